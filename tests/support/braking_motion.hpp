// Ground truth for motion safety (checker_test's MotionSafety tests, the soak in tests/soak):
// smooth random motions of a model's joints, the true braking motion a checker's cycle approves,
// densely sampled, and the bodies' closest distance along it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "ssch/checker.hpp"
#include "ssch/intervals.hpp"
#include "ssch/kinematics.hpp"
#include "ssch/trajectory.hpp"

namespace ssch::test {

/// A smooth random motion of every joint: q_j(t) = c_j + A_j sin(w_j t + phi_j), centred in the
/// middle 40 % of the joint's range, amplitude up to `amplitude` times the range, w in [0.5, 3]
/// rad/s (accelerations well below a_max = 20 rad/s^2 on the sample humanoid). Seeded.
struct RandomMotion {
  RandomMotion(const Kinematics& kinematics, std::uint64_t seed, double amplitude = 0.25);
  /// Positions and velocities at time t (both sized jointCount()).
  void at(double t, std::vector<double>& q, std::vector<double>& qd) const;
  std::vector<double> centre, amplitude, omega, phase;
};

/// The braking motion that cycle k of `trajectory` approves: the trajectory runs on for the
/// latency (it is the next cycle that may brake; cubic Hermite between samples k and k+1, 11
/// samples), then every joint decelerates at a_B to standstill, sampled every millisecond.
std::vector<std::vector<double>> brakingMotion(const Trajectory& trajectory, std::size_t k,
                                               const JointIntervals& intervals);

/// The smallest lower bound, over all checked pairs and all samples, of the distance of the
/// bodies themselves (stateDistances: GJK to convergence, not swept) along `samples`.
double closestAlong(const Checker& checker, const std::vector<std::vector<double>>& samples);

}  // namespace ssch::test
