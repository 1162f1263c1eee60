// Determinism (issue 5, sec. 5): the real tools give bit-identical output files for the same
// input, across runs and across --threads values.
//   ssch-fit:   the model JSON of humanoid meshes with --threads 1, 2, 3 and 1 again: every byte
//               (points, radii, volumes, statistics) must match. The one wall-clock figure,
//               fit.seconds, is left out unless --timings asks for it (checked here too).
//   ssch-check: CYCLES.csv and the pair table of the hands-approach trajectory, two runs each in
//               realtime and plain mode (no column there is timed: FLOPs are counted). The checker
//               is single-threaded and has no --threads option.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include "support/child_process.hpp"
#include "support/scratch_dir.hpp"
#include "support/source_dir.hpp"

#if !defined(SSCH_FIT_EXE) || !defined(SSCH_CHECK_EXE)
#error "SSCH_FIT_EXE and SSCH_CHECK_EXE must name the tools"
#endif

namespace ssch {
namespace {

namespace fs = std::filesystem;

fs::path dataDir() {
  return ssch::test::sourceDir() / "data" / "humanoid";
}

class Determinism : public ::testing::Test {
 protected:
  /// Runs the tool; returns the bytes of `output` (a file in the test's folder).
  std::string run(std::vector<std::string> argv, const std::string& output) {
    const test::ChildResult r = test::runChild(argv, 600.0);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return test::readBytes((dir_ / output).string());
  }

  test::ScratchDir dir_{"determinism_test"};
};

TEST_F(Determinism, FitterModelIsBitIdenticalForAnyThreadCount) {
  const fs::path meshes = dataDir() / "meshes";
  const auto fit = [&](const char* threads, bool timings) {
    std::vector<std::string> argv = {SSCH_FIT_EXE,
                                     (meshes / "arm3.stl").string(),
                                     (meshes / "hand.obj").string(),
                                     "-o",
                                     (dir_ / "model.json").string(),
                                     "--restarts",
                                     "30",
                                     "--threads",
                                     threads,
                                     "--quiet"};
    if (timings) argv.push_back("--timings");
    return run(argv, "model.json");
  };
  std::vector<std::string> models;
  for (const char* threads : {"1", "2", "3", "1"}) models.push_back(fit(threads, false));
  EXPECT_GT(models[0].size(), 1000u);
  EXPECT_EQ(models[0].find("\"seconds\""), std::string::npos);
  for (std::size_t k = 1; k < models.size(); ++k) {
    EXPECT_EQ(models[k], models[0]) << "run " << k;
  }
  // --timings adds exactly one "seconds" per body and changes nothing else.
  static const std::regex seconds(",?\\s*\"seconds\": [-+.0-9eE]+");
  const std::string timed = fit("2", true);
  EXPECT_EQ(std::distance(std::sregex_iterator(timed.begin(), timed.end(), seconds),
                          std::sregex_iterator()),
            2);
  EXPECT_EQ(std::regex_replace(timed, seconds, ""), std::regex_replace(models[0], seconds, ""));
}

TEST_F(Determinism, CheckerCyclesAreBitIdenticalAcrossRuns) {
  for (const char* mode : {"realtime", "plain"}) {
    std::vector<std::string> cycles;
    std::vector<std::string> pairs;
    for (int run_index = 0; run_index < 2; ++run_index) {
      cycles.push_back(run(
          {SSCH_CHECK_EXE, (dataDir() / "model.json").string(), "--trajectory",
           (dataDir() / "hands-approach.csv").string(), "--mode", mode, "--out",
           (dir_ / "cycles.csv").string(), "--pairs-out", (dir_ / "pairs.csv").string(), "--quiet"},
          "cycles.csv"));
      pairs.push_back(test::readBytes((dir_ / "pairs.csv").string()));
    }
    EXPECT_EQ(cycles[0].rfind("t,brake,min_distance,body_a,body_b,flops\n", 0), 0u);
    EXPECT_GT(std::count(cycles[0].begin(), cycles[0].end(), '\n'), 500) << mode;
    EXPECT_EQ(cycles[1], cycles[0]) << mode;
    EXPECT_GT(pairs[0].size(), 1000u);
    EXPECT_EQ(pairs[1], pairs[0]) << mode;
  }
}

}  // namespace
}  // namespace ssch
