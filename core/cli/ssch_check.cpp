// ssch-check: the swept-volume self-collision checker on one state or a trajectory.
//
//   ssch-check MODEL.json (--q Q1,Q2,... [--qd V1,V2,...] | --trajectory TRAJ.csv)
//              [--mode plain|realtime] [--budget-flops 55000] [--latency 0.01]
//              [--safety-distance 0] [--acceleration A] [--deceleration B]
//              [--out CYCLES.csv] [--pairs-out PAIRS.csv] [--plot FIG.png] [--plot-pair A,B]
//              [--export-swept DIR] [--quiet]
//
// Exit code 0 when the run completed (brake decisions are data), 2 for bad input.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <system_error>
#include <vector>

#include "cli_support.hpp"
#include "ssch/atomic_file.hpp"
#include "ssch/checker.hpp"
#include "ssch/mesh_export.hpp"
#include "ssch/model_json.hpp"
#include "ssch/private_folder.hpp"
#include "ssch/trajectory.hpp"
#include "ssch/utf8.hpp"

#ifndef SSCH_SCRIPTS_DIR
#define SSCH_SCRIPTS_DIR "scripts"
#endif

namespace {

using namespace ssch;

struct Options {
  std::string model;
  std::string q;
  std::string qd;
  std::string trajectory;
  std::string mode = "realtime";
  std::uint64_t budget_flops = 55000;
  double latency = 0.01;
  double safety_distance = 0.0;
  std::optional<double> acceleration;
  std::optional<double> deceleration;
  std::string out;
  std::string plot;
  std::string plot_pair;
  std::string pairs_out;
  std::string export_swept;
  bool quiet = false;
};

struct CycleRecord {
  double t = 0.0;
  CycleResult result;
  double microseconds = 0.0;
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

std::string pairName(const Checker& checker, int pair, bool first) {
  if (pair < 0) return "";
  const BodyPair& p = checker.pairs()[pair];
  return checker.model().bodies[first ? p.body_a : p.body_b].name;
}

// The shortest text that reads back as the same double.
std::string shortest(double x) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
  return std::string(buffer, end);
}

/// A CSV field (RFC 4180): the names come from the model, which may put commas, quotes or line
/// breaks into them.
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::string cyclesCsv(const Checker& checker, const std::vector<CycleRecord>& records) {
  std::ostringstream csv;
  csv << "t,brake,min_distance,body_a,body_b,flops\n";
  for (const CycleRecord& r : records) {
    csv << shortest(r.t) << ',' << (r.result.brake ? 1 : 0) << ','
        << shortest(r.result.min_distance) << ','
        << csvField(pairName(checker, r.result.min_pair, true)) << ','
        << csvField(pairName(checker, r.result.min_pair, false)) << ',' << r.result.distance_flops
        << '\n';
  }
  return csv.str();
}

// The whole pair table of the checker's last cycle, closest pairs first.
std::string pairsCsv(const Checker& checker) {
  std::vector<int> order(checker.pairs().size());
  for (std::size_t p = 0; p < order.size(); ++p) order[p] = static_cast<int>(p);
  std::stable_sort(order.begin(), order.end(),
                   [&](int l, int r) { return checker.bound(l) < checker.bound(r); });
  std::ostringstream csv;
  csv << "body_a,body_b,lca_frame,swept_points_a,swept_points_b,distance_bound\n";
  for (const int p : order) {
    const BodyPair& pair = checker.pairs()[p];
    csv << csvField(checker.model().bodies[pair.body_a].name) << ','
        << csvField(checker.model().bodies[pair.body_b].name) << ','
        << csvField(checker.kinematics().frame(pair.lca).name) << ','
        << checker.sweptVolumes()[pair.volume_a].count << ','
        << checker.sweptVolumes()[pair.volume_b].count << ',' << shortest(checker.bound(p)) << '\n';
  }
  return csv.str();
}

// The files of --export-swept, one per checked pair, named after its bodies.
std::vector<std::string> sweptFiles(const Checker& checker, const std::string& dir) {
  MeshFileNames file_names;
  std::vector<std::string> files;
  for (const BodyPair& pair : checker.pairs()) {
    const std::string a = checker.model().bodies[pair.body_a].name;
    const std::string b = checker.model().bodies[pair.body_b].name;
    files.push_back((std::filesystem::path(dir) / file_names(a + "--" + b, ".obj")).string());
  }
  return files;
}

// Each pair's two swept volumes, to `files` (sweptFiles).
void stageSwept(const Checker& checker, const std::vector<std::string>& files,
                OutputFiles& outputs) {
  for (std::size_t p = 0; p < files.size(); ++p) {
    const BodyPair& pair = checker.pairs()[p];
    outputs.stage(files[p], meshFileContent({{checker.model().bodies[pair.body_a].name,
                                              supportMesh(checker.sweptVolume(pair.volume_a))},
                                             {checker.model().bodies[pair.body_b].name,
                                              supportMesh(checker.sweptVolume(pair.volume_b))}},
                                            files[p]));
  }
}

// The three series of the paper's Fig. 9: bodies at the current state, the swept volumes (plain
// algorithm) and the real-time bound, each as the minimum over all pairs.
// With `pair_name` ("A,B") the series are that pair's instead of the minimum over all pairs.
int findPair(const Checker& checker, const std::string& pair_name) {
  const auto comma = pair_name.find(',');
  const std::string a = pair_name.substr(0, comma);
  const std::string b = comma == std::string::npos ? "" : pair_name.substr(comma + 1);
  const auto& pairs = checker.pairs();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const std::string& x = checker.model().bodies[pairs[p].body_a].name;
    const std::string& y = checker.model().bodies[pairs[p].body_b].name;
    if ((x == a && y == b) || (x == b && y == a)) return static_cast<int>(p);
  }
  throw InputError("--plot-pair: '" + pair_name + "' is not a checked pair of bodies (A,B)");
}

std::string readFileBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The last non-empty line of `text` (a Python traceback ends with the exception).
std::string lastLine(const std::string& text) {
  const std::size_t end = text.find_last_not_of("\n");
  if (end == std::string::npos) return "no message";
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - begin);
}

/// Runs argv[0] with `argv`, no shell, stdout and stderr into `log`; true if it exits with 0.
bool runLogged(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  pid_t child = 0;
  const int error = posix_spawn(&child, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return false;
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return false;
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

/// The PNG of the paper's Fig. 9; with `pair` >= 0 (named `pair_name`) that pair's series.
std::string plotPng(const Model& model, const CheckerSettings& settings,
                    const Trajectory& trajectory, int pair, const std::string& pair_name) {
  Checker plain(model, settings);
  Checker realtime(model, settings);
  std::ostringstream csv;
  csv.precision(17);
  csv << "t,state,plain,realtime,brake\n";
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    const auto& q = trajectory.position[k];
    const auto& qd = trajectory.velocity[k];
    const CycleResult p = plain.cycle(q, qd, CheckMode::kPlain);
    const CycleResult r = realtime.cycle(q, qd, CheckMode::kRealtime);
    const std::vector<double> state = stateDistances(plain, q);
    if (pair >= 0) {
      csv << trajectory.time[k] << ',' << state[pair] << ',' << plain.bound(pair) << ','
          << realtime.bound(pair) << ',' << (r.brake ? 1 : 0) << '\n';
      continue;
    }
    const double state_min = state.empty() ? 0.0 : *std::min_element(state.begin(), state.end());
    csv << trajectory.time[k] << ',' << state_min << ',' << p.min_distance << ',' << r.min_distance
        << ',' << (r.brake ? 1 : 0) << '\n';
  }
  const PrivateFolder work("ssch-check");
  const std::filesystem::path data = work.path() / "distances.csv";
  const std::filesystem::path png = work.path() / "plot.png";
  const std::filesystem::path log = work.path() / "python.log";
  writeFileAtomically(data, csv.str());
  const char* env = std::getenv("SSCH_SCRIPTS_DIR");
  const std::string script = std::string(env ? env : SSCH_SCRIPTS_DIR) + "/plot_distances.py";
  const std::string title = model.name + (pair_name.empty() ? "" : " " + pair_name);
  // The title is the model's name: untrusted, so it goes to python as an argument of its own,
  // never through a shell.
  if (!runLogged({"/usr/bin/python3", script, data.string(), png.string(), title}, log)) {
    throw std::runtime_error("--plot: " + script + " failed: " + lastLine(readFileBytes(log)));
  }
  // The picture is made in the private folder and written by the checked writer, so a bad --plot
  // path is one line naming it (atomic_file.hpp).
  return readFileBytes(png);
}

void progress(std::size_t done, std::size_t total, double seconds) {
  const int width = 40;
  const int filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
  const double eta = done > 0 ? seconds * (total - done) / done : 0.0;
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu cycles, ETA %.0f s ", filled,
               "########################################", width - filled, "", done, total, eta);
  if (done == total) std::fprintf(stderr, "\n");
}

/// The checker of `model`, read from `model_file`. What the checker refuses (a joint with no
/// a_max or a_B, and no --acceleration or --deceleration) is the model's fault, so the error names
/// the model's file.
std::unique_ptr<Checker> makeChecker(const Model& model, const CheckerSettings& settings,
                                     const std::string& model_file) {
  try {
    return std::make_unique<Checker>(model, settings);
  } catch (const InputError& e) {
    throw InputError(model_file + ": " + e.what());
  }
}

int run(const Options& options) {
  const std::vector<cli::NamedPath> inputs = {{"model", options.model},
                                              {"--trajectory", options.trajectory}};
  std::vector<cli::NamedPath> outputs = {
      {"--out", options.out}, {"--pairs-out", options.pairs_out}, {"--plot", options.plot}};
  cli::checkOutputsApart(inputs, outputs);
  const Model model = readModel(options.model);
  CheckerSettings settings;
  settings.intervals.latency = options.latency;
  settings.intervals.default_acceleration = options.acceleration;
  settings.intervals.default_deceleration = options.deceleration;
  settings.safety_distance = options.safety_distance;
  settings.budget_flops = options.budget_flops;
  const std::unique_ptr<Checker> checker_owner = makeChecker(model, settings, options.model);
  Checker& checker = *checker_owner;
  const int plot_pair = options.plot_pair.empty() ? -1 : findPair(checker, options.plot_pair);
  if (!options.plot.empty() && checker.pairs().empty()) {  // the plot was a flat line at 0 cm
    throw InputError("--plot: the model has no pair of bodies to check, so no distance to plot");
  }
  const Kinematics& kinematics = checker.kinematics();
  const auto joints = static_cast<std::size_t>(kinematics.jointCount());

  Trajectory trajectory;
  if (!options.trajectory.empty()) {
    trajectory = readTrajectory(options.trajectory, kinematics);
  } else if (options.q.empty() && joints > 0) {
    // (A model without joints, such as fitted meshes, has one state: q is empty.)
    throw InputError("give the state with --q (and --qd) or a --trajectory CSV (the model has " +
                     std::to_string(joints) + " independent joints)");
  } else {
    trajectory.time = {0.0};
    trajectory.position = {cli::parseNumberList(options.q, joints, "--q")};
    trajectory.velocity = {options.qd.empty() ? std::vector<double>(joints, 0.0)
                                              : cli::parseNumberList(options.qd, joints, "--qd")};
  }
  // The swept files are named after the pairs, so only now can they be checked;
  // the folder is made once every input has been read, before the run.
  std::vector<std::string> swept_files;
  if (!options.export_swept.empty()) {
    swept_files = sweptFiles(checker, options.export_swept);
    for (const std::string& file : swept_files) outputs.push_back({"--export-swept", file});
    cli::checkOutputsApart(inputs, outputs);
    cli::createFolder(options.export_swept);
  }
  // Each output is checked before the run: a folder that does not exist is found now, not after
  // the last cycle.
  for (const cli::NamedPath& output : outputs) {
    if (!output.path.empty()) OutputFiles::probe(output.path);
  }
  const CheckMode mode = options.mode == "plain" ? CheckMode::kPlain : CheckMode::kRealtime;
  const bool show_progress =
      !options.quiet && ::isatty(STDERR_FILENO) && trajectory.time.size() > 200;

  std::vector<CycleRecord> records;
  records.reserve(trajectory.time.size());
  const auto start = std::chrono::steady_clock::now();
  std::size_t closest = 0;
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    const auto before = std::chrono::steady_clock::now();
    const CycleResult result = checker.cycle(trajectory.position[k], trajectory.velocity[k], mode);
    const auto after = std::chrono::steady_clock::now();
    records.push_back({trajectory.time[k], result,
                       std::chrono::duration<double, std::micro>(after - before).count()});
    if (result.min_distance < records[closest].result.min_distance) closest = k;
    if (show_progress && (k % 100 == 0 || k + 1 == trajectory.time.size())) {
      progress(k + 1, trajectory.time.size(), std::chrono::duration<double>(after - start).count());
    }
  }
  // Every output is staged, then all are renamed together: one that fails leaves none behind.
  OutputFiles written;
  if (!options.out.empty()) written.stage(options.out, cyclesCsv(checker, records));
  if (!options.pairs_out.empty()) written.stage(options.pairs_out, pairsCsv(checker));
  if (!options.export_swept.empty()) {
    // The swept volumes of the cycle with the smallest distance: rerun up to it.
    Checker replay(model, settings);
    for (std::size_t k = 0; k <= closest; ++k) {
      replay.cycle(trajectory.position[k], trajectory.velocity[k], mode);
    }
    stageSwept(replay, swept_files, written);
  }
  if (!options.plot.empty()) {
    written.stage(options.plot, plotPng(model, settings, trajectory, plot_pair, options.plot_pair));
  }
  written.commit();

  if (!options.quiet) {
    const CheckerCounts c = checker.counts();
    std::vector<double> micros;
    std::vector<double> flops;
    std::vector<double>
        sweep_flops;  // varies: sweeps of joints whose interval is unchanged are kept
    int brakes = 0;
    for (const CycleRecord& r : records) {
      micros.push_back(r.microseconds);
      flops.push_back(static_cast<double>(r.result.distance_flops));
      sweep_flops.push_back(static_cast<double>(r.result.sweep_flops));
      brakes += r.result.brake ? 1 : 0;
    }
    const CycleRecord& min = records[closest];
    std::printf("model %s: %d bodies, %d points, %d swept volumes, %d swept points, %d pairs\n",
                tableCell(model.name, 0).c_str(), c.bodies, c.points, c.swept_volumes,
                c.swept_points, c.pairs);
    std::printf("mode %s, budget %llu FLOPs, latency %g s, safety distance %g m\n",
                options.mode.c_str(), static_cast<unsigned long long>(options.budget_flops),
                options.latency, options.safety_distance);
    std::printf("%-28s %s\n", "cycles", std::to_string(records.size()).c_str());
    std::printf("%-28s %d\n", "brake cycles", brakes);
    if (min.result.min_pair < 0) {
      std::printf("%-28s none (no pair of bodies to check)\n", "min distance bound");
    } else {
      std::printf("%-28s %.6f m (%s - %s, t = %g s)\n", "min distance bound",
                  min.result.min_distance,
                  tableCell(pairName(checker, min.result.min_pair, true), 0).c_str(),
                  tableCell(pairName(checker, min.result.min_pair, false), 0).c_str(), min.t);
    }
    std::printf("%-28s %.1f / %.1f\n", "time per cycle [us] med/max", median(micros),
                *std::max_element(micros.begin(), micros.end()));
    std::printf("%-28s %.0f / %.0f\n", "distance FLOPs med/max", median(flops),
                *std::max_element(flops.begin(), flops.end()));
    std::printf("%-28s %.0f / %.0f\n", "sweep + eq. 30 FLOPs med/max", median(sweep_flops),
                *std::max_element(sweep_flops.begin(), sweep_flops.end()));
    if (records.size() == 1) {
      std::printf("decision: %s\n",
                  records[0].result.brake ? "BRAKE" : "safe to wait one more cycle");
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ssch-check: swept-volume self-collision check of a robot's braking motion"};
  Options o;
  app.add_option("model", o.model, "collision model (JSON v1)")->required();
  auto* q = app.add_option("--q", o.q, "joint positions, comma separated (independent joints)");
  app.add_option("--qd", o.qd, "joint velocities, comma separated (default 0)")->needs(q);
  auto* trajectory =
      app.add_option("--trajectory", o.trajectory, "trajectory CSV: t,<joints...>[,<joint>.vel]");
  q->excludes(trajectory);
  app.add_option("--mode", o.mode, "plain (GJK_r to convergence) or realtime (FLOP budget)")
      ->check(CLI::IsMember({"plain", "realtime"}));
  app.add_option("--budget-flops", o.budget_flops, "real-time FLOP budget per cycle")
      ->check(ssch::cli::unsignedInteger());
  app.add_option("--latency", o.latency, "t_L of eq. 36 [s]")
      ->check(ssch::cli::finiteAtLeastZero());
  app.add_option("--safety-distance", o.safety_distance, "brake at or below this distance [m]")
      ->check(ssch::cli::finiteAtLeastZero());
  app.add_option("--acceleration", o.acceleration,
                 "a_max for joints the model gives none [rad/s^2]")
      ->check(ssch::cli::finiteAtLeastZero(true));
  app.add_option("--deceleration", o.deceleration, "a_B for joints the model gives none [rad/s^2]")
      ->check(ssch::cli::finiteAtLeastZero(true));
  app.add_option("--out", o.out, "per-cycle CSV: t,brake,min_distance,body_a,body_b,flops");
  auto* plot = app.add_option("--plot", o.plot, "PNG of distances over time (paper Fig. 9)");
  app.add_option("--pairs-out", o.pairs_out,
                 "CSV of every pair's distance bound at the last cycle, closest first");
  app.add_option("--plot-pair", o.plot_pair, "plot this pair 'A,B' instead of the minimum")
      ->needs(plot);
  app.add_option("--export-swept", o.export_swept, "folder for every pair's swept volumes (OBJ)");
  app.add_flag("--quiet", o.quiet, "no summary, no progress bar");
  if (const int code = ssch::cli::parseCommandLine(app, argc, argv, "ssch-check"); code >= 0) {
    return code;
  }
  return ssch::cli::exitCodeOf("ssch-check", [&] { return run(o); });
}
