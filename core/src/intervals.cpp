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
  double lo = q;
  double hi = q;
  for (const double sign : {-1.0, 1.0}) {
    const double qd_end = qd + sign * a_max * latency;        // eq. 37
    const double q_end = q + 0.5 * (qd + qd_end) * latency +  // eq. 36
                         qd_end * std::abs(qd_end) / (2.0 * a_brake);
    lo = std::min(lo, q_end);  // eq. 35
    hi = std::max(hi, q_end);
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
    if (!a_max || !(*a_max > 0.0)) {
      throw InputError("joint '" + joint->name +
                       "' has no acceleration (a_max) in the model; give one or pass "
                       "--acceleration");
    }
    if (!a_brake || !(*a_brake > 0.0)) {
      throw InputError("joint '" + joint->name +
                       "' has no deceleration (a_B) in the model; give one or pass "
                       "--deceleration");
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
    const double a = joint->mimic->multiplier * master.lo + joint->mimic->offset;
    const double b = joint->mimic->multiplier * master.hi + joint->mimic->offset;
    frame_intervals[frame] = limitTo(*joint, widenForRounding({std::min(a, b), std::max(a, b)}),
                                     kinematics_->frameJointValue(frame, q));
  }
}

}  // namespace ssch
