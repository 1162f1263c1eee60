#include "fit_support/robot_bodies.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <stdexcept>

#include "ssch/fit/mesh_loader.hpp"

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
  const std::filesystem::path urdf = dir / "robot.urdf";
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf.string());
  if (!model) throw std::runtime_error(urdf.string() + ": urdfdom cannot read it");
  std::vector<RobotBody> bodies;
  for (const auto& [name, link] : model->links_) {
    RobotBody body{robot, name, {}};
    for (const urdf::CollisionSharedPtr& collision : link->collision_array) {
      if (!collision->geometry || collision->geometry->type != urdf::Geometry::MESH) continue;
      const auto& mesh = static_cast<const urdf::Mesh&>(*collision->geometry);
      const urdf::Pose& o = collision->origin;
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translate(Vec3(o.position.x, o.position.y, o.position.z));
      pose.rotate(Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z));
      const Vec3 scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      for (const Vec3& p : loadMesh(dir / mesh.filename).vertices()) {
        body.vertices.push_back(pose * scale.cwiseProduct(p));
      }
    }
    if (!body.vertices.empty()) bodies.push_back(std::move(body));
  }
  return bodies;
}

}  // namespace ssch::fit::test
