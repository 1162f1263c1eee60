#include "ssch/model_json.hpp"

#include <cmath>
#include <map>

#include "ssch/atomic_file.hpp"
#include "ssch/input_file.hpp"
#include "ssch/json_text.hpp"
#include "ssch/utf8.hpp"

namespace ssch {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

std::string describe(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return std::string("boolean ") + (value.get<bool>() ? "true" : "false");
    case Json::value_t::string: {
      return "string \"" + excerpt(value.get<std::string>(), 40) + "\"";
    }
    case Json::value_t::array:
      return "an array of " + std::to_string(value.size());
    case Json::value_t::object:
      return "an object";
    default:
      return "number " + value.dump();
  }
}

// Reads typed values out of the JSON tree; every failure names the source, the JSON pointer and
// what was expected.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& expected,
                         const Json& got) const {
    throw InputError(source_ + ": " + (path.empty() ? "/" : path) + ": expected " + expected +
                     ", got " + describe(got));
  }
  [[noreturn]] void missing(const std::string& path) const {
    throw InputError(source_ + ": " + path + ": required field is missing");
  }

  const Json& object(const Json& value, const std::string& path) const {
    if (!value.is_object()) fail(path, "an object", value);
    return value;
  }
  const Json& array(const Json& value, const std::string& path) const {
    if (!value.is_array()) fail(path, "an array", value);
    return value;
  }
  /// The field, or nullptr when absent or null.
  const Json* optional(const Json& object, const char* key) const {
    const auto it = object.find(key);
    return it == object.end() || it->is_null() ? nullptr : &*it;
  }
  const Json& required(const Json& object, const std::string& path, const char* key) const {
    const Json* value = optional(object, key);
    if (!value) missing(path + "/" + key);
    return *value;
  }
  std::string string(const Json& value, const std::string& path) const {
    if (!value.is_string()) fail(path, "a string", value);
    return value.get<std::string>();
  }
  double number(const Json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, "a number", value);
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(path, "a finite number", value);
    return x;
  }
  Vec3 vec3(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3) fail(path, "an array of 3 numbers", value);
    return {number(value[0], path + "/0"), number(value[1], path + "/1"),
            number(value[2], path + "/2")};
  }
  /// A finite number within +-kMaxModelLength metres.
  double length(const Json& value, const std::string& path) const {
    const double x = number(value, path);
    if (std::abs(x) > kMaxModelLength) fail(path, "a length within 1e9 m", value);
    return x;
  }
  Vec3 point(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3) fail(path, "an array of 3 numbers", value);
    return {length(value[0], path + "/0"), length(value[1], path + "/1"),
            length(value[2], path + "/2")};
  }
  double field(const Json& object, const std::string& path, const char* key) const {
    return number(required(object, path, key), path + "/" + key);
  }
  std::optional<double> optionalNumber(const Json& object, const std::string& path,
                                       const char* key) const {
    const Json* value = optional(object, key);
    if (!value) return std::nullopt;
    return number(*value, path + "/" + key);
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

Origin readOrigin(const Reader& in, const Json& value, const std::string& path) {
  in.object(value, path);
  Origin origin;
  if (const Json* xyz = in.optional(value, "xyz")) origin.xyz = in.point(*xyz, path + "/xyz");
  if (const Json* rpy = in.optional(value, "rpy")) origin.rpy = in.vec3(*rpy, path + "/rpy");
  return origin;
}

Joint readJoint(const Reader& in, const Json& value, const std::string& path, bool& has_sweep) {
  in.object(value, path);
  Joint joint;
  joint.name = in.string(in.required(value, path, "name"), path + "/name");
  const Json& type = in.required(value, path, "type");
  const auto parsed_type = parseJointType(in.string(type, path + "/type"));
  if (!parsed_type) in.fail(path + "/type", "\"revolute\", \"continuous\" or \"prismatic\"", type);
  joint.type = *parsed_type;
  joint.axis = in.vec3(in.required(value, path, "axis"), path + "/axis");
  if (joint.type == JointType::kContinuous) {
    joint.lower = in.optionalNumber(value, path, "lower").value_or(0.0);
    joint.upper = in.optionalNumber(value, path, "upper").value_or(0.0);
  } else {
    joint.lower = in.field(value, path, "lower");
    joint.upper = in.field(value, path, "upper");
  }
  joint.velocity = in.optionalNumber(value, path, "velocity").value_or(0.0);
  joint.acceleration = in.optionalNumber(value, path, "acceleration");
  joint.deceleration = in.optionalNumber(value, path, "deceleration");
  joint.uncertainty = in.optionalNumber(value, path, "uncertainty").value_or(0.0);
  has_sweep = false;
  if (const Json* sweep = in.optional(value, "sweep")) {
    const auto op = parseSweepOperator(in.string(*sweep, path + "/sweep"));
    if (!op) in.fail(path + "/sweep", "circ1, circ2, circS:N, trans1 or trans2", *sweep);
    joint.sweep = *op;
    has_sweep = true;
  }
  if (const Json* mimic = in.optional(value, "mimic")) {
    const std::string mpath = path + "/mimic";
    in.object(*mimic, mpath);
    Mimic m;
    m.joint = in.string(in.required(*mimic, mpath, "joint"), mpath + "/joint");
    m.multiplier = in.optionalNumber(*mimic, mpath, "multiplier").value_or(1.0);
    m.offset = in.optionalNumber(*mimic, mpath, "offset").value_or(0.0);
    joint.mimic = m;
  }
  return joint;
}

Body readBody(const Reader& in, const Json& value, const std::string& path) {
  in.object(value, path);
  Body body;
  body.name = in.string(in.required(value, path, "name"), path + "/name");
  body.frame = in.string(in.required(value, path, "frame"), path + "/frame");
  const double radius = in.length(in.required(value, path, "radius"), path + "/radius");
  if (radius < 0.0) in.fail(path + "/radius", "a radius >= 0", value["radius"]);
  const Json& points = in.array(in.required(value, path, "points"), path + "/points");
  if (points.empty()) in.fail(path + "/points", "at least one point", points);
  std::vector<Vec3> coordinates;
  coordinates.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    coordinates.push_back(in.point(points[i], path + "/points/" + std::to_string(i)));
  }
  body.shape = Ssch(std::move(coordinates), radius, in.source() + ": " + path);
  if (const Json* fit = in.optional(value, "fit")) body.fit = in.object(*fit, path + "/fit");
  return body;
}

IgnorePair readIgnorePair(const Reader& in, const Json& value, const std::string& path) {
  if (!value.is_array() || value.size() < 2 || value.size() > 3) {
    in.fail(path, "[body, body] or [body, body, reason]", value);
  }
  IgnorePair pair;
  pair.body_a = in.string(value[0], path + "/0");
  pair.body_b = in.string(value[1], path + "/1");
  if (value.size() == 3) pair.reason = in.string(value[2], path + "/2");
  return pair;
}

}  // namespace

// DESIGN.md's default, as the paper uses it for Justin: circ2 (trans2) from the root up to the
// third joint of each limb, circ1 (trans1) beyond, because the joints near the root have the
// longest levers. What a limb is: the tree branches into limbs at a frame with at least two child
// subtrees of two joints or more, so the fingers of a gripper (one joint each) do not turn the arm
// that carries them into a trunk. The trunk (circ2 throughout) is the path from the root to the
// first such branching; a tree without one is a single limb. Below the first branching, a limb's
// joints are counted from the nearest branching above it, so fingers of several joints are limbs
// of the hand.
void applyDefaultSweeps(Model& model, const std::vector<bool>& has_sweep) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < model.frames.size(); ++i) index[model.frames[i].name] = i;
  const std::size_t n = model.frames.size();
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!model.frames[i].parent.empty())
      parent[i] = static_cast<int>(index[model.frames[i].parent]);
  }
  std::vector<int> joints(n, 0);  // joints in the subtree of frame i, its own included
  for (std::size_t i = 0; i < n; ++i) {
    if (!model.frames[i].joint) continue;
    for (int at = static_cast<int>(i); at >= 0; at = parent[at]) ++joints[at];
  }
  std::vector<int> limbs(n, 0);  // child subtrees with two joints or more
  for (std::size_t i = 0; i < n; ++i) {
    if (parent[i] >= 0 && joints[i] >= 2) ++limbs[parent[i]];
  }
  const auto branches = [&](int frame) { return limbs[frame] >= 2; };
  std::vector<bool> trunk(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (!branches(static_cast<int>(i))) continue;
    bool first = true;
    for (int at = parent[i]; at >= 0 && first; at = parent[at]) first = !branches(at);
    if (!first) continue;
    for (int at = static_cast<int>(i); at >= 0; at = parent[at]) trunk[at] = true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    auto& joint = model.frames[i].joint;
    if (!joint || has_sweep[i]) continue;
    // This joint's place in its limb: the joints from it up to the nearest branching above it.
    int in_limb = 0;
    for (int at = static_cast<int>(i); at >= 0 && !(at != static_cast<int>(i) && branches(at));
         at = parent[at]) {
      if (model.frames[at].joint) ++in_limb;
    }
    const bool precise = trunk[i] || in_limb <= 3;
    const bool rotary = joint->type != JointType::kPrismatic;
    using Kind = SweepOperator::Kind;
    joint->sweep.kind = rotary ? (precise ? Kind::kCirc2 : Kind::kCirc1)
                               : (precise ? Kind::kTrans2 : Kind::kTrans1);
    joint->sweep.segments = 0;
  }
}

namespace {

OrderedJson vec3Json(const Vec3& v) {
  return OrderedJson::array({v.x(), v.y(), v.z()});
}

OrderedJson optionalJson(const std::optional<double>& x) {
  return x ? OrderedJson(*x) : OrderedJson(nullptr);
}

}  // namespace

Model parseModel(const std::string& text, const std::string& source) {
  const Json root = parseJsonText(text, source);
  const Reader in(source);
  in.object(root, "");
  const Json& format = in.required(root, "", "format");
  if (format != "ssch-model") in.fail("/format", "\"ssch-model\"", format);
  const Json& version = in.required(root, "", "version");
  if (!version.is_number_integer() || version.get<long long>() != kModelVersion) {
    in.fail("/version", "version " + std::to_string(kModelVersion) + " (the only one supported)",
            version);
  }
  Model model;
  if (const Json* name = in.optional(root, "name")) model.name = in.string(*name, "/name");
  if (const Json* units = in.optional(root, "units")) {
    model.units = in.string(*units, "/units");
    if (model.units != "m") in.fail("/units", "\"m\"", *units);
  }
  const Json& frames = in.array(in.required(root, "", "frames"), "/frames");
  std::vector<bool> has_sweep(frames.size(), false);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string path = "/frames/" + std::to_string(i);
    const Json& value = in.object(frames[i], path);
    Frame frame;
    frame.name = in.string(in.required(value, path, "name"), path + "/name");
    if (const Json* parent = in.optional(value, "parent")) {
      frame.parent = in.string(*parent, path + "/parent");
      if (frame.parent.empty()) in.fail(path + "/parent", "a frame name", *parent);
    }
    if (const Json* origin = in.optional(value, "origin")) {
      frame.origin = readOrigin(in, *origin, path + "/origin");
    }
    if (const Json* joint = in.optional(value, "joint")) {
      bool explicit_sweep = false;
      frame.joint = readJoint(in, *joint, path + "/joint", explicit_sweep);
      has_sweep[i] = explicit_sweep;
    }
    model.frames.push_back(std::move(frame));
  }
  const Json& bodies = in.array(in.required(root, "", "bodies"), "/bodies");
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    model.bodies.push_back(readBody(in, bodies[i], "/bodies/" + std::to_string(i)));
  }
  if (const Json* pairs = in.optional(root, "ignore_pairs")) {
    in.array(*pairs, "/ignore_pairs");
    for (std::size_t i = 0; i < pairs->size(); ++i) {
      model.ignore_pairs.push_back(
          readIgnorePair(in, (*pairs)[i], "/ignore_pairs/" + std::to_string(i)));
    }
  }
  // Default sweeps need a sound tree, and the sweep check in validateModel needs the defaults.
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    auto& joint = model.frames[i].joint;
    if (joint && !has_sweep[i] && joint->type == JointType::kPrismatic) {
      joint->sweep.kind = SweepOperator::Kind::kTrans2;
    }
  }
  validateModel(model, source);
  applyDefaultSweeps(model, has_sweep);
  return model;
}

Model readModel(const std::filesystem::path& file) {
  constexpr std::uint64_t kMaxModelBytes = std::uint64_t{256} << 20;  // 100x a 26-body model
  return parseModel(readInputFile(file, kMaxModelBytes), file.string());
}

std::string modelToJson(const Model& model) {
  OrderedJson root;
  root["format"] = "ssch-model";
  root["version"] = kModelVersion;
  root["name"] = model.name;
  root["units"] = model.units;
  OrderedJson frames = OrderedJson::array();
  for (const Frame& frame : model.frames) {
    OrderedJson f;
    f["name"] = frame.name;
    if (!frame.parent.empty()) f["parent"] = frame.parent;
    f["origin"] = {{"xyz", vec3Json(frame.origin.xyz)}, {"rpy", vec3Json(frame.origin.rpy)}};
    if (frame.joint) {
      const Joint& joint = *frame.joint;
      OrderedJson j;
      j["name"] = joint.name;
      j["type"] = toString(joint.type);
      j["axis"] = vec3Json(joint.axis);
      j["lower"] = joint.lower;
      j["upper"] = joint.upper;
      j["velocity"] = joint.velocity;
      j["acceleration"] = optionalJson(joint.acceleration);
      j["deceleration"] = optionalJson(joint.deceleration);
      j["uncertainty"] = joint.uncertainty;
      j["sweep"] = toString(joint.sweep);
      if (joint.mimic) {
        j["mimic"] = {{"joint", joint.mimic->joint},
                      {"multiplier", joint.mimic->multiplier},
                      {"offset", joint.mimic->offset}};
      } else {
        j["mimic"] = nullptr;
      }
      f["joint"] = std::move(j);
    }
    frames.push_back(std::move(f));
  }
  root["frames"] = std::move(frames);
  OrderedJson bodies = OrderedJson::array();
  for (const Body& body : model.bodies) {
    OrderedJson b;
    b["name"] = body.name;
    b["frame"] = body.frame;
    b["radius"] = body.shape.radius();
    OrderedJson points = OrderedJson::array();
    for (const Vec3& p : body.shape.points()) points.push_back(vec3Json(p));
    b["points"] = std::move(points);
    if (!body.fit.is_null()) b["fit"] = OrderedJson::parse(body.fit.dump());
    bodies.push_back(std::move(b));
  }
  root["bodies"] = std::move(bodies);
  OrderedJson pairs = OrderedJson::array();
  for (const IgnorePair& pair : model.ignore_pairs) {
    OrderedJson p = OrderedJson::array({pair.body_a, pair.body_b});
    if (!pair.reason.empty()) p.push_back(pair.reason);
    pairs.push_back(std::move(p));
  }
  root["ignore_pairs"] = std::move(pairs);
  return root.dump(2) + "\n";
}

void writeModel(const Model& model, const std::filesystem::path& file) {
  writeFileAtomically(file, modelToJson(model));
}

}  // namespace ssch
