#include "ssch/intervals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssch {
namespace {

// The interval ends are computed in floating point; widening them outward by a few ulps of their
// magnitude keeps the interval a superset of the exact one of eq. 35.
Interval widenForRounding(Interval interval) {
  const double slack = 8.0 * std::numeric_limits<double>::epsilon() *
                       (std::abs(interval.lo) + std::abs(interval.hi));
  return {interval.lo - slack, interval.hi + slack};
}

/// q+- of eq. 36 for the extreme acceleration sign x a_max during the latency.
template <typename Real>
Real brakingEnd(Real q, Real qd, Real a_max, Real a_brake, Real latency, Real sign) {
  const Real qd_end = qd + sign * a_max * latency;  // eq. 37
  return q + (qd + qd_end) / 2 * latency + qd_end * std::abs(qd_end) / (2 * a_brake);
}

Interval limitTo(const Joint& joint, Interval interval, double q) {
  interval.lo -= joint.uncertainty;
  interval.hi += joint.uncertainty;
  if (joint.type != JointType::kContinuous) {
    interval.lo = std::min(std::max(interval.lo, joint.lower), q);
    interval.hi = std::max(std::min(interval.hi, joint.upper), q);
  }
  return interval;
}

}  // namespace

Interval brakingInterval(double q, double qd, double a_max, double a_brake, double latency) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  // With |qd|, a_max, a_B and t_L each 0 or within [1/R, R], R = 1e50, no intermediate of
  // eq. 36-37 leaves double's normal range [2.2e-308, 1.8e308]: qd_end^2 / a_B lies within
  // [R^-5, R^5], also where qd_end cancels (qd - a_max t_L is then 0 or a multiple of the ulp of
  // |qd| >= 1/R). So double is exact to rounding there, which widenForRounding covers. Outside it,
  // double went wrong: for qd = 1e308 and t_L = 0, (qd + qd_end) / 2 overflowed to inf and inf x 0
  // is NaN, which min and max skip, so the interval shrank to q; and products of tiny values
  // underflowed to 0. long double's exponent (15 bits on x86-64 and AArch64) holds every such
  // intermediate, and its ends are rounded outward to double. It is slow on AArch64 (software quad
  // precision), but only such inputs take it.
  const auto ordinary = [](double x) {
    x = std::abs(x);
    return x == 0.0 || (x >= 1e-50 && x <= 1e50);
  };
  const bool in_range = ordinary(qd) && ordinary(a_max) && ordinary(a_brake) && ordinary(latency);
  double lo = q;
  double hi = q;
  for (const double sign : {-1.0, 1.0}) {
    double q_lo = 0.0;
    double q_hi = 0.0;
    if (in_range) {
      q_lo = q_hi = brakingEnd<double>(q, qd, a_max, a_brake, latency, sign);
    } else {
      const long double exact = brakingEnd<long double>(q, qd, a_max, a_brake, latency, sign);
      q_lo = q_hi = static_cast<double>(exact);
      if (q_lo > exact) q_lo = std::nextafter(q_lo, -kInfinity);
      if (q_hi < exact) q_hi = std::nextafter(q_hi, kInfinity);
    }
    // A NaN input, or an infinite one (inf - inf): the motion is not bounded, and neither is the
    // interval (limitTo keeps a joint with limits within them).
    if (std::isnan(q_lo)) return {-kInfinity, kInfinity};
    lo = std::min(lo, q_lo);  // eq. 35
    hi = std::max(hi, q_hi);
  }
  return widenForRounding({lo, hi});
}

JointIntervals::JointIntervals(const Kinematics& kinematics, const IntervalSettings& settings)
    : kinematics_(&kinematics), latency_(settings.latency) {
  if (!(latency_ >= 0.0) || !std::isfinite(latency_)) {
    throw InputError("latency: expected a finite value >= 0 s");
  }
  const int n = kinematics.jointCount();
  acceleration_.assign(n, 0.0);
  deceleration_.assign(n, 0.0);
  for (int frame = 0; frame < kinematics.frameCount(); ++frame) {
    const auto& joint = kinematics.frame(frame).joint;
    if (!joint || joint->mimic) continue;
    const int j = kinematics.drivingJoint(frame);
    const auto a_max = joint->acceleration ? joint->acceleration : settings.default_acceleration;
    const auto a_brake = joint->deceleration ? joint->deceleration : settings.default_deceleration;
    // The model's frames are the kinematics' frames, in the same order: the JSON pointer.
    std::string where = "/frames/";  // appended: GCC 12 warns falsely on "..." + to_string
    where += std::to_string(frame) + "/joint: joint '" + joint->name;
    if (!a_max || !(*a_max > 0.0)) {
      throw InputError(where + "' has no acceleration (a_max); give one or pass --acceleration");
    }
    if (!a_brake || !(*a_brake > 0.0)) {
      throw InputError(where + "' has no deceleration (a_B); give one or pass --deceleration");
    }
    acceleration_[j] = *a_max;
    deceleration_[j] = *a_brake;
  }
}

void JointIntervals::compute(std::span<const double> q, std::span<const double> qd,
                             std::span<Interval> frame_intervals) const {
  for (int frame = 0; frame < kinematics_->frameCount(); ++frame) {
    const auto& joint = kinematics_->frame(frame).joint;
    if (!joint) {
      frame_intervals[frame] = {0.0, 0.0};
      continue;
    }
    const int j = kinematics_->drivingJoint(frame);
    const int master_frame = kinematics_->jointFrame(j);
    const Interval master =
        limitTo(*kinematics_->frame(master_frame).joint,
                brakingInterval(q[j], qd[j], acceleration_[j], deceleration_[j], latency_), q[j]);
    if (!joint->mimic) {
      frame_intervals[frame] = master;
      continue;
    }
    // A multiplier of 0 pins the mimic at its offset, even where the master's interval is
    // unbounded (0 x inf would be NaN).
    const double multiplier = joint->mimic->multiplier;
    const double a = multiplier == 0.0 ? 0.0 : multiplier * master.lo;
    const double b = multiplier == 0.0 ? 0.0 : multiplier * master.hi;
    const double offset = joint->mimic->offset;
    frame_intervals[frame] =
        limitTo(*joint, widenForRounding({std::min(a, b) + offset, std::max(a, b) + offset}),
                kinematics_->frameJointValue(frame, q));
  }
}

}  // namespace ssch
