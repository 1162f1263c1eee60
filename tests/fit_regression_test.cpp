// Regression of the fitter's results (issue 4, "Regression"): every mesh in data/humanoid/meshes
// and every link of the real robots in ../shared/robots (skipped when absent) fits to within 1% of
// the volume stored in data/reference/<set>.json, with the options stored there (fewer restarts
// than the default, to keep the test fast). Every fit also passes the exact validation (fitBody
// refuses to return an unvalidated body; the test checks the vertices again).
//
// The references are made once, with the same code path:
//   SSCH_WRITE_REFERENCE=1 build/tests/fit_regression_test
// which rewrites data/reference/*.json (atomically) instead of comparing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fit_support/robot_bodies.hpp"
#include "ssch/atomic_file.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/mesh_loader.hpp"
#include "ssch/fit/validation.hpp"
#include "support/source_dir.hpp"

namespace ssch::fit {
namespace {

namespace fs = std::filesystem;

struct NamedVertices {
  std::string name;
  std::vector<Vec3> vertices;
};

FitOptions referenceOptions() {
  FitOptions options;
  options.points = 4;
  options.restarts = 100;
  options.slp_starts = 2;
  options.refine_rounds = 1;  // fewer than the default too: the sanitizer run's time
  options.seed = 1;
  options.threads = 2;  // results are bit-identical for any thread count
  return options;
}

nlohmann::json optionsJson(const FitOptions& o) {
  return {{"points", o.points},
          {"restarts", o.restarts},
          {"slp_starts", o.slp_starts},
          {"refine_rounds", o.refine_rounds},
          {"seed", o.seed},
          {"optimizer", optimizerName(o.optimizer)}};
}

void checkSet(const std::string& set, const std::vector<NamedVertices>& bodies) {
  ASSERT_FALSE(bodies.empty()) << set;
  const fs::path file = ssch::test::sourceDir() / "data" / "reference" / (set + ".json");
  const FitOptions options = referenceOptions();
  const bool write = std::getenv("SSCH_WRITE_REFERENCE") != nullptr;
  nlohmann::json reference;
  if (!write) {
    std::ifstream in(file);
    ASSERT_TRUE(in) << file << " is missing; make it with SSCH_WRITE_REFERENCE=1";
    reference = nlohmann::json::parse(in);
    ASSERT_EQ(reference["options"], optionsJson(options)) << file;
    ASSERT_EQ(reference["bodies"].size(), bodies.size()) << file;
  }
  nlohmann::json volumes = nlohmann::json::object();
  double worst = 0.0;
  for (const NamedVertices& body : bodies) {
    const FittedBody fit = fitBody(prepareBody(body.vertices, body.name), body.name, options);
    EXPECT_EQ(validateExact(fit.shape.points(), fit.shape.radius(), body.vertices).violations, 0u)
        << set << " " << body.name;
    volumes[body.name] = fit.stats.volume;
    if (write) continue;
    ASSERT_TRUE(reference["bodies"].contains(body.name)) << set << " " << body.name;
    const double expected = reference["bodies"][body.name].get<double>();
    EXPECT_NEAR(fit.stats.volume, expected, 0.01 * expected) << set << " " << body.name;
    worst = std::max(worst, std::abs(fit.stats.volume / expected - 1.0));
  }
  if (write) {
    fs::create_directories(file.parent_path());
    const nlohmann::json out = {{"options", optionsJson(options)}, {"bodies", volumes}};
    writeFileAtomically(file, out.dump(2) + "\n");
    std::printf("wrote %s (%zu bodies)\n", file.string().c_str(), bodies.size());
  } else {
    std::printf("%s: %zu bodies, largest relative volume change %.2e\n", set.c_str(), bodies.size(),
                worst);
  }
}

TEST(FitRegression, HumanoidMeshes) {
  std::vector<NamedVertices> bodies;
  std::vector<fs::path> files;
  for (const auto& entry :
       fs::directory_iterator(ssch::test::sourceDir() / "data" / "humanoid" / "meshes")) {
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) bodies.push_back({f.filename().string(), loadMesh(f).vertices()});
  checkSet("humanoid", bodies);
}

// One test per robot, so that ctest runs them side by side (under the sanitizers the four in one
// test took 786 s of CI's 900 s per-test limit).
class FitRegressionRobots : public testing::TestWithParam<std::string> {};

TEST_P(FitRegressionRobots, MatchReference) {
  const std::string& robot = GetParam();
  const fs::path dir = test::robotsDir(ssch::test::sourceDir());
  if (!fs::exists(dir / robot / "robot.urdf")) GTEST_SKIP() << dir / robot << " is absent";
  std::vector<NamedVertices> bodies;
  for (test::RobotBody& b : test::loadRobotBodies(dir / robot, robot)) {
    bodies.push_back({b.link, std::move(b.vertices)});
  }
  checkSet(robot, bodies);
}

// The paper's numeric derivatives on icub's l_hand at n = 4 (1000 restarts, the benchmark's
// setting) once made lp_solve's dual simplex cycle inside one solve() for over 20 minutes; the
// LP now gives up after a counted number of polls (slp_optimizer.cpp). The fit must finish (the
// ctest timeout is the bound) and land near the analytic fit.
TEST(FitRegression, NumericDerivativesTerminateOnIcubLeftHand) {
  const fs::path dir = test::robotsDir(ssch::test::sourceDir());
  if (!fs::exists(dir / "icub" / "robot.urdf"))
    GTEST_SKIP() << dir / "icub"
                 << " is absent";
  for (test::RobotBody& b : test::loadRobotBodies(dir / "icub", "icub")) {
    if (b.link != "l_hand") continue;
    const BodyPoints body = prepareBody(b.vertices, b.link);
    FitOptions options;
    options.points = 4;
    options.restarts = 1000;
    options.threads = 2;
    const FittedBody analytic = fitBody(body, b.link, options);
    options.slp.derivatives = Derivatives::kNumeric;
    const FittedBody numeric = fitBody(body, b.link, options);
    EXPECT_EQ(validateExact(numeric.shape.points(), numeric.shape.radius(), b.vertices).violations,
              0u);
    EXPECT_LT(numeric.stats.volume, 1.02 * analytic.stats.volume);
    return;
  }
  FAIL() << "icub has no link l_hand";
}

INSTANTIATE_TEST_SUITE_P(Robots, FitRegressionRobots, testing::ValuesIn(test::robotNames()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace ssch::fit
