// libFuzzer target: ssch-fit's URDF-to-model path on arbitrary URDF text, everything up to the
// optimiser: loadUrdf, robotInput, the joint settings, prepareBody and robotModel (validation
// and the default ignore pairs), as robotPlan in fitter/cli/ssch_fit.cpp runs them.
//
// The file system: the text goes to one file in a private temporary folder (loadUrdf reads a
// file); ROS_PACKAGE_PATH is unset and the only package is "humanoid". Every mesh element that
// resolves is redirected to one of a fixed set of small meshes, listed in the file
// SSCH_FUZZ_URDF_MESHES (tests/fuzz/CMakeLists.txt writes it): a mesh whose file name is that of
// a "named" mesh gets it, any other one of the "any" meshes by a hash of its filename. So no path
// the input names is ever opened, while the mesh branches of robotInput (the cache, the split
// modes, the warnings, unusable meshes) still run. The split mode and --use-visual come from a
// hash of the text.
//
// Bad input may only raise InputError. A model that comes out (each body's shape here is its
// hull with radius 0, which is what the fit would start from) must hold:
//  - its JSON reads back and serialises to the same text (ssch-check can read what ssch-fit
//    writes);
//  - every body's link lies where the URDF puts it: Kinematics at q = 0 times the body's
//    recorded link_origin equals the product of the URDF joint origins and joint motions (mimic
//    offsets applied) from the root down to the link, walked here from the joint list alone.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "ssch/fit/hull_points.hpp"
#include "ssch/fit/urdf_loader.hpp"
#include "ssch/fit/urdf_model.hpp"
#include "ssch/kinematics.hpp"
#include "ssch/model_json.hpp"
#include "ssch/private_folder.hpp"

#ifndef SSCH_FUZZ_URDF_MESHES
#error "SSCH_FUZZ_URDF_MESHES must name the file that lists the meshes, one a line"
#endif
#ifndef SSCH_HUMANOID_DIR
#error "SSCH_HUMANOID_DIR must name data/humanoid"
#endif

namespace {

namespace fs = std::filesystem;
using ssch::Pose;
using ssch::Vec3;

/// The private folder with the URDF file, and the meshes that mesh elements get.
class Workspace {
 public:
  Workspace() {
    unsetenv("ROS_PACKAGE_PATH");
    std::ifstream list(SSCH_FUZZ_URDF_MESHES);
    for (std::string kind, mesh; list >> kind && std::getline(list >> std::ws, mesh);) {
      (kind == "named" ? named_ : any_).emplace_back(mesh);
    }
    SSCH_FUZZ_CHECK(!any_.empty());
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  fs::path write(const std::string& text) const {
    const fs::path file = dir_.path() / "robot.urdf";
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
    SSCH_FUZZ_CHECK(out.good());
    return file;
  }
  const fs::path& meshFor(const std::string& filename) const {
    const fs::path name = fs::path(filename).filename();
    for (const fs::path& mesh : named_) {
      if (mesh.filename() == name) return mesh;
    }
    return any_[std::hash<std::string>{}(filename) % any_.size()];
  }

 private:
  ssch::PrivateFolder dir_{"ssch-fuzz-urdf"};
  std::vector<fs::path> any_;
  std::vector<fs::path> named_;
};

const Workspace& workspace() {
  static const Workspace instance;
  return instance;
}

void redirectMeshes(std::vector<ssch::fit::UrdfGeometry>& elements) {
  for (ssch::fit::UrdfGeometry& element : elements) {
    if (element.kind == ssch::fit::UrdfGeometry::Kind::kMesh && element.problem.empty()) {
      element.file = workspace().meshFor(element.filename);
    }
  }
}

/// The link's pose in the root link's frame at q = 0 (mimic joints at their offset), from the
/// URDF joints alone; `reach` sums the translation lengths on the way (the rounding scale).
Pose urdfLinkPose(const ssch::fit::UrdfRobot& robot, const std::string& link, double& reach) {
  std::map<std::string, const ssch::fit::UrdfJoint*> parent_joint;
  for (const ssch::fit::UrdfJoint& joint : robot.joints) parent_joint[joint.child] = &joint;
  Pose pose = Pose::Identity();
  reach = 0.0;
  for (auto up = parent_joint.find(link); up != parent_joint.end();
       up = parent_joint.find(up->second->parent)) {
    const ssch::fit::UrdfJoint& joint = *up->second;
    const double value = joint.mimic ? joint.mimic->offset : 0.0;
    Pose motion = Pose::Identity();
    if (joint.type == "revolute" || joint.type == "continuous") {
      motion.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
    } else if (joint.type == "prismatic") {
      motion.translation() = value * joint.axis;
    }
    pose = joint.origin * motion * pose;
    reach += joint.origin.translation().norm() + std::abs(value);
  }
  return pose;
}

void checkLinkPlaces(const ssch::fit::UrdfRobot& robot, const ssch::Model& model) {
  const ssch::Kinematics kinematics(model);
  const std::vector<double> q(kinematics.jointCount(), 0.0);
  std::vector<Pose> world(kinematics.frameCount());
  kinematics.worldPoses(q, world);
  for (const ssch::Body& body : model.bodies) {
    double reach = 0.0;
    const Pose expected = urdfLinkPose(robot, body.fit.at("link").get<std::string>(), reach);
    if (!expected.matrix().allFinite()) continue;  // beyond doubles on the way; nothing to compare
    const nlohmann::json& at = body.fit.at("link_origin");
    ssch::Origin origin;
    for (int i = 0; i < 3; ++i) {
      origin.xyz[i] = at.at("xyz").at(i).get<double>();
      origin.rpy[i] = at.at("rpy").at(i).get<double>();
    }
    const Pose got = world[kinematics.frameIndex(body.frame)] * ssch::originPose(origin);
    // Each joint step rounds the rotation by a few eps and the position by a few eps of the
    // distance travelled so far; 1e-9 leaves orders of magnitude for chains of any depth a URDF
    // of fuzzer size can hold.
    SSCH_FUZZ_CHECK((got.linear() - expected.linear()).cwiseAbs().maxCoeff() <= 1e-9);
    SSCH_FUZZ_CHECK((got.translation() - expected.translation()).norm() <= 1e-9 * (1.0 + reach));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const fs::path file = workspace().write(text);
  const std::size_t hash = std::hash<std::string>{}(text);
  ssch::fit::RobotOptions options;
  options.split = static_cast<ssch::fit::SplitMode>(hash % 4);
  options.use_visual = (hash / 4) % 2 == 1;
  ssch::fit::UrdfRobot robot;
  ssch::fit::RobotInput input;
  std::vector<ssch::fit::FittedBody> fitted;
  try {
    robot = ssch::fit::loadUrdf(file, {{"humanoid", fs::path(SSCH_HUMANOID_DIR)}});
    for (ssch::fit::UrdfLink& link : robot.links) {
      redirectMeshes(link.collision);
      redirectMeshes(link.visual);
    }
    input = ssch::fit::robotInput(robot, options);
    if (input.bodies.empty()) return 0;  // ssch-fit: "no link has geometry to fit"
    ssch::fit::applyJointSettings(input.model, ssch::fit::FitConfig{}, file.string());
    for (const ssch::fit::BodyInput& body : input.bodies) {
      const ssch::fit::BodyPoints points = ssch::fit::prepareBody(body.vertices, body.name);
      fitted.push_back({ssch::Ssch(points.hull, 0.0, body.name), {}});
    }
  } catch (const ssch::InputError&) {
    return 0;
  }
  const ssch::Model model = ssch::fit::robotModel(input.model, input.bodies, fitted);
  const std::string once = ssch::modelToJson(model);
  const ssch::Model reread = ssch::parseModel(once, "fuzz-urdf.json");
  SSCH_FUZZ_CHECK(ssch::modelToJson(reread) == once);
  checkLinkPlaces(robot, reread);
  return 0;
}
