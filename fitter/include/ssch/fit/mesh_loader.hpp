// Loading triangle meshes with assimp: every format assimp reads (STL, OBJ, PLY, DAE, glTF/GLB,
// OFF, 3MF, ...).
//
// The node tree is walked by hand and every node's transform is composed from the root down, so
// the vertices come out in the file's root frame. Collada's <unit meter> is part of assimp's root
// transform and is honoured. Its <up_axis> is not, by default: assimp turns Z_UP and X_UP
// scenes into its own Y-up convention by a rotation in the root transform, which RViz and
// MoveIt (geometric_shapes) remove again, and URDF origins are written against meshes as RViz
// shows them. `LoadOptions::collada_up_axis` keeps assimp's rotation instead.
//
// Walking the tree ourselves (rather than aiProcess_PreTransformVertices) keeps every (node, mesh)
// instance apart, so splitting a file per node or per mesh is a choice over `parts`.
//
// A polygon counts as the triangles of its fan (assimp's triangulation is not run: the fit needs
// only the vertices that faces use). Point and line primitives are counted and ignored; vertices
// used only by them are not part of the mesh. A 3MF file's unit is not applied: assimp drops it,
// and RViz and MoveIt show the numbers as metres too.
//
// The input is untrusted: every failure is an InputError whose one-line message starts with the
// file name. That includes geometry that assimp repairs and only logs (an OFF face index past the
// last vertex, an OFF file shorter than its header, glTF faces with an index out of range): see
// ImportLog in mesh_loader.cpp. assimp itself is not safe on hostile files: measured on 5.2, random
// byte edits of small files make it abort on its own assertions (3MF's zip reader), crash (OFF)
// or loop forever (PLY), and a header may declare billions of vertices. So assimp runs in a child
// process (child_process.hpp) with a memory budget of 1 GiB + 256 bytes per byte of the file and a
// CPU budget (LoadOptions::reader_cpu_seconds); a child that dies or runs out of either is an
// InputError, and the parent takes the vertices back through a pipe. It reads no more of the
// answer than the child's memory budget, and checks every length in the answer against its bytes
// before it allocates (mesh_answer.hpp).
#pragma once

#include <cstddef>
#include <exception>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "ssch/ssch.hpp"

namespace ssch::fit {

struct LoadOptions {
  /// Apply the rotation assimp puts into a Collada root transform for <up_axis> Z_UP / X_UP.
  bool collada_up_axis = false;
  /// The reader's CPU budget in seconds, on top of 1 s per MiB of the file (assimp loops forever
  /// on some broken files).
  double reader_cpu_seconds = 60.0;
  /// How many files loadMeshes reads at once, each in a child process of its own (below 1: 1).
  /// Each child has its own memory budget, so a hostile file in each may cost that many budgets.
  int parallel_reads = 1;
};

/// The vertices of one mesh instance: one aiMesh referenced by one node.
struct MeshPart {
  std::string node;  ///< path of node names from the root, "/"-separated
  std::string mesh;  ///< the aiMesh's name (may be empty)
  /// The distinct positions of the vertices the instance's triangles use, in the file's root
  /// frame, in first-use order. Positions equal in the file's numbers appear once (an STL repeats
  /// a corner per triangle); -0 and +0 count as distinct here, prepareBody merges them.
  std::vector<Vec3> vertices;
  std::size_t triangles = 0;
  /// How far any of `vertices` may lie from the point the file's numbers give, in metres: assimp
  /// holds coordinates and transforms in float, so "0.1" is read as 0.100000001490116... A fit
  /// that contains `vertices` contains the file's points once its radius grows by this
  /// (BodyPoints::rounding). The bound, derived in mesh_loader.cpp, is 16 float roundings of the
  /// vertex's coordinates (about 1e-6 x its distance from the origin) in formats without node
  /// transforms (STL, OBJ, PLY, OFF), plus 64 per node level in formats with them, plus what the
  /// digits assimp drops after the 15th decimal can be worth (MeshTextNumbers::fraction_cut).
  double rounding = 0.0;
};

struct LoadedMesh {
  std::string source;              ///< the file as given
  std::vector<MeshPart> parts;     ///< instances with at least one triangle, in node-tree order
  std::size_t ignored_points = 0;  ///< point primitives skipped
  std::size_t ignored_lines = 0;   ///< line primitives skipped

  /// All parts' vertices, concatenated in order.
  std::vector<Vec3> vertices() const;
  std::size_t triangles() const;
};

/// Reads a mesh file. Throws InputError naming the file if it cannot be opened or parsed, holds no
/// triangle, or a vertex or transform is not finite. Forks (child_process.hpp): in a program with
/// other threads, a reader blocked on a lock that one of them held at the fork is killed after
/// 10 x its CPU budget in real time, and that is a std::runtime_error (not the file's fault).
LoadedMesh loadMesh(const std::filesystem::path& file, const LoadOptions& options = {});

/// What loadMeshes read from one file: the mesh, or the exception loadMesh would have thrown.
struct MeshRead {
  LoadedMesh mesh;
  std::exception_ptr error;  ///< null when `mesh` was read
};

/// loadMesh of every file, up to LoadOptions::parallel_reads at a time, all forked from the
/// calling thread (runInChildren). The reads are in the order of `files`; each file is read in
/// full whatever the others' outcome, so the caller reports the first error in its own order.
std::vector<MeshRead> loadMeshes(std::span<const std::filesystem::path> files,
                                 const LoadOptions& options = {});

/// "FILE: ignored 2 points and 1 line (points and lines enclose no volume)", naming only the
/// kinds present; empty when nothing was ignored.
std::string ignoredPrimitivesWarning(const LoadedMesh& mesh);

}  // namespace ssch::fit
