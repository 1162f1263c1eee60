// ssch-info: what a collision model holds. Prints its bodies with their volumes and the closest
// body pairs at one configuration, and can export the bodies as a mesh for viewing.
//
//   ssch-info MODEL.json [--q Q1,Q2,...] [--pairs N] [--with BODY] [--export FILE.stl|.obj|.ply]
//
// Exit code 0 on success, 2 on bad input (one line on stderr naming the file and the problem).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli_support.hpp"
#include "ssch/gjk.hpp"
#include "ssch/kinematics.hpp"
#include "ssch/mesh_export.hpp"
#include "ssch/model_json.hpp"
#include "ssch/utf8.hpp"
#include "ssch/volume.hpp"

namespace {

using namespace ssch;

std::vector<double> parseConfiguration(const std::string& text, const Kinematics& kinematics) {
  if (text.empty()) return std::vector<double>(kinematics.jointCount(), 0.0);
  return cli::parseNumberList(text, kinematics.jointCount(), "--q");
}

struct PairDistance {
  std::size_t a = 0;
  std::size_t b = 0;
  int lca = 0;
  GjkResult gjk;
};

int run(const std::string& model_file, const std::string& q_text, int pair_count,
        const std::string& with_body, const std::string& export_file) {
  cli::checkOutputsApart({{"model", model_file}}, {{"--export", export_file}});
  const Model model = readModel(model_file);
  if (!with_body.empty() &&
      std::none_of(model.bodies.begin(), model.bodies.end(),
                   [&](const Body& body) { return body.name == with_body; })) {
    throw InputError("--with: the model has no body '" + with_body + "'");
  }
  const Kinematics kinematics(model);
  const std::vector<double> q = parseConfiguration(q_text, kinematics);

  // Bodies at q, each in its lca frame with the other body of a pair: the world frame is used
  // here only because at a single configuration every frame gives the same distance.
  std::vector<Pose> world(kinematics.frameCount());
  kinematics.worldPoses(q, world);
  std::vector<std::vector<Vec3>> placed;
  std::vector<int> frame_of;
  for (const Body& body : model.bodies) {
    const int frame = kinematics.frameIndex(body.frame);
    frame_of.push_back(frame);
    std::vector<Vec3> moved;
    for (const Vec3& p : body.shape.points()) moved.push_back(world[frame] * p);
    placed.push_back(std::move(moved));
  }
  // Written before anything is printed, so that a failed export is the only output.
  if (!export_file.empty()) {
    std::vector<NamedMesh> meshes;
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
      meshes.push_back(
          {model.bodies[i].name, supportMesh({placed[i], model.bodies[i].shape.radius()})});
    }
    exportMeshes(meshes, export_file);
  }

  std::size_t points = 0;
  for (const Body& body : model.bodies) points += body.shape.size();
  std::printf(
      "%s: model '%s', %d frames, %d independent joints, %zu bodies, %zu points, %zu ignored "
      "pairs\n\n",
      model_file.c_str(), tableCell(model.name, 0).c_str(), kinematics.frameCount(),
      kinematics.jointCount(), model.bodies.size(), points, model.ignore_pairs.size());

  std::printf("%-12s %-10s %6s %10s %12s %12s\n", "body", "frame", "points", "radius[m]",
              "volume[dm3]", "hull[dm3]");
  double total = 0.0;
  for (const Body& body : model.bodies) {
    const SschMeasures m = measure(body.shape.view());
    total += m.volume;
    std::printf("%s %s %6zu %10.4f %12.4f %12.4f\n", tableCell(body.name, 12).c_str(),
                tableCell(body.frame, 10).c_str(), body.shape.size(), body.shape.radius(),
                1e3 * m.volume, 1e3 * m.hull_volume);
  }
  std::printf("%-12s %-10s %6zu %10s %12.4f\n\n", "total", "", points, "", 1e3 * total);

  auto ignored = [&](const std::string& a, const std::string& b) {
    return std::any_of(model.ignore_pairs.begin(), model.ignore_pairs.end(), [&](const auto& p) {
      return (p.body_a == a && p.body_b == b) || (p.body_a == b && p.body_b == a);
    });
  };
  std::vector<PairDistance> pairs;
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < model.bodies.size(); ++j) {
      const bool listed = with_body.empty() || model.bodies[i].name == with_body ||
                          model.bodies[j].name == with_body;
      if (!listed || ignored(model.bodies[i].name, model.bodies[j].name)) continue;
      PairDistance pair{i, j, kinematics.lowestCommonAncestor(frame_of[i], frame_of[j]), {}};
      pair.gjk = gjkDistance({placed[i], model.bodies[i].shape.radius()},
                             {placed[j], model.bodies[j].shape.radius()});
      pairs.push_back(pair);
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const auto& l, const auto& r) { return l.gjk.lower < r.gjk.lower; });
  std::printf("closest pairs at q = %s (%zu pairs checked):\n",
              q_text.empty() ? "0" : q_text.c_str(), pairs.size());
  std::printf("%-12s %-12s %-10s %14s %14s %5s\n", "body a", "body b", "lca frame", "lower[mm]",
              "upper[mm]", "iter");
  for (std::size_t k = 0; k < pairs.size() && static_cast<int>(k) < pair_count; ++k) {
    const PairDistance& p = pairs[k];
    std::printf("%s %s %s %14.6f %14.6f %5d\n", tableCell(model.bodies[p.a].name, 12).c_str(),
                tableCell(model.bodies[p.b].name, 12).c_str(),
                tableCell(kinematics.frame(p.lca).name, 10).c_str(), 1e3 * p.gjk.lower,
                1e3 * p.gjk.upper, p.gjk.iterations);
  }

  if (!export_file.empty()) {
    std::printf("\nwrote %zu body meshes at q to %s\n", model.bodies.size(), export_file.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ssch-info: bodies, volumes and closest pairs of an SSCH collision model"};
  std::string model_file;
  std::string q_text;
  int pair_count = 10;
  std::string with_body;
  std::string export_file;
  app.add_option("model", model_file, "collision model (JSON v1)")->required();
  app.add_option("--q", q_text,
                 "joint values, comma separated, one per independent joint [rad, m]");
  app.add_option("--pairs", pair_count, "how many of the closest pairs to list")
      ->check(ssch::cli::finiteAtLeastZero());
  app.add_option("--with", with_body, "list only the pairs of this body");
  app.add_option("--export", export_file, "write the bodies at q as one mesh (.stl, .obj, .ply)");
  if (const int code = ssch::cli::parseCommandLine(app, argc, argv, "ssch-info"); code >= 0) {
    return code;
  }
  return ssch::cli::exitCodeOf(
      "ssch-info", [&] { return run(model_file, q_text, pair_count, with_body, export_file); });
}
