// A second opinion on the fitter's prisms (issue 4): a search that shares nothing with the
// fitter's own (no hull-vertex picks, no box or capsule starts, no SLP, no eq. 34 radius), to
// check whether any n-point SSCH containing a regular k-gon prism is smaller than what fitBody
// finds. 36 of the 84 benchmark links are such prisms (baxter's URDF cylinders are 50-gons,
// icub's octagonal links 8-gons), and the fitter ends on them at the bounding box or the optimal
// capsule; whether those are global optima was so far only checked by the fitter itself.
//
// Per (k, H, n): fitBody with default options on one thread gives the fitter's volume; then S
// seeded starts, each n points uniform in the prism's bounding box enlarged by 20 % and r
// uniform in [0, circumradius], run NLopt's LN_COBYLA directly over x = (p_1..p_n, r): minimise
// core's exact Steiner volume (volume.hpp) subject to pointDistance(q) = d(q, conv P) - r <= 0 for
// every prism vertex q (point_distance.hpp). Each COBYLA result is made feasible for sure: r is
// raised by the largest remaining violation over all vertices (plus 1e-12 of the prism's size)
// and the volume recomputed. Then `hops` times: one point, drawn at random, is moved to a random
// place in the box and COBYLA runs again; the result is kept if smaller (basin hopping). The
// smallest over the starts is the second opinion; how many starts end within 0.1 % of it says
// how often its basin is found.
// Why the hops: COBYLA alone fails the unit cube at n = 8 (0 of 60 starts within 0.1 % of the
// hull, best 1.0036; 10,000 evaluations instead of 4,000 the same): its starts end in basins (a
// point left inside the cube, two points sharing a corner, points stuck on an edge line where
// d(q, conv P) has a kink) that no local step leaves. Measured on the cube (one-off probes,
// docs/fit-benchmark.md): squared constraints reached it from 1 of 40 starts, a lower bound on r
// lowered in stages from 1 of 16, 4 hops from 2 of 32; the hops also try other basins.
//
// Every COBYLA run happens in a child process stopped after --run-timeout CPU seconds: NLopt's
// COBYLA hung on the 50-gon at H = 3, n = 8 (cobylaWithTimeout); a row counts such runs.
//
// `--links` runs the same comparison on links of the real robots instead (their hull vertices,
// with core's hull volume), e.g. the links next to the fitter's median at n = 4.
//
// Before the prisms, two sanity cases whose optimum is known, the unit cube at n = 8 and the
// regular tetrahedron at n = 4 (the hull itself, vol/hull 1 with r = 0): the search must reach
// them or its prism results mean nothing; the exit code is 1 if it does not (`--sanity-only` is
// the ctest).
//
// Output: Markdown table rows on stdout; with --print-best (and always for a case where the
// second opinion beats the fitter by more than 0.1 %) the best configuration, to 17 digits.
// Everything is seeded: the same command gives the same table on any machine with the same
// libraries (the per-start seed is seed x golden ratio + start, so S = 100 is a prefix of 200).
#include <CLI/CLI.hpp>
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "fit_support/robot_bodies.hpp"
#include "ssch/fit/child_process.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/hull_points.hpp"
#include "ssch/point_distance.hpp"
#include "ssch/volume.hpp"
#include "test_random.hpp"

namespace {

using namespace ssch;

constexpr double kPi = 3.14159265358979323846;

/// A body to contain, with its hull volume known in closed form.
struct Shape {
  std::string name;
  double height = 0.0;  ///< prisms: H; 0 for the sanity cases
  std::vector<Vec3> vertices;
  double hull_volume = 0.0;
};

/// Regular k-gon prism, circumradius 1, height H, axis z, centred at the origin; its volume is
/// (k / 2) sin(2 pi / k) H.
Shape prism(int k, double height) {
  Shape s{std::to_string(k) + "-gon prism", height, {}, 0.5 * k * std::sin(2.0 * kPi / k) * height};
  for (int i = 0; i < k; ++i) {
    const double a = 2.0 * kPi * i / k;
    for (double z : {-0.5 * height, 0.5 * height})
      s.vertices.emplace_back(std::cos(a), std::sin(a), z);
  }
  return s;
}

Shape unitCube() {
  Shape s{"unit cube", 0.0, {}, 1.0};
  for (int i = 0; i < 8; ++i)
    s.vertices.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  return s;
}

/// Alternate corners of the cube [-1, 1]^3: edge 2 sqrt 2, volume 8 / 3.
Shape regularTetrahedron() {
  return {
      "regular tetrahedron", 0.0, {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, 8.0 / 3.0};
}

struct SearchOptions {
  int starts = 0;
  std::uint64_t seed = 1;
  int max_evaluations = 0;    ///< per COBYLA run
  int hops = 0;               ///< per start: relocate a random point, search again, keep if smaller
  double run_timeout = 60.0;  ///< CPU seconds per COBYLA run before it counts as hung
};

struct Candidate {
  std::vector<Vec3> points;
  double radius = 0.0;
  double volume = 0.0;
  double raise = 0.0;  ///< by how much r was raised to contain every vertex
  int evaluations = 0;
};

struct SearchResult {
  Candidate best;
  int within = 0;  ///< starts that ended within 0.1 % of the best
  double seconds = 0.0;
  double evaluations_per_start = 0.0;
  int hung = 0;  ///< COBYLA runs stopped by the timeout (their start point is used instead)
};

/// Runs COBYLA from x in a child process (fit::runInChild) and takes its result back. NLopt's
/// COBYLA can loop forever inside its trust-region subproblem (trstlp), where maxeval and
/// maxtime are not checked (stevengj/nlopt#370, #118; measured here on the 50-gon at H = 3,
/// n = 8): a child that has used `timeout` seconds of CPU is stopped and x is left as it was.
/// Returns false then. The child computes exactly what the parent would, so results do not
/// depend on the timeout unless a run hangs.
bool cobylaWithTimeout(nlopt::opt& opt, std::vector<double>& x, int& evaluations, double timeout) {
  fit::ChildBudget budget;
  budget.cpu_seconds = timeout;
  const fit::ChildOutcome outcome = fit::runInChild(
      [&] {
        double value = HUGE_VAL;
        try {
          opt.optimize(x, value);
        } catch (const nlopt::roundoff_limited&) {
          // x holds the best point found; the parent makes it feasible
        }
        std::vector<double> message(x);
        message.push_back(static_cast<double>(evaluations));
        return std::string(reinterpret_cast<const char*>(message.data()),
                           message.size() * sizeof(double));
      },
      budget);
  if (outcome.end != fit::ChildOutcome::End::kAnswered ||
      outcome.answer.size() != (x.size() + 1) * sizeof(double))
    return false;
  std::vector<double> message(x.size() + 1);
  std::memcpy(message.data(), outcome.answer.data(), outcome.answer.size());
  std::copy(message.begin(), message.end() - 1, x.begin());
  evaluations = static_cast<int>(message.back());
  return true;
}

/// The problem as COBYLA sees it: x = (p_1, ..., p_n, r) in the shape's units.
struct Problem {
  const Shape& shape;
  std::size_t n = 0;
  std::vector<Vec3> points;  // P at the current x
  int evaluations = 0;

  void unpack(const double* x) {
    for (std::size_t i = 0; i < n; ++i) points[i] = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  }
};

double volumeOf(unsigned dimension, const double* x, double* /*grad: COBYLA has none*/,
                void* data) {
  Problem& p = *static_cast<Problem*>(data);
  ++p.evaluations;
  p.unpack(x);
  return volume({p.points, x[dimension - 1]});
}

/// c_q = d(q, conv P) - r <= 0 for every vertex q (the fitter's eq. 33, computed here by core).
void containment(unsigned m, double* result, unsigned dimension, const double* x, double* /*grad*/,
                 void* data) {
  Problem& p = *static_cast<Problem*>(data);
  p.unpack(x);
  const SschView view{p.points, x[dimension - 1]};
  for (unsigned j = 0; j < m; ++j) result[j] = pointDistance(view, p.shape.vertices[j]).distance;
}

/// The independent search on `shape` at n points.
SearchResult secondOpinion(const Shape& shape, int n, const SearchOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  Vec3 lo = shape.vertices[0], hi = shape.vertices[0];
  for (const Vec3& q : shape.vertices) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec3 centre = 0.5 * (lo + hi);
  const Vec3 half = 0.6 * (hi - lo);  // the bounding box enlarged by 20 %
  double circumradius = 0.0;
  for (const Vec3& q : shape.vertices) circumradius = std::max(circumradius, (q - centre).norm());
  const double size = (hi - lo).norm();

  const unsigned dimension = static_cast<unsigned>(3 * n + 1);
  Problem problem{shape, static_cast<std::size_t>(n), std::vector<Vec3>(n), 0};
  nlopt::opt opt(nlopt::LN_COBYLA, dimension);
  std::vector<double> lower(dimension, -HUGE_VAL), step(dimension);
  lower[dimension - 1] = 0.0;
  opt.set_lower_bounds(lower);
  opt.set_min_objective(volumeOf, &problem);
  opt.add_inequality_mconstraint(containment, &problem,
                                 std::vector<double>(shape.vertices.size(), 0.0));
  opt.set_xtol_rel(1e-10);
  opt.set_ftol_rel(1e-12);
  opt.set_maxeval(options.max_evaluations);
  // COBYLA's first simplex, per axis a tenth of the start box: NLopt rescales its variables by
  // these steps, so a tall prism's z is searched in proportion to its x and y.
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) step[3 * i + a] = 0.2 * half[a];
  }
  step[dimension - 1] = 0.1 * circumradius;
  opt.set_initial_step(step);

  SearchResult out;
  out.best.volume = HUGE_VAL;
  // One local search from x: COBYLA, then feasible for sure (r raised by the largest remaining
  // violation, the volume recomputed).
  auto local = [&](std::vector<double> x) {
    if (!cobylaWithTimeout(opt, x, problem.evaluations, options.run_timeout)) ++out.hung;
    Candidate c;
    problem.unpack(x.data());
    c.points = problem.points;
    const SschView view{c.points, x[dimension - 1]};
    double violation = 0.0;
    for (const Vec3& q : shape.vertices) {
      violation = std::max(violation, pointDistance(view, q).distance);
    }
    c.raise = violation + 1e-12 * size;
    c.radius = x[dimension - 1] + c.raise;
    c.volume = volume({c.points, c.radius});
    return c;
  };
  auto pack = [&](const Candidate& c) {
    std::vector<double> x(dimension);
    for (int i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) x[3 * i + a] = c.points[i][a];
    }
    x[dimension - 1] = c.radius;
    return x;
  };
  auto inBox = [&](test::Random& random) {
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = random.uniform(centre[a] - half[a], centre[a] + half[a]);
    return p;
  };

  std::vector<double> finals;
  long total_evaluations = 0;
  for (int start = 0; start < options.starts; ++start) {
    test::Random random(options.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(start));
    Candidate c;
    c.points.resize(n);
    for (Vec3& p : c.points) p = inBox(random);
    c.radius = random.uniform(0.0, circumradius);
    problem.evaluations = 0;
    c = local(pack(c));
    // Hops: one point, drawn at random, moves to a random place in the box; kept if smaller.
    for (int hop = 0; hop < options.hops; ++hop) {
      Candidate moved = c;
      moved.points[random.integer(0, n - 1)] = inBox(random);
      const Candidate next = local(pack(moved));
      if (next.volume < c.volume) c = next;
    }
    c.evaluations = problem.evaluations;
    total_evaluations += problem.evaluations;
    finals.push_back(c.volume);
    if (c.volume < out.best.volume) out.best = c;
  }
  for (double v : finals) out.within += v <= out.best.volume * 1.001 ? 1 : 0;
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  out.evaluations_per_start = static_cast<double>(total_evaluations) / options.starts;
  return out;
}

/// A prism's H for the table; empty for the other shapes.
std::string heightColumn(const Shape& shape) {
  if (shape.height <= 0.0) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%g", shape.height);
  return text;
}

/// The links whose "robot/link" name contains one of `names` (as fit_bench's --only), loaded as
/// `ssch-fit ROBOT.urdf` loads them; each as its hull vertices, with core's hull volume.
std::vector<Shape> robotLinks(const std::vector<std::string>& names) {
  namespace fs = std::filesystem;
  const fs::path dir = fit::test::robotsDir(SSCH_SOURCE_DIR);
  std::vector<Shape> shapes;
  for (const std::string& robot : fit::test::robotNames()) {
    if (!fs::exists(dir / robot / "robot.urdf")) continue;
    for (const fit::test::RobotBody& b : fit::test::loadRobotBodies(dir / robot, robot)) {
      const std::string name = robot + "/" + b.link;
      const bool wanted = std::any_of(names.begin(), names.end(), [&](const std::string& part) {
        return name.find(part) != std::string::npos;
      });
      if (!wanted) continue;
      const fit::BodyPoints body = fit::prepareBody(b.vertices, name);
      if (body.dimension < 3) throw std::invalid_argument(name + " is flat: no volume ratio");
      shapes.push_back({name, 0.0, body.hull, body.hull_volume});
    }
  }
  if (shapes.empty())
    throw std::invalid_argument("--links: no link of the robots in " + dir.string() + " matches");
  return shapes;
}

void printConfiguration(const Shape& shape, int n, const Candidate& c) {
  std::printf("\n%s%s%s, n = %d: r = %.17g, volume = %.17g (vol/hull %.9f), r raised by %.3g\n",
              shape.name.c_str(), shape.height > 0.0 ? ", H = " : "", heightColumn(shape).c_str(),
              n, c.radius, c.volume, c.volume / shape.hull_volume, c.raise);
  for (const Vec3& p : c.points) std::printf("  %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
}

/// The sanity cases: the hull itself is the optimum, vol/hull 1 at r = 0.
bool sanity(const SearchOptions& options, bool print_best) {
  std::printf(
      "| sanity case | n | best vol/hull | r | starts within 0.1 %% | evaluations per start | "
      "seconds | passed |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  bool all = true;
  for (const auto& [shape, n] : {std::pair{unitCube(), 8}, std::pair{regularTetrahedron(), 4}}) {
    const SearchResult r = secondOpinion(shape, n, options);
    const double ratio = r.best.volume / shape.hull_volume;
    const bool passed = ratio <= 1.001 && r.best.radius <= 1e-3;
    all = all && passed;
    std::printf("| %s | %d | %.6f | %.2e | %d / %d | %.0f | %.1f | %s |\n", shape.name.c_str(), n,
                ratio, r.best.radius, r.within, options.starts, r.evaluations_per_start, r.seconds,
                passed ? "yes" : "NO");
    if (print_best) printConfiguration(shape, n, r.best);
  }
  std::printf("\n");
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "fit_second_opinion: an independent multistart COBYLA search for n-point SSCHs containing "
      "regular k-gon prisms, against fitBody's result (issue 4)."};
  std::vector<int> gons{8, 50};
  std::vector<double> heights{0.5, 1, 2, 3, 5, 8};
  std::vector<int> points{4, 8};
  std::vector<std::string> links;
  SearchOptions options{50, 1, 4000, 4};
  bool sanity_only = false;
  bool print_best = false;
  app.add_option("--gons", gons, "k of the regular k-gon prisms")->check(CLI::Range(3, 1000));
  app.add_option("--heights", heights, "prism heights H (circumradius 1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--links", links,
                 "instead of the prisms, the robot links whose robot/link name contains one of "
                 "these (../shared/robots or $SSCH_ROBOTS_DIR)");
  app.add_option("--points", points, "the n to fit")->check(CLI::Range(1, fit::kMaxPoints));
  app.add_option("--starts", options.starts, "random starts of the second opinion per case")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", options.seed, "seed of the starts");
  app.add_option("--max-evaluations", options.max_evaluations, "COBYLA evaluations per run")
      ->check(CLI::PositiveNumber);
  app.add_option("--hops", options.hops,
                 "per start: moves of one random point to a random place, each searched again")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--run-timeout", options.run_timeout,
                 "CPU seconds before a COBYLA run counts as hung and is stopped (NLopt bug)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--sanity-only", sanity_only,
               "only the cube and tetrahedron cases; exit 1 if failed");
  app.add_flag("--print-best", print_best, "print every case's best configuration");
  CLI11_PARSE(app, argc, argv);

  std::printf(
      "second opinion: %d starts per case, seed %llu, COBYLA at most %d evaluations per run, "
      "%d hops per start\n\n",
      options.starts, static_cast<unsigned long long>(options.seed), options.max_evaluations,
      options.hops);
  const bool sane = sanity(options, print_best);
  if (sanity_only || !sane) {
    if (!sane) std::printf("sanity cases failed: no prism results from this search\n");
    return sane ? 0 : 1;
  }

  // The shapes: the prisms, or with --links the named robot links (their hull vertices, which
  // the fitter contains too: containing them contains the mesh, as the SSCH is convex).
  std::vector<Shape> shapes;
  if (links.empty()) {
    for (int k : gons) {
      for (double height : heights) shapes.push_back(prism(k, height));
    }
  } else {
    try {
      shapes = robotLinks(links);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fit_second_opinion: %s\n", e.what());
      return 2;
    }
  }

  std::printf(
      "| shape | H | n | fitter vol/hull | second opinion vol/hull | second / fitter | "
      "starts within 0.1 %% | fitter s | second s | |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::pair<Shape, int>> flagged_cases;
  std::vector<Candidate> flagged;
  for (const Shape& shape : shapes) {
    const fit::BodyPoints body = fit::prepareBody(shape.vertices, shape.name);
    // The expected hull volume (a prism's closed form; a link's hull, of its whole mesh) and core's
    // hull of these vertices (prepareBody) must agree, or the ratios compare nothing.
    if (std::abs(body.hull_volume - shape.hull_volume) > 1e-9 * shape.hull_volume) {
      std::fprintf(stderr, "%s, H = %g: hull volume %.17g, expected %.17g\n", shape.name.c_str(),
                   shape.height, body.hull_volume, shape.hull_volume);
      return 1;
    }
    for (int n : points) {
      fit::FitOptions fit_options;
      fit_options.points = n;
      fit_options.threads = 1;
      const auto fit_start = std::chrono::steady_clock::now();
      const fit::FittedBody fitted = fitBody(body, shape.name, fit_options);
      const double fit_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
      const double fitter_ratio = fitted.stats.volume / shape.hull_volume;
      const SearchResult r = secondOpinion(shape, n, options);
      const double ratio = r.best.volume / shape.hull_volume;
      const bool smaller = r.best.volume < fitted.stats.volume * (1.0 - 1e-3);
      const std::string hung =
          r.hung > 0 ? std::to_string(r.hung) + " COBYLA runs hung (killed)" : "";
      std::printf("| %s | %s | %d | %.4f | %.4f | %.4f | %d / %d | %.1f | %.1f | %s%s |\n",
                  shape.name.c_str(), heightColumn(shape).c_str(), n, fitter_ratio, ratio,
                  r.best.volume / fitted.stats.volume, r.within, options.starts, fit_seconds,
                  r.seconds, smaller ? "**SMALLER than the fitter** " : "", hung.c_str());
      std::fflush(stdout);
      if (smaller || print_best) {
        flagged_cases.emplace_back(shape, n);
        flagged.push_back(r.best);
      }
    }
  }
  for (std::size_t i = 0; i < flagged.size(); ++i) {
    printConfiguration(flagged_cases[i].first, flagged_cases[i].second, flagged[i]);
  }
  return 0;
}
