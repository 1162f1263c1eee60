// The mesh reader's answer: what loadMesh's child process (mesh_loader.hpp) sends back through a
// pipe after assimp parsed the file. The child runs assimp on untrusted bytes, and memory errors
// that do not crash it can corrupt what it sends, so the parent checks every length in the answer
// against the bytes that are really there before it allocates for it.
#pragma once

#include <string>

#include "ssch/fit/mesh_loader.hpp"

namespace ssch::fit {

/// The answer for a mesh: 'M'; the ignored point and line counts; the number of parts; then per
/// part its node and mesh names (a length, then the bytes), its triangle count, its rounding (a
/// double), its vertex count and the vertices (3 doubles each). Integers are uint64 and all numbers
/// are in this machine's byte order: the child is a fork of the same program. (An error is 'E' and
/// the error line.)
std::string encodeMeshAnswer(const LoadedMesh& mesh);

/// Reads what encodeMeshAnswer wrote; `source` becomes the mesh's source. Throws InputError
/// naming `source` if the answer is not 'M', ends early, goes on after the last part, holds a
/// rounding that is not finite and >= 0, or declares more parts or vertices than its remaining
/// bytes can hold. The check comes before the allocation, so a corrupt answer cannot make the
/// parent allocate more than a few times its size.
LoadedMesh decodeMeshAnswer(const std::string& answer, const std::string& source);

}  // namespace ssch::fit
