// Tests of OutputFiles and writeFileAtomically (atomic_file.hpp), and of exportMeshes through
// them: the target appears whole or not at all, no temporary file is left behind, a write that
// fails names the target and the reason, links are written through and stay links, devices and
// FIFOs stay what they are, and of several outputs none appears unless all are written. A full disk
// is stood in for by RLIMIT_FSIZE, which fails a write past the limit (EFBIG) the way ENOSPC does,
// without mounting a small file system.
#include "ssch/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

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

// A rename over the target would put a regular file where a link, a device or a FIFO was: as
// root, `--out /dev/null` replaced the null device with a CSV.
TEST(AtomicFile, LinksAreWrittenThroughAndStreamsStayStreams) {
  namespace fs = std::filesystem;
  const test::ScratchDir dir("atomic_file_kinds");
  fs::create_directory(dir / "real");
  writeFileAtomically(dir / "real/cycles.csv", "old");
  fs::create_symlink("real/cycles.csv", dir / "link.csv");  // relative, as ln -s makes them
  writeFileAtomically(dir / "link.csv", "through the link");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link.csv")));
  EXPECT_EQ(test::readBytes((dir / "real/cycles.csv").string()), "through the link");
  fs::create_symlink(dir / "real/new.csv", dir / "dangling.csv");  // names a file not yet made
  writeFileAtomically(dir / "dangling.csv", "made");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "dangling.csv")));
  EXPECT_EQ(test::readBytes((dir / "real/new.csv").string()), "made");
  EXPECT_EQ(entries(dir / "real"), 2u);  // no temporary file beside either

  // Devices of its own, made beside the test's files (never /dev's: a regression would replace
  // them): Linux's null device (1, 3) and always-full device (1, 7). Making them takes root.
  const fs::path null_device = dir / "null";
  const fs::path full_device = dir / "full";
  if (mknod(null_device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0 &&
      mknod(full_device.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    writeFileAtomically(null_device, "discarded");
    EXPECT_TRUE(fs::is_character_file(null_device));
    EXPECT_EQ(test::inputErrorOf([&] { writeFileAtomically(full_device, "x"); }),
              full_device.string() + ": cannot write the file: No space left on device");
    EXPECT_TRUE(fs::is_character_file(full_device));
  } else {
    std::printf("the devices are not tested: making them takes root\n");
  }

  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = test::readBytes(fifo.string()); });
  writeFileAtomically(fifo, "streamed");
  reader.join();
  EXPECT_EQ(received, "streamed");
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));

  fs::create_symlink("loop-b", dir / "loop-a");
  fs::create_symlink("loop-a", dir / "loop-b");
  EXPECT_EQ(
      test::inputErrorOf([&] { writeFileAtomically(dir / "loop-a", "x"); }),
      (dir / "loop-a").string() + ": cannot write the file: Too many levels of symbolic links");
}

TEST(AtomicFile, OfSeveralOutputsNoneAppearsUnlessAllAreWritten) {
  const test::ScratchDir dir("atomic_file_set");
  writeFileAtomically(dir / "a.csv", "old a");
  {
    OutputFiles outputs;
    outputs.stage(dir / "a.csv", "new a");
    outputs.stage(dir / "b.csv", "new b");
    EXPECT_EQ(
        test::inputErrorOf([&] { outputs.stage(dir / "missing/c.csv", "c"); }),
        (dir / "missing/c.csv").string() + ": cannot write the file: No such file or directory");
    EXPECT_EQ(test::readBytes((dir / "a.csv").string()), "old a");  // staged, not yet renamed
  }  // never committed: the staged files go
  EXPECT_EQ(test::readBytes((dir / "a.csv").string()), "old a");
  EXPECT_EQ(entries(dir.path()), 1u);
  OutputFiles outputs;
  outputs.stage(dir / "a.csv", "new a");
  outputs.stage(dir / "b.csv", "new b");
  outputs.commit();
  EXPECT_EQ(test::readBytes((dir / "a.csv").string()), "new a");
  EXPECT_EQ(test::readBytes((dir / "b.csv").string()), "new b");
  EXPECT_EQ(entries(dir.path()), 2u);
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
