// End-to-end test of the ssch-check command line on the sample humanoid: the summary it prints
// must agree with the per-cycle CSV it writes (cycles, brakes, the distance FLOPs), the real-time
// mode must stay within its FLOP budget, and the sweep FLOPs line must describe every cycle, not
// only the last (a trajectory that rests at its end reuses all sweeps there: 0 FLOPs).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/child_process.hpp"
#include "support/scratch_dir.hpp"
#include "support/source_dir.hpp"

#ifndef SSCH_CHECK_EXE
#error "SSCH_CHECK_EXE must name the ssch-check executable"
#endif

namespace ssch {
namespace {

namespace fs = std::filesystem;

/// The two numbers of a summary line "LABEL   MED / MAX".
std::pair<double, double> medianAndMax(const std::string& summary, const std::string& label) {
  const std::size_t at = summary.find(label);
  EXPECT_NE(at, std::string::npos) << "no '" << label << "' in:\n" << summary;
  if (at == std::string::npos) return {-1, -1};
  std::istringstream line(summary.substr(at + label.size()));
  double median = -1, max = -1;
  char slash = 0;
  line >> median >> slash >> max;
  EXPECT_EQ(slash, '/') << label;
  return {median, max};
}

TEST(CheckCli, SummaryAgreesWithTheCycleCsv) {
  test::ScratchDir dir("check_cli_test");
  const fs::path data = test::sourceDir() / "data/humanoid";
  for (const char* mode : {"realtime", "plain"}) {
    const fs::path csv = dir / (std::string(mode) + ".csv");
    const test::ChildResult r = test::runChild(
        {SSCH_CHECK_EXE, (data / "model.json").string(), "--trajectory",
         (data / "hands-approach.csv").string(), "--mode", mode, "--out", csv.string()},
        600.0);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // t,brake,min_distance,body_a,body_b,flops
    std::istringstream rows(test::readBytes(csv.string()));
    std::string row;
    std::getline(rows, row);
    ASSERT_EQ(row, "t,brake,min_distance,body_a,body_b,flops");
    int cycles = 0, brakes = 0;
    std::vector<double> flops;
    while (std::getline(rows, row)) {
      std::vector<std::string> fields;
      std::istringstream cells(row);
      for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
      ASSERT_EQ(fields.size(), 6u) << row;
      ++cycles;
      brakes += fields[1] == "1";
      flops.push_back(std::stod(fields[5]));
    }
    EXPECT_NE(r.out.find("cycles                       " + std::to_string(cycles) + "\n"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("brake cycles                 " + std::to_string(brakes) + "\n"),
              std::string::npos)
        << r.out;
    EXPECT_GT(brakes, 0);
    const auto [distance_median, distance_max] = medianAndMax(r.out, "distance FLOPs med/max");
    EXPECT_EQ(distance_max, *std::max_element(flops.begin(), flops.end()));
    if (std::string(mode) == "realtime") {
      EXPECT_LE(distance_max, 55000);
    }
    const auto [sweep_median, sweep_max] = medianAndMax(r.out, "sweep + eq. 30 FLOPs med/max");
    EXPECT_GT(sweep_max, 0) << mode;
    EXPECT_LE(sweep_median, sweep_max) << mode;
  }
}

// A joint at the largest speeds with no latency cannot stop: the decision is to brake. With
// qd = 1e308, eq. 36's mean speed overflowed, inf x 0 was NaN, the interval shrank to q and the
// decision was "safe to wait one more cycle" (intervals_test has the arithmetic).
TEST(CheckCli, AJointTooFastToStopMeansBrake) {
  const fs::path model = test::sourceDir() / "data/humanoid/model.json";
  const std::string q = "0,0,0,-0.9,0.4,-0.81,-1.2,0,0,0,-0.9,0.4,-0.81,-1.2,0,0,0,0,0";
  for (const char* speed : {"1e200", "1e308", "1.7976931348623157e308"}) {
    const std::string qd = "0,0,0,0,0," + std::string(speed) + ",0,0,0,0,0,0,0,0,0,0,0,0,0";
    for (const char* mode : {"plain", "realtime"}) {
      const test::ChildResult r = test::runChild(
          {SSCH_CHECK_EXE, model.string(), "--mode", mode, "--latency", "0", "--q", q, "--qd", qd},
          600.0);
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_NE(r.out.find("decision: BRAKE"), std::string::npos) << speed << " " << mode << "\n"
                                                                  << r.out;
    }
  }
}

TEST(CheckCli, AModelWithoutJointsOrPairsHasOneStateAndNothingToPlot) {
  // Fitted meshes (ssch-fit a.obj b.obj) are fixed bodies: no joint, so no --q to give. With one
  // body there is no pair either: the summary says so, and --plot refuses (it drew a flat line).
  const test::ScratchDir dir("check_cli_no_joints");
  const fs::path model =
      dir.write("fixed.json",
                R"({"format": "ssch-model", "version": 1, "name": "fixed", "units": "m",
          "frames": [{"name": "world"}],
          "bodies": [{"name": "box", "frame": "world", "points": [[0, 0, 0], [1, 0, 0]],
                      "radius": 0.1}]})");
  const test::ChildResult r = test::runChild({SSCH_CHECK_EXE, model.string()}, 600.0);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("min distance bound           none (no pair of bodies to check)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("decision: safe to wait one more cycle"), std::string::npos) << r.out;
  const test::ChildResult plot =
      test::runChild({SSCH_CHECK_EXE, model.string(), "--plot", (dir / "p.png").string()}, 600.0);
  EXPECT_EQ(plot.exit_code, 2);
  EXPECT_EQ(plot.err,
            "ssch-check: --plot: the model has no pair of bodies to check, so no distance to "
            "plot\n");
  EXPECT_FALSE(fs::exists(dir / "p.png"));
  // A model with joints still needs the state.
  const test::ChildResult humanoid = test::runChild(
      {SSCH_CHECK_EXE, (test::sourceDir() / "data/humanoid/model.json").string()}, 600.0);
  EXPECT_EQ(humanoid.exit_code, 2);
  EXPECT_EQ(humanoid.err,
            "ssch-check: give the state with --q (and --qd) or a --trajectory CSV (the model has "
            "19 independent joints)\n");
}

/// The rows of an RFC 4180 CSV text: fields split at commas outside quotes, "" inside quotes is
/// one quote, and a line break inside quotes is part of the field.
std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1, std::vector<std::string>(1));
  bool quoted = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    std::string& field = rows.back().back();
    if (quoted) {
      if (c == '"' && k + 1 < text.size() && text[k + 1] == '"') {
        field += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().emplace_back();
    } else if (c == '\n') {
      rows.emplace_back(1);
    } else {
      field += c;
    }
  }
  if (rows.back() == std::vector<std::string>(1)) rows.pop_back();  // after the last line break
  return rows;
}

// Body names come from the model file: a comma, a quote or a line break in one split its CSV
// rows (7 fields, then 2) before the fields were quoted.
TEST(CheckCli, NamesWithCommasQuotesAndLineBreaksStayOneCsvField) {
  test::ScratchDir dir("check_cli_names");
  const std::string odd = "l,Hand \"x\"\nnext";
  std::string text = test::readBytes((test::sourceDir() / "data/humanoid/model.json").string());
  for (std::size_t at; (at = text.find("\"lHand\"")) != std::string::npos;) {
    text.replace(at, 7, R"("l,Hand \"x\"\nnext")");
  }
  const fs::path model = dir / "odd.json";
  std::ofstream(model, std::ios::binary) << text;
  const fs::path cycles = dir / "cycles.csv";
  const fs::path pairs = dir / "pairs.csv";
  const test::ChildResult r =
      test::runChild({SSCH_CHECK_EXE, model.string(), "--mode", "plain", "--quiet", "--q",
                      "0,0,0,-0.9,0.4,-0.81,-1.2,0,0,0,-0.9,0.4,-0.81,-1.2,0,0,0,0,0", "--out",
                      cycles.string(), "--pairs-out", pairs.string()},
                     600.0);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto pair_rows = csvRows(test::readBytes(pairs.string()));
  ASSERT_EQ(pair_rows.size(), 282u);  // the header and 281 pairs
  int odd_rows = 0;
  for (const auto& row : pair_rows) {
    ASSERT_EQ(row.size(), 6u);
    odd_rows += row[0] == odd || row[1] == odd;
  }
  EXPECT_GT(odd_rows, 0);
  for (const auto& row : csvRows(test::readBytes(cycles.string()))) EXPECT_EQ(row.size(), 6u);
}

// The plot's title is the model's name, which the model file sets: it reached python through a
// shell command line, so a quote in it ran commands. And the plot's data went to a fixed name in
// TMPDIR, left there when the plot failed.
TEST(CheckCli, PlotTitleIsNeverRunByAShell) {
  test::ScratchDir dir("check_cli_plot");
  const fs::path data = test::sourceDir() / "data/humanoid";
  std::string model = test::readBytes((data / "model.json").string());
  const std::string name = "\"name\": \"humanoid\"";
  ASSERT_NE(model.find(name), std::string::npos);
  const fs::path pwned = dir / "pwned";
  model.replace(
      model.find(name), name.size(),
      "\"name\": \"x'; touch " + pwned.string() + "; echo '$(touch " + pwned.string() + ")\"");
  const fs::path model_file = dir.write("model.json", model);
  std::istringstream rows(test::readBytes((data / "hands-approach.csv").string()));
  std::string trajectory;
  std::string row;
  for (int k = 0; k < 30 && std::getline(rows, row); ++k) trajectory += row + "\n";
  const fs::path csv = dir.write("short.csv", trajectory);
  auto leftovers = [] {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(fs::temp_directory_path())) {
      count += entry.path().filename().string().rfind("ssch-check-", 0) == 0;
    }
    return count;
  };
  const int before = leftovers();
  const fs::path png = dir / "plot.png";
  const test::ChildResult r = test::runChild({SSCH_CHECK_EXE, model_file.string(), "--trajectory",
                                              csv.string(), "--plot", png.string(), "--quiet"},
                                             600.0);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::readBytes(png.string()).substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_FALSE(fs::exists(pwned));
  // A plot that cannot be written is one line naming the path, and leaves no folder behind.
  const fs::path nowhere = dir / "no-such-folder" / "plot.png";
  const test::ChildResult bad =
      test::runChild({SSCH_CHECK_EXE, model_file.string(), "--trajectory", csv.string(), "--plot",
                      nowhere.string(), "--quiet"},
                     600.0);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "ssch-check: " + nowhere.string() +
                         ": cannot write the file: No such file or directory\n");
  EXPECT_EQ(leftovers(), before);
}

}  // namespace
}  // namespace ssch
