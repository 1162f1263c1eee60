// The collision model: a tree of frames with joints, and SSCH bodies attached to frames
// (DESIGN.md, "Data model"). Plain data; `validateModel` checks the structure.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ssch/ssch.hpp"

namespace ssch {

enum class JointType { kRevolute, kContinuous, kPrismatic };

/// The sweep operator of a joint (paper Sec. III-F, III-G).
struct SweepOperator {
  enum class Kind { kCirc1, kCirc2, kCircS, kTrans1, kTrans2 };
  Kind kind = Kind::kCirc2;
  int segments = 0;  ///< S of circS:N (eq. 26); 0 for the others
};

/// Parses "circ1", "circ2", "circS:N" (N >= 1), "trans1", "trans2"; nullopt otherwise.
std::optional<SweepOperator> parseSweepOperator(const std::string& text);
std::string toString(const SweepOperator& op);
std::optional<JointType> parseJointType(const std::string& text);
std::string toString(JointType type);

/// Whether `op` sweeps a joint of `type`: circ* a revolute or continuous one, trans* a prismatic.
bool sweepFits(const SweepOperator& op, JointType type);

struct Mimic {
  std::string joint;  ///< the master joint: q = multiplier * q_master + offset
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  Vec3 axis = Vec3::UnitZ();  ///< unit vector in the frame's own coordinates
  double lower = 0.0;         ///< position limits (ignored for continuous joints)
  double upper = 0.0;
  double velocity = 0.0;               ///< velocity limit, > 0
  std::optional<double> acceleration;  ///< a_max of eq. 37
  std::optional<double> deceleration;  ///< a_B of eq. 36
  double uncertainty = 0.0;            ///< widens the joint interval on both sides
  SweepOperator sweep;
  std::optional<Mimic> mimic;
};

/// URDF-style fixed origin: translation `xyz`, then roll-pitch-yaw `rpy` (R = Rz(y) Ry(p) Rx(r)).
struct Origin {
  Vec3 xyz = Vec3::Zero();
  Vec3 rpy = Vec3::Zero();
};

struct Frame {
  std::string name;
  std::string parent;  ///< empty for the root
  Origin origin;
  std::optional<Joint> joint;  ///< none: the frame is fixed to its parent
};

struct Body {
  std::string name;
  std::string frame;
  Ssch shape;
  nlohmann::json fit;  ///< the fitter's statistics (an object), or null; carried through verbatim
};

struct IgnorePair {
  std::string body_a;
  std::string body_b;
  std::string reason;  ///< may be empty
};

struct Model {
  std::string name;
  std::string units = "m";
  std::vector<Frame> frames;
  std::vector<Body> bodies;
  std::vector<IgnorePair> ignore_pairs;
};

/// Deepest frame tree accepted; deeper trees are refused as hostile input.
inline constexpr int kMaxFrameDepth = 1000;
/// Lengths in a model (origin translations, body points, radii) beyond this many metres are
/// refused: they are not a robot in metres, and the sweeps' bounds of such frames overflow.
inline constexpr double kMaxModelLength = 1e9;

/// Sets DESIGN.md's default sweep operator on every joint i with !has_sweep[i]: circ2 (trans2 for
/// prismatic joints) on the trunk, from the root to the first frame where the tree branches into
/// two or more limbs of at least two joints, and on the first three joints of every limb; circ1
/// (trans1) beyond. A tree without such a branching (an arm with a gripper) is one limb.
/// `model` must have a sound frame tree (validateModel's structure checks).
void applyDefaultSweeps(Model& model, const std::vector<bool>& has_sweep);

/// Checks what the types alone cannot: unique frame, joint and body names; exactly one root; every
/// parent exists; no cycles; depth <= kMaxFrameDepth; bodies on existing frames; ignore pairs name
/// existing bodies; mimic masters exist, are not themselves mimics, and are not the joint itself;
/// limits ordered; unit axes; origin translations, body points and radii within kMaxModelLength.
/// Throws InputError whose message starts with `source`.
void validateModel(const Model& model, const std::string& source);

}  // namespace ssch
