// Fitter benchmark (scripts/bench-fit).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "fit_support/robot_bodies.hpp"
#include "oracle/capsule.hpp"
#include "ssch/fit/fitter.hpp"

namespace {

using namespace ssch;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fit_bench"};
  std::vector<std::string> robots = fit::test::robotNames();
  std::vector<int> points{4};
  int restarts = 1000;
  int slp_starts = 4;
  bool no_greedy = false;
  std::string optimizer = "slp";
  bool numeric = false;
  bool grid = false;
  app.add_option("--optimizer", optimizer);
  app.add_flag("--numeric", numeric);
  app.add_flag("--grid", grid);
  bool capsule = false;
  int max_iterations = 200;
  app.add_option("--max-iterations", max_iterations);
  app.add_flag("--capsule", capsule);
  app.add_option("--robots", robots);
  app.add_option("--points", points);
  app.add_option("--restarts", restarts);
  app.add_option("--slp-starts", slp_starts);
  app.add_flag("--no-greedy", no_greedy);
  CLI11_PARSE(app, argc, argv);
  const auto dir = fit::test::robotsDir(SSCH_SOURCE_DIR);
  std::vector<std::pair<std::string, fit::BodyPoints>> bodies;
  for (const std::string& robot : robots) {
    for (auto& b : fit::test::loadRobotBodies(dir / robot, robot)) {
      bodies.push_back({robot + "/" + b.link, fit::prepareBody(b.vertices, b.link)});
    }
  }
  for (int n : points) {
    std::vector<double> ratio, seconds;
    for (const auto& [name, body] : bodies) {
      fit::FitOptions o;
      o.points = n;
      o.restarts = restarts;
      o.threads = 1;
      o.slp_starts = slp_starts;
      o.greedy_start = !no_greedy;
      o.optimizer = fit::parseOptimizer(optimizer);
      o.slp.max_iterations = max_iterations;
      if (numeric) o.slp.derivatives = fit::Derivatives::kNumeric;
      if (grid) o.volume = fit::VolumeMode::kSupportGrid;
      const fit::FittedBody f = fit::fitBody(body, name, o);
      if (f.stats.volume_ratio) ratio.push_back(*f.stats.volume_ratio);
      seconds.push_back(f.stats.seconds);
      double cap = 0;
      if (capsule) cap = oracle::optimalCapsule(body.hull).volume() / body.hull_volume;
      std::printf("%-40s cap=%.4f n=%d hull=%5zu ratio=%.4f it=%3d start=%-12s %.2fs\n",
                  name.c_str(), cap, n, body.hull.size(), f.stats.volume_ratio.value_or(0),
                  f.stats.slp_iterations, f.stats.best_start.c_str(), f.stats.seconds);
      std::fflush(stdout);
    }
    std::printf("n=%d bodies=%zu median ratio %.4f median seconds %.3f\n", n, ratio.size(),
                median(ratio), median(seconds));
  }
}
