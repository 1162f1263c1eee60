// ssch-fit: fits sphere swept convex hulls (paper Sec. V-B) to mesh files or to the links of a
// URDF robot and writes a JSON v1 collision model whose bodies provably contain every vertex of
// their meshes (and every point of their URDF primitives).
//
//   ssch-fit MESH... -o MODEL.json [--split file|node|mesh] [options]
//   ssch-fit ROBOT.urdf -o MODEL.json [--split link|file|node|mesh] [--use-visual]
//            [--package-path NAME=DIR]... [--config FILE.json] [--acceleration A]
//            [--deceleration B] [options]
//   options: [--points N|auto[:TOL]] [--restarts 1000] [--seed 1] [--slp-starts 4] [--no-greedy]
//            [--refine-rounds R] [--threads T] [--max-iterations 200] [--mesh-out DIR]
//            [--collada-up-axis] [--quiet]
//            [--optimizer slp|nlopt-slsqp|nlopt-mma|nlopt-cobyla] [--volume exact|support-grid]
//            [--gradient analytic|numeric]
//
// Every input is loaded and checked before anything is fitted; nothing is written unless every
// body was fitted and validated. Exit code 0 on success, 2 on bad input (one line on stderr
// naming the file and the problem), 1 on other failures.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "ssch/atomic_file.hpp"
#include "ssch/file_extension.hpp"
#include "ssch/fit/fit_bodies.hpp"
#include "ssch/fit/fit_config.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/heap_memory.hpp"
#include "ssch/fit/ignore_pairs.hpp"
#include "ssch/fit/mesh_loader.hpp"
#include "ssch/fit/mesh_split.hpp"
#include "ssch/fit/stall_guard.hpp"
#include "ssch/fit/urdf_loader.hpp"
#include "ssch/fit/urdf_model.hpp"
#include "ssch/mesh_export.hpp"
#include "ssch/model_json.hpp"
#include "ssch/support_mesh.hpp"
#include "ssch/utf8.hpp"

namespace {

using namespace ssch;
using Clock = std::chrono::steady_clock;

/// CPU seconds an NLopt run may spend between two evaluations before it counts as stuck. The
/// longest gap measured in healthy runs is far below it (README, "--optimizer").
constexpr double kQuietCpuSeconds = 10.0;

struct Settings {
  std::vector<std::string> inputs;
  std::string output;
  fit::FitOptions fit;
  std::string mesh_out;
  bool collada_up_axis = false;
  bool quiet = false;
  bool timings = false;
  std::string split;  // empty: per link for a URDF, per file for meshes
  bool use_visual = false;
  std::vector<std::string> package_paths;
  std::string config;
  std::optional<double> acceleration;
  std::optional<double> deceleration;
};

/// A one-line progress bar with ETA on stderr, redrawn at most ten times a second; only on a TTY.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(Clock::now()) {}
  ~ProgressBar() { finish(); }

  void update(double fraction, const std::string& label) {
    if (!enabled_) return;
    const std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(100) && fraction < 1.0) return;
    last_ = now;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth + 0.5);
    std::string bar(filled, '#');
    bar.resize(kWidth, '-');
    char eta[32] = "--";
    if (fraction > 0.01)
      std::snprintf(eta, sizeof eta, "%.0fs", elapsed * (1.0 - fraction) / fraction);
    std::fprintf(stderr, "\r\033[K[%s] %3.0f%%  ETA %s  %s", bar.c_str(), 100.0 * fraction, eta,
                 label.c_str());
    std::fflush(stderr);
  }

  void finish() {
    if (!enabled_) return;
    const std::lock_guard lock(mutex_);  // a stall report clears the bar from another thread
    if (!drawn_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    drawn_ = false;
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  Clock::time_point start_;
  Clock::time_point last_;
  std::mutex mutex_;
};

bool isUrdf(const std::string& file) {
  return lowerExtension(file) == ".urdf";
}

/// The table of the fitted bodies. `seconds` is the fits' elapsed time: bodies are fitted several
/// at a time, so their own times (a body's row) add up to more.
void printSummary(const std::vector<fit::NamedBody>& bodies, double seconds) {
  constexpr std::size_t kLongestName = 40;  // longer names are cut in the table (not the model)
  std::size_t width = 5;
  for (const fit::NamedBody& entry : bodies) {
    width = std::max(width, std::min(characterCount(entry.name), kLongestName));
  }
  std::printf("%s %9s %9s %3s %10s %12s %9s %8s\n", tableCell("body", width).c_str(), "vertices",
              "hull", "n", "r[m]", "volume[dm3]", "vol/hull", "seconds");
  double volume = 0.0;
  for (const fit::NamedBody& entry : bodies) {
    const fit::FitStats& s = entry.body.stats;
    char ratio[32] = "-";
    if (s.volume_ratio) std::snprintf(ratio, sizeof ratio, "%.4f", *s.volume_ratio);
    std::printf("%s %9zu %9zu %3d %10.6f %12.6f %9s %8.2f\n",
                tableCell(entry.name, width, kLongestName).c_str(), s.vertices, s.hull_vertices,
                s.points, s.radius, 1e3 * s.volume, ratio, s.seconds);
    volume += s.volume;
  }
  std::printf("%s %9s %9s %3s %10s %12.6f %9s %8.2f\n", tableCell("total", width).c_str(), "", "",
              "", "", 1e3 * volume, "", seconds);
}

/// What is to be fitted: the bodies, and for a robot its frames.
struct Plan {
  std::string name;
  std::optional<fit::RobotInput> robot;  ///< a URDF input
  std::vector<fit::BodyInput> bodies;
  std::vector<fit::BodyPoints> points;  ///< prepared bodies, one per entry of `bodies`
  std::vector<std::string> warnings;
  /// The files read beyond the command line's: for a robot, each mesh its URDF names (used or
  /// not: writing over any of them would damage the robot's package).
  std::vector<ssch::cli::NamedPath> inputs;
};

fit::SplitMode splitMode(const Settings& settings, bool urdf) {
  if (settings.split.empty()) return urdf ? fit::SplitMode::kLink : fit::SplitMode::kFile;
  const fit::SplitMode mode = *fit::parseSplitMode(settings.split);  // checked by CLI11
  if (!urdf && mode == fit::SplitMode::kLink) {
    throw InputError("--split link: needs a .urdf input (meshes split by file, node or mesh)");
  }
  return mode;
}

/// The mesh files are read as many at a time as there are fitting threads.
fit::LoadOptions loadOptions(const Settings& settings) {
  fit::LoadOptions load;
  load.collada_up_axis = settings.collada_up_axis;
  load.parallel_reads = fit::resolvedThreads(settings.fit.threads);
  return load;
}

Plan robotPlan(const Settings& settings, const fit::FitConfig& config) {
  fit::PackagePaths packages;
  for (const std::string& entry : settings.package_paths) {
    auto [name, dir] = fit::parsePackagePath(entry);
    packages[name] = dir;
  }
  const std::string& file = settings.inputs.front();
  const fit::UrdfRobot robot = fit::loadUrdf(file, packages);
  fit::RobotOptions options;
  options.split = splitMode(settings, true);
  options.use_visual = settings.use_visual;
  options.load = loadOptions(settings);
  options.acceleration = settings.acceleration;
  options.deceleration = settings.deceleration;
  Plan plan;
  for (const fit::UrdfLink& link : robot.links) {
    for (const auto* elements : {&link.collision, &link.visual}) {
      for (const fit::UrdfGeometry& element : *elements) {
        if (!element.file.empty()) plan.inputs.push_back({"mesh of " + file, element.file});
      }
    }
  }
  plan.robot = fit::robotInput(robot, options);
  plan.name = plan.robot->model.name;
  plan.bodies = std::move(plan.robot->bodies);
  plan.warnings = std::move(plan.robot->warnings);
  if (plan.bodies.empty()) throw InputError(file + ": no link has geometry to fit");
  std::vector<std::string> joints;
  for (const Frame& frame : plan.robot->model.frames) {
    if (frame.joint) joints.push_back(frame.joint->name);
  }
  std::vector<std::string> bodies;
  for (const fit::BodyInput& body : plan.bodies) bodies.push_back(body.name);
  fit::checkNames(config, bodies, joints);
  fit::applyJointSettings(plan.robot->model, config, file);
  return plan;
}

Plan meshPlan(const Settings& settings, const fit::FitConfig& config) {
  const std::vector<std::filesystem::path> files(settings.inputs.begin(), settings.inputs.end());
  std::vector<fit::MeshRead> reads = fit::loadMeshes(files, loadOptions(settings));
  const fit::SplitMode mode = splitMode(settings, false);
  Plan plan;
  const std::string stem = std::filesystem::path(settings.output).stem().string();
  plan.name = stem.empty() ? "model" : fit::utf8Name(stem, settings.output, plan.warnings);
  std::set<std::string> names;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string& file = settings.inputs[i];
    if (reads[i].error) std::rethrow_exception(reads[i].error);  // the first bad file in order
    const fit::LoadedMesh& mesh = reads[i].mesh;
    if (std::string warning = fit::ignoredPrimitivesWarning(mesh); !warning.empty()) {
      plan.warnings.push_back(std::move(warning));
    }
    const std::string base = std::filesystem::path(file).stem().string();
    for (fit::MeshPiece& piece : fit::splitMesh(mesh, mode, base)) {
      fit::BodyInput body;
      body.name = fit::uniqueName(fit::utf8Name(piece.name, file, plan.warnings), names);
      body.frame = "world";
      body.source = file;
      body.vertices = std::move(piece.vertices);
      body.rounding = piece.rounding;
      plan.bodies.push_back(std::move(body));
    }
  }
  std::vector<std::string> bodies;
  for (const fit::BodyInput& body : plan.bodies) bodies.push_back(body.name);
  fit::checkNames(config, bodies, {});
  return plan;
}

int run(const Settings& settings) {
  // Load and check every input first: a bad one stops the run before anything is fitted.
  for (const std::string& file : settings.inputs) {
    if (lowerExtension(file) == ".xacro") {  // ROS robots often come as xacro macros
      throw InputError(file + ": a xacro file must be expanded to URDF first (xacro " + file +
                       " > robot.urdf)");
    }
  }
  const bool urdf = std::any_of(settings.inputs.begin(), settings.inputs.end(), isUrdf);
  if (urdf && settings.inputs.size() > 1) {
    throw InputError("a .urdf input must be the only input");
  }
  if (!urdf && (settings.use_visual || !settings.package_paths.empty() || settings.acceleration ||
                settings.deceleration)) {
    throw InputError(
        "--use-visual, --package-path, --acceleration and --deceleration need a .urdf input");
  }
  std::vector<ssch::cli::NamedPath> inputs = {{"--config", settings.config}};
  for (const std::string& file : settings.inputs) inputs.push_back({"file", file});
  ssch::cli::checkOutputsApart(inputs, {{"-o", settings.output}});
  const fit::FitConfig config =
      settings.config.empty() ? fit::FitConfig{} : fit::readFitConfig(settings.config);
  Plan plan = urdf ? robotPlan(settings, config) : meshPlan(settings, config);
  // The mesh files are named after the bodies, so only now can they be checked against the
  // inputs (`ssch-fit meshes/*.obj --mesh-out meshes` would write over the meshes).
  std::vector<std::string> mesh_files;  // one per body, empty without --mesh-out
  // The --mesh-out folder itself is an output too: `-o m.json --mesh-out m.json` made a folder
  // where the model was to go.
  std::vector<ssch::cli::NamedPath> outputs = {{"-o", settings.output},
                                               {"--mesh-out", settings.mesh_out}};
  if (!settings.mesh_out.empty()) {
    MeshFileNames file_names;
    for (const fit::BodyInput& body : plan.bodies) {
      mesh_files.push_back(
          (std::filesystem::path(settings.mesh_out) / file_names(body.name, ".obj")).string());
      outputs.push_back({"--mesh-out", mesh_files.back()});
    }
  }
  inputs.insert(inputs.end(), plan.inputs.begin(), plan.inputs.end());
  ssch::cli::checkOutputsApart(inputs, outputs);
  for (const fit::BodyInput& body : plan.bodies) {
    const std::string context =
        urdf ? settings.inputs.front() + ": body '" + body.name + "' (" + body.source + ")"
             : body.source;
    plan.points.push_back(fit::prepareBody(body.vertices, context, body.rounding));
  }
  // Every output path is checked before the fit, which takes minutes: a folder that does not
  // exist is found now, -o before the --mesh-out folder is made (a bad -o left it behind).
  OutputFiles::probe(settings.output);
  if (!settings.mesh_out.empty()) ssch::cli::createFolder(settings.mesh_out);
  for (const std::string& file : mesh_files) OutputFiles::probe(file);
  for (const std::string& warning : plan.warnings) {
    std::cerr << cli::errorLine("ssch-fit", "warning: " + warning);
  }

  ProgressBar bar(!settings.quiet && isatty(STDERR_FILENO));
  std::vector<fit::NamedBody> bodies;
  const std::size_t count = plan.bodies.size();
  // An NLopt run that stops evaluating is stuck for good (stall_guard.hpp): say so and end, as
  // the run cannot be stopped. Nothing has been written yet.
  std::optional<fit::StallGuard> guard;
  if (settings.fit.optimizer != fit::Optimizer::kSlp) {
    guard.emplace(kQuietCpuSeconds, [&](const std::string& run, double quiet) {
      bar.finish();
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%.0f", quiet);
      std::cerr << cli::errorLine(
          "ssch-fit", run + " made no progress for " + seconds +
                          " s of CPU: NLopt is stuck (its COBYLA can loop forever, NLopt "
                          "issue #370); nothing was written; --optimizer slp does not use NLopt");
      std::_Exit(1);
    });
  }
  std::vector<fit::BodyToFit> to_fit(count);
  for (std::size_t i = 0; i < count; ++i) {
    const fit::BodyInput& input = plan.bodies[i];
    to_fit[i].points = &plan.points[i];
    to_fit[i].source = input.source;
    to_fit[i].options = settings.fit;
    to_fit[i].options.nlopt.stall_guard = guard ? &*guard : nullptr;
    to_fit[i].options.nlopt.watch_label = "body '" + input.name + "'";
    if (auto it = config.points.find(input.name); it != config.points.end()) {
      fit::applyPointsSpec(it->second, to_fit[i].options);  // checked when the config was read
    }
  }
  // Several bodies are fitted at once (fit_bodies.hpp); each has the share of the bar of its
  // expected time (fit_cost.hpp), so that the ETA holds when a few large bodies take most of it.
  std::vector<std::string> labels;  // [done]; made once, as a fit reports thousands of times
  for (std::size_t done = 0; done <= count; ++done) {
    labels.push_back(std::to_string(done) + "/" + std::to_string(count) + " bodies fitted");
  }
  const auto fit_start = std::chrono::steady_clock::now();
  std::vector<fit::FittedBody> results = fit::fitBodies(
      to_fit, settings.fit.threads,
      [&](double fraction, std::size_t done) { bar.update(fraction, labels[done]); });
  const double fit_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
  for (std::size_t i = 0; i < count; ++i) {
    bodies.push_back({plan.bodies[i].name, std::move(results[i])});
  }
  bar.finish();

  Model model;
  if (plan.robot) {
    std::vector<fit::FittedBody> fitted;
    for (const fit::NamedBody& entry : bodies) fitted.push_back(entry.body);
    model = fit::robotModel(plan.robot->model, plan.bodies, fitted);
  } else {
    model = fit::fixedBodiesModel(plan.name, bodies);
  }
  // Wall-clock time is the one figure that differs from run to run; without it a model is
  // byte-identical for the same input and any --threads (the summary table always shows it).
  if (!settings.timings) {
    for (Body& body : model.bodies) body.fit.erase("seconds");
  }
  // The meshes and the model land together, or none of them does (atomic_file.hpp).
  OutputFiles written;
  for (std::size_t i = 0; i < mesh_files.size(); ++i) {
    written.stage(mesh_files[i],
                  meshFileContent({{bodies[i].name, supportMesh(bodies[i].body.shape.view())}},
                                  mesh_files[i]));
  }
  written.stage(settings.output, modelToJson(model));
  written.commit();
  if (!settings.quiet) {
    printSummary(bodies, fit_seconds);
    std::printf("wrote %s (%zu bodies", settings.output.c_str(), bodies.size());
    if (plan.robot) {
      std::size_t adjacent = 0;
      for (const IgnorePair& pair : model.ignore_pairs)
        adjacent += pair.reason == fit::kAdjacentReason;
      std::printf(" on %zu frames, %zu ignore pairs: %zu adjacent, %zu overlapping at zero",
                  model.frames.size(), model.ignore_pairs.size(), adjacent,
                  model.ignore_pairs.size() - adjacent);
    }
    std::printf("; every vertex validated exactly)\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  fit::retainFreedMemory();  // before any fit: lp_solve's churn (heap_memory.hpp)
  CLI::App app{"ssch-fit: fit sphere swept convex hulls to meshes (paper Sec. V-B)"};
  Settings s;
  app.add_option("inputs", s.inputs, "mesh files (any format assimp reads), or one robot .urdf")
      ->required();
  app.add_option("-o,--output", s.output, "collision model to write (JSON v1)")->required();
  std::string points = "4";
  app.add_option("--points", points,
                 "generating points per body: N (1..16), or auto[:TOL] for the smallest n in "
                 "1..8 within TOL (default 0.05) of n + 1's volume")
      ->capture_default_str();
  app.add_option("--restarts", s.fit.restarts, "random initial guesses per body")
      ->capture_default_str()
      ->check(CLI::Range(1, 100'000'000));
  app.add_option("--seed", s.fit.seed, "seed of the random initial guesses")
      ->capture_default_str()
      ->check(ssch::cli::unsignedInteger());
  app.add_option("--slp-starts", s.fit.slp_starts,
                 "run the SLP from this many of the best random initial guesses")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--refine-rounds", s.fit.refine_rounds,
                 "rounds of iterated local search from the best fit (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app.add_option("--threads", s.fit.threads, "worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
  std::string optimizer = "slp";
  app.add_option("--optimizer", optimizer, "local optimizer (NLopt ones for comparison)")
      ->capture_default_str()
      ->check(CLI::IsMember({"slp", "nlopt-slsqp", "nlopt-mma", "nlopt-cobyla"}));
  std::string volume = "exact";
  app.add_option("--volume", volume,
                 "volume minimised: exact (Steiner) or support-grid (the paper's eq. 32 estimate)")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "support-grid"}));
  std::string gradient = "analytic";
  app.add_option("--gradient", gradient,
                 "SLP derivatives: analytic, or numeric (the paper's, step = step box)")
      ->capture_default_str()
      ->check(CLI::IsMember({"analytic", "numeric"}));
  app.add_option("--max-iterations", s.fit.slp.max_iterations, "SLP iteration cap")
      ->capture_default_str()
      ->check(CLI::Range(0, 1'000'000));
  app.add_option("--mesh-out", s.mesh_out, "write each fitted SSCH as DIR/BODY.obj");
  app.add_flag(
      "--collada-up-axis", s.collada_up_axis,
      "apply assimp's rotation for a Collada <up_axis> (default: ignore it, as RViz does)");
  bool no_greedy = false;
  app.add_flag("--no-greedy", no_greedy,
               "no SLP from the greedy start (with --slp-starts 1: the paper's method)");
  app.add_flag("--quiet", s.quiet, "no progress bar and no summary");
  app.add_flag("--timings", s.timings,
               "record each body's fit time (fit.seconds) in the model; without it the model is "
               "byte-identical from run to run");
  app.add_option("--split", s.split,
                 "bodies: per URDF link (default for a URDF), per file or URDF element (default "
                 "for meshes), per node, per mesh")
      ->check(CLI::IsMember({"link", "file", "node", "mesh"}));
  app.add_flag("--use-visual", s.use_visual,
               "URDF links without collision geometry use their visual geometry");
  app.add_option("--package-path", s.package_paths,
                 "NAME=DIR: where package://NAME/ is (repeatable; overrides ROS_PACKAGE_PATH)");
  app.add_option("--config", s.config,
                 "JSON file, or YAML (.yaml, .yml): per-body points, per-joint sweep, "
                 "acceleration, deceleration, uncertainty, velocity");
  app.add_option("--acceleration", s.acceleration,
                 "a_max written into every joint (default: none, ssch-check's apply)")
      ->check(ssch::cli::finiteAtLeastZero(true));
  app.add_option("--deceleration", s.deceleration,
                 "a_B written into every joint (default: none, ssch-check's apply)")
      ->check(ssch::cli::finiteAtLeastZero(true));
  if (const int code = ssch::cli::parseCommandLine(app, argc, argv, "ssch-fit"); code >= 0) {
    return code;
  }
  s.fit.greedy_start = !no_greedy;
  s.fit.optimizer = ssch::fit::parseOptimizer(optimizer);
  try {
    ssch::fit::applyPointsSpec(points, s.fit);
  } catch (const std::invalid_argument& e) {
    std::cerr << ssch::cli::errorLine("ssch-fit", e.what());
    return 2;
  }
  if (volume == "support-grid") s.fit.volume = ssch::fit::VolumeMode::kSupportGrid;
  if (gradient == "numeric") s.fit.slp.derivatives = ssch::fit::Derivatives::kNumeric;
  return ssch::cli::exitCodeOf("ssch-fit", [&] { return run(s); });
}
