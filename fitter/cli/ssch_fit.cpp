// ssch-fit: fits one sphere swept convex hull per mesh file (paper Sec. V-B) and writes a JSON v1
// collision model whose bodies provably contain every vertex of their meshes.
//
//   ssch-fit MESH... -o MODEL.json [--points N] [--restarts 1000] [--seed 1] [--slp-starts 4]
//            [--no-greedy] [--threads T] [--max-iterations 200] [--mesh-out DIR]
//            [--collada-up-axis] [--quiet]
//
// Every input is loaded and checked before anything is fitted; nothing is written unless every
// body was fitted and validated. Exit code 0 on success, 2 on bad input (one line on stderr
// naming the file and the problem), 1 on other failures.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/mesh_loader.hpp"
#include "ssch/mesh_export.hpp"
#include "ssch/model_json.hpp"
#include "ssch/support_mesh.hpp"

namespace {

using namespace ssch;
using Clock = std::chrono::steady_clock;

struct Settings {
  std::vector<std::string> inputs;
  std::string output;
  fit::FitOptions fit;
  std::string mesh_out;
  bool collada_up_axis = false;
  bool quiet = false;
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
    if (!enabled_ || !drawn_) return;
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

struct Input {
  std::string name;
  std::string source;
  fit::BodyPoints points;
};

void printSummary(const std::vector<fit::NamedBody>& bodies) {
  int width = 5;
  for (const fit::NamedBody& entry : bodies)
    width = std::max(width, static_cast<int>(entry.name.size()));
  std::printf("%-*s %9s %9s %3s %10s %12s %9s %8s\n", width, "body", "vertices", "hull", "n",
              "r[m]", "volume[dm3]", "vol/hull", "seconds");
  double volume = 0.0;
  double seconds = 0.0;
  for (const fit::NamedBody& entry : bodies) {
    const fit::FitStats& s = entry.body.stats;
    char ratio[32] = "-";
    if (s.volume_ratio) std::snprintf(ratio, sizeof ratio, "%.4f", *s.volume_ratio);
    std::printf("%-*s %9zu %9zu %3d %10.6f %12.6f %9s %8.2f\n", width, entry.name.c_str(),
                s.vertices, s.hull_vertices, s.points, s.radius, 1e3 * s.volume, ratio, s.seconds);
    volume += s.volume;
    seconds += s.seconds;
  }
  std::printf("%-*s %9s %9s %3s %10s %12.6f %9s %8.2f\n", width, "total", "", "", "", "",
              1e3 * volume, "", seconds);
}

int run(const Settings& settings) {
  // Load and check every input first: a bad one stops the run before anything is fitted.
  fit::LoadOptions load;
  load.collada_up_axis = settings.collada_up_axis;
  std::vector<Input> inputs;
  std::set<std::string> names;
  std::vector<std::string> warnings;  // printed once every input is known to be good
  for (const std::string& file : settings.inputs) {
    const fit::LoadedMesh mesh = fit::loadMesh(file, load);
    if (std::string warning = fit::ignoredPrimitivesWarning(mesh); !warning.empty()) {
      warnings.push_back(std::move(warning));
    }
    Input input;
    input.source = file;
    input.points = fit::prepareBody(mesh.vertices(), file);
    input.name = fit::uniqueName(std::filesystem::path(file).stem().string(), names);
    inputs.push_back(std::move(input));
  }
  for (const std::string& warning : warnings) std::cerr << "ssch-fit: warning: " << warning << "\n";

  ProgressBar bar(!settings.quiet && isatty(STDERR_FILENO));
  std::vector<fit::NamedBody> bodies;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string label = "body " + std::to_string(i + 1) + "/" +
                              std::to_string(inputs.size()) + " " + inputs[i].name;
    auto progress = [&](double fraction) {
      bar.update((static_cast<double>(i) + fraction) / static_cast<double>(inputs.size()), label);
    };
    bodies.push_back(
        {inputs[i].name, fit::fitBody(inputs[i].points, inputs[i].source, settings.fit, progress)});
  }
  bar.finish();

  if (!settings.mesh_out.empty()) {
    const std::filesystem::path dir(settings.mesh_out);
    std::filesystem::create_directories(dir);
    for (const fit::NamedBody& entry : bodies) {
      exportMeshes({{entry.name, supportMesh(entry.body.shape.view())}},
                   dir / (entry.name + ".obj"));
    }
  }
  const std::string model_name = std::filesystem::path(settings.output).stem().string();
  writeModel(fit::fixedBodiesModel(model_name.empty() ? "model" : model_name, bodies),
             settings.output);
  if (!settings.quiet) {
    printSummary(bodies);
    std::printf("wrote %s (%zu bodies, every vertex validated exactly)\n", settings.output.c_str(),
                bodies.size());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ssch-fit: fit sphere swept convex hulls to meshes (paper Sec. V-B)"};
  Settings s;
  app.add_option("inputs", s.inputs, "mesh files (any format assimp reads), one body each")
      ->required();
  app.add_option("-o,--output", s.output, "collision model to write (JSON v1)")->required();
  app.add_option("--points", s.fit.points, "generating points per body")
      ->capture_default_str()
      ->check(CLI::Range(1, ssch::fit::kMaxPoints));
  app.add_option("--restarts", s.fit.restarts, "random initial guesses per body")
      ->capture_default_str()
      ->check(CLI::Range(1, 100'000'000));
  app.add_option("--seed", s.fit.seed, "seed of the random initial guesses")->capture_default_str();
  app.add_option("--slp-starts", s.fit.slp_starts,
                 "run the SLP from this many of the best random initial guesses")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--threads", s.fit.threads, "worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
  std::string optimizer = "slp";
  app.add_option("--optimizer", optimizer, "optimizer (slp)")->check(CLI::IsMember({"slp"}));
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
  if (const int code = ssch::cli::parseCommandLine(app, argc, argv, "ssch-fit"); code >= 0) {
    return code;
  }
  s.fit.greedy_start = !no_greedy;
  try {
    return run(s);
  } catch (const ssch::InputError& e) {
    std::cerr << "ssch-fit: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ssch-fit: " << e.what() << "\n";
    return 1;
  }
}
