// Joint intervals that bound the braking motion (paper step 1, eq. 35-37).
//
// If the robot starts braking at the next cycle, joint j first moves for the latency t_L with an
// acceleration of at most a_max, then stops with a deceleration of at least a_B. Every such motion
// stays within
//   [q0, q1] = [min(q, q-, q+), max(q, q-, q+)]                                    (eq. 35)
//   q+- = q + (qd + qd+-) / 2 t_L + qd+- |qd+-| / (2 a_B)                            (eq. 36)
//   qd+- = qd +- a_max t_L                                                          (eq. 37)
// because the extreme accelerations +-a_max maximise (minimise) the position at every instant of
// the latency, the stopping distance grows with the speed reached, and a motion that reverses
// passes through q. The interval is widened by the joint's `uncertainty` on both sides and
// intersected with its position limits (but always keeps q itself, so a measurement slightly
// beyond a limit stays covered). A mimic joint's interval is its master's mapped through
// multiplier and offset, widened by its own uncertainty and limited by its own limits.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "ssch/kinematics.hpp"

namespace ssch {

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  double width() const { return hi - lo; }
  bool contains(double x) const { return lo <= x && x <= hi; }
};

struct IntervalSettings {
  double latency = 0.01;                       ///< t_L [s]
  std::optional<double> default_acceleration;  ///< a_max for joints whose model gives none
  std::optional<double> default_deceleration;  ///< a_B for joints whose model gives none
};

/// eq. 35-37 for one joint with a_max > 0, a_B > 0, t_L >= 0.
Interval brakingInterval(double q, double qd, double a_max, double a_brake, double latency);

/// Per-frame joint intervals, computed every cycle without allocation.
class JointIntervals {
 public:
  /// Throws InputError naming the first joint that lacks an acceleration or deceleration when no
  /// default is given, or a negative latency.
  JointIntervals(const Kinematics& kinematics, const IntervalSettings& settings);

  /// Fills `frame_intervals` (one entry per frame; fixed frames get [0, 0]) from the independent
  /// joints' positions q and velocities qd.
  void compute(std::span<const double> q, std::span<const double> qd,
               std::span<Interval> frame_intervals) const;

  double acceleration(int joint) const { return acceleration_[joint]; }
  double deceleration(int joint) const { return deceleration_[joint]; }
  double latency() const { return latency_; }

 private:
  const Kinematics* kinematics_;
  std::vector<double> acceleration_;  // per independent joint
  std::vector<double> deceleration_;
  double latency_;
};

}  // namespace ssch
