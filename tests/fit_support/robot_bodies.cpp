#include "fit_support/robot_bodies.hpp"

#include <cstdlib>

#include "ssch/fit/urdf_loader.hpp"
#include "ssch/fit/urdf_model.hpp"

namespace ssch::fit::test {

const std::vector<std::string>& robotNames() {
  static const std::vector<std::string> names{"panda", "ur5", "icub", "baxter"};
  return names;
}

std::filesystem::path robotsDir(const std::filesystem::path& fallback_source) {
  if (const char* dir = std::getenv("SSCH_ROBOTS_DIR")) return dir;
  const char* source = std::getenv("SSCH_SOURCE_DIR");
  return std::filesystem::path(source ? source : fallback_source.string()) / ".." / "shared" /
         "robots";
}

std::vector<RobotBody> loadRobotBodies(const std::filesystem::path& dir, const std::string& robot) {
  RobotInput input = robotInput(loadUrdf(dir / "robot.urdf"), RobotOptions{});
  std::vector<RobotBody> bodies;
  for (BodyInput& body : input.bodies) {
    bodies.push_back({robot, body.name, body.source, std::move(body.vertices)});
  }
  return bodies;
}

}  // namespace ssch::fit::test
