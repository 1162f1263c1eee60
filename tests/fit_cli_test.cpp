// End-to-end tests of the ssch-fit command line: fitting meshes of the sample humanoid into a
// model that ssch::readModel accepts, the mesh output, and bad inputs (exit code 2, one line on
// stderr, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ssch/fit/mesh_loader.hpp"
#include "ssch/fit/validation.hpp"
#include "ssch/model_json.hpp"
#include "ssch/volume.hpp"
#include "support/source_dir.hpp"

#ifndef SSCH_FIT_EXE
#error "SSCH_FIT_EXE must name the ssch-fit executable"
#endif

namespace ssch {
namespace {

namespace fs = std::filesystem;

/// The path in single quotes, for the shell (built by appending: GCC 12 reports a false
/// -Wrestrict on "'" + std::string).
std::string q(const fs::path& path) {
  std::string out;
  out += '\'';
  out += path.string();
  out += '\'';
  return out;
}

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

class FitCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ssch_fit_cli_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult run(const std::string& arguments) {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    std::string command = q(SSCH_FIT_EXE);
    command += ' ';
    command += arguments;
    command += " >";
    command += q(out);
    command += " 2>";
    command += q(err);
    const int status = std::system(command.c_str());
    RunResult result;
    result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = slurp(out);
    result.err = slurp(err);
    return result;
  }

  static std::string slurp(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  fs::path write(const std::string& name, const std::string& content) {
    const fs::path file = dir_ / name;
    std::ofstream(file, std::ios::binary) << content;
    return file;
  }

  fs::path dir_;
};

TEST_F(FitCli, FitsHumanoidMeshesIntoAValidModel) {
  const fs::path meshes = ssch::test::sourceDir() / "data/humanoid/meshes";
  const fs::path model_file = dir_ / "model.json";
  const fs::path mesh_dir = dir_ / "fitted";
  const RunResult r =
      run(q(meshes / "arm3.stl") + " " + q(meshes / "hand.obj") + " " + q(meshes / "hand.obj") +
          " -o " + q(model_file) + " --restarts 100 --threads 2 --mesh-out " + q(mesh_dir));
  ASSERT_EQ(r.code, 0) << r.err;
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

TEST_F(FitCli, BadInputsExitWithCodeTwoAndWriteNothing) {
  const fs::path good = ssch::test::sourceDir() / "data/humanoid/meshes/hand.obj";
  const std::string ascii_nan =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "vertex NaN 1 0\nendloop\nendfacet\nendsolid t\n";
  const std::string same =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 1 2 3\nvertex 1 2 3\n"
      "vertex 1 2 3\nendloop\nendfacet\nendsolid t\n";
  const std::vector<fs::path> bad = {
      dir_ / "missing.stl",
      write("empty.stl", ""),
      write("garbage.stl", "this is not a mesh at all, just some text\n\x01\x02\x03"),
      write("nan.stl", ascii_nan),
      write("same.stl", same),
  };
  for (const fs::path& input : bad) {
    const fs::path model_file = dir_ / "model.json";
    const fs::path mesh_dir = dir_ / "meshes";
    // The bad file after a good one: nothing may be written for the good one either.
    const RunResult r = run(q(good) + " " + q(input) + " -o " + q(model_file) +
                            " --restarts 10 --mesh-out " + q(mesh_dir));
    EXPECT_EQ(r.code, 2) << input << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("ssch-fit: " + input.string() + ": ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(model_file)) << input;
    EXPECT_FALSE(fs::exists(mesh_dir)) << input;
  }
  // Usage errors.
  EXPECT_EQ(run(q(good)).code, 2);  // no -o
  EXPECT_EQ(run(q(good) + " -o x.json --points 17").code, 2);
  EXPECT_EQ(run(q(good) + " -o x.json --points 0").code, 2);
  EXPECT_EQ(run(q(good) + " -o x.json --optimizer magic").code, 2);
  EXPECT_FALSE(fs::exists("x.json"));
}

}  // namespace
}  // namespace ssch
