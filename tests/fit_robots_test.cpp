// The real robots in ../shared/robots (panda: OBJ, ur5: STL and DAE, icub: Y-up DAE with
// polygons, baxter: DAE with node transforms and primitives) load as a user expects: every fitted
// body's vertices, placed at q = 0 by ssch's kinematics, have the world bounding box of the
// URDF's collision geometry placed by an independent walk of urdfdom's own joint tree here (mesh
// vertices through the mesh loader, primitives by closed forms), and each robot has a plausible
// size. Skipped when the folder is absent.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "ssch/fit/mesh_loader.hpp"
#include "ssch/fit/urdf_loader.hpp"
#include "ssch/fit/urdf_model.hpp"
#include "ssch/kinematics.hpp"
#include "support/source_dir.hpp"

namespace ssch::fit {
namespace {

namespace fs = std::filesystem;

fs::path robotsDir() {
  return ssch::test::sourceDir() / ".." / "shared" / "robots";
}

struct Box {
  Vec3 lo = Vec3::Constant(1e300);
  Vec3 hi = Vec3::Constant(-1e300);
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box& b) {
    add(b.lo);
    add(b.hi);
  }
};

Pose toEigen(const urdf::Pose& p) {
  Pose out = Pose::Identity();
  out.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  out.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                     .normalized()
                     .toRotationMatrix();
  return out;
}

/// World pose of a link at q = 0 from urdfdom's tree (joint motion at 0 is the identity).
Pose linkPose(const urdf::LinkConstSharedPtr& link) {
  if (!link->parent_joint) return Pose::Identity();
  return linkPose(link->getParent()) *
         toEigen(link->parent_joint->parent_to_joint_origin_transform);
}

/// Bounding box of one collision element in the world; `slack` is how much larger the fitted
/// tessellation of a curved primitive may be per side.
Box elementBox(const urdf::Collision& c, const Pose& link, const fs::path& dir, double& slack) {
  const Pose t = link * toEigen(c.origin);
  Box box;
  const urdf::Geometry& g = *c.geometry;
  if (g.type == urdf::Geometry::MESH) {
    const auto& mesh = static_cast<const urdf::Mesh&>(g);
    const Vec3 scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
    for (const Vec3& v : loadMesh(dir / mesh.filename).vertices())
      box.add(t * v.cwiseProduct(scale));
    return box;
  }
  const Eigen::Matrix3d r = t.linear();
  Vec3 half = Vec3::Zero();
  if (g.type == urdf::Geometry::BOX) {
    const auto& b = static_cast<const urdf::Box&>(g);
    half = r.cwiseAbs() * Vec3(b.dim.x, b.dim.y, b.dim.z) / 2.0;
  } else if (g.type == urdf::Geometry::SPHERE) {
    const double radius = static_cast<const urdf::Sphere&>(g).radius;
    half = Vec3::Constant(radius);
    slack = std::max(slack, radius * kPrimitiveTolerance);
  } else {
    const auto& cyl = static_cast<const urdf::Cylinder&>(g);
    const Vec3 axis = r.col(2);
    for (int k = 0; k < 3; ++k) {
      half[k] = std::abs(axis[k]) * cyl.length / 2 +
                cyl.radius * std::sqrt(std::max(0.0, 1.0 - axis[k] * axis[k]));
    }
    slack = std::max(slack, cyl.radius * kPrimitiveTolerance);
  }
  box.add(t.translation() - half);
  box.add(t.translation() + half);
  return box;
}

struct Expected {
  const char* robot;
  int bodies;
  int frames;
  int axis;  ///< the axis whose extent is checked
  double min_extent;
  double max_extent;
};

void PrintTo(const Expected& e, std::ostream* out) {
  *out << e.robot;
}

class FitRobots : public ::testing::TestWithParam<Expected> {};

TEST_P(FitRobots, LinksLoadInTheirUrdfFrames) {
  const Expected e = GetParam();
  const fs::path dir = robotsDir() / e.robot;
  if (!fs::exists(dir / "robot.urdf")) GTEST_SKIP() << dir << " is absent";
  const fs::path file = dir / "robot.urdf";
  const RobotInput input = robotInput(loadUrdf(file), {});
  Model model = input.model;
  applyJointSettings(model, {}, file.string());
  const Kinematics kinematics(model);
  std::vector<Pose> world(kinematics.frameCount());
  const std::vector<double> q(kinematics.jointCount(), 0.0);
  kinematics.worldPoses(q, world);

  const urdf::ModelInterfaceSharedPtr oracle = urdf::parseURDFFile(file.string());
  ASSERT_TRUE(oracle);
  Box robot;
  int checked = 0;
  for (const BodyInput& body : input.bodies) {
    SCOPED_TRACE(body.name);
    const urdf::LinkConstSharedPtr link = oracle->getLink(body.record.at("link"));
    ASSERT_TRUE(link);
    Box expected;
    double slack = 0.0;
    const Pose pose = linkPose(link);
    for (const auto& c : link->collision_array) expected.add(elementBox(*c, pose, dir, slack));
    Box actual;
    const Pose& frame = world[kinematics.frameIndex(body.frame)];
    for (const Vec3& v : body.vertices) actual.add(frame * v);
    const double tolerance = 1e-9 + slack;
    EXPECT_LE((actual.lo - expected.lo).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_LE((actual.hi - expected.hi).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_TRUE((actual.lo.array() <= expected.lo.array() + 1e-9).all())  // never smaller
        << actual.lo.transpose() << " vs " << expected.lo.transpose();
    EXPECT_TRUE((actual.hi.array() >= expected.hi.array() - 1e-9).all())
        << actual.hi.transpose() << " vs " << expected.hi.transpose();
    robot.add(actual);
    ++checked;
  }
  EXPECT_EQ(checked, e.bodies);
  EXPECT_EQ(static_cast<int>(model.frames.size()), e.frames);
  const Vec3 extent = robot.hi - robot.lo;
  std::printf("%s: %d bodies, %zu frames, extent at q = 0: %.3f x %.3f x %.3f m\n", e.robot,
              checked, model.frames.size(), extent.x(), extent.y(), extent.z());
  EXPECT_GE(extent[e.axis], e.min_extent);
  EXPECT_LE(extent[e.axis], e.max_extent);
}

INSTANTIATE_TEST_SUITE_P(Robots, FitRobots,
                         // Heights (z) at q = 0: panda stands ~1.1 m with its hand, iCub
                         // ~1 m, Baxter on its pedestal ~1.9 m; the UR5 lies along x, reach
                         // 0.85 m plus its base.
                         ::testing::Values(Expected{"panda", 11, 10, 2, 0.9, 1.3},
                                           Expected{"ur5", 8, 7, 0, 0.8, 1.2},
                                           Expected{"icub", 28, 33, 2, 0.8, 1.2},
                                           Expected{"baxter", 37, 20, 2, 1.6, 2.1}),
                         [](const auto& info) { return std::string(info.param.robot); });

}  // namespace
}  // namespace ssch::fit
