#include "ssch/model_json.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace ssch {
namespace {

// A small valid model: a two-link arm with a mimic and a prismatic joint.
const char* kValid = R"({
  "format": "ssch-model", "version": 1, "name": "arm", "units": "m",
  "frames": [
    {"name": "world"},
    {"name": "link1", "parent": "world", "origin": {"xyz": [0, 0, 0.333], "rpy": [0, 0, 0]},
     "joint": {"name": "j1", "type": "revolute", "axis": [0, 0, 1], "lower": -2.9, "upper": 2.9,
               "velocity": 2.2, "acceleration": 20, "deceleration": 20, "uncertainty": 0.001,
               "sweep": "circ2", "mimic": null}},
    {"name": "link2", "parent": "link1", "origin": {"xyz": [0, 0.1, 0], "rpy": [1.5707963267948966, 0, 0]},
     "joint": {"name": "j2", "type": "revolute", "axis": [0, 1, 0], "lower": -1, "upper": 1,
               "velocity": 2.0, "sweep": "circS:3", "mimic": {"joint": "j1", "multiplier": -1, "offset": 0.1}}},
    {"name": "slider", "parent": "link2",
     "joint": {"name": "j3", "type": "prismatic", "axis": [1, 0, 0], "lower": 0, "upper": 0.2,
               "velocity": 0.5, "acceleration": 2, "deceleration": 3}}
  ],
  "bodies": [
    {"name": "b1", "frame": "link1", "radius": 0.031, "points": [[0, 0, -0.1], [0, 0, 0.05]],
     "fit": {"source": "meshes/link1.stl", "vertices": 900, "validated": "exact"}},
    {"name": "b2", "frame": "link2", "radius": 0.02, "points": [[0.1, 0.2, 0.3]]},
    {"name": "b3", "frame": "slider", "radius": 0, "points": [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0]]}
  ],
  "ignore_pairs": [["b1", "b2", "adjacent links"], ["b2", "b3"]]
})";

TEST(ModelJson, ReadsEveryField) {
  const Model m = parseModel(kValid, "arm.json");
  ASSERT_EQ(m.frames.size(), 4u);
  ASSERT_EQ(m.bodies.size(), 3u);
  const Joint& j2 = *m.frames[2].joint;
  EXPECT_EQ(j2.sweep.kind, SweepOperator::Kind::kCircS);
  EXPECT_EQ(j2.sweep.segments, 3);
  ASSERT_TRUE(j2.mimic);
  EXPECT_EQ(j2.mimic->joint, "j1");
  EXPECT_EQ(j2.mimic->multiplier, -1.0);
  EXPECT_FALSE(j2.acceleration);
  EXPECT_EQ(*m.frames[1].joint->acceleration, 20.0);
  EXPECT_EQ(m.frames[3].joint->sweep.kind, SweepOperator::Kind::kTrans2);  // default
  EXPECT_EQ(m.bodies[0].fit["vertices"], 900);
  EXPECT_EQ(m.ignore_pairs[0].reason, "adjacent links");
  EXPECT_EQ(m.ignore_pairs[1].reason, "");
}

TEST(ModelJson, RoundTripIsLossless) {
  const Model m = parseModel(kValid, "arm.json");
  const std::string once = modelToJson(m);
  const Model again = parseModel(once, "again.json");
  EXPECT_EQ(modelToJson(again), once);
  EXPECT_EQ(again.frames[2].origin.rpy.x(), 1.5707963267948966);
  EXPECT_EQ(again.bodies[0].shape.radius(), 0.031);
  EXPECT_EQ(again.bodies[2].shape.points()[1].x(), 0.1);
}

TEST(ModelJson, WritesAtomicallyAndReadsTheFileBack) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("ssch_model_json_test_" + std::to_string(::getpid()) + ".json");
  writeModel(parseModel(kValid, "arm.json"), file);
  EXPECT_EQ(readModel(file).bodies[1].name, "b2");
  std::filesystem::remove(file);
  try {
    readModel(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": no such file");
  }
}

// A frame tree given as "name:parent:type" (type revolute, prismatic or fixed), with its
// default sweeps as "name=operator ..." in frame order.
std::string defaultSweeps(const std::vector<std::string>& tree) {
  std::string frames = R"({"name": "root"})";
  for (const std::string& entry : tree) {
    const std::size_t a = entry.find(':');
    const std::size_t b = entry.find(':', a + 1);
    const std::string name = entry.substr(0, a);
    const std::string type = entry.substr(b + 1);
    frames +=
        R"(, {"name": ")" + name + R"(", "parent": ")" + entry.substr(a + 1, b - a - 1) + R"(")";
    if (type != "fixed") {
      frames += R"(, "joint": {"name": ")" + name + R"(", "type": ")" + type +
                R"(", "axis": [0, 0, 1], "lower": -1, "upper": 1})";
    }
    frames += "}";
  }
  const Model m = parseModel(
      R"({"format": "ssch-model", "version": 1, "frames": [)" + frames + R"(], "bodies": []})",
      "tree.json");
  std::string sweeps;
  for (const Frame& f : m.frames) {
    if (f.joint) sweeps += f.name + "=" + toString(f.joint->sweep) + " ";
  }
  return sweeps;
}

std::vector<std::string> chain(const std::string& prefix, const std::string& parent, int joints,
                               const std::string& type = "revolute") {
  std::vector<std::string> out;
  for (int i = 0; i < joints; ++i) {
    out.push_back(prefix + std::to_string(i) + ":" +
                  (i == 0 ? parent : prefix + std::to_string(i - 1)) + ":" + type);
  }
  return out;
}

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(ModelJson, DefaultSweepsFollowThePaper) {
  // A trunk of two joints, then two limbs of five joints each: circ2 on the trunk and on the
  // first three joints of each limb, circ1 beyond.
  EXPECT_EQ(defaultSweeps(chain("t", "root", 2) + chain("l", "t1", 5) + chain("r", "t1", 5)),
            "t0=circ2 t1=circ2 l0=circ2 l1=circ2 l2=circ2 l3=circ1 l4=circ1 r0=circ2 r1=circ2 "
            "r2=circ2 r3=circ1 r4=circ1 ");
  // An arm with a two-finger gripper (panda): the fingers of one joint each are no branching, so
  // the arm is one limb and not a trunk of circ2 throughout.
  EXPECT_EQ(defaultSweeps(chain("a", "root", 7) + std::vector<std::string>{"hand:a6:fixed"} +
                          chain("f", "hand", 1, "prismatic") + chain("g", "hand", 1, "prismatic")),
            "a0=circ2 a1=circ2 a2=circ2 a3=circ1 a4=circ1 a5=circ1 a6=circ1 f0=trans1 g0=trans1 ");
  // Two arms whose hands have fingers of three joints: the trunk ends at the first branching;
  // the arms are limbs of the torso, the fingers limbs of the hand.
  EXPECT_EQ(defaultSweeps(chain("t", "root", 1) + chain("l", "t0", 4) + chain("r", "t0", 2) +
                          chain("i", "l3", 3) + chain("m", "l3", 3)),
            "t0=circ2 l0=circ2 l1=circ2 l2=circ2 l3=circ1 r0=circ2 r1=circ2 i0=circ2 i1=circ2 "
            "i2=circ2 m0=circ2 m1=circ2 m2=circ2 ");
}

struct Malformed {
  const char* name;
  const char* from;   // replaced in kValid ...
  const char* to;     // ... by this
  const char* error;  // the exact message
};

void PrintTo(const Malformed& c, std::ostream* out) {
  *out << c.name;
}

class ModelJsonErrors : public ::testing::TestWithParam<Malformed> {};

TEST_P(ModelJsonErrors, GiveOneClearLine) {
  const Malformed& c = GetParam();
  std::string text = kValid;
  const auto at = text.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  text.replace(at, std::string(c.from).size(), c.to);
  try {
    parseModel(text, "arm.json");
    FAIL() << "accepted: " << c.name;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), c.error);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

const Malformed kMalformed[] = {
    {"syntax", R"("units": "m",)", R"("units": "m",,)",
     "arm.json: invalid JSON at line 2, column 69: syntax error while parsing object key - "
     "unexpected ','; expected string literal"},
    {"version 2", R"("version": 1)", R"("version": 2)",
     "arm.json: /version: expected version 1 (the only one supported), got number 2"},
    {"version string", R"("version": 1)", R"("version": "1")",
     "arm.json: /version: expected version 1 (the only one supported), got string \"1\""},
    {"format", R"("ssch-model")", R"("mesh")",
     "arm.json: /format: expected \"ssch-model\", got string \"mesh\""},
    {"units", R"("units": "m")", R"("units": "mm")",
     "arm.json: /units: expected \"m\", got string \"mm\""},
    {"ignore pairs not array", R"("ignore_pairs": [["b1", "b2", "adjacent links"], ["b2", "b3"]])",
     R"("ignore_pairs": "none")",
     "arm.json: /ignore_pairs: expected an array, got string \"none\""},
    {"missing radius", R"("radius": 0.02, )", "",
     "arm.json: /bodies/1/radius: required field is missing"},
    {"radius wrong type", R"("radius": 0.02)", R"("radius": "big")",
     "arm.json: /bodies/1/radius: expected a number, got string \"big\""},
    {"negative radius", R"("radius": 0.02)", R"("radius": -0.02)",
     "arm.json: /bodies/1/radius: expected a radius >= 0, got number -0.02"},
    {"infinite coordinate", R"([0.1, 0.2, 0.3])", R"([0.1, 1e999, 0.3])",
     "arm.json: invalid JSON: number overflow parsing '1e999'"},
    {"coordinate beyond 1e9 m", R"([0.1, 0.2, 0.3])", R"([0.1, 1.000001e9, 0.3])",
     "arm.json: /bodies/1/points/0/1: expected a length within 1e9 m, got number 1000001000.0"},
    {"radius beyond 1e9 m", R"("radius": 0.02)", R"("radius": 1e300)",
     "arm.json: /bodies/1/radius: expected a length within 1e9 m, got number 1e+300"},
    {"origin beyond 1e9 m", R"("xyz": [0, 0, 0.333])", R"("xyz": [0, 0, -1e300])",
     "arm.json: /frames/1/origin/xyz/2: expected a length within 1e9 m, got number -1e+300"},
    {"point of two", R"([0.1, 0.2, 0.3])", R"([0.1, 0.2])",
     "arm.json: /bodies/1/points/0: expected an array of 3 numbers, got an array of 2"},
    {"zero points", R"("points": [[0.1, 0.2, 0.3]])", R"("points": [])",
     "arm.json: /bodies/1/points: expected at least one point, got an array of 0"},
    {"unknown joint type", R"("type": "prismatic")", R"("type": "ball")",
     "arm.json: /frames/3/joint/type: expected \"revolute\", \"continuous\" or \"prismatic\", "
     "got string \"ball\""},
    {"unknown sweep", R"("sweep": "circ2")", R"("sweep": "circ7")",
     "arm.json: /frames/1/joint/sweep: expected circ1, circ2, circS:N, trans1 or trans2, got "
     "string \"circ7\""},
    {"sweep for another joint type", R"("deceleration": 3)",
     R"("deceleration": 3, "sweep": "circ1")",
     "arm.json: /frames/3/joint/sweep: operator circ1 does not fit a prismatic joint"},
    {"zero axis", R"("axis": [1, 0, 0])", R"("axis": [0, 0, 0])",
     "arm.json: /frames/3/joint/axis: expected a unit vector"},
    {"limits reversed", R"("lower": -1, "upper": 1)", R"("lower": 1, "upper": -1)",
     "arm.json: /frames/2/joint: expected lower <= upper"},
    {"duplicate body", R"("name": "b2")", R"("name": "b1")",
     "arm.json: /bodies/1/name: duplicate body name 'b1'"},
    {"duplicate frame", R"("name": "slider")", R"("name": "link1")",
     "arm.json: /frames/3/name: duplicate frame name 'link1'"},
    {"duplicate joint", R"("name": "j3")", R"("name": "j1")",
     "arm.json: /frames/3/joint/name: duplicate joint name 'j1'"},
    {"unknown body frame", R"("frame": "slider")", R"("frame": "hand")",
     "arm.json: /bodies/2/frame: unknown frame 'hand'"},
    {"unknown parent", R"("parent": "link2")", R"("parent": "link9")",
     "arm.json: /frames/3/parent: unknown frame 'link9'"},
    {"cycle", R"("parent": "world", )", R"("parent": "slider", )",
     "arm.json: /frames/1/parent: the frame tree has a cycle through 'link1'"},
    {"two roots", R"("parent": "link2",)", "",
     "arm.json: /frames: expected exactly one root frame (without parent), got 2"},
    {"unknown mimic", R"("joint": "j1")", R"("joint": "j9")",
     "arm.json: /frames/2/joint/mimic/joint: unknown joint 'j9'"},
    {"self mimic", R"("joint": "j1")", R"("joint": "j2")",
     "arm.json: /frames/2/joint/mimic/joint: a joint cannot mimic itself"},
    {"unknown ignore body", R"(["b2", "b3"])", R"(["b2", "b7"])",
     "arm.json: /ignore_pairs/1: unknown body 'b7'"},
    {"ignore pair of one", R"(["b2", "b3"])", R"(["b2"])",
     "arm.json: /ignore_pairs/1: expected [body, body] or [body, body, reason], got an array of 1"},
    {"fit not object",
     R"("fit": {"source": "meshes/link1.stl", "vertices": 900, "validated": "exact"})",
     R"("fit": 7)", "arm.json: /bodies/0/fit: expected an object, got number 7"},
    {"frame not object", R"({"name": "world"})", R"("world")",
     "arm.json: /frames/0: expected an object, got string \"world\""},
};

INSTANTIATE_TEST_SUITE_P(Table, ModelJsonErrors, ::testing::ValuesIn(kMalformed),
                         [](const auto& info) {
                           std::string name = info.param.name;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

TEST(ModelJson, CycleInTheFrameTreeIsNamed) {
  // One root, and two frames that are each other's parent.
  const std::string text = R"({"format": "ssch-model", "version": 1, "frames": [
    {"name": "root"}, {"name": "a", "parent": "b"}, {"name": "b", "parent": "a"}], "bodies": []})";
  try {
    parseModel(text, "cycle.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cycle.json: /frames/1/parent: the frame tree has a cycle through 'a'");
  }
}

TEST(ModelJson, AnUnknownParentIsNamedWhenAFrameListedEarlierHangsBelowIt) {
  // The walk from "a" to the root meets "b" first; the fuzzer found this threw std::out_of_range.
  const std::string text = R"({"format": "ssch-model", "version": 1, "frames": [
    {"name": "root"}, {"name": "a", "parent": "b"}, {"name": "b", "parent": "nowhere"}],
    "bodies": []})";
  try {
    parseModel(text, "orphan.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "orphan.json: /frames/2/parent: unknown frame 'nowhere'");
  }
}

TEST(ModelJson, ValidateModelRefusesLengthsBeyondTheLimitInModelsBuiltInMemory) {
  const Model valid = parseModel(kValid, "arm.json");
  auto error = [](const Model& model) -> std::string {
    try {
      validateModel(model, "mem");
    } catch (const InputError& e) {
      return e.what();
    }
    return {};
  };
  EXPECT_EQ(error(valid), "");
  Model far = valid;
  far.frames[1].origin.xyz.x() = -2e9;
  EXPECT_EQ(error(far), "mem: /frames/1/origin/xyz: expected lengths within 1e9 m");
  Model wide = valid;
  wide.bodies[2].shape = Ssch({Vec3::Zero(), Vec3(1e300, 0, 0)}, 0.0);
  EXPECT_EQ(error(wide), "mem: /bodies/2/points/1: expected lengths within 1e9 m");
  Model fat = valid;
  fat.bodies[0].shape = Ssch({Vec3::Zero()}, 1.5e9);
  EXPECT_EQ(error(fat), "mem: /bodies/0/radius: expected a length within 1e9 m");
}

TEST(ModelJson, FrameTreesDeeperThanTheLimitAreRefused) {
  std::string frames = R"({"name": "f0"})";
  for (int i = 1; i <= kMaxFrameDepth + 1; ++i) {
    frames += R"(, {"name": "f)" + std::to_string(i) + R"(", "parent": "f)" +
              std::to_string(i - 1) + R"("})";
  }
  EXPECT_THROW(parseModel(R"({"format": "ssch-model", "version": 1, "frames": [)" + frames +
                              R"(], "bodies": []})",
                          "deep.json"),
               InputError);
}

}  // namespace
}  // namespace ssch
