// Tests of the sweep operators (paper eq. 18, 24-28): closed forms for every operator, and
// containment: every rotated (translated) input point lies within the output SSCH,
// d(T p, conv P') <= r' - r, for densely sampled joint values of the interval.
//
// Oracles: the closed forms below are derived by hand (axis z, a point at radius rho and polar
// angle beta). Containment is certified by oracle/exact_certificate: the rotated point is the
// exact image of the input point under the test's own double matrices (Eigen::AngleAxisd and an
// explicit Rz Ry Rx product), and the certificate (a convex combination of the output points) is
// verified in interval / exact rational arithmetic. ssch::pointDistance only proposes the weights.
#include "ssch/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "oracle/exact_certificate.hpp"
#include "ssch/point_distance.hpp"
#include "support/rpy_matrix.hpp"
#include "test_random.hpp"

namespace ssch {
namespace {

using Kind = SweepOperator::Kind;
using Matrix3 = Eigen::Matrix3d;
constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// ---------------------------------------------------------------------------------------------
// Test-side geometry (independent of ssch's kinematics and sweep code).

Matrix3 rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

Pose pose(const Matrix3& linear, const Vec3& translation) {
  Pose p = Pose::Identity();
  p.linear() = linear;
  p.translation() = translation;
  return p;
}

Joint joint(JointType type, const Vec3& axis, SweepOperator op) {
  static const std::string kName = "joint";  // (a literal assignment trips GCC 12's -Wrestrict)
  Joint j;
  j.name = kName;
  j.type = type;
  j.axis = axis;
  j.lower = -100;
  j.upper = 100;
  j.velocity = 1;
  j.sweep = op;
  return j;
}

Joint revolute(SweepOperator op, const Vec3& axis = Vec3::UnitZ()) {
  return joint(JointType::kRevolute, axis, op);
}

struct Output {
  JointSweep sweep;
  std::vector<Vec3> points;
  double radius = 0.0;
};

Output run(const Joint& j, Interval interval, const Pose& origin, const std::vector<Vec3>& points,
           double radius) {
  Output o;
  std::uint64_t flops = 0;
  o.sweep = prepareJointSweep(j, interval, origin, flops);
  o.points.resize(points.size() * o.sweep.count);
  double norm = 0.0;
  for (const Vec3& p : points) norm = std::max(norm, p.norm());
  const SweepOutput swept = applySweep(o.sweep, points, radius, norm, o.points, flops);
  o.radius = swept.radius;
  for (const Vec3& p : o.points) EXPECT_LE(p.norm(), swept.norm_bound);
  EXPECT_EQ(static_cast<int>(o.points.size()),
            static_cast<int>(points.size()) * sweepMultiplier(j.sweep));
  return o;
}

Vec3 polar(double rho, double angle, double h) {
  return {rho * std::cos(angle), rho * std::sin(angle), h};
}

// Largest (r' - r - expected) / expected seen by expectRadius, for the report.
double g_max_relative_excess = 0.0;

// The rounding budget (rounding.hpp) adds at most about 1500 u (|p| + |t|) per step.
constexpr double kBudget = 4e-13;

// Radius excess over the closed form: 0 <= r' - (r + expected) <= allowance.
void expectRadius(double actual, double r, double expected, double scale) {
  if (expected > 0) {
    g_max_relative_excess = std::max(g_max_relative_excess, (actual - r - expected) / expected);
  }
  EXPECT_GE(actual - r, expected) << "radius below the closed form";
  EXPECT_LE(actual - r - expected, 1e-12 * expected + kBudget * scale) << "radius excess too large";
}

void expectNear(const Vec3& actual, const Vec3& expected, double tol) {
  EXPECT_LE((actual - expected).norm(), tol)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
}

// ---------------------------------------------------------------------------------------------
// Closed forms.

TEST(Sweep, Circ1IsTheChordMidpointWithRadiusRhoSinPhi) {
  test::Random random(201);
  for (int trial = 0; trial < 500; ++trial) {
    const double rho = random.uniform(0.01, 2);
    const double beta = random.uniform(-kPi, kPi);
    const double h = random.uniform(-1, 1);
    const double lo = random.uniform(-10, 10);
    const double width = random.uniform(0, kPi * 0.999);
    const double r = random.uniform(0, 0.2);
    const double phi = width / 2;
    const Output o = run(revolute({Kind::kCirc1, 0}), {lo, lo + width}, Pose::Identity(),
                         {polar(rho, beta, h)}, r);
    ASSERT_EQ(o.points.size(), 1u);
    EXPECT_FALSE(o.sweep.full_circle);
    const double scale = rho + std::abs(h) + r;
    expectNear(o.points[0], polar(rho * std::cos(phi), beta + lo + phi, h), 1e-14 * scale);
    expectRadius(o.radius, r, rho * std::sin(phi), scale);
  }
  std::printf("[ circ1    ] largest radius excess over rho sin(phi): %.3g relative\n",
              g_max_relative_excess);
}

TEST(Sweep, Circ2UsesTheRadialPart) {
  // Eq. 25 with the radial part u of p: points R(lo) p + f R(mid) u and R(hi) p + f R(mid) u,
  // f = (1 - cos phi) / 2, radius f rho.
  test::Random random(202);
  for (int trial = 0; trial < 500; ++trial) {
    const double rho = random.uniform(0.01, 2);
    const double beta = random.uniform(-kPi, kPi);
    const double h = random.uniform(-1, 1);
    const double lo = random.uniform(-10, 10);
    const double width = random.uniform(0, kPi * 0.999);
    const double r = random.uniform(0, 0.2);
    const double phi = width / 2;
    const double f = (1 - std::cos(phi)) / 2;
    const Output o = run(revolute({Kind::kCirc2, 0}), {lo, lo + width}, Pose::Identity(),
                         {polar(rho, beta, h)}, r);
    ASSERT_EQ(o.points.size(), 2u);
    const double scale = rho + std::abs(h) + r;
    const Vec3 shift = polar(f * rho, beta + lo + phi, 0);
    expectNear(o.points[0], polar(rho, beta + lo, h) + shift, 1e-14 * scale);
    expectNear(o.points[1], polar(rho, beta + lo + width, h) + shift, 1e-14 * scale);
    expectRadius(o.radius, r, f * rho, scale);
  }
  std::printf("[ circ2    ] largest radius excess over f rho (with circ1): %.3g relative\n",
              g_max_relative_excess);
}

TEST(Sweep, Circ2MapsAPointOnTheAxisToItself) {
  // The paper's printed eq. 25 adds f p^{1/2} with the whole position vector: a point h a on the
  // axis would move to (1 + f) h a, off the (degenerate) arc. With the radial part it stays put.
  test::Random random(203);
  for (int trial = 0; trial < 200; ++trial) {
    const bool exact_axis = trial % 2 == 0;
    const Vec3 axis = exact_axis ? Vec3::UnitZ() : random.onSphere();
    const double h = random.uniform(-3, 3);
    const Vec3 p = exact_axis ? Vec3(0, 0, h) : Vec3(h * axis);
    const double lo = random.uniform(-5, 5);
    const double width = random.uniform(0.1, kPi * 0.99);
    const double r = random.uniform(0, 0.2);
    const double f = (1 - std::cos(width / 2)) / 2;
    const Output o =
        run(revolute({Kind::kCirc2, 0}, axis), {lo, lo + width}, Pose::Identity(), {p}, r);
    ASSERT_EQ(o.points.size(), 2u);
    for (const Vec3& q : o.points) expectNear(q, p, 8 * kEps * (std::abs(h) + 1e-300));
    // Radius unchanged up to the rounding allowance (rho = 0 up to rounding).
    EXPECT_GE(o.radius, r);
    EXPECT_LE(o.radius - r, kBudget * (std::abs(h) + r));
    // The paper's formula would need the displacement f |h| to be covered; the output does not
    // allow for it, which shows the radial part is what is used.
    if (std::abs(h) > 0.5 && f > 1e-3) {
      EXPECT_LT(o.radius - r, 0.5 * f * std::abs(h));
    }
  }
}

TEST(Sweep, CircSIsATangentPolygonAroundTheArc) {
  test::Random random(204);
  for (int segments = 1; segments <= kMaxCircSegments; ++segments) {
    for (int trial = 0; trial < 60; ++trial) {
      const double rho = random.uniform(0.01, 2);
      const double beta = random.uniform(-kPi, kPi);
      const double h = random.uniform(-1, 1);
      const double lo = random.uniform(-10, 10);
      const double step = random.uniform(0, kPi / 3);  // Delta alpha, within the formula's range
      const double width = 2 * segments * step;
      const double r = random.uniform(0, 0.2);
      const Output o = run(revolute({Kind::kCircS, segments}), {lo, lo + width}, Pose::Identity(),
                           {polar(rho, beta, h)}, r);
      ASSERT_EQ(static_cast<int>(o.points.size()), segments + 2);
      EXPECT_FALSE(o.sweep.full_circle);
      const double scale = rho + std::abs(h) + r;
      const double tol = 1e-14 * (scale + rho / std::cos(step));
      expectNear(o.points[0], polar(rho, beta + lo, h), tol);
      expectNear(o.points[1], polar(rho, beta + lo + width, h), tol);
      for (int s = 0; s < segments; ++s) {
        expectNear(o.points[2 + s], polar(rho / std::cos(step), beta + lo + (2 * s + 1) * step, h),
                   tol);
      }
      EXPECT_GE(o.radius, r);
      EXPECT_LE(o.radius - r, kBudget * scale);
      // The polygon p0, h_0, ..., h_{N-1}, p1 has every edge tangent to the circle: each edge's
      // line is at distance rho from the axis, touching it at lo, lo + 2 da, ..., hi.
      std::vector<Vec3> chain = {o.points[0]};
      for (int s = 0; s < segments; ++s) chain.push_back(o.points[2 + s]);
      chain.push_back(o.points[1]);
      for (std::size_t e = 0; e + 1 < chain.size(); ++e) {
        const Eigen::Vector2d a = chain[e].head<2>();
        const Eigen::Vector2d b = chain[e + 1].head<2>();
        const Eigen::Vector2d touch = polar(rho, beta + lo + 2 * e * step, 0).head<2>();
        if ((b - a).norm() < 1e-9) continue;  // step 0: the polygon collapses to a point
        const Eigen::Vector2d d = (b - a).normalized();
        const double line_distance = std::abs(a.x() * d.y() - a.y() * d.x());
        EXPECT_NEAR(line_distance, rho, 1e-12 * scale);
        EXPECT_NEAR(std::abs((touch - a).x() * d.y() - (touch - a).y() * d.x()), 0.0,
                    1e-12 * scale);
      }
    }
  }
}

TEST(Sweep, Trans1AndTrans2) {
  test::Random random(205);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 axis = trial % 3 == 0 ? Vec3::UnitX() : random.onSphere();
    const Vec3 p = random.inBox(1.5);
    const double lo = random.uniform(-2, 2);
    const double hi = lo + random.uniform(0, 1.5);
    const double r = random.uniform(0, 0.2);
    const double scale = p.norm() + std::abs(lo) + std::abs(hi) + r;
    const Output one = run(joint(JointType::kPrismatic, axis, {Kind::kTrans1, 0}), {lo, hi},
                           Pose::Identity(), {p}, r);
    ASSERT_EQ(one.points.size(), 1u);
    expectNear(one.points[0], p + 0.5 * (lo + hi) * axis, 1e-14 * scale);
    expectRadius(one.radius, r, 0.5 * (hi - lo), scale);
    const Output two = run(joint(JointType::kPrismatic, axis, {Kind::kTrans2, 0}), {lo, hi},
                           Pose::Identity(), {p}, r);
    ASSERT_EQ(two.points.size(), 2u);
    expectNear(two.points[0], p + lo * axis, 1e-14 * scale);
    expectNear(two.points[1], p + hi * axis, 1e-14 * scale);
    expectRadius(two.radius, r, 0.0, scale);
  }
}

TEST(Sweep, FullCircleBounds) {
  test::Random random(206);
  // Thresholds: circ1 / circ2 switch at width pi, circS:N at Delta alpha = pi / 3.
  const Vec3 p = polar(1.0, 0.3, 0.5);
  for (const Kind kind : {Kind::kCirc1, Kind::kCirc2}) {
    EXPECT_FALSE(run(revolute({kind, 0}), {0, std::nextafter(kPi, 0.0)}, Pose::Identity(), {p}, 0)
                     .sweep.full_circle);
    EXPECT_TRUE(run(revolute({kind, 0}), {0, kPi}, Pose::Identity(), {p}, 0).sweep.full_circle);
  }
  for (int n = 1; n <= kMaxCircSegments; ++n) {
    const double edge = 2 * n * (kPi / 3);
    EXPECT_FALSE(run(revolute({Kind::kCircS, n}), {0, 0.999999 * edge}, Pose::Identity(), {p}, 0)
                     .sweep.full_circle);
    EXPECT_TRUE(run(revolute({Kind::kCircS, n}), {0, 1.000001 * edge}, Pose::Identity(), {p}, 0)
                    .sweep.full_circle);
  }
  // Closed form of circ1 / circ2's full circle: every output point is the circle's centre h,
  // radius r + rho.
  for (int trial = 0; trial < 200; ++trial) {
    const double rho = random.uniform(0.01, 2);
    const double h = random.uniform(-1, 1);
    const double r = random.uniform(0, 0.2);
    const double lo = random.uniform(-10, 10);
    const double width = kPi + random.uniform(0, 50);
    const Kind kind = trial % 2 ? Kind::kCirc1 : Kind::kCirc2;
    const Output o =
        run(revolute({kind, 0}), {lo, lo + width}, Pose::Identity(), {polar(rho, 1.0, h)}, r);
    EXPECT_TRUE(o.sweep.full_circle);
    for (const Vec3& q : o.points) expectNear(q, Vec3(0, 0, h), 1e-14 * (rho + std::abs(h)));
    expectRadius(o.radius, r, rho, rho + std::abs(h) + r);
  }
}

TEST(Sweep, FixedOriginTransformsLikeOriginPose) {
  test::Random random(207);
  for (int trial = 0; trial < 300; ++trial) {
    Origin origin;
    origin.xyz = random.inBox(2.0);
    origin.rpy = random.inBox(4.0);
    const Pose core = originPose(origin);
    // The test's own Rz Ry Rx agrees with originPose (the URDF convention).
    EXPECT_LE((test::rpyMatrix(origin.rpy) - core.linear()).cwiseAbs().maxCoeff(), 4 * kEps);
    EXPECT_EQ(core.translation(), origin.xyz);
    const std::vector<Vec3> points = {random.inBox(1), random.inBox(1), random.inBox(1)};
    const double r = random.uniform(0, 0.2);
    const JointSweep s = prepareFixed(core);
    EXPECT_EQ(s.count, 1);
    std::vector<Vec3> out(3);
    std::uint64_t flops = 0;
    double norm = 0.0;
    for (const Vec3& p : points) norm = std::max(norm, p.norm());
    const double r_out = applySweep(s, points, r, norm, out, flops).radius;
    for (int i = 0; i < 3; ++i) {
      expectNear(out[i], core * points[i], 4 * kEps * (points[i].norm() + origin.xyz.norm()));
    }
    EXPECT_GE(r_out, r);
    EXPECT_LE(r_out - r, kBudget * (norm + origin.xyz.norm()));
  }
  // A joint sweep of width 0 folds in its origin the same way.
  Origin origin;
  origin.xyz = Vec3(0.1, -0.2, 0.3);
  origin.rpy = Vec3(0.4, -0.5, 0.6);
  const Vec3 p(0.3, 0.2, -0.1);
  const Output o =
      run(revolute({Kind::kCirc1, 0}, Vec3::UnitY()), {0.7, 0.7}, originPose(origin), {p}, 0.0);
  expectNear(o.points[0], originPose(origin) * (rotation(Vec3::UnitY(), 0.7) * p), 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Containment, certified.

struct Stats {
  long checks = 0;
  long filter = 0;
  long exact = 0;
  long witness = 0;
  long exact_distance = 0;
  long failures = 0;
  double max_ratio = 0.0;        // over all checks with a budget > 0
  double max_ratio_loose = 0.0;  // over checks whose budget exceeds 1e-9 (a real radius term)
};

void check(const oracle::MappedPoints& mp, std::size_t i, const Output& o, double r_in,
           Stats& stats, const std::string& context) {
  const PointDistance pd = pointDistance({o.points, 0.0}, mp.point(i).approx);
  const oracle::ContainmentCertificate c = oracle::certifyContainment(
      mp, i, o.points, o.radius, r_in, std::span<const std::uint32_t>(pd.index.data(), pd.count),
      std::span<const double>(pd.weight.data(), pd.count));
  ++stats.checks;
  switch (c.stage) {
    case oracle::CertificateStage::kFilter:
      ++stats.filter;
      break;
    case oracle::CertificateStage::kExact:
      ++stats.exact;
      break;
    case oracle::CertificateStage::kWitnessFilter:
    case oracle::CertificateStage::kWitnessExact:
      ++stats.witness;
      break;
    case oracle::CertificateStage::kExactDistance:
      ++stats.exact_distance;
      break;
    case oracle::CertificateStage::kFailed:
      break;
  }
  if (c.budget > 0) stats.max_ratio = std::max(stats.max_ratio, c.distance / c.budget);
  if (c.budget > 1e-9)
    stats.max_ratio_loose = std::max(stats.max_ratio_loose, c.distance / c.budget);
  if (!c.ok()) {
    ++stats.failures;
    if (stats.failures <= 5) {
      char line[160];
      std::snprintf(line, sizeof line, "distance %.17g > budget %.17g\n", c.distance, c.budget);
      ADD_FAILURE() << "containment not certified: " << context << "\n"
                    << line << oracle::describeContainmentCase(mp, i, o.points, o.radius, r_in);
    }
  }
}

enum class Width {
  kZero,
  kTiny,
  kSmall,
  kMedium,
  kNearPi,
  kWide,
  kContinuous,
  kNegative,
  kNearCircSLimit
};

Interval randomInterval(test::Random& random, Width w, int segments) {
  double lo = random.uniform(-20, 20);
  double width = 0.0;
  switch (w) {
    case Width::kZero:
      break;
    case Width::kTiny:
      width = std::pow(10.0, random.uniform(-15, -6));
      break;
    case Width::kSmall:
      width = random.uniform(0, 1);
      break;
    case Width::kMedium:
      width = random.uniform(1, kPi - 0.01);
      break;
    case Width::kNearPi: {
      const double d = std::pow(10.0, random.uniform(-12, -3));
      const int pick = random.integer(0, 2);
      width = pick == 0 ? kPi - d : pick == 1 ? kPi : kPi + d;
      break;
    }
    case Width::kWide:
      width = random.uniform(kPi, 2 * kPi);
      break;
    case Width::kContinuous:
      lo = random.uniform(-100, 100);
      width = random.uniform(2 * kPi, 60);
      break;
    case Width::kNegative:
      lo = -random.uniform(0.5, 20);
      width = random.uniform(0, std::min(-lo, 3.0));
      break;
    case Width::kNearCircSLimit: {
      const double edge = 2 * std::max(segments, 1) * kPi / 3;
      width = edge * (1 + random.uniform(-1, 1) * std::pow(10.0, random.uniform(-12, -2)));
      break;
    }
  }
  return {lo, lo + width};
}

std::vector<double> sampleValues(test::Random& random, Interval interval, int count) {
  std::vector<double> values = {interval.lo, interval.hi};
  for (int k = 1; k < count / 2; ++k) {
    values.push_back(interval.lo + interval.width() * k / (count / 2));
  }
  while (static_cast<int>(values.size()) < count) {
    values.push_back(
        std::clamp(interval.lo + interval.width() * random.unit(), interval.lo, interval.hi));
  }
  return values;
}

std::vector<Vec3> randomPoints(test::Random& random, const Vec3& axis, double scale) {
  std::vector<Vec3> points;
  const int n = random.integer(1, 4);
  const Vec3 offset = scale * random.inBox(1.0);
  for (int i = 0; i < n; ++i) {
    const int kind = random.integer(0, 9);
    if (kind == 0) {
      points.push_back(scale * random.uniform(-2, 2) * axis);  // on the axis (up to rounding)
    } else if (kind == 1) {
      points.push_back(scale * (random.uniform(-2, 2) * axis + 1e-9 * random.onSphere()));
    } else {
      points.push_back(offset + scale * random.inBox(0.5));
    }
  }
  return points;
}

void containmentForOperator(SweepOperator op, std::uint64_t seed, int trials_per_width) {
  test::Random random(seed);
  const bool prismatic = op.kind == Kind::kTrans1 || op.kind == Kind::kTrans2;
  const std::vector<Width> widths =
      prismatic ? std::vector<Width>{Width::kZero, Width::kTiny, Width::kSmall, Width::kMedium,
                                     Width::kNegative}
                : std::vector<Width>{Width::kZero,       Width::kTiny,     Width::kSmall,
                                     Width::kMedium,     Width::kNearPi,   Width::kWide,
                                     Width::kContinuous, Width::kNegative, Width::kNearCircSLimit};
  Stats stats;
  long full_circles = 0;
  for (const Width w : widths) {
    for (int trial = 0; trial < trials_per_width; ++trial) {
      const int axis_kind = random.integer(0, 3);
      const Vec3 axis = axis_kind == 0   ? Vec3::UnitZ()
                        : axis_kind == 1 ? Vec3::UnitX()
                                         : Vec3(random.onSphere());
      // Mostly metre scale, sometimes millimetres or tens of metres.
      const double scale = trial % 7 == 3 ? 1e-3 : trial % 7 == 5 ? 30.0 : 1.0;
      const Pose origin = trial % 4 == 0
                              ? Pose::Identity()
                              : pose(test::rpyMatrix(random.inBox(kPi)), scale * random.inBox(1.0));
      const std::vector<Vec3> points = randomPoints(random, axis, scale);
      const double r = trial % 5 == 0 ? 0.0 : scale * random.uniform(0, 0.2);
      const Interval interval = randomInterval(random, w, op.segments);
      const Joint j = joint(prismatic ? JointType::kPrismatic : JointType::kRevolute, axis, op);
      const Output o = run(j, interval, origin, points, r);
      full_circles += o.sweep.full_circle;
      // Full-circle bounds contain the whole circle: sample it all, not only the interval.
      const Interval sampled = o.sweep.full_circle && trial % 2 ? Interval{0.0, 2 * kPi} : interval;
      char context[200];
      std::snprintf(context, sizeof context, "%s width-kind %d trial %d interval [%.17g, %.17g]",
                    toString(op).c_str(), static_cast<int>(w), trial, sampled.lo, sampled.hi);
      for (const double value : sampleValues(random, sampled, 1000)) {
        oracle::AffineMap motion;
        if (prismatic) {
          motion.translation = value * axis;
        } else {
          motion.linear = rotation(axis, value);
        }
        oracle::MappedPoints mp(points);
        mp.apply(motion);
        mp.apply({origin.linear(), origin.translation()});
        for (std::size_t i = 0; i < points.size(); ++i) check(mp, i, o, r, stats, context);
      }
    }
  }
  std::printf(
      "[ %-8s ] %ld checks (filter %ld, exact %ld, witness %ld, exact distance %ld), %ld "
      "full-circle "
      "sweeps, "
      "max slack ratio %.12f (budget > 1e-9: %.12f)\n",
      toString(op).c_str(), stats.checks, stats.filter, stats.exact, stats.witness,
      stats.exact_distance, full_circles, stats.max_ratio, stats.max_ratio_loose);
  EXPECT_EQ(stats.failures, 0);
  EXPECT_GT(stats.checks, 0);
}

TEST(SweepContainment, Circ1) {
  containmentForOperator({Kind::kCirc1, 0}, 301, 14);
}
TEST(SweepContainment, Circ2) {
  containmentForOperator({Kind::kCirc2, 0}, 302, 14);
}
TEST(SweepContainment, CircS1) {
  containmentForOperator({Kind::kCircS, 1}, 303, 10);
}
TEST(SweepContainment, CircS2) {
  containmentForOperator({Kind::kCircS, 2}, 304, 10);
}
TEST(SweepContainment, CircS3) {
  containmentForOperator({Kind::kCircS, 3}, 305, 10);
}
TEST(SweepContainment, CircS5) {
  containmentForOperator({Kind::kCircS, 5}, 306, 8);
}
TEST(SweepContainment, CircS8) {
  containmentForOperator({Kind::kCircS, 8}, 307, 8);
}
TEST(SweepContainment, Trans1) {
  containmentForOperator({Kind::kTrans1, 0}, 308, 14);
}
TEST(SweepContainment, Trans2) {
  containmentForOperator({Kind::kTrans2, 0}, 309, 14);
}

TEST(SweepContainment, TheOracleRejectsAPointOutside) {
  // Sanity of the oracle: shrinking the output radius by a little makes the extreme points of a
  // circ1 sweep fail; the certificate search then reports failure rather than passing.
  const Output o = run(revolute({Kind::kCirc1, 0}), {0, 1}, Pose::Identity(), {polar(1, 0, 0)}, 0);
  oracle::MappedPoints mp({polar(1, 0, 0)});
  oracle::AffineMap motion;
  motion.linear = rotation(Vec3::UnitZ(), 0.0);
  mp.apply(motion);
  const PointDistance pd = pointDistance({o.points, 0.0}, mp.point(0).approx);
  const auto certify = [&](double r_out) {
    return oracle::certifyContainment(mp, 0, o.points, r_out, 0.0,
                                      std::span<const std::uint32_t>(pd.index.data(), pd.count),
                                      std::span<const double>(pd.weight.data(), pd.count));
  };
  EXPECT_TRUE(certify(o.radius).ok());
  EXPECT_FALSE(certify(std::sin(0.5) * (1 - 1e-12)).ok());
}

TEST(SweepContainment, TheOracleDecidesBoundaryCasesExactly) {
  // x = 0.1 * (1, 0, 0) (one map with the double 0.1) against the hull {0}: |x| equals the double
  // 0.1 exactly, so r_out = 0.1 is certified (only exact rationals can decide equality of
  // rounded squares) and the next double below is refused by every stage.
  oracle::MappedPoints mp({Vec3(1, 0, 0)});
  oracle::AffineMap scale;
  scale.linear = 0.1 * Matrix3::Identity();
  scale.translation = Vec3(0, 0, 0);
  mp.apply(scale);
  const std::vector<Vec3> hull = {Vec3::Zero()};
  const std::uint32_t index = 0;
  const double weight = 1.0;
  const auto certify = [&](double r_out, double r_in) {
    return oracle::certifyContainment(mp, 0, hull, r_out, r_in, {&index, 1}, {&weight, 1});
  };
  EXPECT_EQ(certify(0.1, 0.0).stage, oracle::CertificateStage::kExact);
  EXPECT_FALSE(certify(std::nextafter(0.1, 0.0), 0.0).ok());
  EXPECT_TRUE(certify(1.1, 1.0).ok() || 1.1 - 1.0 < 0.1);  // r_out - r_in is taken exactly
  EXPECT_EQ(certify(0.35, 0.25).ok(), 0.35 - 0.25 >= 0.1);
  // A bad candidate (the far vertex) is repaired by the witness search.
  const std::vector<Vec3> segment = {Vec3(-1, 0, 0), Vec3(1, 0, 0)};
  oracle::MappedPoints on({Vec3(0.25, 1e-17, 0)});
  EXPECT_TRUE(
      oracle::certifyContainment(on, 0, segment, 1e-16, 0.0, {&index, 1}, {&weight, 1}).ok());

  // Distance bounds: two points 1 apart, radii 0.25 each: bound 0.5 holds, the next double not.
  oracle::MappedPoints a({Vec3(0, 0, 0)});
  oracle::MappedPoints b({Vec3(1, 0, 0)});
  const oracle::PointEnclosure ea = a.point(0);
  const oracle::PointEnclosure eb = b.point(0);
  EXPECT_TRUE(
      oracle::certifyDistanceBound({&ea, 1}, {&eb, 1}, 0.5, 0.25, 0.25, Vec3(1, 0, 0)).proven);
  EXPECT_FALSE(oracle::certifyDistanceBound({&ea, 1}, {&eb, 1}, std::nextafter(0.5, 1.0), 0.25,
                                            0.25, Vec3(1, 0, 0))
                   .proven);
  // A useless hint falls back to CGAL, which still decides.
  const oracle::DistanceCertificate hinted =
      oracle::certifyDistanceBound({&ea, 1}, {&eb, 1}, 0.4, 0.25, 0.25, Vec3(0, 1, 0));
  EXPECT_TRUE(hinted.proven);
  EXPECT_TRUE(hinted.used_exact);
}

}  // namespace
}  // namespace ssch
