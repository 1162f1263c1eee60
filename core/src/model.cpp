#include "ssch/model.hpp"

#include <cmath>
#include <map>
#include <set>

#include "ssch/utf8.hpp"

namespace ssch {

std::optional<SweepOperator> parseSweepOperator(const std::string& text) {
  using Kind = SweepOperator::Kind;
  if (text == "circ1") return SweepOperator{Kind::kCirc1, 0};
  if (text == "circ2") return SweepOperator{Kind::kCirc2, 0};
  if (text == "trans1") return SweepOperator{Kind::kTrans1, 0};
  if (text == "trans2") return SweepOperator{Kind::kTrans2, 0};
  const std::string prefix = "circS:";
  if (text.size() > prefix.size() && text.compare(0, prefix.size(), prefix) == 0) {
    const std::string digits = text.substr(prefix.size());
    if (digits.size() > 3 || digits.find_first_not_of("0123456789") != std::string::npos) {
      return std::nullopt;
    }
    const int segments = std::stoi(digits);
    if (segments >= 1) return SweepOperator{Kind::kCircS, segments};
  }
  return std::nullopt;
}

std::string toString(const SweepOperator& op) {
  switch (op.kind) {
    case SweepOperator::Kind::kCirc1:
      return "circ1";
    case SweepOperator::Kind::kCirc2:
      return "circ2";
    case SweepOperator::Kind::kCircS:
      return "circS:" + std::to_string(op.segments);
    case SweepOperator::Kind::kTrans1:
      return "trans1";
    case SweepOperator::Kind::kTrans2:
      return "trans2";
  }
  return "?";
}

std::optional<JointType> parseJointType(const std::string& text) {
  if (text == "revolute") return JointType::kRevolute;
  if (text == "continuous") return JointType::kContinuous;
  if (text == "prismatic") return JointType::kPrismatic;
  return std::nullopt;
}

std::string toString(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& where,
                       const std::string& problem) {
  throw InputError(source + ": " + where + ": " + problem);
}

/// A name from the model file, quoted for a message (at most 60 bytes of it: excerpt, utf8.hpp).
std::string quoted(const std::string& name) {
  // Appended, not "'" + excerpt(name) + "'": GCC 12 reports a false -Wrestrict on that.
  std::string text = "'";
  text += excerpt(name);
  text += '\'';
  return text;
}

std::string framePath(std::size_t i) {
  return "/frames/" + std::to_string(i);
}

bool isRotation(JointType type) {
  return type != JointType::kPrismatic;
}

void validateJoint(const Joint& joint, const std::string& source, const std::string& where) {
  if (joint.name.empty()) fail(source, where + "/name", "expected a non-empty joint name");
  const double axis_norm = joint.axis.norm();
  if (!joint.axis.allFinite() || std::abs(axis_norm - 1.0) > 1e-6) {
    fail(source, where + "/axis", "expected a unit vector");
  }
  if (joint.type != JointType::kContinuous && !(joint.lower <= joint.upper)) {
    fail(source, where, "expected lower <= upper");
  }
  if (!(joint.velocity >= 0.0)) fail(source, where + "/velocity", "expected a value >= 0");
  if (joint.acceleration && !(*joint.acceleration > 0.0)) {
    fail(source, where + "/acceleration", "expected a value > 0");
  }
  if (joint.deceleration && !(*joint.deceleration > 0.0)) {
    fail(source, where + "/deceleration", "expected a value > 0");
  }
  if (!(joint.uncertainty >= 0.0)) fail(source, where + "/uncertainty", "expected a value >= 0");
  if (joint.sweep.kind == SweepOperator::Kind::kCircS && joint.sweep.segments > 8) {
    fail(source, where + "/sweep", "circS:N supports N <= 8");
  }
  if (!sweepFits(joint.sweep, joint.type)) {
    fail(
        source, where + "/sweep",
        "operator " + toString(joint.sweep) + " does not fit a " + toString(joint.type) + " joint");
  }
}

}  // namespace

bool sweepFits(const SweepOperator& op, JointType type) {
  const bool rotary =
      op.kind != SweepOperator::Kind::kTrans1 && op.kind != SweepOperator::Kind::kTrans2;
  return rotary == isRotation(type);
}

void validateModel(const Model& model, const std::string& source) {
  if (model.frames.empty()) fail(source, "/frames", "expected at least one frame");

  std::map<std::string, std::size_t> frame_index;
  std::map<std::string, std::size_t> joint_index;
  std::size_t roots = 0;
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    const Frame& frame = model.frames[i];
    if (frame.name.empty()) fail(source, framePath(i) + "/name", "expected a non-empty name");
    if (!frame_index.emplace(frame.name, i).second) {
      fail(source, framePath(i) + "/name", "duplicate frame name " + quoted(frame.name));
    }
    if (!frame.origin.xyz.allFinite() || !frame.origin.rpy.allFinite()) {
      fail(source, framePath(i) + "/origin", "expected finite numbers");
    }
    if (frame.origin.xyz.cwiseAbs().maxCoeff() > kMaxModelLength) {
      fail(source, framePath(i) + "/origin/xyz", "expected lengths within 1e9 m");
    }
    if (frame.parent.empty()) ++roots;
    if (frame.joint) {
      validateJoint(*frame.joint, source, framePath(i) + "/joint");
      if (!joint_index.emplace(frame.joint->name, i).second) {
        fail(source, framePath(i) + "/joint/name",
             "duplicate joint name " + quoted(frame.joint->name));
      }
    }
  }
  if (roots != 1) {
    fail(source, "/frames",
         "expected exactly one root frame (without parent), got " + std::to_string(roots));
  }
  // Every parent must exist before any walk: a walk from frame i passes frames listed after it.
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    const Frame& frame = model.frames[i];
    if (frame.parent.empty()) {
      if (frame.joint) fail(source, framePath(i) + "/joint", "the root frame cannot have a joint");
    } else if (!frame_index.count(frame.parent)) {
      fail(source, framePath(i) + "/parent", "unknown frame " + quoted(frame.parent));
    }
  }
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    const Frame& frame = model.frames[i];
    if (frame.parent.empty()) continue;
    // Walk to the root; more steps than frames means a cycle.
    std::size_t at = i;
    int depth = 0;
    while (!model.frames[at].parent.empty()) {
      at = frame_index.at(model.frames[at].parent);
      if (++depth > static_cast<int>(model.frames.size())) {
        fail(source, framePath(i) + "/parent",
             "the frame tree has a cycle through " + quoted(frame.name));
      }
    }
    if (depth > kMaxFrameDepth) {
      fail(source, framePath(i),
           "frame " + quoted(frame.name) + " is deeper than " + std::to_string(kMaxFrameDepth) +
               " levels in the frame tree");
    }
  }
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    const auto& joint = model.frames[i].joint;
    if (!joint || !joint->mimic) continue;
    const std::string where = framePath(i) + "/joint/mimic/joint";
    const auto master = joint_index.find(joint->mimic->joint);
    if (master == joint_index.end()) {
      fail(source, where, "unknown joint " + quoted(joint->mimic->joint));
    }
    if (master->second == i) fail(source, where, "a joint cannot mimic itself");
    if (model.frames[master->second].joint->mimic) {
      fail(
          source, where,
          "joint " + quoted(joint->mimic->joint) + " is itself a mimic (chains are not supported)");
    }
    if (!std::isfinite(joint->mimic->multiplier) || !std::isfinite(joint->mimic->offset)) {
      fail(source, framePath(i) + "/joint/mimic", "expected finite multiplier and offset");
    }
  }

  std::set<std::string> body_names;
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& body = model.bodies[i];
    const std::string where = "/bodies/" + std::to_string(i);
    if (body.name.empty()) fail(source, where + "/name", "expected a non-empty name");
    if (!body_names.insert(body.name).second) {
      fail(source, where + "/name", "duplicate body name " + quoted(body.name));
    }
    if (!frame_index.count(body.frame)) {
      fail(source, where + "/frame", "unknown frame " + quoted(body.frame));
    }
    for (std::size_t k = 0; k < body.shape.points().size(); ++k) {
      if (body.shape.points()[k].cwiseAbs().maxCoeff() > kMaxModelLength) {
        fail(source, where + "/points/" + std::to_string(k), "expected lengths within 1e9 m");
      }
    }
    if (body.shape.radius() > kMaxModelLength) {
      fail(source, where + "/radius", "expected a length within 1e9 m");
    }
  }
  for (std::size_t i = 0; i < model.ignore_pairs.size(); ++i) {
    const IgnorePair& pair = model.ignore_pairs[i];
    const std::string where = "/ignore_pairs/" + std::to_string(i);
    for (const std::string* name : {&pair.body_a, &pair.body_b}) {
      if (!body_names.count(*name)) fail(source, where, "unknown body " + quoted(*name));
    }
    if (pair.body_a == pair.body_b) fail(source, where, "a pair needs two different bodies");
  }
}

}  // namespace ssch
