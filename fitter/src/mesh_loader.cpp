#include "ssch/fit/mesh_loader.hpp"

#include <sys/stat.h>

#include <assimp/config.h>
#include <assimp/scene.h>

#include <assimp/DefaultIOSystem.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "ssch/file_extension.hpp"
#include "ssch/fit/child_process.hpp"
#include "ssch/fit/heap_memory.hpp"
#include "ssch/fit/mesh_answer.hpp"
#include "ssch/fit/mesh_text_check.hpp"
#include "ssch/input_file.hpp"
#include "ssch/utf8.hpp"

namespace ssch::fit {
namespace {

/// Deeper node trees and larger ones are refused as hostile input.
constexpr std::size_t kMaxNodeDepth = 1000;
constexpr std::size_t kMaxNodes = 10'000'000;

std::string oneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return out;
}

/// The file's size, once it is known to be a readable, non-empty regular file.
std::uint64_t checkReadable(const std::filesystem::path& file, const std::string& source) {
  // No size limit here: the reader's budgets, which grow with the size, bound what it costs.
  const std::uint64_t size = checkInputFile(file, std::numeric_limits<std::uint64_t>::max());
  if (!std::ifstream(file, std::ios::binary)) throw InputError(source + ": cannot open the file");
  if (size == 0) throw InputError(source + ": the file is empty");
  return size;
}

/// What assimp logs (warnings and errors) while it reads one file. Some importers repair broken
/// geometry and only say so in the log, measured on assimp 5.2: OFF moves a face index past the
/// last vertex onto the last vertex, and pads a file shorter than its header with zero vertices
/// and empty faces; glTF drops faces with an index out of range. A fit of the repaired geometry
/// could miss what the file meant, so those messages fail the load (repairMessage). Other
/// messages, such as OBJ's missing material files on panda's meshes, do not touch the geometry.
/// assimp's logger is one per process; the import runs in a child of its own (loadMesh), which
/// uses a logger the application set up as it is, with this stream attached.
class ImportLog : public Assimp::LogStream {
 public:
  ImportLog() {
    created_ = Assimp::DefaultLogger::isNullLogger();
    // No default streams: assimp's default would write AssimpLog.txt into the working folder.
    if (created_) Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(this, kSeverities);
  }
  ~ImportLog() override {
    Assimp::DefaultLogger::get()->detachStream(this, kSeverities);
    if (created_) Assimp::DefaultLogger::kill();
  }
  ImportLog(const ImportLog&) = delete;
  ImportLog& operator=(const ImportLog&) = delete;

  void write(const char* message) override { messages_.emplace_back(message); }

  /// The first message that reports repaired geometry, without assimp's "Error, T0: " prefix;
  /// empty if there is none.
  std::string repairMessage() const {
    static constexpr std::array<const char*, 4> kRepairs = {"out of range", "out-of-range",
                                                            "is incorrect", "were dropped"};
    for (const std::string& message : messages_) {
      for (const char* repair : kRepairs) {
        if (message.find(repair) == std::string::npos) continue;
        const std::size_t prefix = message.find(": ");
        return oneLine(prefix == std::string::npos ? message : message.substr(prefix + 2));
      }
    }
    return {};
  }

 private:
  static constexpr unsigned kSeverities = Assimp::Logger::Warn | Assimp::Logger::Err;
  bool created_ = false;
  std::vector<std::string> messages_;
};

/// assimp's file system, but only regular files open. A mesh names other files (an OBJ's mtllib,
/// glTF buffers), and a FIFO there blocked the reader until its wall-clock budget ran out (600
/// s, measured); a device could be read forever. The file itself is checked by checkReadable.
class RegularFilesOnly : public Assimp::DefaultIOSystem {
 public:
  bool Exists(const char* file) const override { return isRegularFile(file); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    return isRegularFile(file) ? DefaultIOSystem::Open(file, mode) : nullptr;
  }

 private:
  static bool isRegularFile(const char* file) {
    struct stat status {};
    return file != nullptr && ::stat(file, &status) == 0 && S_ISREG(status.st_mode);
  }
};

struct PendingNode {
  const aiNode* node;
  Eigen::Matrix4d transform;  ///< root frame <- node frame
  /// The product of the floored magnitudes (flooredMagnitude) of the matrices composed into
  /// `transform`: what bounds how far assimp's rounding of them can move a vertex (roundingOf).
  Eigen::Matrix4d magnitude;
  double relative_error;  ///< e_v + (depth + 1) e_m (below)
  /// E_d (below): how far the digits assimp drops can move `transform`'s entries.
  Eigen::Matrix4d cut_error;
  std::string path;
  std::size_t depth;
};

// How far assimp's float rounding can move a vertex from the point the file's numbers give
// (MeshPart::rounding). assimp stores every coordinate and matrix entry as ai_real (float in
// Debian's build) and composes a Collada root transform with its <unit> in ai_real. The file's
// exact point is X = M_0 ... M_d [v; 1] for the node chain M_0 (root) .. M_d; what we compute is
// that with each factor replaced by assimp's rounded one. With entrywise relative errors e_v for
// v and e_m for each M_i, the computed point is off by at most
//   ((1 + e_v)(1 + e_m)^(d+1) - 1) |M_0| ... |M_d| [|v|; 1]   (|.| entrywise),
// which for (d + 1) e_m <= 0.02 is at most 1.01 (e_v + (d + 1) e_m) times the same product; the
// factor 1.01 also covers our double arithmetic (about d 2^-53 relative, far below 0.01 e_m).
// A number below the smallest normal ai_real loses relative precision (a subnormal, or 0): its
// magnitude is floored at that smallest normal, which makes the absolute error of a few
// subnormal ulps relative again.

/// The unit roundoff of ai_real: 2^-24 for float.
constexpr double kAiRealRoundoff = std::numeric_limits<ai_real>::epsilon() / 2.0;
/// e_v: a coordinate parsed from text. assimp's fast_atoreal_move (fast_atof.h, 5.2) rounds the
/// integer part to ai_real, the fraction (computed in double) to ai_real, their sum, and for an
/// exponent 10^e in ai_real and the product: at most 5 roundings. An OBJ vertex with a 4th
/// number w is divided by it (x / w, both parsed): 11. 16 leaves room. A binary float is exact.
constexpr double kCoordinateError = 16.0 * kAiRealRoundoff;
/// e_m: one node's matrix. Its entries are parsed (a Collada <matrix>, a glTF node), and the root
/// may be multiplied by the <unit> scale, itself parsed: about 13 roundings. A Collada node made
/// of several <translate>/<rotate>/<scale>/<matrix> elements, or of a <rotate>, is their product,
/// computed by assimp in ai_real with sines and cosines: the text check bounds those apart
/// (MeshTextNumbers::node_error), as absolute errors of the entries (E_d below).
constexpr double kNodeMatrixError = 64.0 * kAiRealRoundoff;
constexpr double kSmallestNormal = std::numeric_limits<ai_real>::min();
static_assert((kMaxNodeDepth + 1) * kNodeMatrixError <= 0.02, "the factor 1.01 above");

/// Whether the format has node transforms in the file. STL, OBJ, PLY and OFF have none: their
/// readers make the nodes, with identity matrices, which are exact (e_m = 0).
bool formatHasTransforms(const std::string& source) {
  const std::string extension = lowerExtension(source);
  return extension != ".stl" && extension != ".obj" && extension != ".ply" && extension != ".off";
}

/// e_v + (d + 1) e_m for the node at `depth`.
double relativeError(std::size_t depth, bool transforms_in_file) {
  return kCoordinateError +
         (transforms_in_file ? static_cast<double>(depth + 1) * kNodeMatrixError : 0.0);
}

// The file's numbers may also have more than the 15 digits after the point that assimp reads:
// each is then off by up to the file's fraction cut c (MeshTextNumbers), an absolute error, which
// is bounded apart from the relative one. A node matrix's parsed entries (its top three rows: J
// below is 1 there, 0 in the last row) are off by up to C = c J + N, with N the Collada node
// composition's error (MeshTextNumbers::node_error), so the chain P = M_0 ... M_d is off, from
// these, by at most E_d, where E_0 = C and
//   E_d = E_(d-1) (|M_d| + C) + |M_0| ... |M_(d-1)| C;
// a vertex is then off by |P| [c; c; c; 0] + E_d [|v| + c; 1]. The factor 1.05 on this part
// covers its products with the relative errors (at most 0.02 of it, as above).

Eigen::Matrix4d flooredMagnitude(const Eigen::Matrix4d& m) {
  return m.cwiseAbs().cwiseMax(kSmallestNormal);
}

/// c J.
Eigen::Matrix4d parsedEntriesCut(double fraction_cut) {
  Eigen::Matrix4d cut = Eigen::Matrix4d::Constant(fraction_cut);
  cut.row(3).setZero();
  return cut;
}

/// The bound above for one vertex v (as assimp holds it) under the chain `at`, with the file's
/// fraction cut c. `exact_numbers`: c = 0 and E_d = 0 (the usual file), whose cut part is 0.
double roundingOf(const aiVector3D& v, const PendingNode& at, double fraction_cut,
                  bool exact_numbers) {
  auto magnitude = [](ai_real x) { return std::max<double>(std::abs(x), kSmallestNormal); };
  const Eigen::Vector4d point(magnitude(v.x), magnitude(v.y), magnitude(v.z), 1.0);
  const double relative = 1.01 * at.relative_error * (at.magnitude * point).head<3>().norm();
  if (exact_numbers) return relative;
  const Eigen::Vector4d cut(fraction_cut, fraction_cut, fraction_cut, 0.0);
  return relative + 1.05 * (at.magnitude * cut + at.cut_error * (point + cut)).head<3>().norm();
}

/// The distinct positions among a mesh's vertices. A binary STL (and assimp's OBJ reader) repeats
/// each corner once per triangle, 6 times on a closed surface, and each copy cost a transform, 24
/// bytes of the child's answer and a place in prepareBody's sort. Measured on an STL of 978,600
/// triangles (2,935,800 vertices, 490,000 distinct): loadMesh took 2.4 to 2.8 s with the copies
/// and 1.3 to 1.6 s without. Positions are compared by their bits, so -0 and +0 stay apart
/// (prepareBody merges them). Open addressing with linear probing over a table at most half full,
/// sized once for the mesh (4 bytes a slot: assimp counts vertices in `unsigned`).
class DistinctPositions {
 public:
  explicit DistinctPositions(std::size_t vertices) {
    std::size_t size = 16;
    while (size < 2 * vertices) size *= 2;
    slots_.assign(size, kEmpty);
  }

  /// True the first time a position is seen.
  bool insert(const aiVector3D& v) {
    Key key{};
    std::memcpy(key.data(), &v.x, sizeof v.x);
    std::memcpy(key.data() + 1, &v.y, sizeof v.y);
    std::memcpy(key.data() + 2, &v.z, sizeof v.z);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t slot = hash(key) & mask;; slot = (slot + 1) & mask) {
      if (slots_[slot] == kEmpty) {
        slots_[slot] = static_cast<std::uint32_t>(keys_.size());
        keys_.push_back(key);
        return true;
      }
      if (keys_[slots_[slot]] == key) return false;
    }
  }

 private:
  using Key = std::array<std::uint64_t, 3>;  // wide enough for ai_real = double
  static constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

  static std::size_t hash(const Key& key) {
    std::uint64_t h = key[0] * 0x9E3779B97F4A7C15ull ^ key[1] * 0xC2B2AE3D27D4EB4Full ^
                      key[2] * 0x165667B19E3779F9ull;
    h ^= h >> 29;  // products mix low bits only upward; the shifts bring them down to the index
    return static_cast<std::size_t>(h * 0xBF58476D1CE4E5B9ull ^ (h >> 32));
  }

  std::vector<std::uint32_t> slots_;  ///< indices into keys_, or kEmpty
  std::vector<Key> keys_;
};

void addInstance(const aiScene& scene, unsigned mesh_index, const PendingNode& at,
                 double fraction_cut, const std::string& source, LoadedMesh& out) {
  if (mesh_index >= scene.mNumMeshes || scene.mMeshes[mesh_index] == nullptr) {
    throw InputError(source + ": node '" + at.path + "' references a missing mesh");
  }
  const aiMesh& mesh = *scene.mMeshes[mesh_index];
  MeshPart part;
  part.node = at.path;
  part.mesh = mesh.mName.C_Str();
  const Eigen::Matrix3d linear = at.transform.topLeftCorner<3, 3>();
  const Vec3 offset = at.transform.topRightCorner<3, 1>();
  const bool exact_numbers = fraction_cut == 0.0 && at.cut_error.isZero();
  std::vector<char> used(mesh.mNumVertices, 0);
  DistinctPositions distinct(mesh.mNumVertices);
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices == 1) {
      ++out.ignored_points;
      continue;
    }
    if (face.mNumIndices == 2) {
      ++out.ignored_lines;
      continue;
    }
    if (face.mNumIndices == 0) continue;
    part.triangles += face.mNumIndices - 2;  // a polygon's fan triangulation
    for (unsigned k = 0; k < face.mNumIndices; ++k) {
      const unsigned index = face.mIndices[k];
      if (index >= mesh.mNumVertices || mesh.mVertices == nullptr) {
        throw InputError(source + ": mesh '" + part.mesh + "' has a face index out of range");
      }
      if (used[index]) continue;
      used[index] = 1;
      const aiVector3D& v = mesh.mVertices[index];
      if (!distinct.insert(v)) continue;
      const Vec3 p = linear * Vec3(v.x, v.y, v.z) + offset;
      if (!p.allFinite()) {
        throw InputError(source + ": vertex " + std::to_string(index) + " of mesh '" + part.mesh +
                         "' is not finite");
      }
      part.vertices.push_back(p);
      part.rounding = std::max(part.rounding, roundingOf(v, at, fraction_cut, exact_numbers));
    }
  }
  if (part.triangles > 0) out.parts.push_back(std::move(part));
}

/// The reader's address-space budget (child_process.hpp) on top of what it inherits: a small file
/// cannot make the reader allocate gigabytes (measured: a 44-byte OFF file declaring 3e8 vertices
/// took 3.5 GB and 14 s, a PLY header as much and over 120 s). Measured peak RSS of the child: 231
/// MB for a 50 MB binary STL of 1e6 triangles (4.6 x), 21 MB for baxter's 2.7 MB torso DAE; the
/// wide margin is for compressed formats (glTF with Draco, 3MF's ZIP), which expand more.
constexpr std::uint64_t kMemoryBase = std::uint64_t{1} << 30;
constexpr std::uint64_t kMemoryPerFileByte = 256;

/// The error for an import that ran out of its budget.
std::string outOfMemory(const std::string& source) {
  return source + ": cannot read the mesh: it needs more memory than " +
         std::to_string(kMemoryBase >> 20) + " MiB + " + std::to_string(kMemoryPerFileByte) +
         " bytes per byte of the file";
}

/// assimp's reason for refusing `source`, in words that fit it. assimp says "No suitable reader
/// found" both for a format it does not read and for a file that its reader for the extension
/// refused (a truncated GLB), and "Failed to open file" for a 3MF file that is not a ZIP archive,
/// although the file itself opened (readBytes).
std::string readerError(const Assimp::Importer& importer, const std::string& source,
                        const std::string& why) {
  const std::string extension = lowerExtension(source);
  const bool known = !extension.empty() && importer.IsExtensionSupported(extension);
  if (why.starts_with("No suitable reader found")) {
    return known
               ? "not a valid " + extension + " file (its reader refused it: truncated or corrupt?)"
               : "assimp has no reader for " + (extension.empty() ? "files without an extension"
                                                                  : "'" + extension + "' files");
  }
  if (known && why.starts_with("Failed to open file")) {
    return "not a valid " + extension + " file (assimp: " + why + ")";
  }
  return why;
}

/// Reads the file with assimp, in this process (loadMesh runs it in a child).
LoadedMesh readMesh(const std::string& source, const LoadOptions& options) {
  Assimp::Importer importer;
  importer.SetIOHandler(new RegularFilesOnly);  // the importer owns it
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, !options.collada_up_axis);
  // No post-processing: the fit needs only the vertices that faces use, and assimp's own
  // triangulation asserts (aborting the process) on the empty faces of a truncated OFF file.
  const MeshTextNumbers text = checkMeshText(source, source);
  const aiScene* scene = nullptr;
  std::string repair;
  {
    const ImportLog log;
    scene = importer.ReadFile(source, 0);
    repair = log.repairMessage();
  }
  if (scene == nullptr) {
    // assimp quotes what it could not parse up to the end of the file: 5 MB of an STL.
    const std::string why = excerpt(oneLine(importer.GetErrorString()), 200);
    // assimp catches the std::bad_alloc of the memory budget (loadMesh) and keeps its what().
    if (why.find("bad_alloc") != std::string::npos) throw InputError(outOfMemory(source));
    throw InputError(source + ": cannot read the mesh: " + readerError(importer, source, why));
  }
  if (!repair.empty()) {
    throw InputError(source + ": broken geometry: " + repair);
  }
  if (scene->mRootNode == nullptr) throw InputError(source + ": the file holds no triangles");

  LoadedMesh out;
  out.source = source;
  std::vector<PendingNode> stack;
  const bool transforms_in_file = formatHasTransforms(source);
  const Eigen::Matrix4d matrix_cut =
      transforms_in_file ? Eigen::Matrix4d(parsedEntriesCut(text.fraction_cut) + text.node_error)
                         : Eigen::Matrix4d::Zero();
  const Eigen::Matrix4d root = toEigen(scene->mRootNode->mTransformation);
  stack.push_back({scene->mRootNode, root, flooredMagnitude(root),
                   relativeError(0, transforms_in_file), matrix_cut,
                   std::string(scene->mRootNode->mName.C_Str()), 0});
  std::size_t visited = 0;
  while (!stack.empty()) {
    const PendingNode at = std::move(stack.back());
    stack.pop_back();
    if (++visited > kMaxNodes) throw InputError(source + ": too many nodes");
    if (!at.transform.allFinite()) {
      throw InputError(source + ": node '" + at.path + "' has a non-finite transform");
    }
    for (unsigned k = 0; k < at.node->mNumMeshes; ++k) {
      addInstance(*scene, at.node->mMeshes[k], at, text.fraction_cut, source, out);
    }
    if (at.node->mNumChildren > 0 && at.depth + 1 > kMaxNodeDepth) {
      throw InputError(source + ": the node tree is deeper than " + std::to_string(kMaxNodeDepth));
    }
    // Children are pushed in reverse, so they are visited in file order (depth first).
    for (unsigned k = at.node->mNumChildren; k-- > 0;) {
      const aiNode* child = at.node->mChildren[k];
      if (child == nullptr) continue;
      const Eigen::Matrix4d local = toEigen(child->mTransformation);
      const Eigen::Matrix4d magnitude = flooredMagnitude(local);
      stack.push_back({child, at.transform * local, at.magnitude * magnitude,
                       relativeError(at.depth + 1, transforms_in_file),
                       at.cut_error * (magnitude + matrix_cut) + at.magnitude * matrix_cut,
                       at.path + "/" + child->mName.C_Str(), at.depth + 1});
    }
  }
  if (out.parts.empty()) throw InputError(source + ": the file holds no triangles");
  return out;
}

/// The stream cache of assimp 5.2's OBJ reader: IOStreamBuffer's default of 4096 x 4096 chars,
/// which it allocates and writes twice for every file, however small.
constexpr std::size_t kObjStreamCacheBytes = std::size_t{4096} * 4096;

/// What the child answers (it runs in the child, runInChild): 'M' and the mesh, or 'E' and the
/// error line.
std::string readAndEncode(const std::string& source, const LoadOptions& options) {
  // The OBJ stream cache's 4,096 fresh pages took about 40 ms per file on the benchmark VM:
  // panda's ten OBJ links spent half of their 0.8 s of loading in those faults. The child's heap
  // is its own and dies with it, so it may prefault it (heap_memory.hpp).
  if (lowerExtension(source) == ".obj") prefaultHeap(kObjStreamCacheBytes);
  try {
    return encodeMeshAnswer(readMesh(source, options));
  } catch (const InputError& e) {
    return std::string("E") + e.what();
  } catch (const std::bad_alloc&) {
    return "E" + outOfMemory(source);
  } catch (const std::exception& e) {
    return "E" + source + ": cannot read the mesh: " + e.what();
  }
}

}  // namespace

std::vector<Vec3> LoadedMesh::vertices() const {
  std::vector<Vec3> all;
  for (const MeshPart& part : parts)
    all.insert(all.end(), part.vertices.begin(), part.vertices.end());
  return all;
}

std::size_t LoadedMesh::triangles() const {
  std::size_t count = 0;
  for (const MeshPart& part : parts) count += part.triangles;
  return count;
}

namespace {

/// A file's reader budgets, from its size.
ChildBudget readerBudget(std::uint64_t size, const LoadOptions& options) {
  ChildBudget budget;  // the memory as kMemoryBase explains; CPU: + 1 s per MiB of the file
  budget.memory_bytes = kMemoryBase + kMemoryPerFileByte * size;
  budget.cpu_seconds = options.reader_cpu_seconds + static_cast<double>(size >> 20);
  // A reader that burns no CPU is blocked, not slow: on a lock that another thread of a library
  // user held when loadMesh forked (child_process.hpp). Ten times the CPU budget in real time
  // leaves room for a machine loaded ten times over.
  budget.wall_seconds = 10.0 * budget.cpu_seconds;
  // The child builds its whole answer within its memory budget, so an honest answer is never
  // longer. A longer one comes from a reader gone wrong that keeps writing into the pipe.
  budget.answer_bytes = budget.memory_bytes;
  return budget;
}

/// The mesh in the reader's answer, or the error its end means.
LoadedMesh meshOf(const ChildOutcome& outcome, const std::string& source,
                  const ChildBudget& budget) {
  switch (outcome.end) {
    case ChildOutcome::End::kAnswered:
      break;
    case ChildOutcome::End::kCpuBudget: {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%g", budget.cpu_seconds);
      throw InputError(source + ": assimp did not finish reading the file within " + seconds +
                       " s of CPU");
    }
    case ChildOutcome::End::kWallBudget: {  // not the file's fault
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%g", budget.wall_seconds);
      throw std::runtime_error(source + ": the mesh reader was blocked for " + seconds +
                               " s (by a lock another thread held when loadMesh forked?)");
    }
    case ChildOutcome::End::kAnswerTooLong:
      throw InputError(source + ": the mesh reader's answer is longer than its " +
                       std::to_string(budget.answer_bytes >> 20) + " MiB memory budget");
    case ChildOutcome::End::kSignal:
      throw InputError(source + ": assimp crashed reading the file (" + strsignal(outcome.signal) +
                       ")");
    case ChildOutcome::End::kExitCode:
      throw InputError(source + ": the mesh reader stopped with exit code " +
                       std::to_string(outcome.exit_code));
  }
  if (outcome.answer.empty()) throw InputError(source + ": the mesh reader gave no answer");
  if (outcome.answer[0] == 'E') throw InputError(oneLine(outcome.answer.substr(1)));
  return decodeMeshAnswer(outcome.answer, source);
}

}  // namespace

LoadedMesh loadMesh(const std::filesystem::path& file, const LoadOptions& options) {
  const std::string source = file.string();
  const ChildBudget budget = readerBudget(checkReadable(file, source), options);
  return meshOf(runInChild([&] { return readAndEncode(source, options); }, budget), source, budget);
}

std::vector<MeshRead> loadMeshes(std::span<const std::filesystem::path> files,
                                 const LoadOptions& options) {
  std::vector<MeshRead> reads(files.size());
  std::vector<std::string> sources(files.size());
  std::vector<ChildTask> tasks;
  std::vector<std::size_t> file_of_task;
  for (std::size_t i = 0; i < files.size(); ++i) {
    sources[i] = files[i].string();
    try {
      const ChildBudget budget = readerBudget(checkReadable(files[i], sources[i]), options);
      tasks.push_back({[&, i] { return readAndEncode(sources[i], options); }, budget});
      file_of_task.push_back(i);
    } catch (...) {
      reads[i].error = std::current_exception();
    }
  }
  const std::vector<ChildOutcome> outcomes = runInChildren(tasks, options.parallel_reads);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const std::size_t i = file_of_task[t];
    try {
      reads[i].mesh = meshOf(outcomes[t], sources[i], tasks[t].budget);
    } catch (...) {
      reads[i].error = std::current_exception();
    }
  }
  return reads;
}

std::string ignoredPrimitivesWarning(const LoadedMesh& mesh) {
  auto count = [](std::size_t k, const char* what) {
    return std::to_string(k) + " " + what + (k == 1 ? "" : "s");
  };
  std::string ignored;
  if (mesh.ignored_points > 0) ignored = count(mesh.ignored_points, "point");
  if (mesh.ignored_points > 0 && mesh.ignored_lines > 0) ignored += " and ";
  if (mesh.ignored_lines > 0) ignored += count(mesh.ignored_lines, "line");
  if (ignored.empty()) return {};
  return mesh.source + ": ignored " + ignored + " (points and lines enclose no volume)";
}

}  // namespace ssch::fit
