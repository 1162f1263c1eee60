// libFuzzer target: the trajectory CSV parser on arbitrary bytes, against the sample humanoid.
// Bad input may only raise InputError. A trajectory that parses must hold what the checker
// relies on: one finite position and velocity per joint and sample, strictly increasing finite
// times; and the checker's first cycles on it must give a distance bound that is a number.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "ssch/checker.hpp"
#include "ssch/model_json.hpp"
#include "ssch/trajectory.hpp"

#ifndef SSCH_HUMANOID_MODEL
#error "SSCH_HUMANOID_MODEL must name data/humanoid/model.json"
#endif

namespace {

ssch::Checker& checker() {
  static ssch::Checker instance(ssch::readModel(SSCH_HUMANOID_MODEL), ssch::CheckerSettings{});
  return instance;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ssch::Checker& check = checker();
  ssch::Trajectory trajectory;
  try {
    trajectory = ssch::parseTrajectory(text, "fuzz.csv", check.kinematics());
  } catch (const ssch::InputError&) {
    return 0;
  }
  const std::size_t joints = static_cast<std::size_t>(check.kinematics().jointCount());
  const std::size_t n = trajectory.time.size();
  SSCH_FUZZ_CHECK(n > 0 && trajectory.position.size() == n && trajectory.velocity.size() == n);
  for (std::size_t k = 0; k < n; ++k) {
    SSCH_FUZZ_CHECK(std::isfinite(trajectory.time[k]));
    SSCH_FUZZ_CHECK(k == 0 || trajectory.time[k] > trajectory.time[k - 1]);
    SSCH_FUZZ_CHECK(trajectory.position[k].size() == joints);
    SSCH_FUZZ_CHECK(trajectory.velocity[k].size() == joints);
    for (std::size_t j = 0; j < joints; ++j) {
      SSCH_FUZZ_CHECK(std::isfinite(trajectory.position[k][j]));
      SSCH_FUZZ_CHECK(std::isfinite(trajectory.velocity[k][j]));
    }
  }
  check.reset();
  for (std::size_t k = 0; k < std::min<std::size_t>(n, 3); ++k) {
    const ssch::CycleResult r =
        check.cycle(trajectory.position[k], trajectory.velocity[k], ssch::CheckMode::kRealtime);
    SSCH_FUZZ_CHECK(!std::isnan(r.min_distance));
  }
  return 0;
}
