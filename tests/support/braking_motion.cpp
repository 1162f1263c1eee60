#include "support/braking_motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "test_random.hpp"

namespace ssch::test {

RandomMotion::RandomMotion(const Kinematics& k, std::uint64_t seed, double max_amplitude) {
  Random random(seed);
  for (int j = 0; j < k.jointCount(); ++j) {
    const Joint& joint = *k.frame(k.jointFrame(j)).joint;
    const double span = joint.upper - joint.lower;
    centre.push_back(joint.lower + span * random.uniform(0.3, 0.7));
    amplitude.push_back(span * random.uniform(0.0, max_amplitude));
    omega.push_back(random.uniform(0.5, 3.0));
    phase.push_back(random.uniform(0, 6.28));
  }
}

void RandomMotion::at(double t, std::vector<double>& q, std::vector<double>& qd) const {
  for (std::size_t j = 0; j < centre.size(); ++j) {
    q[j] = centre[j] + amplitude[j] * std::sin(omega[j] * t + phase[j]);
    qd[j] = amplitude[j] * omega[j] * std::cos(omega[j] * t + phase[j]);
  }
}

std::vector<std::vector<double>> brakingMotion(const Trajectory& trajectory, std::size_t k,
                                               const JointIntervals& intervals) {
  std::vector<std::vector<double>> samples;
  const std::size_t next = std::min(k + 1, trajectory.time.size() - 1);
  const double dt = trajectory.time[next] - trajectory.time[k];
  const std::size_t joints = trajectory.position[k].size();
  const int steps = 10;
  for (int s = 0; s <= steps && dt > 0; ++s) {  // cubic Hermite between the two samples
    const double u = static_cast<double>(s) / steps;
    const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
    const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
    std::vector<double> q(joints);
    for (std::size_t j = 0; j < joints; ++j) {
      q[j] = h00 * trajectory.position[k][j] + h10 * dt * trajectory.velocity[k][j] +
             h01 * trajectory.position[next][j] + h11 * dt * trajectory.velocity[next][j];
    }
    samples.push_back(q);
  }
  const std::vector<double>& q1 = trajectory.position[next];
  const std::vector<double>& v1 = trajectory.velocity[next];
  double stop = 0.0;
  for (std::size_t j = 0; j < joints; ++j)
    stop = std::max(stop, std::abs(v1[j]) / intervals.deceleration(j));
  for (double tau = 0.001; tau < stop + 0.001; tau += 0.001) {
    std::vector<double> q(joints);
    for (std::size_t j = 0; j < joints; ++j) {
      const double a = intervals.deceleration(j);
      const double t = std::min(tau, std::abs(v1[j]) / a);
      q[j] = q1[j] + v1[j] * t - 0.5 * std::copysign(a, v1[j]) * t * t;
    }
    samples.push_back(q);
  }
  return samples;
}

double closestAlong(const Checker& checker, const std::vector<std::vector<double>>& samples) {
  double closest = std::numeric_limits<double>::infinity();
  for (const std::vector<double>& q : samples) {
    const std::vector<double> d = stateDistances(checker, q);
    if (!d.empty()) closest = std::min(closest, *std::min_element(d.begin(), d.end()));
  }
  return closest;
}

}  // namespace ssch::test
