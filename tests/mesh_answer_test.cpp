// The mesh reader's answer (mesh_answer.hpp): every bit survives the round trip, and a corrupt
// answer (short, long, a count too large, random byte edits) is an InputError naming the file,
// never an allocation the answer's bytes cannot back.
#include "ssch/fit/mesh_answer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "test_random.hpp"

namespace ssch::fit {
namespace {

constexpr const char* kSource = "meshes/arm.dae";

LoadedMesh sampleMesh() {
  LoadedMesh mesh;
  mesh.source = kSource;
  mesh.ignored_points = 3;
  mesh.ignored_lines = 1;
  MeshPart first;
  first.node = std::string("root/arm\0tip", 12);  // names are bytes: a NUL stays a byte
  first.mesh = "caf\xc3\xa9";
  first.triangles = 2;
  first.rounding = std::nextafter(3e-7, 1.0);
  first.vertices = {Vec3(-0.0, 5e-324, std::numeric_limits<double>::max()), Vec3(1.0, -2.5, 0.1),
                    Vec3(std::nextafter(1.0, 2.0), 0.0, -1e300)};
  MeshPart empty_names;
  empty_names.triangles = 1;
  empty_names.vertices = {Vec3(0.25, 0.5, 0.75)};
  mesh.parts = {first, empty_names};
  return mesh;
}

bool sameBits(const LoadedMesh& a, const LoadedMesh& b) {
  if (a.source != b.source || a.ignored_points != b.ignored_points ||
      a.ignored_lines != b.ignored_lines || a.parts.size() != b.parts.size()) {
    return false;
  }
  for (std::size_t k = 0; k < a.parts.size(); ++k) {
    const MeshPart& p = a.parts[k];
    const MeshPart& q = b.parts[k];
    if (p.node != q.node || p.mesh != q.mesh || p.triangles != q.triangles ||
        std::memcmp(&p.rounding, &q.rounding, sizeof p.rounding) != 0 ||
        p.vertices.size() != q.vertices.size() ||
        std::memcmp(p.vertices.data(), q.vertices.data(), p.vertices.size() * sizeof(Vec3)) != 0) {
      return false;
    }
  }
  return true;
}

/// The error of decoding `answer`; fails the test unless it is an InputError naming the file.
std::string refusal(const std::string& answer) {
  try {
    decodeMeshAnswer(answer, kSource);
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(std::string(kSource) + ": ", 0), 0u) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "an answer of " << answer.size() << " bytes was accepted";
  return {};
}

/// The answer with the uint64 at byte `offset` replaced.
std::string withInteger(std::string answer, std::size_t offset, std::uint64_t value) {
  std::memcpy(answer.data() + offset, &value, sizeof value);
  return answer;
}

TEST(MeshAnswer, RoundTripKeepsEveryBit) {
  const LoadedMesh mesh = sampleMesh();
  EXPECT_TRUE(sameBits(decodeMeshAnswer(encodeMeshAnswer(mesh), kSource), mesh));
  LoadedMesh nothing;
  nothing.source = kSource;
  EXPECT_TRUE(sameBits(decodeMeshAnswer(encodeMeshAnswer(nothing), kSource), nothing));
}

TEST(MeshAnswer, EveryShortAnswerAndATrailingByteAreRefused) {
  const std::string answer = encodeMeshAnswer(sampleMesh());
  EXPECT_NE(refusal("").find("is not a mesh"), std::string::npos);
  EXPECT_NE(refusal("E").find("is not a mesh"), std::string::npos);
  for (std::size_t size = 1; size < answer.size(); ++size) refusal(answer.substr(0, size));
  EXPECT_NE(refusal(answer + '\0').find("goes on after the mesh"), std::string::npos);
}

TEST(MeshAnswer, CountsLargerThanTheBytesAreRefusedBeforeAllocating) {
  // Offsets in the sample's answer: 'M', 2 ignored counts, the parts' count at 17; the first part's
  // node name (8 + 12 bytes) and mesh name (8 + 5), its triangle count and its rounding put its
  // vertex count at 17 + 8 + 20 + 13 + 8 + 8 = 74.
  const std::string answer = encodeMeshAnswer(sampleMesh());
  constexpr std::size_t kParts = 17;
  constexpr std::size_t kFirstVertexCount = 74;
  ASSERT_EQ(answer.substr(kParts + 8 + 8, 8), "root/arm");
  std::uint64_t vertices = 0;
  std::memcpy(&vertices, answer.data() + kFirstVertexCount, sizeof vertices);
  ASSERT_EQ(vertices, 3u);
  // Without the check these would throw std::length_error (2^62 parts) or std::bad_alloc (2^40
  // vertices, 24 TiB), or make the caller allocate that much.
  for (const std::uint64_t count : {std::uint64_t{1} << 40, std::uint64_t{1} << 62,
                                    std::numeric_limits<std::uint64_t>::max()}) {
    EXPECT_NE(refusal(withInteger(answer, kParts, count)).find("declares more items than it holds"),
              std::string::npos)
        << count << " parts";
    EXPECT_NE(refusal(withInteger(answer, kFirstVertexCount, count))
                  .find("declares more items than it holds"),
              std::string::npos)
        << count << " vertices";
  }
  // Counts the bytes could back, but the answer then ends early.
  EXPECT_NE(refusal(withInteger(answer, kParts, 3)).find("ends early"), std::string::npos);
  EXPECT_NE(refusal(withInteger(answer, kFirstVertexCount, 5)).find("ends early"),
            std::string::npos);
  // A name longer than the answer.
  EXPECT_NE(refusal(withInteger(answer, kParts + 8, std::uint64_t{1} << 40)).find("ends early"),
            std::string::npos);
}

TEST(MeshAnswer, ARoundingThatIsNoDistanceIsRefused) {
  const std::string answer = encodeMeshAnswer(sampleMesh());
  constexpr std::size_t kFirstRounding = 66;
  double rounding = 0.0;
  std::memcpy(&rounding, answer.data() + kFirstRounding, sizeof rounding);
  ASSERT_EQ(rounding, sampleMesh().parts[0].rounding);
  for (const double bad : {-1e-9, -0.0 - 5e-324, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    std::string edited = answer;
    std::memcpy(edited.data() + kFirstRounding, &bad, sizeof bad);
    EXPECT_NE(refusal(edited).find("rounding bound that is not a finite distance"),
              std::string::npos)
        << bad;
  }
  // -0 and the largest double are distances.
  for (const double edge : {-0.0, std::numeric_limits<double>::max()}) {
    std::string edited = answer;
    std::memcpy(edited.data() + kFirstRounding, &edge, sizeof edge);
    EXPECT_EQ(encodeMeshAnswer(decodeMeshAnswer(edited, kSource)), edited) << edge;
  }
}

TEST(MeshAnswer, RandomByteEditsDecodeToThemselvesOrAreRefused) {
  const std::string answer = encodeMeshAnswer(sampleMesh());
  test::Random random(17);
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string edited = answer;
    const int edits = random.integer(1, 4);
    for (int k = 0; k < edits; ++k) {
      edited[random.integer(0, static_cast<int>(edited.size()) - 1)] =
          static_cast<char>(random.integer(0, 255));
    }
    try {
      // Accepted: it must be a mesh whose encoding is exactly these bytes.
      EXPECT_EQ(encodeMeshAnswer(decodeMeshAnswer(edited, kSource)), edited) << "trial " << trial;
      ++accepted;
    } catch (const InputError&) {
    }
  }
  // 145 of the 202 bytes take any value (coordinates, name bytes, the ignored and triangle
  // counts): both outcomes must occur (9,404 accepted with this seed).
  EXPECT_GT(accepted, 5000);
  EXPECT_LT(accepted, 15000);
}

}  // namespace
}  // namespace ssch::fit
