// Tests of writeAtomically and writeFileAtomically (atomic_file.hpp), and of exportMeshes through
// them: the target appears whole or not at all, no temporary file is left behind, and a write
// that fails names the target and the reason. A full disk is stood in for by RLIMIT_FSIZE, which
// fails a write past the limit (EFBIG) the way ENOSPC does, without mounting a small file system.
#include "ssch/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <iterator>
#include <string>

#include "ssch/mesh_export.hpp"
#include "ssch/ssch.hpp"
#include "ssch/support_mesh.hpp"
#include "support/child_process.hpp"
#include "support/input_error.hpp"
#include "support/scratch_dir.hpp"

namespace ssch {
namespace {

std::size_t entries(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir),
                                                std::filesystem::directory_iterator()));
}

/// Files written while this lives are limited to `bytes`; SIGXFSZ is ignored, so a write past the
/// limit fails with EFBIG instead of killing the test.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, saved_.rlim_max};
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*previous_)(int) = nullptr;
};

TEST(AtomicFile, WritesTheWholeFileAndLeavesNothingElse) {
  const test::ScratchDir dir("atomic_file");
  const auto file = dir / "model.json";
  writeFileAtomically(file, "first");
  writeFileAtomically(file, "second, longer");
  EXPECT_EQ(test::readBytes(file.string()), "second, longer");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, AnUnwritablePathNamesTheTargetAndTheReason) {
  const test::ScratchDir dir("atomic_file_paths");
  const auto missing = dir / "no-such-folder" / "m.json";
  EXPECT_EQ(test::inputErrorOf([&] { writeFileAtomically(missing, "x"); }),
            missing.string() + ": cannot write the file: No such file or directory");
  std::filesystem::create_directory(dir / "folder");
  EXPECT_EQ(test::inputErrorOf([&] { writeFileAtomically(dir / "folder", "x"); }),
            (dir / "folder").string() + ": cannot write the file: Is a directory");
  EXPECT_EQ(entries(dir.path()), 1u);  // only the folder: no temporary file is left
}

TEST(AtomicFile, AWriteCutShortIsAnErrorAndKeepsTheOldFile) {
  const test::ScratchDir dir("atomic_file_short");
  const auto file = dir / "cycles.csv";
  writeFileAtomically(file, "old");
  {
    const FileSizeLimit limit(4096);
    EXPECT_EQ(test::inputErrorOf([&] { writeFileAtomically(file, std::string(1 << 20, 'x')); }),
              file.string() + ": cannot write the file: File too large");
  }
  EXPECT_EQ(test::readBytes(file.string()), "old");
  EXPECT_EQ(entries(dir.path()), 1u);
}

// assimp's own file writer ignores write errors: a full disk left a 4 KiB mesh and success.
TEST(AtomicFile, AMeshExportCutShortIsAnError) {
  const test::ScratchDir dir("atomic_file_mesh");
  const std::vector<Vec3> centre = {Vec3(0, 0, 0)};
  const TriangleMesh ball = supportMesh({centre, 0.1}, {64, 128});  // about 0.5 MB as OBJ
  for (const char* name : {"ball.obj", "ball.stl", "ball.ply"}) {
    const auto file = dir / name;
    {
      const FileSizeLimit limit(4096);
      EXPECT_NE(test::inputErrorOf([&] {
                  exportMeshes({{"ball", ball}}, file);
                }).find(file.string() + ": cannot write the file: File too large"),
                std::string::npos)
          << name;
    }
    EXPECT_EQ(entries(dir.path()), 0u) << name;
    exportMeshes({{"ball", ball}}, file);  // without the limit it is written
    EXPECT_GT(std::filesystem::file_size(file), 4096u) << name;
    std::filesystem::remove(file);
  }
}

}  // namespace
}  // namespace ssch
