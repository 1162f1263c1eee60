// The promise against the file's own numbers: assimp holds coordinates and transforms in float,
// so the vertices a fit is validated on are the file's decimals rounded (mesh_loader.hpp,
// MeshPart::rounding). These tests write meshes whose every number is a decimal with a known
// integer numerator, fit them, and decide exactly (the oracle's exact GJK on integers, no ssch
// geometry code) that each true point X = N / 10^K lies in the fitted V(r; P):
//   d(X, conv P) <= r  <=>  d(N, conv(10^K P)) <= 10^K r,
// where 10^K P is exact in Gmpzf (an integer times a power of two). Without the rounding bound
// (the fit made again with it set to 0), the same oracle finds true points outside: the test can
// tell.
#include <gtest/gtest.h>

#include <CGAL/Gmpzf.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "oracle/exact_points.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/hull_points.hpp"
#include "ssch/fit/mesh_loader.hpp"
#include "ssch/fit/mesh_split.hpp"
#include "ssch/fit/urdf_loader.hpp"
#include "ssch/fit/urdf_model.hpp"
#include "support/scratch_dir.hpp"

namespace ssch::fit {
namespace {

using CGAL::Gmpzf;
using oracle::ExactPoint;

/// A vertex written as integers over a common power of ten.
using IntegerPoint = std::array<std::int64_t, 3>;

Gmpzf powerOfTen(int k) {
  Gmpzf p(1);
  for (int i = 0; i < k; ++i) p = p * Gmpzf(10);
  return p;
}

/// N / 10^k as decimal text, every digit written ("-0.000012345" for N = -12345, k = 9); with
/// an exponent e > 0, as the mantissa N / 10^(k + e) and "e<e>" ("-0.000000000012345e3" for
/// e = 3): with 12 zeros after the point, assimp's 15 decimals keep 3 of N's digits.
std::string decimal(std::int64_t n, int k, int e = 0) {
  if (e > 0) return decimal(n, k + e) + "e" + std::to_string(e);
  const bool negative = n < 0;
  std::string digits = std::to_string(negative ? -n : n);
  if (digits.size() <= static_cast<std::size_t>(k)) {
    digits.insert(0, static_cast<std::size_t>(k) + 1 - digits.size(), '0');
  }
  digits.insert(digits.size() - static_cast<std::size_t>(k), ".");
  return (negative ? "-" : "") + digits;
}

/// Seeded points near an ellipsoid's surface (most of them hull vertices, where a fit is tight),
/// as integers: semi-axes `axes` and centre `centre` in units of 10^-k.
std::vector<IntegerPoint> ellipsoidPoints(std::size_t count, const std::array<double, 3>& axes,
                                          const std::array<double, 3>& centre, int k,
                                          std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> shell(0.97, 1.0);
  const double unit = std::pow(10.0, k);
  std::vector<IntegerPoint> points;
  for (std::size_t i = 0; i < count; ++i) {
    Eigen::Vector3d d(normal(random), normal(random), normal(random));
    d *= shell(random) / d.norm();
    IntegerPoint p;
    for (int c = 0; c < 3; ++c) p[c] = std::llround((centre[c] + axes[c] * d[c]) * unit);
    points.push_back(p);
  }
  return points;
}

/// An OBJ of the points with every one used by a face (a fan from the first), with exponent e
/// (decimal).
std::string objText(const std::vector<IntegerPoint>& points, int k, int e = 0) {
  std::string text;
  for (const IntegerPoint& p : points) {
    text +=
        "v " + decimal(p[0], k, e) + " " + decimal(p[1], k, e) + " " + decimal(p[2], k, e) + "\n";
  }
  for (std::size_t i = 2; i < points.size(); ++i) {
    text += "f 1 " + std::to_string(i) + " " + std::to_string(i + 1) + "\n";
  }
  return text;
}

/// How many of the exact points `truth[i] / denominator` lie outside V(r; P) of `fit`.
std::size_t exactlyOutside(const Ssch& fit, const std::vector<std::array<Gmpzf, 3>>& truth,
                           const Gmpzf& denominator) {
  std::vector<ExactPoint> scaled;  // denominator x P, exact
  for (const Vec3& p : fit.points()) {
    scaled.push_back(
        {Gmpzf(p.x()) * denominator, Gmpzf(p.y()) * denominator, Gmpzf(p.z()) * denominator});
  }
  const Gmpzf radius = Gmpzf(fit.radius()) * denominator;
  std::size_t outside = 0;
  for (const std::array<Gmpzf, 3>& x : truth) {
    const oracle::ExactSquaredDistance d = oracle::exactSquaredHullDistance(scaled, {x});
    if (!(d.num <= radius * radius * d.den)) ++outside;
  }
  return outside;
}

std::vector<std::array<Gmpzf, 3>> exactPoints(const std::vector<IntegerPoint>& points) {
  std::vector<std::array<Gmpzf, 3>> exact;
  for (const IntegerPoint& p : points) {
    exact.push_back({Gmpzf(static_cast<double>(p[0])), Gmpzf(static_cast<double>(p[1])),
                     Gmpzf(static_cast<double>(p[2]))});
  }
  return exact;
}

FitOptions quickFit(int n) {
  FitOptions options;
  options.points = n;
  options.restarts = 40;
  options.refine_rounds = 0;
  options.threads = 1;
  return options;
}

/// The outside counts of fits at n = 1, 2, 4 of `piece` with and without its rounding.
struct Outside {
  std::size_t with_bound = 0;
  std::size_t without_bound = 0;
};

Outside fitAndCount(const std::vector<Vec3>& vertices, double rounding,
                    const std::vector<std::array<Gmpzf, 3>>& truth, const Gmpzf& denominator) {
  Outside count;
  for (int n : {1, 2, 4}) {
    for (const bool bounded : {true, false}) {
      const BodyPoints body = prepareBody(vertices, "test", bounded ? rounding : 0.0);
      const FittedBody fit = fitBody(body, "test", quickFit(n));
      const std::size_t outside = exactlyOutside(fit.shape, truth, denominator);
      (bounded ? count.with_bound : count.without_bound) += outside;
      if (bounded) {
        EXPECT_EQ(fit.stats.input_rounding, rounding);
      }
    }
  }
  std::cout << "rounding " << rounding << " m: true points outside " << count.with_bound
            << " with it, " << count.without_bound << " without\n";
  return count;
}

class FitInputRounding : public ::testing::Test {
 protected:
  /// The points written as the OBJ `name` (decimals with exponent e), read by the loader.
  MeshPiece loadObj(const std::string& name, const std::vector<IntegerPoint>& points, int k,
                    int e = 0) {
    const LoadedMesh mesh = loadMesh(dir_.write(name, objText(points, k, e)));
    return splitMesh(mesh, SplitMode::kFile, name).front();
  }

  /// Fits `piece`, and checks that no true point N / 10^k lies outside with its bound, and that
  /// some do without it (the oracle can tell).
  static void expectContained(const MeshPiece& piece, const std::vector<IntegerPoint>& points,
                              int k) {
    const Outside outside =
        fitAndCount(piece.vertices, piece.rounding, exactPoints(points), powerOfTen(k));
    EXPECT_EQ(outside.with_bound, 0u);
    EXPECT_GT(outside.without_bound, 0u);
  }

  test::ScratchDir dir_{"fit_input_rounding_test"};
};

/// An OBJ of seeded ellipsoid points written as decimals, and what its bound must be.
struct ObjCase {
  const char* name;
  std::size_t count;
  std::array<double, 3> axes;
  std::array<double, 3> centre;
  int digits;    ///< after the point
  int exponent;  ///< written with this exponent (decimal), or 0
  std::uint64_t seed;
  double least_bound;
  double most_bound;
};

TEST_F(FitInputRounding, ObjDecimalsAreInsideTheFit) {
  const ObjCase cases[] = {
      // Nanometres, as CAD exporters write metres: a few float ulps of the largest coordinate
      // (about 1.1 m from the origin).
      {"ellipsoid.obj", 300, {0.31, 0.12, 0.07}, {0.4, -0.2, 0.9}, 9, 0, 11, 1e-8, 1e-5},
      // At 1e5 m a float's ulp is 7.8 mm: the rounding bound is that large, and still holds.
      {"far.obj", 200, {0.5, 0.3, 0.2}, {1e5, 2e4, -3e4}, 6, 0, 12, 1e-3, 1.0},
      // Written with 12 zeros after the point and e12, each coordinate keeps 3 significant digits
      // in assimp (0.000000000000123456789e12 is read as 0.123): the file's fraction cut,
      // 10^(12 - 15), is then the bound's largest part.
      {"cut.obj", 200, {0.31, 0.12, 0.07}, {0.4, -0.2, 0.9}, 9, 12, 15, 1e-3, 2e-3},
      // A body 1e-10 m across written with 21 decimals: assimp keeps 15, an absolute error of up
      // to 1e-15 m, which is 1e-5 of the coordinates, ten times float's relative rounding.
      {"tiny.obj",
       200,
       {3.1e-11, 1.2e-11, 0.7e-11},
       {4e-11, -2e-11, 9e-11},
       21,
       0,
       16,
       1e-15,
       3e-15},
  };
  for (const ObjCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::vector<IntegerPoint> points =
        ellipsoidPoints(c.count, c.axes, c.centre, c.digits, c.seed);
    const MeshPiece piece = loadObj(c.name, points, c.digits, c.exponent);
    EXPECT_GT(piece.rounding, c.least_bound);
    EXPECT_LT(piece.rounding, c.most_bound);
    expectContained(piece, points, c.digits);
  }
}

/// 4 x 4 matrices of integers over 10^digits (row-major; the last row is 0 0 0 10^digits).
struct DecimalMatrix {
  std::array<std::int64_t, 12> top;  ///< the first three rows
  int digits;
  std::string text() const {
    std::string out;
    for (std::int64_t n : top) out += decimal(n, digits) + " ";
    return out + "0 0 0 1";
  }
};

/// M [x; w] exactly, for integer matrix entries over 10^M.digits: the result is over
/// 10^M.digits times the input's denominator (its 4th entry).
std::array<Gmpzf, 4> transformed(const DecimalMatrix& m, const std::array<Gmpzf, 4>& x) {
  std::array<Gmpzf, 4> out;
  for (int row = 0; row < 3; ++row) {
    Gmpzf sum(0);
    for (int col = 0; col < 4; ++col) {
      sum = sum + Gmpzf(static_cast<double>(m.top[4 * row + col])) * x[col];
    }
    out[row] = sum;
  }
  out[3] = x[3] * powerOfTen(m.digits);
  return out;
}

/// A Collada file of one mesh whose float_array is `positions` (`count` points, every one used by
/// a fan of triangles), placed by the nodes `nodes_open` ... `nodes_close` (instance_geometry goes
/// between), with the asset's `unit` tag.
std::string colladaText(const std::string& positions, std::size_t count, const std::string& unit,
                        const std::string& nodes_open, const std::string& nodes_close) {
  std::string triangles;
  for (std::size_t i = 1; i + 1 < count; ++i) {
    triangles += "0 " + std::to_string(i) + " " + std::to_string(i + 1) + " ";
  }
  return "<?xml version=\"1.0\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset>" +
         unit +
         "<up_axis>Y_UP</up_axis></asset>\n"
         "<library_geometries><geometry id=\"g\"><mesh>\n"
         "<source id=\"p\"><float_array id=\"pa\" count=\"" +
         std::to_string(3 * count) + "\">" + positions +
         "</float_array><technique_common><accessor source=\"#pa\" count=\"" +
         std::to_string(count) +
         "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
         "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
         "<triangles count=\"" +
         std::to_string(count - 2) +
         "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>" + triangles +
         "</p></triangles>\n"
         "</mesh></geometry></library_geometries>\n"
         "<library_visual_scenes><visual_scene id=\"s\">\n" +
         nodes_open + "<instance_geometry url=\"#g\"/>" + nodes_close +
         "\n</visual_scene></library_visual_scenes>\n"
         "<scene><instance_visual_scene url=\"#s\"/></scene>\n"
         "</COLLADA>\n";
}

/// The points as a float_array's text.
std::string positionsText(const std::vector<IntegerPoint>& points, int k) {
  std::string positions;
  for (const IntegerPoint& p : points) {
    positions += decimal(p[0], k) + " " + decimal(p[1], k) + " " + decimal(p[2], k) + " ";
  }
  return positions;
}

TEST_F(FitInputRounding, ColladaNodeTransformsAndUnitAreBounded) {
  // Two nested nodes with <matrix> transforms of decimal entries and a <unit> of millimetres:
  // the true point is unit x M_outer x M_inner x v, all decimals.
  constexpr int kDigits = 6;
  const std::vector<IntegerPoint> points =
      ellipsoidPoints(200, {310.0, 120.0, 70.0}, {40.0, -20.0, 90.0}, kDigits, 13);  // mm
  const DecimalMatrix outer{
      {866025, -500000, 0, 123456789, 500000, 866025, 0, -98765432, 0, 0, 1000000, 55555555},
      6};  // a 30 degree turn about z, rounded to 6 digits
  const DecimalMatrix inner{
      {1000000, 0, 0, 1234567, 0, 707107, -707107, 7654321, 0, 707107, 707107, -3141592}, 6};
  const DecimalMatrix unit{{1000, 0, 0, 0, 0, 1000, 0, 0, 0, 0, 1000, 0}, 6};  // 0.001
  const std::size_t count = points.size();
  const std::string dae = colladaText(
      positionsText(points, kDigits), count, "<unit name=\"millimeter\" meter=\"0.001\"/>",
      "<node id=\"outer\" name=\"outer\"><matrix>" + outer.text() +
          "</matrix><node id=\"inner\" name=\"inner\"><matrix>" + inner.text() + "</matrix>",
      "</node></node>");
  const LoadedMesh mesh = loadMesh(dir_.write("nodes.dae", dae));
  const MeshPiece piece = splitMesh(mesh, SplitMode::kFile, "nodes").front();
  ASSERT_EQ(piece.vertices.size(), count);

  std::vector<std::array<Gmpzf, 3>> truth;
  Gmpzf denominator(0);
  for (const IntegerPoint& p : points) {
    const std::array<Gmpzf, 4> v = {Gmpzf(static_cast<double>(p[0])),
                                    Gmpzf(static_cast<double>(p[1])),
                                    Gmpzf(static_cast<double>(p[2])), powerOfTen(kDigits)};
    const std::array<Gmpzf, 4> x = transformed(unit, transformed(outer, transformed(inner, v)));
    truth.push_back({x[0], x[1], x[2]});
    denominator = x[3];
  }
  // The loader's points are the true ones to float precision: the oracle's own arithmetic checks.
  const double scale = CGAL::to_double(denominator);
  EXPECT_NEAR(piece.vertices[0].x(), CGAL::to_double(truth[0][0]) / scale, 1e-5);
  const Outside outside = fitAndCount(piece.vertices, piece.rounding, truth, denominator);
  EXPECT_EQ(outside.with_bound, 0u);
  EXPECT_GT(outside.without_bound, 0u);
}

TEST_F(FitInputRounding, DigitsDroppedFromANodeMatrixAreBounded) {
  // A <matrix> translation of 0.123456789 m written as 0.000000000000123456789e12: assimp keeps
  // 0.123, so every vertex moves by 4.6e-4 m in x, which the bound must cover.
  const std::string dae =
      colladaText("0 0 0 0.5 0 0 0 0.5 0 0 0 0.5", 4, "<unit meter=\"1\"/>",
                  "<node id=\"n\"><matrix>1 0 0 0.000000000000123456789e12 0 1 0 0 0 0 1 0 0 0 "
                  "0 1</matrix>",
                  "</node>");
  const MeshPiece piece =
      splitMesh(loadMesh(dir_.write("cut.dae", dae)), SplitMode::kFile, "cut").front();
  ASSERT_EQ(piece.vertices.size(), 4u);
  const double error = std::abs(piece.vertices[0].x() - 0.123456789);
  EXPECT_GT(error, 4e-4);  // assimp did drop the digits
  EXPECT_GE(piece.rounding, error);
  EXPECT_LT(piece.rounding, 0.01);
}

TEST_F(FitInputRounding, ColladaTransformElementsAreBoundedHoweverTheyStack) {
  // Node transforms made of elements that compose to the identity, so the true points are the
  // float_array's decimals; assimp multiplies them in float, with sinf and cosf of each angle.
  constexpr int kDigits = 6;
  const std::vector<IntegerPoint> points =
      ellipsoidPoints(200, {0.31, 0.12, 0.07}, {0.4, -0.2, 0.9}, kDigits, 17);
  std::string turns;  // eight turns of 3690 degrees: 82 full turns
  for (int i = 0; i < 8; ++i) turns += "<rotate sid=\"r\">0 0 1 3690</rotate>\n";
  const std::vector<std::string> stacks = {
      turns,
      "<rotate>0.6 0 0.8 36000</rotate>",
      "<translate>1000 0 0</translate><rotate>0 0 1 360</rotate><translate>-1000 0 0</translate>",
      "<rotate>1 0 0 120</rotate><rotate>1 0 0 120</rotate><rotate>1 0 0 120</rotate>",
  };
  for (const std::string& stack : stacks) {
    SCOPED_TRACE(stack);
    const std::string dae =
        colladaText(positionsText(points, kDigits), points.size(), "<unit meter=\"1\"/>",
                    "<node id=\"n\">" + stack, "</node>");
    const MeshPiece piece =
        splitMesh(loadMesh(dir_.write("stack.dae", dae)), SplitMode::kFile, "stack").front();
    EXPECT_LT(piece.rounding, 0.1);  // a bound, not a give-up
    expectContained(piece, points, kDigits);
  }
}

TEST_F(FitInputRounding, UrdfScaleAndOriginKeepTheBound) {
  // A mesh in millimetres scaled by 0.001 and moved by a decimal origin (no rotation, so the
  // true point s v + t is a decimal too), under a fixed joint with a decimal origin.
  constexpr int kDigits = 6;
  const std::vector<IntegerPoint> points =
      ellipsoidPoints(200, {210.0, 95.0, 60.0}, {-30.0, 15.0, 250.0}, kDigits, 14);
  dir_.write("part.obj", objText(points, kDigits));
  const std::string urdf =
      "<robot name=\"r\"><link name=\"base\"/>"
      "<link name=\"tool\"><collision><origin xyz=\"0.123456 -0.654321 0.5\"/>"
      "<geometry><mesh filename=\"part.obj\" scale=\"0.001 0.001 0.001\"/></geometry>"
      "</collision></link>"
      "<joint name=\"mount\" type=\"fixed\"><parent link=\"base\"/><child link=\"tool\"/>"
      "<origin xyz=\"0.25 0.375 -1.125\"/></joint></robot>";
  const RobotInput input = robotInput(loadUrdf(dir_.write("r.urdf", urdf)), {});
  ASSERT_EQ(input.bodies.size(), 1u);
  const BodyInput& body = input.bodies.front();
  // x = 0.001 v + (0.123456 + 0.25, -0.654321 + 0.375, 0.5 - 1.125), over 10^9.
  const std::array<std::int64_t, 3> offset = {373456000, -279321000, -625000000};
  std::vector<std::array<Gmpzf, 3>> truth;
  for (const IntegerPoint& p : points) {
    truth.push_back({Gmpzf(static_cast<double>(p[0] + offset[0])),
                     Gmpzf(static_cast<double>(p[1] + offset[1])),
                     Gmpzf(static_cast<double>(p[2] + offset[2]))});
  }
  const Outside outside = fitAndCount(body.vertices, body.rounding, truth, powerOfTen(9));
  EXPECT_EQ(outside.with_bound, 0u);
  EXPECT_GT(outside.without_bound, 0u);
}

TEST(FitInputRoundingBound, PrepareBodyRefusesAHopelessBound) {
  const std::vector<Vec3> vertices = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  EXPECT_EQ(prepareBody(vertices, "m.obj", 1e-7).rounding, 1e-7);
  EXPECT_THROW(prepareBody(vertices, "m.obj", -1.0), std::invalid_argument);
  try {
    prepareBody(vertices, "m.obj", 2e9);
    FAIL() << "a 2e9 m rounding was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("m.obj: ", 0), 0u) << e.what();
  }
}

TEST(FitInputRoundingBound, TheFitGrowsByTheBoundExactly) {
  const std::vector<Vec3> vertices = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(),
                                      Vec3(0.3, 0.3, 0.3)};
  const FittedBody plain = fitBody(prepareBody(vertices, "t"), "t", quickFit(1));
  const FittedBody grown = fitBody(prepareBody(vertices, "t", 1e-6), "t", quickFit(1));
  EXPECT_EQ(plain.shape.points(), grown.shape.points());
  EXPECT_GE(grown.shape.radius(), plain.shape.radius() + 1e-6);
  EXPECT_LE(grown.shape.radius(), plain.shape.radius() + 1e-6 + 1e-15);
  EXPECT_EQ(grown.stats.input_rounding, 1e-6);
  EXPECT_EQ(fitJson(grown.stats).at("input_rounding"), 1e-6);
}

}  // namespace
}  // namespace ssch::fit
