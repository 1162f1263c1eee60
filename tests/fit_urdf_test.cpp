// Tests of URDF input: urdf_loader (urdfdom, file order, paths, mimic chains, one-line errors),
// urdf_model (fixed-joint merging, element placement, splitting, joint settings, default sweeps),
// fit_config, ignore_pairs and mesh_split. Expected poses are composed here from the URDF's
// numbers with Eigen's AngleAxis, independently of the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "ssch/fit/fit_config.hpp"
#include "ssch/fit/ignore_pairs.hpp"
#include "ssch/fit/mesh_split.hpp"
#include "ssch/fit/urdf_loader.hpp"
#include "ssch/fit/urdf_model.hpp"
#include "ssch/kinematics.hpp"
#include "support/fit_config_text.hpp"
#include "support/input_error.hpp"
#include "support/scratch_dir.hpp"
#include "support/source_dir.hpp"

namespace ssch::fit {
namespace {

namespace fs = std::filesystem;

Pose pose(const Vec3& xyz, const Vec3& rpy) {
  Pose out = Pose::Identity();
  out.translation() = xyz;
  out.linear() =
      (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
          .toRotationMatrix();
  return out;
}

double poseError(const Pose& a, const Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

const char* kTetra =
    "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
const std::vector<Vec3> kTetraVertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};

// A toy robot: a fixed joint, a mesh with scale and origin from a package, primitives, a link
// without geometry, one with only visual geometry, a continuous joint and a mimic chain.
const char* kToy = R"(<?xml version="1.0"?>
<robot name="toy">
  <link name="base">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.2 0.2"/></geometry></collision>
  </link>
  <link name="mount">
    <collision>
      <origin xyz="0.01 0 0" rpy="0 0 1.5707963267948966"/>
      <geometry><mesh filename="package://toypkg/meshes/tetra.obj" scale="2 1 0.5"/></geometry>
    </collision>
  </link>
  <link name="arm">
    <collision name="upper"><origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry></collision>
    <collision name="tip"><origin xyz="0 0 0.3"/><geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
  <link name="tool"/>
  <link name="finger">
    <visual><geometry><box size="0.01 0.01 0.05"/></geometry></visual>
  </link>
  <joint name="fix" type="fixed"><parent link="base"/><child link="mount"/>
    <origin xyz="0 0 0.2" rpy="0.3 0 0"/></joint>
  <joint name="shoulder" type="revolute"><parent link="mount"/><child link="arm"/>
    <origin xyz="0 0.1 0.05" rpy="0 0.2 0"/><axis xyz="0 0 2"/>
    <limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
  <joint name="wrist" type="continuous"><parent link="arm"/><child link="tool"/>
    <origin xyz="0 0 0.35"/><axis xyz="1 0 0"/><limit velocity="3" effort="1"/>
    <mimic joint="shoulder" multiplier="2" offset="0.1"/></joint>
  <joint name="slide" type="prismatic"><parent link="tool"/><child link="finger"/>
    <axis xyz="0 1 0"/><limit lower="0.01" upper="0.04" velocity="0.1" effort="1"/>
    <mimic joint="wrist" multiplier="3" offset="0.5"/></joint>
</robot>
)";

class FitUrdf : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "pkg/meshes");
    std::ofstream(dir_ / "pkg/meshes/tetra.obj") << kTetra;
  }

  fs::path write(const std::string& name, const std::string& content) {
    return dir_.write(name, content);
  }

  UrdfRobot toy() { return loadUrdf(write("toy.urdf", kToy), {{"toypkg", dir_ / "pkg"}}); }

  test::ScratchDir dir_{"fit_urdf_test"};
};

const Frame* findFrame(const Model& model, const std::string& name) {
  for (const Frame& f : model.frames)
    if (f.name == name) return &f;
  return nullptr;
}

TEST_F(FitUrdf, LoadsLinksAndJointsInFileOrderWithResolvedMimicChains) {
  const UrdfRobot robot = toy();
  EXPECT_EQ(robot.name, "toy");
  EXPECT_EQ(robot.root, "base");
  std::vector<std::string> links;
  for (const UrdfLink& l : robot.links) links.push_back(l.name);
  EXPECT_EQ(links, (std::vector<std::string>{"base", "mount", "arm", "tool", "finger"}));
  ASSERT_EQ(robot.joints.size(), 4u);
  EXPECT_EQ(robot.joints[1].name, "shoulder");
  EXPECT_EQ(robot.joints[1].axis, Vec3(0, 0, 1));  // normalised
  ASSERT_TRUE(robot.joints[2].mimic);
  EXPECT_EQ(robot.joints[2].mimic->joint, "shoulder");
  // slide = 3 wrist + 0.5 = 3 (2 shoulder + 0.1) + 0.5
  ASSERT_TRUE(robot.joints[3].mimic);
  EXPECT_EQ(robot.joints[3].mimic->joint, "shoulder");
  EXPECT_DOUBLE_EQ(robot.joints[3].mimic->multiplier, 6.0);
  EXPECT_DOUBLE_EQ(robot.joints[3].mimic->offset, 0.8);
  EXPECT_EQ(robot.links[1].collision[0].file, dir_ / "pkg" / "meshes/tetra.obj");
}

TEST_F(FitUrdf, FixedJointsMergeIntoTheParentFrame) {
  const RobotInput input = robotInput(toy(), {});
  // Frames: base (root), arm, tool, finger; mount is merged into base.
  ASSERT_EQ(input.model.frames.size(), 4u);
  EXPECT_EQ(input.model.frames[0].name, "base");
  const Frame* arm = findFrame(input.model, "arm");
  ASSERT_NE(arm, nullptr);
  EXPECT_EQ(arm->parent, "base");
  const Pose expected_arm = pose({0, 0, 0.2}, {0.3, 0, 0}) * pose({0, 0.1, 0.05}, {0, 0.2, 0});
  EXPECT_LT(poseError(originPose(arm->origin), expected_arm), 1e-15);
  ASSERT_TRUE(arm->joint);
  EXPECT_EQ(arm->joint->type, JointType::kRevolute);
  EXPECT_EQ(arm->joint->velocity, 2.0);
  EXPECT_FALSE(arm->joint->acceleration);  // never invented
  const Frame* finger = findFrame(input.model, "finger");
  ASSERT_NE(finger, nullptr);
  EXPECT_EQ(finger->parent, "tool");
  EXPECT_EQ(finger->joint->type, JointType::kPrismatic);
  EXPECT_EQ(findFrame(input.model, "tool")->joint->type, JointType::kContinuous);

  // Bodies: base, mount (on base), arm (cylinder + sphere); tool and finger skipped.
  ASSERT_EQ(input.bodies.size(), 3u);
  EXPECT_EQ(input.bodies[1].name, "mount");
  EXPECT_EQ(input.bodies[1].frame, "base");
  EXPECT_EQ(input.bodies[2].source, "cylinder r 0.03 l 0.3 + sphere r 0.04");
  ASSERT_EQ(input.warnings.size(), 1u);
  EXPECT_EQ(input.warnings[0], (dir_ / "toy.urdf").string() +
                                   ": 2 links have no collision geometry, skipped (--use-visual"
                                   " uses visual geometry): 'tool', 'finger'");

  // The mesh: scaled in its file frame, then the collision origin, then the fixed joint.
  const Pose mesh_in_base =
      pose({0, 0, 0.2}, {0.3, 0, 0}) * pose({0.01, 0, 0}, {0, 0, std::numbers::pi / 2});
  // (assimp repeats the vertices per face and reads them as floats.)
  std::vector<int> seen(4, 0);
  for (const Vec3& v : input.bodies[1].vertices) {
    bool found = false;
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec3 expected = mesh_in_base * kTetraVertices[k].cwiseProduct(Vec3(2, 1, 0.5));
      if ((v - expected).norm() < 1e-8) found = ++seen[k] > 0;  // assimp reads floats
    }
    EXPECT_TRUE(found) << v.transpose();
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 0), 0);
  // Recorded link origin: the mount link's pose in the base frame.
  const nlohmann::json& origin = input.bodies[1].record.at("link_origin");
  auto vec = [&](const char* key) {
    return Vec3(origin[key][0].get<double>(), origin[key][1].get<double>(),
                origin[key][2].get<double>());
  };
  const Pose recorded = pose(vec("xyz"), vec("rpy"));
  EXPECT_LT(poseError(recorded, pose({0, 0, 0.2}, {0.3, 0, 0})), 1e-15);

  // Box corners 0.1 above the base origin; the arm's primitives along its z axis.
  for (const Vec3& v : input.bodies[0].vertices) {
    EXPECT_EQ(std::abs(v.x()), 0.2);
    EXPECT_EQ(std::abs(v.y()), 0.1);
    EXPECT_TRUE(v.z() == 0.0 || v.z() == 0.2) << v.z();
  }
  double zmin = 1e9, zmax = -1e9;
  for (const Vec3& v : input.bodies[2].vertices) {
    zmin = std::min(zmin, v.z());
    zmax = std::max(zmax, v.z());
  }
  EXPECT_NEAR(zmin, 0.0, 1e-15);                                // cylinder bottom
  EXPECT_NEAR(zmax, 0.34, 0.04 * kPrimitiveTolerance + 1e-12);  // sphere top, circumscribed
  EXPECT_GE(zmax, 0.34);
}

TEST_F(FitUrdf, SplitAndUseVisual) {
  RobotOptions options;
  options.split = SplitMode::kFile;
  options.use_visual = true;
  const RobotInput input = robotInput(toy(), options);
  std::vector<std::string> names;
  for (const BodyInput& b : input.bodies) names.push_back(b.name);
  EXPECT_EQ(names, (std::vector<std::string>{"base", "mount", "upper", "tip", "finger"}));
  EXPECT_EQ(input.bodies[4].record.at("geometry"), "visual");
  EXPECT_EQ(input.bodies[4].frame, "finger");
  ASSERT_EQ(input.warnings.size(), 1u);  // tool has nothing at all
  EXPECT_EQ(input.warnings[0], (dir_ / "toy.urdf").string() +
                                   ": link 'tool': neither collision nor visual geometry,"
                                   " skipped");
}

TEST_F(FitUrdf, LinksWithoutGeometryAreOneWarningNamingTheFirstFew) {
  std::string urdf = R"(<robot name="r"><link name="body"><collision><geometry>)"
                     R"(<sphere radius="0.1"/></geometry></collision></link>)";
  for (int k = 1; k <= 1200; ++k) {
    const std::string link = "frame" + std::to_string(k);
    urdf += "<link name=\"" + link + "\"/><joint name=\"j" + std::to_string(k) +
            "\" type=\"fixed\"><parent link=\"body\"/><child link=\"" + link + "\"/></joint>";
  }
  const RobotInput input = robotInput(loadUrdf(write("frames.urdf", urdf + "</robot>")), {});
  ASSERT_EQ(input.bodies.size(), 1u);
  ASSERT_EQ(input.warnings.size(), 1u);
  EXPECT_EQ(input.warnings[0], (dir_ / "frames.urdf").string() +
                                   ": 1200 links have no collision geometry, skipped (--use-visual"
                                   " uses visual geometry): 'frame1', 'frame2', 'frame3', 'frame4',"
                                   " 'frame5', 'frame6', 'frame7', 'frame8' and 1192 more");
}

TEST_F(FitUrdf, JointSettingsAndDefaultSweeps) {
  RobotOptions options;
  options.acceleration = 20.0;
  RobotInput input = robotInput(toy(), options);
  FitConfig config = parseFitConfig(
      R"({"joints": {"wrist": {"sweep": "circ1", "deceleration": 7, "uncertainty": 0.01}}})",
      "cfg.json");
  applyJointSettings(input.model, config, "toy.urdf");
  const Model& m = input.model;
  // A serial chain is one limb: circ2 / trans2 on its first three joints.
  EXPECT_EQ(toString(findFrame(m, "arm")->joint->sweep), "circ2");
  EXPECT_EQ(toString(findFrame(m, "tool")->joint->sweep), "circ1");  // the config's
  EXPECT_EQ(toString(findFrame(m, "finger")->joint->sweep), "trans2");
  EXPECT_EQ(findFrame(m, "tool")->joint->deceleration, 7.0);
  EXPECT_EQ(findFrame(m, "tool")->joint->acceleration, 20.0);
  EXPECT_EQ(findFrame(m, "tool")->joint->uncertainty, 0.01);
  EXPECT_FALSE(findFrame(m, "arm")->joint->deceleration);
}

TEST_F(FitUrdf, HumanoidDefaultSweepsAndCommittedConfig) {
  const UrdfRobot robot = loadUrdf(ssch::test::sourceDir() / "data/humanoid/humanoid.urdf");
  RobotInput input = robotInput(robot, {});
  EXPECT_EQ(input.model.frames.size(), 21u);
  EXPECT_EQ(input.bodies.size(), 26u);
  Model defaults = input.model;
  applyJointSettings(defaults, {}, robot.source);
  for (const Frame& f : defaults.frames) {
    if (!f.joint) continue;
    // The torso is the trunk below the branching at torso3; arms and neck branch off there.
    const bool distal = f.name.find("Arm") != std::string::npos && f.name.back() >= '3';
    EXPECT_EQ(toString(f.joint->sweep), distal ? "circ1" : "circ2") << f.name;
  }
  const FitConfig config = readFitConfig(ssch::test::sourceDir() / "data/humanoid/fit-config.json");
  applyJointSettings(input.model, config, robot.source);
  for (const Frame& f : input.model.frames) {
    if (f.joint && f.name.rfind("torso", 0) == 0) {
      EXPECT_EQ(toString(f.joint->sweep), "circ1");
    }
  }
}

/// Sets an environment variable for its lifetime, then restores it.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnvironment() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// package://NAME is found as ROS 1 and ROS 2 find it, in this order: --package-path,
// ROS_PACKAGE_PATH (ENTRY/NAME or an entry called NAME), AMENT_PREFIX_PATH (PREFIX/share/NAME),
// the URDF's folder or an ancestor called NAME. Each place holds the mesh at another size, so the
// body's extent tells which one was read.
TEST_F(FitUrdf, PackagesAreFoundWhereRos1AndRos2PutThem) {
  auto tetraAt = [&](const fs::path& package, double size) {
    fs::create_directories(dir_ / package / "meshes");
    std::ofstream(dir_ / package / "meshes/tetra.obj")
        << "v 0 0 0\nv " << size << " 0 0\nv 0 " << size << " 0\nv 0 0 " << size
        << "\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  };
  tetraAt("flag/rospkg", 1.0);               // ROS_PACKAGE_PATH entry/NAME
  tetraAt("rospkg", 2.0);                    // an entry called NAME (listed after flag/)
  tetraAt("install/b/share/rospkg", 3.0);    // AMENT_PREFIX_PATH prefix/share/NAME
  tetraAt("override/rospkg", 4.0);           // --package-path
  tetraAt("install/b/share/amentpkg", 5.0);  // found by AMENT_PREFIX_PATH alone
  auto size = [&](const std::string& package, const PackagePaths& packages) {
    const fs::path urdf = write(
        package + ".urdf",
        "<robot name=\"r\"><link name=\"a\"><collision><geometry><mesh filename=\"package://" +
            package + "/meshes/tetra.obj\"/></geometry></collision></link></robot>");
    const RobotInput input = robotInput(loadUrdf(urdf, packages), {});
    double extent = 0.0;
    for (const Vec3& v : input.bodies.at(0).vertices) extent = std::max(extent, v.maxCoeff());
    return extent;
  };
  const ScopedEnvironment ros1("ROS_PACKAGE_PATH", (dir_ / "none").string() + ":" +
                                                       (dir_ / "flag").string() +
                                                       "::" + (dir_ / "rospkg").string());
  const ScopedEnvironment ros2("AMENT_PREFIX_PATH",
                               (dir_ / "install/a").string() + ":" + (dir_ / "install/b").string());
  EXPECT_EQ(size("rospkg", {{"rospkg", dir_ / "override/rospkg"}}), 4.0);
  EXPECT_EQ(size("rospkg", {}), 1.0);
  EXPECT_EQ(size("amentpkg", {}), 5.0);
  {
    const ScopedEnvironment only_entry("ROS_PACKAGE_PATH", (dir_ / "rospkg").string());
    EXPECT_EQ(size("rospkg", {}), 2.0);
  }
  {
    const ScopedEnvironment no_ros1("ROS_PACKAGE_PATH", "");
    EXPECT_EQ(size("rospkg", {}), 3.0);
  }
}

TEST_F(FitUrdf, BadRobotsAreOneLineErrorsNamingFileAndPlace) {
  const std::string link_a = R"(<link name="a"/>)";
  auto robot = [](const std::string& body) {
    return "<?xml version=\"1.0\"?>\n<robot name=\"bad\">\n" + body + "\n</robot>\n";
  };
  auto joint = [](const std::string& attributes, const std::string& inner) {
    return "<joint name=\"j\" " + attributes + "><parent link=\"a\"/><child link=\"b\"/>" + inner +
           "</joint>";
  };
  const std::string ab = link_a + R"(<link name="b"/>)";
  const std::string limit = R"(<limit lower="-1" upper="1" velocity="1" effort="1"/>)";
  struct Case {
    std::string name;
    std::string text;
    std::string expected;  // part of the message
  };
  const std::vector<Case> cases = {
      {"malformed", "<robot name='x'><link name='a'>", "not a valid URDF"},
      {"nan_origin", robot(ab + joint(R"(type="revolute")", R"(<origin xyz="nan 0 0"/>)" + limit)),
       "for joint [j]"},
      {"zero_axis", robot(ab + joint(R"(type="revolute")", R"(<axis xyz="0 0 0"/>)" + limit)),
       "joint 'j': the axis is zero"},
      {"mimic_unknown", robot(ab + joint(R"(type="revolute")", limit + R"(<mimic joint="nope"/>)")),
       "joint 'j': mimics unknown joint 'nope'"},
      {"mimic_cycle",
       robot(ab + R"(<link name="c"/>)" +
             joint(R"(type="revolute")", limit + R"(<mimic joint="k"/>)") +
             R"(<joint name="k" type="revolute"><parent link="b"/><child link="c"/>)" + limit +
             R"(<mimic joint="j"/></joint>)"),
       "mimic cycle"},
      {"two_roots", robot(ab), "not a valid URDF"},
      {"cycle",
       robot(ab + joint(R"(type="fixed")", "") +
             R"(<joint name="k" type="fixed"><parent link="b"/><child link="a"/></joint>)"),
       "the joints form a cycle through link 'a' (no root link)"},
      {"cycle_beside_a_tree",
       robot(ab + joint(R"(type="fixed")", "") + R"(<link name="c"/><link name="d"/>)" +
             R"(<joint name="k" type="fixed"><parent link="c"/><child link="d"/></joint>)" +
             R"(<joint name="l" type="fixed"><parent link="d"/><child link="c"/></joint>)"),
       "the joints form a cycle through link 'c' (no root link)"},
      {"missing_parent",
       robot(link_a + R"(<joint name="j" type="fixed"><parent link="ghost"/><child link="a"/>)"
                      R"(</joint>)"),
       "not a valid URDF"},
      {"floating", robot(ab + joint(R"(type="floating")", "")),
       "joint 'j': floating joints are not supported"},
      {"planar", robot(ab + joint(R"(type="planar")", limit)),
       "joint 'j': planar joints are not supported"},
      // Not UTF-8 (the model JSON could not hold the name): overlong, a surrogate, above
      // U+10FFFF, cut short, a lone continuation byte.
      {"overlong", robot("<link name=\"a\xC0\x80\"/>"), "line 3: not valid UTF-8"},
      {"surrogate", robot("<link name=\"a\xED\xA0\x80\"/>"), "line 3: not valid UTF-8"},
      {"above_max", robot("<link name=\"a\xF4\x90\x80\x80\"/>"), "line 3: not valid UTF-8"},
      {"cut_short", robot("<link name=\"a\xE2\x82\"/>"), "line 3: not valid UTF-8"},
      {"continuation", robot("<link name=\"a\x80\"/>"), "line 3: not valid UTF-8"},
      {"negative_size",
       robot(R"(<link name="a"><collision><geometry><box size="0.1 -1 0.1"/></geometry>)"
             R"(</collision></link>)"),
       "link 'a' collision 0: the box size must be positive"},
      // urdfdom accepts empty names; the model cannot name such a frame or joint.
      {"empty_joint_name",
       robot(ab + R"(<joint name="" type="fixed"><parent link="a"/><child link="b"/></joint>)"),
       "line 3: a joint with an empty name"},
      {"empty_link_name", robot(R"(<link name=""/>)"), "line 3: a link with an empty name"},
  };
  for (const Case& c : cases) {
    const fs::path file = write(c.name + ".urdf", c.text);
    const std::string message = test::inputErrorOf([&] { robotInput(loadUrdf(file), {}); });
    EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.name << ": " << message;
  }
  // Well-formed UTF-8 of two, three and four bytes is a name like any other.
  EXPECT_EQ(test::inputErrorOf([&] {
              loadUrdf(write("utf8.urdf",
                             robot("<link name=\"\xC3\xA9\xE2\x82\xAC\xF0\x9F\xA4\x96\"/>")));
            }),
            "");
  // Mesh paths: a missing file and an unknown package name the link and the path.
  const std::string missing = test::inputErrorOf([&] {
    robotInput(loadUrdf(write("missing.urdf",
                              robot(R"(<link name="a"><collision><geometry>)"
                                    R"(<mesh filename="meshes/none.stl"/></geometry></collision>)"
                                    R"(</link>)"))),
               {});
  });
  EXPECT_EQ(missing.rfind((dir_ / "missing.urdf").string() + ": link 'a'", 0), 0u) << missing;
  EXPECT_NE(missing.find("meshes/none.stl"), std::string::npos) << missing;
  EXPECT_NE(missing.find("no such file"), std::string::npos) << missing;
  const std::string package = test::inputErrorOf([&] {
    robotInput(
        loadUrdf(write("package.urdf", robot(R"(<link name="a"><collision><geometry>)"
                                             R"(<mesh filename="package://nopkg_ssch/x.stl"/>)"
                                             R"(</geometry></collision></link>)"))),
        {});
  });
  EXPECT_EQ(package.rfind((dir_ / "package.urdf").string() + ": link 'a'", 0), 0u) << package;
  EXPECT_NE(package.find("package://nopkg_ssch/x.stl"), std::string::npos) << package;
  EXPECT_NE(package.find("--package-path nopkg_ssch=DIR"), std::string::npos) << package;
  // An unused visual element with a bad path is no error.
  EXPECT_EQ(test::inputErrorOf([&] {
              robotInput(loadUrdf(write("visual.urdf",
                                        robot(R"(<link name="a"><visual><geometry>)"
                                              R"(<mesh filename="package://nopkg_ssch/x.stl"/>)"
                                              R"(</geometry></visual><collision><geometry>)"
                                              R"(<sphere radius="0.1"/></geometry></collision>)"
                                              R"(</link>)"))),
                         {});
            }),
            "");
  // A continuous joint without a velocity limit needs one from the config.
  const fs::path novel =
      write("novel.urdf", robot(ab + joint(R"(type="continuous")", R"(<axis xyz="0 0 1"/>)")));
  RobotInput input = robotInput(loadUrdf(novel), {});
  const std::string velocity =
      test::inputErrorOf([&] { applyJointSettings(input.model, {}, novel.string()); });
  EXPECT_EQ(velocity, novel.string() +
                          ": joint 'j': no velocity limit (give one in --config: "
                          "joints.j.velocity)");
  applyJointSettings(input.model, parseFitConfig(R"({"joints": {"j": {"velocity": 2}}})", "c"),
                     novel.string());
  EXPECT_EQ(input.model.frames[1].joint->velocity, 2.0);
  // A config's sweep operator that does not fit the joint's type is the config's fault.
  EXPECT_EQ(
      test::inputErrorOf([&] {
        applyJointSettings(
            input.model,
            parseFitConfig(R"({"joints": {"j": {"velocity": 2, "sweep": "trans1"}}})", "cfg.json"),
            novel.string());
      }),
      "cfg.json: joint 'j': sweep operator trans1 does not fit a continuous joint");
  // And what the model cannot hold is found before the fit, naming the URDF: a chain of 1001
  // joints is deeper than kMaxFrameDepth.
  std::string links = "<link name=\"l0\"/>";
  std::string chain;
  for (int k = 1; k <= kMaxFrameDepth + 1; ++k) {
    links += "<link name=\"l" + std::to_string(k) + "\"/>";
    chain += "<joint name=\"j" + std::to_string(k) + "\" type=\"revolute\"><parent link=\"l" +
             std::to_string(k - 1) + "\"/><child link=\"l" + std::to_string(k) + "\"/>" + limit +
             "</joint>";
  }
  const fs::path deep = write("deep.urdf", robot(links + chain));
  RobotInput deep_input = robotInput(loadUrdf(deep), {});
  EXPECT_EQ(test::inputErrorOf([&] { applyJointSettings(deep_input.model, {}, deep.string()); }),
            deep.string() + ": /frames/1001: frame 'l1001' is deeper than 1000 levels in the " +
                "frame tree");
}

// The meshes are read side by side (LoadOptions::parallel_reads), but a robot's warnings and its
// first error come in the URDF's order, as one read after another would give them: the error is
// the second link's slow one, not the third link's, found before any reader starts.
TEST_F(FitUrdf, MeshesReadSideBySideReportInTheOrderOfTheUrdf) {
  const std::string lined = std::string(kTetra) + "l 1 2\n";
  write("pkg/meshes/z_lined.obj", lined);  // names sort against the URDF order
  write("pkg/meshes/a_lined.obj", lined);
  // assimp 5.2's PLY reader loops forever on this (fit_loader_test): the slowest error.
  write("pkg/meshes/loop.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\npropert5y flproperty float y\n"
        "property float z\nele");
  auto link = [](const std::string& name, const std::string& mesh) {
    return "<link name=\"" + name + "\"><collision><geometry><mesh filename=\"package://toypkg/" +
           "meshes/" + mesh + "\"/></geometry></collision></link>";
  };
  auto chain = [](const std::vector<std::string>& links) {
    std::string joints;
    for (std::size_t k = 1; k < links.size(); ++k) {
      joints += "<joint name=\"j" + std::to_string(k) + "\" type=\"fixed\"><parent link=\"" +
                links[k - 1] + "\"/><child link=\"" + links[k] + "\"/></joint>";
    }
    return joints;
  };
  const std::string good = "<robot name=\"r\">" + link("first", "z_lined.obj") +
                           link("second", "a_lined.obj") + link("third", "z_lined.obj") +
                           chain({"first", "second", "third"}) + "</robot>";
  const std::string bad = "<robot name=\"r\">" + link("first", "z_lined.obj") +
                          link("second", "loop.ply") + link("third", "missing.obj") +
                          chain({"first", "second", "third"}) + "</robot>";
  const fs::path good_file = write("good.urdf", good);
  const fs::path bad_file = write("bad.urdf", bad);
  const std::string meshes = (dir_ / "pkg/meshes/").string();
  for (int parallel : {1, 4}) {
    RobotOptions options;
    options.load.parallel_reads = parallel;
    options.load.reader_cpu_seconds = 2.0;  // the PLY loops; the OBJs take far less, sanitized too
    const RobotInput input = robotInput(loadUrdf(good_file, {{"toypkg", dir_ / "pkg"}}), options);
    ASSERT_EQ(input.bodies.size(), 3u);
    const std::vector<std::string> expected = {
        good_file.string() + ": link 'first' collision 0: " + meshes +
            "z_lined.obj: ignored 1 line (points and lines enclose no volume)",
        good_file.string() + ": link 'second' collision 0: " + meshes +
            "a_lined.obj: ignored 1 line (points and lines enclose no volume)"};
    EXPECT_EQ(input.warnings, expected) << parallel << " at a time";
    const std::string error = test::inputErrorOf([&] {
      robotInput(loadUrdf(bad_file, {{"toypkg", dir_ / "pkg"}}), options);
    });
    EXPECT_EQ(error.rfind(bad_file.string() + ": link 'second' collision 0: mesh '", 0), 0u)
        << error;
    EXPECT_NE(error.find("loop.ply: assimp did not finish reading"), std::string::npos) << error;
  }
}

// An axis is a direction: "1e200 0 0" is the x axis, though its norm overflows.
TEST_F(FitUrdf, AxesOfAnyFiniteLengthAreTheirDirection) {
  for (const std::string axis : {"1e200 0 0", "1e-8 1e-8 0", "3 4 0"}) {
    const fs::path file = write("axis.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>)"
                                             R"(<joint name="j" type="revolute"><parent link="a"/>)"
                                             R"(<child link="b"/><axis xyz=")" +
                                                 axis +
                                                 R"("/><limit lower="-1" upper="1" velocity="1")"
                                                 R"( effort="1"/></joint></robot>)");
    const UrdfRobot robot = loadUrdf(file);
    const Vec3 expected = axis == "3 4 0"         ? Vec3(0.6, 0.8, 0.0)
                          : axis == "1e-8 1e-8 0" ? Vec3(1.0, 1.0, 0.0).normalized()
                                                  : Vec3::UnitX();
    EXPECT_LT((robot.joints.at(0).axis - expected).norm(), 1e-15) << axis;
    EXPECT_NEAR(robot.joints.at(0).axis.norm(), 1.0, 1e-15) << axis;
  }
}

TEST(FitConfigTest, ParsesAndRefusesWithOneLineErrors) {
  const FitConfig config =
      parseFitConfig(R"({"bodies": {"hand": {"points": 8}, "head": {"points": "auto:0.03"}},)"
                     R"( "joints": {"j1": {"sweep": "circS:3"}}})",
                     "c.json");
  EXPECT_EQ(config.points.at("hand"), "8");
  FitOptions head;
  applyPointsSpec(config.points.at("head"), head);
  EXPECT_TRUE(head.points_auto);
  EXPECT_EQ(head.points_tolerance, 0.03);
  EXPECT_EQ(toString(*config.joints.at("j1").sweep), "circS:3");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"[1]", "c.json: /: expected an object"},
      {R"({"body": {}})", "c.json: /body: unknown field"},
      {R"({"bodies": {"a": {"points": 0}}})", "c.json: /bodies/a/points: expected an integer in"},
      {R"({"bodies": {"a": {"points": 2.5}}})", "c.json: /bodies/a/points: expected an integer"},
      {R"({"bodies": {"a": {"points": "4"}}})", "c.json: /bodies/a/points: expected an integer"},
      {R"({"bodies": {"a": {"points": "auto:2"}}})",
       "c.json: /bodies/a/points: expected an integer in 1..16, \"auto\" or \"auto:TOL\", got "
       "'auto:2'"},
      {R"({"joints": {"j": {"sweep": "circ9"}}})", "c.json: /joints/j/sweep: expected circ1"},
      {R"({"joints": {"j": {"acceleration": -1}}})",
       "c.json: /joints/j/acceleration: expected a positive number"},
      {R"({"joints": {"j": {"swep": "circ1"}}})", "c.json: /joints/j/swep: unknown field"},
      {"{", "c.json: invalid JSON at line 1, column 2: syntax error while parsing object key"},
      {R"({"bodies": {"a": {"points": 18446744073709551615}}})",
       "c.json: /bodies/a/points: expected an integer in 1..16, \"auto\" or \"auto:TOL\", got "
       "'18446744073709551615'"},
      {R"({"joints": {"j": {"velocity": 1e400}}})",
       "c.json: invalid JSON: number overflow parsing '1e400'"},
      {std::string("{\"joints\":\n {\0}", 15),
       "c.json: invalid JSON at line 2, column 3: a NUL byte"},
  };
  for (const auto& [text, expected] : bad) {
    try {
      parseFitConfig(text, "c.json");
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
    }
  }
  try {
    checkNames(config, {"hand", "head"}, {"j2"});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "c.json: /joints/j1: no joint 'j1' in the model");
  }
  try {
    checkNames(config, {"foot"}, {"j1"});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "c.json: /bodies/hand: no body 'hand' in the model");
  }
}

TEST(FitConfigTest, YamlConfigsReadAsTheirJsonAndErrorsNameTheSamePlace) {
  test::ScratchDir dir("fit_config_yaml_test");
  const std::string json =
      R"({"bodies": {"lHand": {"points": 8}, "head": {"points": "auto:0.03"}},)"
      R"( "joints": {"lArm1": {"sweep": "circ2", "acceleration": 20},)"
      R"( "lArm2": {"sweep": "circ2", "acceleration": 20},)"
      R"( "lArm3": {"sweep": "circ1", "acceleration": 20, "uncertainty": 0.0},)"
      R"( "torso0": {"sweep": "circS:3", "deceleration": 7.5, "velocity": 1.5}}})";
  const std::string yaml = R"(# the same settings, with an anchor and a merge key
bodies:
  lHand: {points: 8}
  head:
    points: auto:0.03
joints:
  lArm1: &arm
    sweep: circ2
    acceleration: 20
  lArm2: *arm
  lArm3: {<<: *arm, sweep: circ1, uncertainty: 0}
  torso0: {sweep: "circS:3", deceleration: 7.5, velocity: 1.5}
)";
  const std::string expected = test::settingsText(parseFitConfig(json, "c.json"));
  EXPECT_EQ(test::settingsText(parseFitConfig(yaml, "c.yaml", ConfigSyntax::kYaml)), expected);
  EXPECT_EQ(test::settingsText(readFitConfig(dir.write("c.YML", yaml))), expected);
  EXPECT_EQ(test::settingsText(readFitConfig(dir.write("c.cfg", json))), expected);
  EXPECT_EQ(configSyntaxOf("a/b.yaml"), ConfigSyntax::kYaml);
  EXPECT_EQ(configSyntaxOf("b.Yml"), ConfigSyntax::kYaml);
  EXPECT_EQ(configSyntaxOf("b.json"), ConfigSyntax::kJson);
  EXPECT_EQ(configSyntaxOf("yaml"), ConfigSyntax::kJson);

  // The schema's errors name the same JSON pointer in both syntaxes.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"({"joints": {"j": {"swep": "circ1"}}})", "joints:\n  j: {swep: circ1}"},
      {R"({"bodies": {"a": {"points": "4"}}})", "bodies: {a: {points: '4'}}"},
      {R"({"bodies": {"a": {"points": 2.5}}})", "bodies: {a: {points: 2.5}}"},
      {R"({"joints": {"j": {"acceleration": -1}}})", "joints: {j: {acceleration: -1}}"},
      {R"({"joints": {"j": {"velocity": null}}})", "joints: {j: {velocity: ~}}"},
      {R"({"joints": {"j": {"sweep": 1}}})", "joints: {j: {sweep: 1}}"},
      {R"([1])", "- 1"},
      {R"(null)", "# nothing"},
  };
  for (const auto& [json_text, yaml_text] : bad) {
    const std::string json_error = test::inputErrorOf([&] { parseFitConfig(json_text, "c"); });
    const std::string yaml_error =
        test::inputErrorOf([&] { parseFitConfig(yaml_text, "c", ConfigSyntax::kYaml); });
    EXPECT_FALSE(json_error.empty()) << json_text;
    EXPECT_EQ(yaml_error, json_error) << yaml_text;
  }
}

TEST(FitIgnorePairs, AdjacentAndOverlappingAtZero) {
  // world -> a (revolute about z, limits [0.5, 1]: zero clamps to 0.5) -> b; c on world.
  Model model;
  model.name = "m";
  model.frames.push_back({"world", "", {}, std::nullopt});
  Joint ja;
  ja.name = "ja";
  ja.lower = 0.5;
  ja.upper = 1.0;
  ja.velocity = 1.0;
  model.frames.push_back({"a", "world", {}, ja});
  Joint jb = ja;
  jb.name = "jb";
  jb.lower = -1.0;
  model.frames.push_back({"b", "a", {Vec3(1, 0, 0), Vec3::Zero()}, jb});
  auto ball = [](const std::string& name, const std::string& frame, const Vec3& at, double r) {
    return Body{name, frame, Ssch({at}, r, name), nullptr};
  };
  // At q = (0.5, 0): b's frame is at (cos 0.5, sin 0.5, 0) = (0.8776, 0.4794, 0).
  model.bodies = {ball("w1", "world", Vec3(0, 0, 0), 0.1),
                  ball("w2", "world", Vec3(0, 0, 5), 0.1),
                  ball("a1", "a", Vec3(0, 0, 0), 0.1),
                  ball("b1", "b", Vec3(0, 0, 0), 0.1),
                  ball("near", "world", Vec3(0.8776, 0.4794 + 0.15, 0), 0.1),
                  ball("far", "world", Vec3(1.0, 0.0, 0), 0.1)};
  validateModel(model, "m");
  EXPECT_EQ(zeroConfiguration(model), (std::vector<double>{0.5, 0.0}));
  const std::vector<IgnorePair> pairs = defaultIgnorePairs(model);
  std::vector<std::string> text;
  for (const IgnorePair& p : pairs) text.push_back(p.body_a + "-" + p.body_b + ":" + p.reason);
  EXPECT_EQ(text, (std::vector<std::string>{
                      "w1-w2:adjacent", "w1-a1:adjacent", "w1-near:adjacent", "w1-far:adjacent",
                      "w2-a1:adjacent", "w2-near:adjacent", "w2-far:adjacent", "a1-b1:adjacent",
                      "a1-near:adjacent", "a1-far:adjacent", "near-far:adjacent",
                      // b1 is 0.15 from near (radii 0.2: overlap); 0.4794 from far (apart)
                      "b1-near:overlap at zero configuration"}));
}

TEST(FitMeshSplit, PerFileNodeAndMesh) {
  const test::ScratchDir dir("fit_split");
  const LoadedMesh mesh = loadMesh(dir.write("split.obj",
                                             "o first\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
                                             "o second\nv 0 0 5\nv 1 0 5\nv 0 1 5\nf 4 5 6\n"));
  EXPECT_EQ(splitMesh(mesh, SplitMode::kFile, "t").size(), 1u);
  EXPECT_EQ(splitMesh(mesh, SplitMode::kFile, "t")[0].vertices.size(), 6u);
  const std::vector<MeshPiece> nodes = splitMesh(mesh, SplitMode::kNode, "t");
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_EQ(nodes[0].name, "t_first");
  EXPECT_EQ(nodes[1].name, "t_second");
  for (const Vec3& v : nodes[0].vertices) EXPECT_EQ(v.z(), 0.0);
  for (const Vec3& v : nodes[1].vertices) EXPECT_EQ(v.z(), 5.0);
  const std::vector<MeshPiece> meshes = splitMesh(mesh, SplitMode::kMesh, "t");
  ASSERT_EQ(meshes.size(), 2u);
  EXPECT_EQ(meshes[0].name.rfind("t_first_", 0), 0u) << meshes[0].name;
  EXPECT_EQ(parseSplitMode("node"), SplitMode::kNode);
  EXPECT_FALSE(parseSplitMode("nodes"));
}

TEST(FitUrdfOrigin, RpyRoundTripsIncludingGimbalLock) {
  for (const Vec3& rpy :
       {Vec3(0.3, -0.2, 2.9), Vec3(-3.0, 1.2, -0.4), Vec3(0.4, std::numbers::pi / 2, 0.1),
        Vec3(0, -std::numbers::pi / 2, 1),
        // near gimbal lock, where reading roll off R directly loses ~1e-7 (found on Baxter)
        Vec3(0.7, std::numbers::pi / 2 - 1e-9, -2.0), Vec3(-1.1, 1e-7 - std::numbers::pi / 2, 0.3),
        Vec3(2.0, std::numbers::pi / 2 - 1e-5, 0.5)}) {
    const Pose p = pose(Vec3(1, 2, 3), rpy);
    EXPECT_LT(poseError(originPose(toOrigin(p)), p), 1e-15) << rpy.transpose();
  }
}

}  // namespace
}  // namespace ssch::fit
