// libFuzzer target: checkMeshText (mesh_text_check.hpp), the reader's own pass over a text mesh
// before assimp reads it, on arbitrary bytes. The format is sniffed from the bytes, so that each
// seed is read as what it is and a mutation mostly stays in its format: "ply" -> .ply, "solid" or
// 84 + 50 n bytes -> .stl, "OFF" -> .off, a '<' first -> .dae, anything else -> .obj. The bytes go
// to one file in a private temporary folder (checkMeshText reads a file). Bad input may only raise
// InputError. What passes must hold:
//  - the fraction cut is a length within 1e9 m, at least 0 (MeshTextNumbers::fraction_cut);
//  - the Collada node error is finite and at least 0 in every entry, 0 in the last row, and 0
//    for every format but Collada.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "ssch/fit/hull_points.hpp"
#include "ssch/fit/mesh_text_check.hpp"
#include "ssch/private_folder.hpp"
#include "ssch/ssch.hpp"

namespace {

namespace fs = std::filesystem;

std::string extensionOf(std::string_view text) {
  if (text.starts_with("ply")) return ".ply";
  if (text.starts_with("solid") || (text.size() >= 84 && (text.size() - 84) % 50 == 0)) {
    return ".stl";
  }
  if (text.starts_with("OFF")) return ".off";
  if (text.starts_with("<")) return ".dae";
  return ".obj";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string extension = extensionOf(text);
  static const ssch::PrivateFolder folder("ssch-fuzz-mesh-text");
  const fs::path file = folder.path() / ("input" + extension);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    SSCH_FUZZ_CHECK(out.good());
  }
  ssch::fit::MeshTextNumbers numbers;
  try {
    numbers = ssch::fit::checkMeshText(file, "fuzz" + extension);
  } catch (const ssch::InputError&) {
    return 0;
  }
  SSCH_FUZZ_CHECK(numbers.fraction_cut >= 0.0 && numbers.fraction_cut <= ssch::fit::kMaxCoordinate);
  SSCH_FUZZ_CHECK(numbers.node_error.allFinite());
  SSCH_FUZZ_CHECK(numbers.node_error.minCoeff() >= 0.0);
  SSCH_FUZZ_CHECK(numbers.node_error.row(3).isZero());
  SSCH_FUZZ_CHECK(extension == ".dae" || numbers.node_error.isZero());
  return 0;
}
