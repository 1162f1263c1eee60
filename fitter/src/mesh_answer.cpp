#include "ssch/fit/mesh_answer.hpp"

#include <cstdint>
#include <cstring>
#include <limits>

namespace ssch::fit {
namespace {

constexpr std::size_t kIntegerBytes = sizeof(std::uint64_t);
constexpr std::size_t kVertexBytes = 3 * sizeof(double);
/// The smallest part: two empty names, the triangle count, the rounding and a zero vertex count.
constexpr std::size_t kSmallestPartBytes = 5 * kIntegerBytes;

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

void putString(std::string& out, const std::string& text) {
  put<std::uint64_t>(out, text.size());
  out += text;
}

class AnswerReader {
 public:
  AnswerReader(const std::string& bytes, const std::string& source)
      : bytes_(bytes), source_(source) {}

  std::uint64_t integer() {
    std::uint64_t value;
    std::memcpy(&value, take(kIntegerBytes), kIntegerBytes);
    return value;
  }
  /// A finite number >= 0.
  double distance() {
    double value;
    std::memcpy(&value, take(sizeof value), sizeof value);
    if (!(value >= 0.0 && value <= std::numeric_limits<double>::max())) {
      malformed("holds a rounding bound that is not a finite distance");
    }
    return value;
  }
  std::string text() {
    const std::uint64_t size = integer();
    return std::string(take(size), size);
  }
  /// A count of items of at least `item_bytes` each, checked against the bytes left.
  std::size_t count(std::size_t item_bytes) {
    const std::uint64_t value = integer();
    if (value > left() / item_bytes) malformed("declares more items than it holds");
    return value;
  }
  const char* take(std::uint64_t size) {
    if (size > left()) malformed("ends early");
    const char* at = bytes_.data() + at_;
    at_ += size;
    return at;
  }
  void finish() const {
    if (left() != 0) malformed("goes on after the mesh");
  }

 private:
  std::size_t left() const { return bytes_.size() - at_; }
  [[noreturn]] void malformed(const char* what) const {
    throw InputError(source_ + ": the mesh reader's answer " + what + " (" +
                     std::to_string(bytes_.size()) + " bytes)");
  }

  const std::string& bytes_;
  const std::string& source_;
  std::size_t at_ = 1;  // after the 'M'
};

}  // namespace

std::string encodeMeshAnswer(const LoadedMesh& mesh) {
  std::string out = "M";
  put<std::uint64_t>(out, mesh.ignored_points);
  put<std::uint64_t>(out, mesh.ignored_lines);
  put<std::uint64_t>(out, mesh.parts.size());
  for (const MeshPart& part : mesh.parts) {
    putString(out, part.node);
    putString(out, part.mesh);
    put<std::uint64_t>(out, part.triangles);
    put<double>(out, part.rounding);
    put<std::uint64_t>(out, part.vertices.size());
    for (const Vec3& v : part.vertices)
      out.append(reinterpret_cast<const char*>(v.data()), kVertexBytes);
  }
  return out;
}

LoadedMesh decodeMeshAnswer(const std::string& answer, const std::string& source) {
  if (answer.empty() || answer[0] != 'M') {
    throw InputError(source + ": the mesh reader's answer is not a mesh");
  }
  AnswerReader in(answer, source);
  LoadedMesh mesh;
  mesh.source = source;
  mesh.ignored_points = in.integer();
  mesh.ignored_lines = in.integer();
  mesh.parts.resize(in.count(kSmallestPartBytes));
  for (MeshPart& part : mesh.parts) {
    part.node = in.text();
    part.mesh = in.text();
    part.triangles = in.integer();
    part.rounding = in.distance();
    part.vertices.resize(in.count(kVertexBytes));
    for (Vec3& v : part.vertices) std::memcpy(v.data(), in.take(kVertexBytes), kVertexBytes);
  }
  in.finish();
  return mesh;
}

}  // namespace ssch::fit
