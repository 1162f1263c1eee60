// Fitter benchmark (issue 4, Sec. 6; run by scripts/bench-fit): every link of the real robots in
// ../shared/robots, loaded as `ssch-fit ROBOT.urdf` loads them (fit_support/robot_bodies.hpp),
// fitted at each requested n with each requested optimizer on one thread, against baselines
// computed in the same run from the same hull corners:
//   hull             the convex hull itself, the lower bound of any convex body (ratio 1);
//   min-sphere       CGAL's minimum enclosing sphere;
//   obb              CGAL's optimal oriented bounding box;
//   pca-capsule      the capsule about the principal axis (oracle/capsule.hpp);
//   optimal-capsule  the optimal capsule, NLopt SLSQP from several starts (oracle/capsule.hpp).
// Every baseline is checked exactly to contain every hull corner (so, being convex, the body);
// the points it missed before its size was raised are reported (fit_baselines.hpp). The SSCHs are
// validated exactly by fitBody itself (validation.hpp); its count of vertices found outside
// before r was raised is reported too.
//
// Output: one CSV row per body and method (--csv, rewritten atomically after every body), progress
// lines on stdout. The Markdown table,
// the medians and the plot are made from the CSV by scripts/bench-fit.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/fit_baselines.hpp"
#include "fit_support/robot_bodies.hpp"
#include "oracle/capsule.hpp"
#include "ssch/atomic_file.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/heap_memory.hpp"

namespace {

using namespace ssch;
namespace fs = std::filesystem;

struct BenchBody {
  std::string robot;
  std::string link;
  std::string source;
  fit::BodyPoints points;
};

/// One CSV row: a method's result on one body.
struct Row {
  const BenchBody* body = nullptr;
  std::string method;
  int n = 0;         ///< points of the SSCH (1 sphere, 2 capsules), 0 for hull and box
  int restarts = 0;  ///< SSCH only
  double volume = 0.0;
  double seconds = 0.0;
  int iterations = 0;          ///< SSCH: local optimizer iterations of the winning start
  std::size_t violations = 0;  ///< points found outside before the size was raised
  double max_excess = 0.0;     ///< by how much it was raised
  std::string best_start;      ///< SSCH: the winning start
  double cpu_seconds = 0.0;    ///< SSCH: process CPU time of the fit (std::clock), 0 for baselines
};

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csvLine(const Row& r) {
  const BenchBody& b = *r.body;
  char numbers[512];
  std::snprintf(numbers, sizeof numbers, "%zu,%zu,%.17g,%s,%d,%d,%.17g,%.17g,%.6f,%d,%zu,%.3g",
                b.points.vertices.size(), b.points.hull.size(), b.points.hull_volume,
                r.method.c_str(), r.n, r.restarts, r.volume, r.volume / b.points.hull_volume,
                r.seconds, r.iterations, r.violations, r.max_excess);
  return csvField(b.robot) + "," + csvField(b.link) + "," + csvField(b.source) + "," + numbers +
         "," + csvField(r.best_start) + "," + std::to_string(r.cpu_seconds) + "\n";
}

constexpr const char* kHeader =
    "robot,link,source,vertices,hull_vertices,hull_volume,method,n,restarts,volume,ratio,"
    "seconds,iterations,violations,max_excess,best_start,cpu_seconds\n";

double secondsOf(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The baselines of one body (fit_baselines.hpp, oracle/capsule.hpp), on its hull corners.
std::vector<Row> baselines(const BenchBody& body, int capsule_starts) {
  const std::vector<Vec3>& hull = body.points.hull;
  std::vector<Row> rows;
  rows.push_back({&body, "hull", 0, 0, body.points.hull_volume, 0.0, 0, 0, 0.0, ""});
  bench::Contained<bench::Sphere> sphere;
  const double sphere_s = secondsOf([&] { sphere = bench::minimumSphere(hull); });
  rows.push_back({&body, "min-sphere", 1, 0, sphere.shape.volume(), sphere_s, 0,
                  sphere.containment.violations, sphere.containment.max_excess, ""});
  bench::Contained<bench::OrientedBox> box;
  const double box_s = secondsOf([&] { box = bench::optimalBox(hull); });
  rows.push_back({&body, "obb", 0, 0, box.shape.volume(), box_s, 0, box.containment.violations,
                  box.containment.max_excess, ""});
  bench::Contained<oracle::Capsule> pca;
  const double pca_s =
      secondsOf([&] { pca = bench::containingCapsule(oracle::pcaCapsule(hull), hull); });
  rows.push_back({&body, "pca-capsule", 2, 0, pca.shape.volume(), pca_s, 0,
                  pca.containment.violations, pca.containment.max_excess, ""});
  bench::Contained<oracle::Capsule> best;
  const double best_s = secondsOf(
      [&] { best = bench::containingCapsule(oracle::optimalCapsule(hull, capsule_starts), hull); });
  rows.push_back({&body, "optimal-capsule", 2, 0, best.shape.volume(), best_s, 0,
                  best.containment.violations, best.containment.max_excess, ""});
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  fit::retainFreedMemory();  // as ssch-fit does (heap_memory.hpp)
  CLI::App app{
      "fit_bench: the fitter on every link of the real robots against the convex hull, CGAL's "
      "minimum sphere and optimal box, the PCA capsule and the optimal capsule (issue 4, Sec. "
      "6). Writes one CSV row per body and method; scripts/bench-fit makes the tables."};
  std::vector<std::string> robots = fit::test::robotNames();
  std::vector<int> points{1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<std::string> optimizers{"slp"};
  std::vector<int> optimizer_points;
  int restarts = 1000;
  int optimizer_restarts = 0;
  int threads = 1;
  int capsule_starts = 8;
  int refine_rounds = fit::FitOptions{}.refine_rounds;
  std::uint64_t seed = 1;
  std::string csv_file;
  std::string only;
  app.add_option("--robots", robots, "robots in ../shared/robots (absent ones are skipped)");
  app.add_option("--points", points, "the n to fit with SLP")->check(CLI::Range(1, 16));
  app.add_option("--restarts", restarts, "random initial guesses per fit")
      ->check(CLI::PositiveNumber);
  app.add_option("--optimizers", optimizers,
                 "optimizers to compare with SLP: nlopt-slsqp, nlopt-mma, nlopt-cobyla (slp is "
                 "always run at --points)");
  app.add_option("--optimizer-points", optimizer_points,
                 "the n the other optimizers run at (default: --points)")
      ->check(CLI::Range(1, 16));
  app.add_option("--optimizer-restarts", optimizer_restarts,
                 "their restarts (default: --restarts)");
  app.add_option("--threads", threads, "fitting threads per body")->check(CLI::PositiveNumber);
  app.add_option("--capsule-starts", capsule_starts, "random starts of the optimal capsule");
  app.add_option("--seed", seed, "the fitter's seed");
  app.add_option("--refine-rounds", refine_rounds,
                 "the fitter's refinement rounds (FitOptions::refine_rounds; default: its default)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--only", only, "only bodies whose robot/link contains this");
  app.add_option("--csv", csv_file, "the per-body CSV to write")->required();
  CLI11_PARSE(app, argc, argv);
  if (optimizer_points.empty()) optimizer_points = points;
  if (optimizer_restarts <= 0) optimizer_restarts = restarts;

  std::vector<fit::Optimizer> compared;
  try {
    for (const std::string& name : optimizers) {
      if (const fit::Optimizer o = fit::parseOptimizer(name); o != fit::Optimizer::kSlp) {
        compared.push_back(o);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fit_bench: --optimizers: %s\n", e.what());
    return 2;
  }

  const fs::path dir = fit::test::robotsDir(SSCH_SOURCE_DIR);
  std::vector<std::unique_ptr<BenchBody>> bodies;
  try {
    for (const std::string& robot : robots) {
      if (!fs::exists(dir / robot / "robot.urdf")) {
        std::printf("skipped %s: %s is absent\n", robot.c_str(), (dir / robot).c_str());
        continue;
      }
      for (fit::test::RobotBody& b : fit::test::loadRobotBodies(dir / robot, robot)) {
        const std::string name = robot + "/" + b.link;
        if (!only.empty() && name.find(only) == std::string::npos) continue;
        fit::BodyPoints prepared = fit::prepareBody(b.vertices, name);
        if (prepared.dimension < 3) {
          std::printf("skipped %s: flat (dimension %d), no volume ratio\n", name.c_str(),
                      prepared.dimension);
          continue;
        }
        bodies.push_back(
            std::make_unique<BenchBody>(BenchBody{robot, b.link, b.source, std::move(prepared)}));
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fit_bench: %s\n", e.what());
    return 2;
  }
  std::printf("%zu bodies; SLP at n =", bodies.size());
  for (int n : points) std::printf(" %d", n);
  std::printf(", %d restarts, %d thread(s)\n", restarts, threads);

  std::string csv = kHeader;
  const auto fitOne = [&](const BenchBody& body, fit::Optimizer optimizer, int n, int r) {
    fit::FitOptions o;
    o.points = n;
    o.restarts = r;
    o.seed = seed;
    o.threads = threads;
    o.optimizer = optimizer;
    o.refine_rounds = refine_rounds;
    // With --threads 1 the fit runs on this thread alone: the process's CPU time is the body's.
    const std::clock_t cpu_start = std::clock();
    const fit::FittedBody f = fit::fitBody(body.points, body.robot + "/" + body.link, o);
    const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const Row row{&body,
                  fit::optimizerName(optimizer),
                  n,
                  r,
                  f.stats.volume,
                  f.stats.seconds,
                  f.stats.slp_iterations,
                  f.stats.violations,
                  f.stats.max_excess,
                  f.stats.best_start,
                  cpu};
    std::printf("  %-8s n=%d vol/hull %.4f %7.2f s, CPU %.2f s (%d it, %s)\n", row.method.c_str(),
                n, row.volume / body.points.hull_volume, row.seconds, row.cpu_seconds,
                row.iterations, row.best_start.c_str());
    std::fflush(stdout);
    csv += csvLine(row);
  };
  for (const auto& body : bodies) {
    std::printf("%s/%s: %zu vertices, %zu hull corners\n", body->robot.c_str(), body->link.c_str(),
                body->points.vertices.size(), body->points.hull.size());
    for (const Row& row : baselines(*body, capsule_starts)) {
      std::printf("  %-16s vol/hull %.4f %7.3f s%s\n", row.method.c_str(),
                  row.volume / body->points.hull_volume, row.seconds,
                  row.violations ? " (raised to contain the mesh)" : "");
      csv += csvLine(row);
    }
    for (int n : points) fitOne(*body, fit::Optimizer::kSlp, n, restarts);
    for (fit::Optimizer o : compared) {
      for (int n : optimizer_points) fitOne(*body, o, n, optimizer_restarts);
    }
    writeFileAtomically(csv_file, csv);  // after every body: a long run stopped early keeps them
  }
  std::printf("wrote %s\n", csv_file.c_str());
}
