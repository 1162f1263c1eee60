// libFuzzer target: decodeMeshAnswer (mesh_answer.hpp) on arbitrary bytes. The answer comes from
// the child process that runs assimp on an untrusted mesh, and a memory error there can corrupt
// it, so the parent trusts none of its lengths. Bad bytes may only raise InputError. An answer
// that decodes must:
//  - encode back to exactly its own bytes (the format has one spelling per mesh, so nothing was
//    skipped, invented or read twice);
//  - have cost at most a few times its size: every part and vertex the decoder allocated is
//    backed by bytes of the answer (the check before the allocation).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "ssch/fit/mesh_answer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string answer(reinterpret_cast<const char*>(data), size);
  ssch::fit::LoadedMesh mesh;
  try {
    mesh = ssch::fit::decodeMeshAnswer(answer, "fuzz.stl");
  } catch (const ssch::InputError&) {
    return 0;
  }
  SSCH_FUZZ_CHECK(mesh.source == "fuzz.stl");
  SSCH_FUZZ_CHECK(ssch::fit::encodeMeshAnswer(mesh) == answer);
  std::size_t vertex_bytes = 0;
  for (const ssch::fit::MeshPart& part : mesh.parts) {
    vertex_bytes += part.vertices.size() * sizeof(ssch::Vec3);
  }
  // A part takes at least its two name lengths, its triangle count, its rounding and its vertex
  // count; the rounding is a distance.
  SSCH_FUZZ_CHECK(mesh.parts.size() * 5 * sizeof(std::uint64_t) <= size && vertex_bytes <= size);
  for (const ssch::fit::MeshPart& part : mesh.parts) {
    SSCH_FUZZ_CHECK(part.rounding >= 0.0 && std::isfinite(part.rounding));
  }
  return 0;
}
