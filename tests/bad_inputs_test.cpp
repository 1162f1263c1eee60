// The hostile-input corpus (issue 5): every case of tests/bad_inputs/cases.txt runs the real
// command-line tool on the files beside it. A bad input must exit with code 2 and print exactly
// one line on stderr that starts with the tool's name, names the offending file and holds the
// expected fragment; it must not crash (no signal, no sanitizer report) and must leave its
// output folder empty (the tools write atomically). The controls and the degenerate meshes that
// must still fit exit with 0 and are checked against an independent oracle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "oracle/brute_force_distance.hpp"
#include "oracle/exact_distance.hpp"
#include "oracle/utf8_decoder.hpp"
#include "ssch/model_json.hpp"
#include "support/child_process.hpp"
#include "support/scratch_dir.hpp"
#include "support/source_dir.hpp"
#include "test_random.hpp"

#if !defined(SSCH_FIT_EXE) || !defined(SSCH_CHECK_EXE) || !defined(SSCH_INFO_EXE)
#error "SSCH_FIT_EXE, SSCH_CHECK_EXE and SSCH_INFO_EXE must name the tools"
#endif

namespace ssch {
namespace {

namespace fs = std::filesystem;

fs::path corpusDir() {
  return ssch::test::sourceDir() / "tests" / "bad_inputs";
}

/// One line of cases.txt.
struct Case {
  std::string name;
  std::string tool;
  int exit_code = 2;
  std::vector<std::string> arguments;  // with the @, %DATA% and %GEN% markers
  std::string expect;                  // the fragment (exit 2) or the checks (exit 0)
  int line = 0;
};

// Test names and failure messages show the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* out) {
  *out << c.name << " (cases.txt:" << c.line << ")";
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(trim(part));
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

std::vector<Case> loadCases() {
  std::ifstream in(corpusDir() / "cases.txt");
  std::vector<Case> cases;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> fields = split(line, '|');
    Case c;
    c.line = number;
    c.name = fields.empty() ? "" : fields[0];
    if (fields.size() == 5) {
      c.tool = fields[1];
      c.exit_code = std::atoi(fields[2].c_str());
      for (const std::string& a : split(fields[3], ' ')) {
        if (!a.empty()) c.arguments.push_back(a);
      }
      c.expect = fields[4];
    }
    cases.push_back(c);  // a malformed line fails its own test below
  }
  return cases;
}

std::string executable(const std::string& tool) {
  if (tool == "ssch-fit") return SSCH_FIT_EXE;
  if (tool == "ssch-check") return SSCH_CHECK_EXE;
  if (tool == "ssch-info") return SSCH_INFO_EXE;
  return "";
}

/// The output options the driver adds, all into `out`.
std::vector<std::string> outputOptions(const std::string& tool, const fs::path& out) {
  if (tool == "ssch-fit") {
    return {"-o",         (out / "model.json").string(),
            "--mesh-out", (out / "meshes").string(),
            "--restarts", "20",
            "--threads",  "2",
            "--quiet"};
  }
  if (tool == "ssch-check") {
    return {"--out", (out / "cycles.csv").string(), "--pairs-out", (out / "pairs.csv").string(),
            "--quiet"};
  }
  return {"--export", (out / "bodies.stl").string()};
}

// --- generated inputs ---

/// 2,000,001 distinct vertices uniform in a 0.3 m box as 666,667 binary STL triangles (33 MB),
/// streamed to disk so that this process stays small (its memory would count in the child's
/// peak RSS, see child_process.hpp).
void writeTwoMillionVertexStl(const fs::path& file) {
  constexpr std::uint32_t kTriangles = 666'667;
  std::ofstream out(file, std::ios::binary);
  const std::string header(80, ' ');
  out.write(header.data(), 80);
  out.write(reinterpret_cast<const char*>(&kTriangles), 4);
  test::Random random(2'000'000);
  for (std::uint32_t t = 0; t < kTriangles; ++t) {
    float facet[12] = {0, 0, 1};
    for (int k = 3; k < 12; ++k) facet[k] = static_cast<float>(random.uniform(-0.15, 0.15));
    out.write(reinterpret_cast<const char*>(facet), sizeof facet);
    out.write("\0\0", 2);
  }
}

/// A URDF with 100,000 nested elements inside <robot>: TinyXML parses nesting by recursion, and
/// this depth overflowed its stack (SIGSEGV) before the loader's depth check.
void writeDeeplyNestedUrdf(const fs::path& file) {
  constexpr int kDepth = 100'000;
  std::ofstream out(file, std::ios::binary);
  out << "<?xml version=\"1.0\"?>\n<robot name=\"deep\">\n  <link name=\"base\"/>\n";
  for (int k = 0; k < kDepth; ++k) out << "<a>";
  for (int k = 0; k < kDepth; ++k) out << "</a>";
  out << "\n</robot>\n";
}

fs::path generated(const std::string& name, const fs::path& dir) {
  const fs::path file = dir / name;
  if (name == "two-million.stl") {
    writeTwoMillionVertexStl(file);
  } else if (name == "deep-100000.urdf") {
    writeDeeplyNestedUrdf(file);
  } else {
    ADD_FAILURE() << "no generator for %GEN%/" << name;
  }
  return file;
}

// --- an independent reader of the meshes the successful cases fit: OBJ 'v' lines and binary STL
// (not assimp, which the tool under test uses). assimp reads coordinates as float: the corpus
// OBJ files hold binary fractions, exact in float and double, so both readers agree exactly ---

std::vector<Vec3> readVertices(const fs::path& file) {
  std::vector<Vec3> vertices;
  if (file.extension() == ".obj") {
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
      std::istringstream words(line);
      std::string tag;
      Vec3 v;
      if (words >> tag && tag == "v" && words >> v.x() >> v.y() >> v.z()) vertices.push_back(v);
    }
    return vertices;
  }
  const std::string bytes = test::readBytes(file.string());
  if (bytes.size() < 84) return vertices;
  std::uint32_t count = 0;
  std::copy_n(bytes.data() + 80, 4, reinterpret_cast<char*>(&count));
  for (std::size_t t = 0; t < count && 84 + 50 * (t + 1) <= bytes.size(); ++t) {
    float facet[12];
    std::copy_n(bytes.data() + 84 + 50 * t, sizeof facet, reinterpret_cast<char*>(facet));
    for (int k = 0; k < 3; ++k)
      vertices.emplace_back(facet[3 + 3 * k], facet[4 + 3 * k], facet[5 + 3 * k]);
  }
  return vertices;
}

/// Every vertex lies in V(r; P): d(v, conv P) <= r. Decided in double (Ericson's closest points,
/// oracle/brute_force_distance.hpp) when the margin is clear, else by CGAL's exact distance.
std::size_t verticesOutside(const std::vector<Vec3>& vertices, const Ssch& body) {
  std::size_t outside = 0;
  const double r = body.radius();
  for (const Vec3& v : vertices) {
    const double d = oracle::bruteForcePointHullDistance(body.points(), v);
    if (d < r - 1e-9) continue;
    if (oracle::exactPointHullDistance(body.points(), v) > r) ++outside;
  }
  return outside;
}

// --- the checks ---

class BadInput : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    fs::create_directories(root_ / "out");
    fs::create_directories(root_ / "gen");
  }
  test::ScratchDir root_{"bad_inputs_" + GetParam().name};
};

/// A line a terminal shows as it is: no control characters, and well-formed UTF-8 (the tools
/// escape hostile bytes they quote as \xHH).
bool readable(const std::string& line) {
  return oracle::wellFormed(line) && std::none_of(line.begin(), line.end(), [](char c) {
           const auto u = static_cast<unsigned char>(c);
           return u < 0x20 || u == 0x7f;
         });
}

std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    files.push_back(entry.path().lexically_relative(dir).string());
  }
  return files;
}

void checkSuccess(const Case& c, const std::vector<std::string>& inputs, const fs::path& out,
                  const test::ChildResult& run) {
  std::istringstream checks(c.expect);
  for (std::string check; checks >> check;) {
    if (check == "fits-every-vertex") {
      const Model model = readModel(out / "model.json");
      ASSERT_EQ(model.bodies.size(), inputs.size());
      for (std::size_t b = 0; b < inputs.size(); ++b) {
        const Body& body = model.bodies[b];
        EXPECT_EQ(body.fit["validated"], "exact");
        const std::vector<Vec3> vertices = readVertices(inputs[b]);
        ASSERT_FALSE(vertices.empty()) << inputs[b];
        EXPECT_EQ(verticesOutside(vertices, body.shape), 0u) << body.name;
        std::printf("%s: %zu vertices in %zu points, r = %.3g m\n", inputs[b].c_str(),
                    vertices.size(), body.shape.size(), body.shape.radius());
      }
    } else if (check.rfind("points=", 0) == 0) {
      const Model model = readModel(out / "model.json");
      for (const Body& body : model.bodies) {
        EXPECT_EQ(body.shape.size(), std::stoul(check.substr(7))) << body.name;
      }
    } else if (check.rfind("rss<=", 0) == 0) {
      const long bound_mib = std::stol(check.substr(5));
      std::printf("peak RSS %.1f MiB (bound %ld MiB)\n", run.max_rss_kib / 1024.0, bound_mib);
#ifdef __SANITIZE_ADDRESS__
      std::printf("not asserted under AddressSanitizer (shadow memory and quarantine)\n");
#else
      EXPECT_LE(run.max_rss_kib, bound_mib * 1024) << "peak RSS above the bound";
#endif
    } else {
      ADD_FAILURE() << "unknown check '" << check << "'";
    }
  }
}

TEST_P(BadInput, Runs) {
  const Case& c = GetParam();
  ASSERT_FALSE(executable(c.tool).empty())
      << "cases.txt:" << c.line << ": expected 'name | tool | exit | arguments | expectation'";
  const fs::path out = root_ / "out";
  std::vector<std::string> argv = {executable(c.tool)};
  std::string named;                // the @ file the error must name
  std::vector<std::string> inputs;  // the meshes, for fits-every-vertex
  for (const std::string& a : c.arguments) {
    std::string arg = a;
    if (arg[0] == '@') {
      arg = (corpusDir() / arg.substr(1)).string();
      if (named.empty()) named = arg;
    } else if (arg.rfind("%DATA%", 0) == 0) {
      arg = (ssch::test::sourceDir() / "data").string() + arg.substr(6);
    } else if (arg.rfind("%GEN%/", 0) == 0) {
      arg = generated(arg.substr(6), root_ / "gen").string();
    }
    if (arg[0] != '-' && (argv.size() == 1 || argv.back()[0] != '-')) inputs.push_back(arg);
    argv.push_back(arg);
  }
  for (const std::string& option : outputOptions(c.tool, out)) argv.push_back(option);

  const test::ChildResult run = test::runChild(argv, 600.0);
  ASSERT_FALSE(run.timed_out) << "killed after 600 s";
  ASSERT_EQ(run.signal, 0) << "crashed with signal " << run.signal << ": " << run.err;
  ASSERT_EQ(run.err.find("Sanitizer"), std::string::npos) << run.err;
  ASSERT_EQ(run.err.find("runtime error:"), std::string::npos) << run.err;
  ASSERT_EQ(run.exit_code, c.exit_code) << run.err;
  if (c.exit_code != 0) {
    ASSERT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    ASSERT_EQ(run.err.back(), '\n') << run.err;
    const std::string line = run.err.substr(0, run.err.size() - 1);
    EXPECT_EQ(line.rfind(c.tool + ": ", 0), 0u) << line;
    EXPECT_NE(line.find(named), std::string::npos) << "does not name " << named << ": " << line;
    EXPECT_NE(line.find(c.expect), std::string::npos) << "no '" << c.expect << "' in: " << line;
    EXPECT_TRUE(readable(line)) << line;
    EXPECT_EQ(leftovers(out), std::vector<std::string>{}) << "output left behind";
  } else {
    EXPECT_EQ(run.err, "");
    EXPECT_FALSE(leftovers(out).empty()) << "no output written";
    checkSuccess(c, inputs, out, run);
  }
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string name = info.param.name;
  std::replace_if(
      name.begin(), name.end(), [](char ch) { return !std::isalnum(ch); }, '_');
  return name.empty() ? "line_" + std::to_string(info.param.line) : name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(loadCases()), caseName);

TEST(BadInputCorpus, HasAtLeastFortyFailingCasesOfEachKindNamedInTheIssue) {
  const std::vector<Case> cases = loadCases();
  int failing = 0;
  for (const Case& c : cases) failing += c.exit_code == 2;
  EXPECT_GE(failing, 40);
  for (const char* kind : {"mesh-", "model-", "csv-", "urdf-"}) {
    EXPECT_TRUE(std::any_of(cases.begin(), cases.end(), [&](const Case& c) {
      return c.name.rfind(kind, 0) == 0;
    })) << kind;
  }
  std::printf("%zu cases, %d of them bad input\n", cases.size(), failing);
}

}  // namespace
}  // namespace ssch
