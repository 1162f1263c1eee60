// End-to-end tests of the ssch-fit command line: fitting meshes of the sample humanoid into a
// model that ssch::readModel accepts, the mesh output, and usage errors (exit code 2, one line on
// stderr, nothing written).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ssch/fit/mesh_loader.hpp"
#include "ssch/fit/validation.hpp"
#include "ssch/model_json.hpp"
#include "ssch/volume.hpp"
#include "support/child_process.hpp"
#include "support/scratch_dir.hpp"
#include "support/source_dir.hpp"

#ifndef SSCH_FIT_EXE
#error "SSCH_FIT_EXE must name the ssch-fit executable"
#endif

namespace ssch {
namespace {

namespace fs = std::filesystem;

class FitCli : public ::testing::Test {
 protected:
  /// Runs ssch-fit with `arguments`.
  static test::ChildResult run(std::vector<std::string> arguments) {
    arguments.insert(arguments.begin(), SSCH_FIT_EXE);
    return test::runChild(arguments, 600.0);
  }

  test::ScratchDir dir_{"fit_cli_test"};
};

TEST_F(FitCli, FitsHumanoidMeshesIntoAValidModel) {
  const fs::path meshes = ssch::test::sourceDir() / "data/humanoid/meshes";
  const fs::path model_file = dir_ / "model.json";
  const fs::path mesh_dir = dir_ / "fitted";
  const test::ChildResult r =
      run({(meshes / "arm3.stl").string(), (meshes / "hand.obj").string(),
           (meshes / "hand.obj").string(), "-o", model_file.string(), "--restarts", "100",
           "--threads", "2", "--mesh-out", mesh_dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("vol/hull"), std::string::npos) << r.out;  // the summary table
  EXPECT_EQ(r.err, "");  // no progress bar: stderr is not a TTY

  const Model model = readModel(model_file);
  ASSERT_EQ(model.frames.size(), 1u);
  EXPECT_EQ(model.frames[0].name, "world");
  ASSERT_EQ(model.bodies.size(), 3u);
  EXPECT_EQ(model.bodies[0].name, "arm3");
  EXPECT_EQ(model.bodies[1].name, "hand");
  EXPECT_EQ(model.bodies[2].name, "hand_2");
  for (const Body& body : model.bodies) {
    EXPECT_EQ(body.frame, "world");
    EXPECT_EQ(body.shape.size(), 4u);
    EXPECT_EQ(body.fit["validated"], "exact");
    EXPECT_EQ(body.fit["radius"].get<double>(), body.shape.radius());
    const double volume = measure(body.shape.view()).volume;
    EXPECT_EQ(body.fit["volume"].get<double>(), volume);
    EXPECT_GT(body.fit["volume_ratio"].get<double>(), 1.0);
    EXPECT_LT(body.fit["volume_ratio"].get<double>(), 1.6);
    EXPECT_TRUE(fs::exists(mesh_dir / (body.name + ".obj"))) << body.name;
    // The model as read back contains every vertex of its source, exactly.
    const fit::LoadedMesh mesh = fit::loadMesh(body.fit["source"].get<std::string>());
    EXPECT_EQ(
        fit::validateExact(body.shape.points(), body.shape.radius(), mesh.vertices()).violations,
        0u);
  }
  // The same body fitted twice is the same (seeded).
  EXPECT_EQ(model.bodies[1].shape.points(), model.bodies[2].shape.points());
}

// Names are whatever bytes an exporter or a file system holds; the model must be UTF-8 (JSON).
// A Latin-1 OBJ object name (--split node) and a Latin-1 file name become names with U+FFFD, each
// with a one-line warning before the fit, and the model reads back.
TEST_F(FitCli, NamesThatAreNotUtf8AreReplacedWithAWarning) {
  const fs::path mesh = dir_ / "arm\xE9.obj";  // Latin-1 e-acute
  {
    std::ofstream out(mesh);
    out << "o caf\xE9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";
  }
  const fs::path model_file = dir_ / "model\xFF.json";
  const test::ChildResult r = run({mesh.string(), "--split", "node", "-o", model_file.string(),
                                   "--restarts", "10", "--mesh-out", (dir_ / "fitted").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(
      r.err,
      "ssch-fit: warning: " + model_file.string().substr(0, model_file.string().size() - 6) +
          "\\xff.json: the name 'model\\xff' is not valid UTF-8; it becomes 'model\xEF\xBF\xBD'\n"
          "ssch-fit: warning: " +
          (dir_ / "arm").string() +
          "\\xe9.obj: the name 'arm\\xe9_caf\\xe9' is not valid UTF-8; it becomes "
          "'arm\xEF\xBF\xBD_caf\xEF\xBF\xBD'\n");
  const Model model = readModel(model_file);
  EXPECT_EQ(model.name, "model\xEF\xBF\xBD");
  ASSERT_EQ(model.bodies.size(), 1u);
  EXPECT_EQ(model.bodies[0].name, "arm\xEF\xBF\xBD_caf\xEF\xBF\xBD");
  EXPECT_EQ(model.bodies[0].fit["source"], (dir_ / "arm\xEF\xBF\xBD.obj").string());
  EXPECT_TRUE(fs::exists(dir_ / "fitted" / (model.bodies[0].name + ".obj")));
}

TEST_F(FitCli, TheSummaryTableShowsControlCharactersInNamesAsQuestionMarks) {
  // An object name with ESC [2J (clear the screen) and a long one: the model keeps them, the
  // table neither clears the screen nor grows past 40 characters a name.
  const fs::path mesh = dir_ / "box.obj";
  {
    std::ofstream out(mesh);
    out << "o a\x1b[2Jb\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"
        << "o " << std::string(200, 'n') << "\nv 5 0 0\nv 6 0 0\nv 5 1 0\nv 5 0 1\n"
        << "f 5 6 7\nf 5 6 8\nf 5 7 8\nf 6 7 8\n";
  }
  const fs::path model_file = dir_ / "m.json";
  const test::ChildResult r =
      run({mesh.string(), "--split", "node", "-o", model_file.string(), "--restarts", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("box_a?[2Jb "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("box_" + std::string(33, 'n') + "... "), std::string::npos) << r.out;
  const Model model = readModel(model_file);
  ASSERT_EQ(model.bodies.size(), 2u);
  EXPECT_EQ(model.bodies[0].name, "box_a\x1b[2Jb");
  EXPECT_EQ(model.bodies[1].name, "box_" + std::string(200, 'n'));
}

// Link names come from the URDF: "../../esc" must not write outside --mesh-out.
TEST_F(FitCli, MeshOutKeepsEveryFileInsideTheFolder) {
  const fs::path urdf = dir_ / "escape.urdf";
  std::ofstream(urdf) << "<robot name=\"escape\"><link name=\"../../esc\"><collision><geometry>"
                         "<box size=\"0.1 0.2 0.3\"/></geometry></collision></link></robot>\n";
  const fs::path meshes = dir_ / "a" / "b" / "meshes";
  const test::ChildResult r = run({urdf.string(), "-o", (dir_ / "m.json").string(), "--restarts",
                                   "10", "--mesh-out", meshes.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(meshes / ".._.._esc.obj"));
  EXPECT_FALSE(fs::exists(dir_ / "a" / "esc.obj"));
  EXPECT_EQ(std::distance(fs::recursive_directory_iterator(dir_ / "a"),
                          fs::recursive_directory_iterator()),
            3);  // b, meshes and the one mesh
}

TEST_F(FitCli, AnOutputThatIsAnInputIsRefusedBeforeTheFit) {
  const fs::path mesh = dir_ / "hand.obj";
  fs::copy_file(ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj", mesh);
  const std::string before = test::readBytes(mesh.string());
  const std::string spelled = (dir_ / "." / "hand.obj").string();
  const test::ChildResult r = run({mesh.string(), "-o", spelled});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "ssch-fit: " + spelled + ": the output of -o is also the input file (" +
                       mesh.string() + ")\n");
  EXPECT_EQ(test::readBytes(mesh.string()), before);
}

// The meshes are read side by side, but of several bad ones the first on the command line is
// reported: here what the reader finds, before the errors found before any reader starts.
TEST_F(FitCli, OfSeveralBadMeshesTheFirstGivenIsReported) {
  const fs::path good = ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj";
  const fs::path broken = dir_ / "broken.off";  // a face index past the last vertex
  std::ofstream(broken) << "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 9\n";
  const fs::path empty = dir_ / "empty.stl";
  std::ofstream(empty).flush();
  const fs::path out = dir_ / "m.json";
  for (const char* threads : {"1", "4"}) {
    const test::ChildResult r =
        run({good.string(), broken.string(), empty.string(), (dir_ / "missing.stl").string(),
             "--threads", threads, "-o", out.string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "ssch-fit: " + broken.string() +
                         ": broken geometry: OFF: Vertex index is out of range\n");
    EXPECT_FALSE(fs::exists(out));
  }
}

// The mesh files are named after the bodies, which are named after the input files: writing them
// next to the inputs would replace the meshes with their fits.
TEST_F(FitCli, MeshOutNeverWritesOverAnInputMesh) {
  const fs::path mesh = dir_ / "hand.obj";
  fs::copy_file(ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj", mesh);
  const std::string before = test::readBytes(mesh.string());
  const test::ChildResult r =
      run({mesh.string(), "-o", (dir_ / "m.json").string(), "--mesh-out", dir_.path().string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "ssch-fit: " + mesh.string() + ": the output of --mesh-out is also the input " +
                       "file (" + mesh.string() + ")\n");
  EXPECT_EQ(test::readBytes(mesh.string()), before);
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
}

// A URDF names its meshes: none of them may be an output, used or not (here a visual mesh).
TEST_F(FitCli, MeshOutNeverWritesOverAMeshOfTheUrdf) {
  fs::create_directories(dir_ / "meshes");
  const fs::path mesh = dir_ / "meshes" / "arm.obj";
  fs::copy_file(ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj", mesh);
  const fs::path urdf = dir_ / "arm.urdf";
  std::ofstream(urdf) << "<robot name=\"r\"><link name=\"arm\"><collision><geometry><box "
                         "size=\"0.1 0.2 0.3\"/></geometry></collision><visual><geometry><mesh "
                         "filename=\"meshes/arm.obj\"/></geometry></visual></link></robot>\n";
  const std::string before = test::readBytes(mesh.string());
  const std::string model = (dir_ / "m.json").string();
  const test::ChildResult r =
      run({urdf.string(), "-o", model, "--mesh-out", (dir_ / "meshes").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "ssch-fit: " + (dir_ / "meshes" / "arm.obj").string() +
                       ": the output of --mesh-out is also the input mesh of " + urdf.string() +
                       " (" + mesh.string() + ")\n");
  EXPECT_EQ(test::readBytes(mesh.string()), before);
  // And -o is checked against them too.
  const test::ChildResult o = run({urdf.string(), "-o", mesh.string()});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(o.err, "ssch-fit: " + mesh.string() + ": the output of -o is also the input mesh of " +
                       urdf.string() + " (" + mesh.string() + ")\n");
  EXPECT_EQ(test::readBytes(mesh.string()), before);
}

// An -o that cannot be written is found before the fit, not after minutes of it, and the meshes
// of --mesh-out are not written either: the outputs land together or not at all.
TEST_F(FitCli, AnOutputThatCannotBeWrittenIsFoundBeforeTheFitAndLeavesNoMeshes) {
  const std::string good = (ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj").string();
  const fs::path model = dir_ / "missing" / "m.json";
  const test::ChildResult r =
      run({good, "--restarts", "100000", "--mesh-out", (dir_ / "meshes").string(), "-o",
           model.string()});  // 100,000 restarts: minutes, were the fit run
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "ssch-fit: " + model.string() + ": cannot write the file: No such file or directory\n");
  EXPECT_FALSE(fs::exists(dir_ / "meshes"));  // -o is checked before the folder is made
  // The --mesh-out folder is an output too: it was made where the model was to go.
  const test::ChildResult same =
      run({good, "--mesh-out", (dir_ / "m.json").string(), "-o", (dir_ / "m.json").string()});
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_EQ(same.err, "ssch-fit: " + (dir_ / "m.json").string() +
                          ": given as the output of both -o and --mesh-out\n");
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
}

// A file-size limit (ulimit -f) killed ssch-fit with SIGXFSZ in the middle of the write and left
// the temporary file; now the write fails, in one line, and leaves nothing.
TEST_F(FitCli, AFileSizeLimitIsAnErrorLineAndLeavesNoTemporaryFile) {
  const std::string good = (ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj").string();
  const fs::path model = dir_ / "m.json";
  rlimit saved{};
  getrlimit(RLIMIT_FSIZE, &saved);
  const rlimit small{1024, saved.rlim_max};  // the model is larger; the child inherits the limit
  setrlimit(RLIMIT_FSIZE, &small);
  const test::ChildResult r = run({good, "--restarts", "10", "--quiet", "-o", model.string()});
  setrlimit(RLIMIT_FSIZE, &saved);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "ssch-fit: " + model.string() + ": cannot write the file: File too large\n");
  EXPECT_TRUE(fs::is_empty(dir_.path()));
}

// A --mesh-out folder that cannot be made is found before the fit, in one line.
TEST_F(FitCli, AMeshOutFolderThatCannotBeMadeIsRefusedBeforeTheFit) {
  const std::string good = (ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj").string();
  std::ofstream(dir_ / "file") << "x";
  const std::string folder = (dir_ / "file" / "meshes").string();
  const test::ChildResult r = run({good, "-o", (dir_ / "m.json").string(), "--mesh-out", folder});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "ssch-fit: " + folder + ": cannot create the folder: Not a directory\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
}

// Bad mesh files (after a good one, so that nothing may be written for that either) are cases of
// the hostile-input corpus, tests/bad_inputs/cases.txt; here the usage errors.
TEST_F(FitCli, UsageErrorsExitWithCodeTwo) {
  const std::string good = (ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj").string();
  const std::string model = (dir_ / "x.json").string();
  for (const std::vector<std::string>& arguments : std::vector<std::vector<std::string>>{
           {good},  // no -o
           {good, "-o", model, "--points", "17"},
           {good, "-o", model, "--points", "0"},
           {good, "-o", model, "--optimizer", "magic"},
           {good, "-o", model, "--seed", "-1"},
           {good, "-o", model, "--seed", "18446744073709551616"}}) {
    const test::ChildResult r = run(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments.back() << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(model));
  }
}

}  // namespace
}  // namespace ssch
