// The rounding budget (core/include/ssch/rounding.hpp) under exact arithmetic: 10,000 random
// checker cycles on short chains with near-touching configurations, large offsets and scales
// from 1e-3 to 1e2 m. Built twice: as sweep_rounding_exact_test (the budget on: no violation may
// occur) and as sweep_rounding_unbudgeted_test (core's sweep, GJK and checker compiled with
// SSCH_ROUNDING_BUDGET=0: the same oracles must find violations, which shows the test has teeth).
//
// What is exact. The model's doubles are exact numbers; the truth is the motion they describe.
// A sampled configuration is realised by EXACT RATIONAL ROTATIONS:
//   * a revolute joint with double axis a at angle theta: the quaternion (w, a) with w a
//     double-double near |a| cot(theta / 2), i.e. the rotation by theta' = 2 atan2(|a|, w) about
//     exactly a / |a|; theta' (mod 2 pi, shifted next to theta) is certified to lie in the
//     checker's interval [lo, hi] by MPFR at 256 bits, with a margin of 2^-200 (|theta| + 8) that
//     covers MPFR's own rounding. Targets are moved 2^-96 (1 + |lo| + |hi|) inside the interval,
//     so corners are hit to about 1e-29 rad;
//   * a prismatic joint: the shift c a with c a double-double near theta / |a|, theta' = c |a|
//     certified in [lo, hi] the same way;
//   * a fixed origin Rz(yaw) Ry(pitch) Rx(roll) (irrational for any double rpy but 0): the
//     quaternion product qz qy qx evaluated in MPFR and rounded to double-doubles. Its rotation
//     differs from the true one by less than 4 * 2^-105 (1e-31) in the operator norm, so an image
//     point X' differs from the true X by less than 1e-31 |X| per origin (later exact rotations
//     keep that distance). Each point carries the bound delta = sum of 1e-30 |X| over its
//     origins, and every check below is made stricter by it.
// Points are kept as homogeneous Gmpzf vectors (y, d), X = y / d, so every rotation M(q) / |q|^2
// stays exact without division.
//
// Checks, decided exactly (a cheap certificate in doubles with a rigorous error bound first;
// exact GJK on Gmpzf, oracle/exact_points.hpp, whenever it cannot decide):
//   * containment: for every body point p and every swept volume V(r'; P') of its chain (the
//     body itself excepted), d(X, conv P') + delta <= r' - r_body;
//   * distance: d(conv A, conv B) - ra - rb - delta >= the checker's reported lower bound for
//     the pair when it is positive, at every sampled configuration.
// Near-touching configurations: each joint takes a value where the paper's operator touches the
// arc or segment it bounds (circ1: the ends; circ2: the ends and the middle; circS: the tangent
// points lo + 2 s da; full circles: the polygon's tangent points or any angle; trans: the ends),
// or a random value. Every second cycle runs in real-time mode (the cycle before, then this one:
// the bound comes through eq. 30-31). Half the cycles have zero latency and velocity (nearly static
// intervals, so the pair's bound is tight against the exact distance of two bodies placed
// 1e-9..1e-3 of their scale apart).
#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "oracle/exact_points.hpp"
#include "ssch/checker.hpp"
#include "ssch/gjk.hpp"
#include "ssch/kinematics.hpp"
#include "ssch/model_json.hpp"
#include "ssch/point_distance.hpp"
#include "ssch/rounding.hpp"
#include "ssch/sweep.hpp"
#include "ssch/trajectory.hpp"
#include "support/source_dir.hpp"
#include "test_random.hpp"

namespace ssch {
namespace {

using ET = CGAL::Gmpzf;
using oracle::ExactPoint;
using Kind = SweepOperator::Kind;
constexpr double kPi = std::numbers::pi;
constexpr double kU = 0x1p-53;
// The unbudgeted build runs fewer (its violations need the slower exact path), and the
// sanitizer build (CI's second pass, where Gmpzf's inline code is instrumented) a fifth of each;
// SSCH_ROUNDING_SWEEPS sets the count for a full run.
#ifdef __SANITIZE_ADDRESS__
constexpr int kSanitizerShare = 5;
#else
constexpr int kSanitizerShare = 1;
#endif
constexpr int kDefaultSweeps = (SSCH_ROUNDING_BUDGET ? 10000 : 1500) / kSanitizerShare;
constexpr int kConfigurations = 3;      // per cycle
constexpr double kOriginDelta = 1e-30;  // per origin, times |X|
constexpr mpfr_prec_t kBits = 256;

// ---------------------------------------------------------------------------------------------
// MPFR scalars (RAII) and double-double rounding.

class Big {
 public:
  Big() {
    mpfr_init2(v_, kBits);
    mpfr_set_zero(v_, 1);
  }
  explicit Big(double x) : Big() { mpfr_set_d(v_, x, MPFR_RNDN); }
  Big(const Big& o) : Big() { mpfr_set(v_, o.v_, MPFR_RNDN); }
  Big& operator=(const Big& o) {
    mpfr_set(v_, o.v_, MPFR_RNDN);
    return *this;
  }
  ~Big() { mpfr_clear(v_); }
  mpfr_ptr get() { return v_; }
  mpfr_srcptr get() const { return v_; }
  double toDouble() const { return mpfr_get_d(v_, MPFR_RNDN); }

 private:
  mpfr_t v_;
};

using MpfrOperation = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t);
Big apply(MpfrOperation operation, const Big& a, const Big& b) {
  Big r;
  operation(r.get(), a.get(), b.get(), MPFR_RNDN);
  return r;
}
Big add(const Big& a, const Big& b) {
  return apply(mpfr_add, a, b);
}
Big sub(const Big& a, const Big& b) {
  return apply(mpfr_sub, a, b);
}
Big mul(const Big& a, const Big& b) {
  return apply(mpfr_mul, a, b);
}
Big div(const Big& a, const Big& b) {
  return apply(mpfr_div, a, b);
}
Big bigPi() {
  Big r;
  mpfr_const_pi(r.get(), MPFR_RNDN);
  return r;
}
Big norm(const Vec3& a) {
  Big r = add(add(mul(Big(a.x()), Big(a.x())), mul(Big(a.y()), Big(a.y()))),
              mul(Big(a.z()), Big(a.z())));
  mpfr_sqrt(r.get(), r.get(), MPFR_RNDN);
  return r;
}

// x rounded to a double-double hi + lo (|x - hi - lo| <= 2^-106 |x|), as an exact Gmpzf.
ET doubleDouble(const Big& x) {
  const double hi = x.toDouble();
  const double lo = sub(x, Big(hi)).toDouble();
  return ET(hi) + ET(lo);
}

Big toBig(const ET& x) {
  // A Gmpzf is m 2^e; MPFR takes it exactly at kBits (test values stay far below 256 bits).
  Big r;
  mpfr_set_z(r.get(), x.man(), MPFR_RNDN);
  mpfr_mul_2si(r.get(), r.get(), x.exp(), MPFR_RNDN);
  return r;
}

// ---------------------------------------------------------------------------------------------
// Exact rational motions on homogeneous points.

struct Quaternion {
  ET w{1}, x{0}, y{0}, z{0};
};

// M(q) / |q|^2 is the exact rotation of q / |q|; M is stored with n = |q|^2.
struct ExactRotation {
  std::array<std::array<ET, 3>, 3> m;
  ET n{1};
  bool identity = true;
};

ExactRotation rotationOf(const Quaternion& q) {
  ExactRotation r;
  r.identity = false;
  const ET ww = q.w * q.w, xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const ET two(2);
  r.n = ww + xx + yy + zz;
  r.m[0] = {ww + xx - yy - zz, two * (q.x * q.y - q.w * q.z), two * (q.x * q.z + q.w * q.y)};
  r.m[1] = {two * (q.x * q.y + q.w * q.z), ww - xx + yy - zz, two * (q.y * q.z - q.w * q.x)};
  r.m[2] = {two * (q.x * q.z - q.w * q.y), two * (q.y * q.z + q.w * q.x), ww - xx - yy + zz};
  return r;
}

struct Homogeneous {
  ExactPoint y;  // X = y / d
  ET d{1};
  /// Bound on |X - X_true| from the origins' rational approximations (1e-31 |X| each, with a
  /// factor 10 to spare for the double evaluation of |X| here).
  double delta = 0.0;
};

void rotate(Homogeneous& h, const ExactRotation& r) {
  if (r.identity) return;
  ExactPoint y;
  for (int i = 0; i < 3; ++i) y[i] = r.m[i][0] * h.y[0] + r.m[i][1] * h.y[1] + r.m[i][2] * h.y[2];
  h.y = y;
  h.d = h.d * r.n;
}

void translate(Homogeneous& h, const ExactPoint& t) {
  for (int i = 0; i < 3; ++i) h.y[i] = h.y[i] + t[i] * h.d;
}

// num / den as a double (den != 0) without overflow: the mantissa/exponent split of both.
double ratio(const ET& num, const ET& den) {
  const std::pair<double, long> n = num.to_double_exp();
  const std::pair<double, long> d = den.to_double_exp();
  return std::ldexp(n.first / d.first, static_cast<int>(n.second - d.second));
}

Vec3 approx(const Homogeneous& h) {
  return {ratio(h.y[0], h.d), ratio(h.y[1], h.d), ratio(h.y[2], h.d)};
}

// Half-angle quaternion product (Hamilton), for the origin's qz qy qx in MPFR.
struct BigQuaternion {
  Big w, x, y, z;
};
BigQuaternion multiply(const BigQuaternion& a, const BigQuaternion& b) {
  BigQuaternion r;
  r.w = sub(sub(mul(a.w, b.w), mul(a.x, b.x)), add(mul(a.y, b.y), mul(a.z, b.z)));
  r.x = add(add(mul(a.w, b.x), mul(a.x, b.w)), sub(mul(a.y, b.z), mul(a.z, b.y)));
  r.y = add(add(mul(a.w, b.y), mul(a.y, b.w)), sub(mul(a.z, b.x), mul(a.x, b.z)));
  r.z = add(add(mul(a.w, b.z), mul(a.z, b.w)), sub(mul(a.x, b.y), mul(a.y, b.x)));
  return r;
}
BigQuaternion elementary(double angle, int axis) {
  BigQuaternion q;
  Big half(angle);
  mpfr_div_2ui(half.get(), half.get(), 1, MPFR_RNDN);
  mpfr_cos(q.w.get(), half.get(), MPFR_RNDN);
  Big s;
  mpfr_sin(s.get(), half.get(), MPFR_RNDN);
  (axis == 0 ? q.x : axis == 1 ? q.y : q.z) = s;
  return q;
}

// The origin's rotation as an exact rational rotation within 1e-31 of Rz Ry Rx (identity for 0).
ExactRotation originRotation(const Vec3& rpy) {
  if (rpy == Vec3::Zero()) return ExactRotation{};
  const BigQuaternion q =
      multiply(multiply(elementary(rpy.z(), 2), elementary(rpy.y(), 1)), elementary(rpy.x(), 0));
  return rotationOf({doubleDouble(q.w), doubleDouble(q.x), doubleDouble(q.y), doubleDouble(q.z)});
}

// theta' (exact angle of the realised motion, in MPFR) lies in [lo, hi] with MPFR's margin.
bool certifiedInside(const Big& theta, double lo, double hi) {
  Big margin(std::ldexp(std::abs(theta.toDouble()) + 8.0, -200));
  return mpfr_cmp_d(sub(theta, margin).get(), lo) >= 0 &&
         mpfr_cmp_d(add(theta, margin).get(), hi) <= 0;
}

// The exact motion of a joint realising (close to) `target` inside [lo, hi]; false if the
// certificate failed (counted; never seen).
struct ExactMotion {
  ExactRotation rotation;
  ExactPoint shift{ET(0), ET(0), ET(0)};
};

bool jointMotion(const Joint& joint, const Big& target_in, double lo, double hi, ExactMotion& out) {
  // Move the target 2^-96 (1 + |lo| + |hi|) inside.
  const double inset = std::ldexp(1.0 + std::abs(lo) + std::abs(hi), -96);
  Big target = target_in;
  if (hi - lo <= 2 * inset) {
    target = div(add(Big(lo), Big(hi)), Big(2.0));
  } else {
    const Big low = add(Big(lo), Big(inset));
    const Big high = sub(Big(hi), Big(inset));
    if (mpfr_cmp(target.get(), low.get()) < 0) target = low;
    if (mpfr_cmp(target.get(), high.get()) > 0) target = high;
  }
  const Vec3& a = joint.axis;
  const Big length = norm(a);
  out = ExactMotion{};
  if (joint.type == JointType::kPrismatic) {
    const ET c = doubleDouble(div(target, length));
    for (int i = 0; i < 3; ++i) out.shift[i] = c * ET(a[i]);
    return certifiedInside(mul(toBig(c), length), lo, hi);
  }
  Big half = target;
  mpfr_div_2ui(half.get(), half.get(), 1, MPFR_RNDN);
  Big s, c;
  mpfr_sin_cos(s.get(), c.get(), half.get(), MPFR_RNDN);
  const Big two_pi = mul(bigPi(), Big(2.0));
  Big angle;  // the exact rotation angle in [0, 2 pi)
  if (mpfr_cmpabs(s.get(), Big(std::ldexp(1.0, -200)).get()) <= 0) {
    mpfr_set_d(angle.get(), 0.0, MPFR_RNDN);  // identity
  } else {
    const ET w = doubleDouble(div(mul(length, c), s));
    out.rotation = rotationOf({w, ET(a.x()), ET(a.y()), ET(a.z())});
    mpfr_atan2(angle.get(), length.get(), toBig(w).get(), MPFR_RNDN);
    mpfr_mul_2ui(angle.get(), angle.get(), 1, MPFR_RNDN);
  }
  // Shift by 2 pi k next to the target.
  Big k = div(sub(target, angle), two_pi);
  mpfr_round(k.get(), k.get());
  return certifiedInside(add(angle, mul(k, two_pi)), lo, hi);
}

// ---------------------------------------------------------------------------------------------
// The exact decisions.

struct Counts {
  long sweeps = 0;
  long realtime = 0;  // of which in real-time mode (two cycles, eq. 30-31)
  long configurations = 0;
  long skipped = 0;  // angle certificates that failed (expected 0)
  long containment = 0;
  long containment_exact = 0;
  long near_touching = 0;  // exact slack below 1e3 u (|X| + max |P'|)
  long containment_violations = 0;
  long pairs = 0;
  long pairs_exact = 0;
  long pair_tight = 0;  // bound within 1e3 u (|A| + |B|) of the exact distance
  long distance_violations = 0;
  double min_slack_ulps = 1e300;  // smallest exact containment slack, in u (|X| + max |P'|)
  int max_volume_points = 0;
};

double maxNorm(std::span<const Vec3> points) {
  double m = 0.0;
  for (const Vec3& p : points) m = std::max(m, p.norm());
  return m;
}

// Is d(X, conv hull) <= r_out - r_in - x.delta? Returns the verdict; counts the work.
bool contained(const Homogeneous& x, std::span<const Vec3> hull, double r_out, double r_in,
               Counts& counts) {
  ++counts.containment;
  const Vec3 xa = approx(x);
  const double hull_norm = maxNorm(hull);
  const double scale = xa.norm() + hull_norm;
  // Certificate in doubles: a convex combination c of the hull points (weights from
  // ssch::pointDistance, only a proposal) with |X - c| <= budget. Rigorous error terms: X's
  // rounding (to_double and the quotient, 8 u |X|), c's (n + 4) u max |P'|, |xa - c| 4 u each,
  // r_out - r_in one u.
  const PointDistance pd = pointDistance({hull, 0.0}, xa);
  Vec3 c = Vec3::Zero();
  double sum = 0.0;
  for (int k = 0; k < pd.count; ++k) {
    const double w = std::max(pd.weight[k], 0.0);
    c += w * hull[pd.index[k]];
    sum += w;
  }
  const double budget = r_out - r_in;
  if (sum > 0.0) {
    c /= sum;
    const double error = 16 * kU * xa.norm() + 2 * (hull.size() + 8) * kU * hull_norm +
                         8 * kU * (xa.norm() + c.norm()) + 4 * kU * (r_out + r_in);
    const double distance = (xa - c).norm();
    if (distance + error + x.delta <= budget) {
      counts.near_touching += (budget - distance) < 1e3 * kU * scale;
      return true;
    }
  }
  ++counts.containment_exact;
  std::vector<ExactPoint> scaled;
  scaled.reserve(hull.size());
  for (const Vec3& p : hull) scaled.push_back({ET(p.x()) * x.d, ET(p.y()) * x.d, ET(p.z()) * x.d});
  const oracle::ExactSquaredDistance d2 = oracle::exactSquaredHullDistance(scaled, {x.y});
  // d(X, conv P) = sqrt(num / den) / d; inside iff num <= (b d)^2 den with b = budget - delta.
  const ET b = ET(r_out) - ET(r_in) - ET(x.delta);
  const double distance = std::sqrt(ratio(d2.num, d2.den * x.d * x.d));
  const double slack = (budget - distance) / (kU * scale);
  counts.min_slack_ulps = std::min(counts.min_slack_ulps, slack);
  counts.near_touching += std::abs(budget - distance) < 1e3 * kU * scale;
  if (b < ET(0)) return false;
  return d2.num <= b * b * x.d * x.d * d2.den;
}

// Is d(conv A, conv B) - ra - rb - delta >= bound (> 0)?
bool boundHolds(const std::vector<Homogeneous>& a, const std::vector<Vec3>& b, double ra, double rb,
                double bound, Counts& counts) {
  ++counts.pairs;
  std::vector<Vec3> pa;
  for (const Homogeneous& h : a) pa.push_back(approx(h));
  const double na = maxNorm(pa);
  const double nb = maxNorm(b);
  // Certificate in doubles: the support-plane bound along the double GJK's direction v,
  // min_b v.b - max_a v.a over |v|, each dot product within 4 u |v| |x| plus X's 16 u |X|.
  const GjkResult g = gjkDistance({pa, 0.0}, {b, 0.0});
  const Vec3 v = g.closest_b - g.closest_a;
  double delta = 0.0;
  for (const Homogeneous& h : a) delta = std::max(delta, h.delta);
  const double need = bound + ra + rb + delta;
  if (v.norm() > 0.0) {
    double max_a = -1e300, min_b = 1e300;
    for (const Vec3& p : pa) max_a = std::max(max_a, p.dot(v));
    for (const Vec3& p : b) min_b = std::min(min_b, p.dot(v));
    const double lower = (min_b - max_a) / v.norm() - 24 * kU * (na + nb);
    if (lower >= need * (1 + 4 * kU)) {
      counts.pair_tight += lower - need < 1e3 * kU * (na + nb);
      return true;
    }
  }
  ++counts.pairs_exact;
  // Common denominator: A_k = y_k d_b (d_b = 1 for B) over d_a, B_k = b_k d_a.
  const ET& d = a.front().d;
  std::vector<ExactPoint> ea, eb;
  for (const Homogeneous& h : a) ea.push_back(h.y);
  for (const Vec3& p : b) eb.push_back({ET(p.x()) * d, ET(p.y()) * d, ET(p.z()) * d});
  const oracle::ExactSquaredDistance d2 = oracle::exactSquaredHullDistance(ea, eb);
  const double distance = std::sqrt(ratio(d2.num, d2.den * d * d));
  counts.pair_tight += std::abs(distance - need) < 1e3 * kU * (na + nb);
  const ET s = ET(bound) + ET(ra) + ET(rb) + ET(delta);
  return d2.num >= s * s * d * d * d2.den;  // d >= s (s > 0)
}

// ---------------------------------------------------------------------------------------------
// Random near-touching cycles.

double logUniform(test::Random& random, double lo, double hi) {
  return std::exp(random.uniform(std::log(lo), std::log(hi)));
}

SweepOperator randomOperator(test::Random& random, bool prismatic, int budget) {
  if (prismatic) {
    return budget >= 2 && random.unit() < 0.5 ? SweepOperator{Kind::kTrans2, 0}
                                              : SweepOperator{Kind::kTrans1, 0};
  }
  const double u = random.unit();
  if (u < 0.35 && budget >= 3) return {Kind::kCircS, random.integer(1, std::min(4, budget - 2))};
  if (u < 0.7 && budget >= 2) return {Kind::kCirc2, 0};
  return {Kind::kCirc1, 0};
}

struct Cycle {
  Model model;
  CheckerSettings settings;
  std::vector<double> q, qd;
  bool tight = false;  // nearly static: the pair bound is tight
};

// A chain root -> f1 -> ... -> fn; body "a" on fn (or a middle frame), body "b" on the root,
// placed near-touching a after the checker's first look at the geometry.
Cycle randomCycle(test::Random& random) {
  Cycle c;
  Model& m = c.model;
  m.name = "rounding";
  Frame root;
  root.name = "world";
  m.frames.push_back(root);
  const double offset = logUniform(random, 1e-3, 1e2);  // size of origins and positions
  const double scale = logUniform(random, 1e-3, 1e2);   // size of the bodies
  const int joints = random.integer(1, 5);
  int product = 1;
  for (int j = 0; j < joints + random.integer(0, 1); ++j) {
    Frame f;
    f.name = "f" + std::to_string(j + 1);
    f.parent = m.frames.back().name;
    f.origin.xyz = offset * random.inBox(1.0);
    if (random.unit() < 0.6) f.origin.rpy = random.inBox(kPi);
    if (j < joints) {  // else one fixed frame at the end
      Joint joint;
      joint.name = "j" + std::to_string(j + 1);
      const double t = random.unit();
      joint.type = t < 0.55  ? JointType::kRevolute
                   : t < 0.8 ? JointType::kContinuous
                             : JointType::kPrismatic;
      joint.axis = random.unit() < 0.3 ? Vec3::UnitZ() : Vec3(random.onSphere());
      joint.lower = -3;
      joint.upper = 3;
      if (joint.type == JointType::kPrismatic) {
        joint.lower = -offset;
        joint.upper = offset;
      }
      joint.velocity = 1;
      joint.sweep = randomOperator(random, joint.type == JointType::kPrismatic, 16 / product);
      product *= sweepMultiplier(joint.sweep);
      f.joint = joint;
    }
    m.frames.push_back(f);
  }
  const auto body = [&](const std::string& name, const std::string& frame, int points) {
    Body b;
    b.name = name;
    b.frame = frame;
    std::vector<Vec3> p;
    const Vec3 centre = offset * random.inBox(1.0);
    for (int i = 0; i < points; ++i) p.push_back(centre + scale * random.inBox(0.5));
    b.shape = Ssch(p, random.unit() < 0.2 ? 0.0 : scale * random.uniform(0, 0.3));
    return b;
  };
  const int a_frame = random.unit() < 0.8
                          ? static_cast<int>(m.frames.size()) - 1
                          : random.integer(1, static_cast<int>(m.frames.size()) - 1);
  m.bodies.push_back(body("a", m.frames[a_frame].name, random.integer(1, 3)));
  m.bodies.push_back(body("b", "world", random.integer(1, 2)));

  c.tight = random.unit() < 0.5;
  c.settings.intervals.latency = c.tight ? 0.0 : random.uniform(0.002, 0.03);
  c.settings.intervals.default_acceleration = random.uniform(1, 20);
  c.settings.intervals.default_deceleration = random.uniform(1, 20);
  for (const Frame& f : m.frames) {
    if (!f.joint) continue;
    const bool prismatic = f.joint->type == JointType::kPrismatic;
    // Continuous joints anywhere up to 1e4 rad (a wrist spinning for half an hour): the angle
    // arithmetic then rounds by u |q|, which circ2 and circS must cover (rounding.hpp).
    const double sign = random.unit() < 0.5 ? -1.0 : 1.0;
    c.q.push_back(f.joint->type == JointType::kContinuous ? sign * logUniform(random, 1e-2, 1e4)
                  : prismatic                             ? random.uniform(-0.5, 0.5) * offset
                                                          : random.uniform(-3, 3));
    const double qd = prismatic ? offset * random.uniform(-1, 1) : random.uniform(-8, 8);
    c.qd.push_back(c.tight ? 0.0 : qd);
    if (f.joint->type == JointType::kRevolute) {  // keep q inside the limits
      c.q.back() = std::clamp(c.q.back(), -2.9, 2.9);
    }
    if (prismatic) c.q.back() = std::clamp(c.q.back(), -0.9 * offset, 0.9 * offset);
  }
  return c;
}

// Values of a joint where its operator's bound touches the motion (see the file comment).
std::vector<Big> touchingValues(const Joint& joint, const Interval& i) {
  std::vector<Big> v = {Big(i.lo), Big(i.hi)};
  if (joint.type == JointType::kPrismatic) return v;
  const double width = i.hi - i.lo;
  const Big lo(i.lo);
  const Big w = sub(Big(i.hi), lo);
  if (joint.sweep.kind == Kind::kCircS) {
    const int n = joint.sweep.segments;
    if (width / (2.0 * n) <= kPi / 3) {
      for (int s = 1; s < n; ++s) v.push_back(add(lo, div(mul(w, Big(s)), Big(n))));
    } else {  // the regular (n+2)-gon's tangent points (2k + 1) pi / (n + 2), inside [lo, hi]
      const Big step = div(mul(bigPi(), Big(2.0)), Big(n + 2.0));
      Big k = div(lo, step);
      mpfr_floor(k.get(), k.get());
      for (int t = 0; t < n + 3; ++t) {
        const Big x = mul(add(k, Big(t + 0.5)), step);
        if (mpfr_cmp_d(x.get(), i.lo) >= 0 && mpfr_cmp_d(x.get(), i.hi) <= 0) v.push_back(x);
      }
    }
  } else if (joint.sweep.kind == Kind::kCirc2 && width < kPi) {
    v.push_back(add(lo, div(w, Big(2.0))));
  }
  return v;
}

void runCycle(int index, std::uint64_t seed, Counts& counts) {
  test::Random random(seed);
  Cycle c = randomCycle(random);
  // Place b near-touching a: first look at a in the world frame at q, then put b's first point
  // just beyond a's support point in a random direction, its others behind it.
  {
    validateModel(c.model, "rounding");
    const Kinematics k(c.model);
    std::vector<Pose> world(k.frameCount());
    k.worldPoses(c.q, world);
    const Body& a = c.model.bodies[0];
    const Pose& pose = world[k.frameIndex(a.frame)];
    const Vec3 n = random.onSphere();
    Vec3 support = pose * a.shape.points()[0];
    for (const Vec3& p : a.shape.points()) {
      if ((pose * p).dot(n) > support.dot(n)) support = pose * p;
    }
    Body& b = c.model.bodies[1];
    const double size = a.shape.radius() + b.shape.radius() + maxNorm(a.shape.points()) * 1e-3;
    const double gap = (random.unit() < 0.1 ? -1.0 : 1.0) * size * logUniform(random, 1e-9, 1e-3);
    const Vec3 first = support + (a.shape.radius() + b.shape.radius() + gap) * n;
    std::vector<Vec3> points = {first};
    for (std::size_t i = 1; i < b.shape.size(); ++i) {
      Vec3 d = random.onSphere();
      if (d.dot(n) < 0) d = -d;
      points.push_back(first + size * d);
    }
    b.shape = Ssch(points, b.shape.radius());
  }
  Checker checker(c.model, c.settings);
  if (index % 2 == 0) {
    checker.cycle(c.q, c.qd, CheckMode::kPlain);
  } else {
    // Real-time mode: a cycle 10 ms earlier, then this one, so the bound is last cycle's carried
    // over by eq. 30-31 (with their rounding allowance) and improved by GJK iterations.
    std::vector<double> before = c.q;
    for (std::size_t j = 0; j < before.size(); ++j) before[j] -= 0.01 * c.qd[j];
    checker.cycle(before, c.qd, CheckMode::kRealtime);
    checker.cycle(c.q, c.qd, CheckMode::kRealtime);
    ++counts.realtime;
  }
  ++counts.sweeps;
  const Kinematics& k = checker.kinematics();
  const Model& model = checker.model();
  const std::span<const Interval> intervals = checker.frameIntervals();
  const std::vector<SweptVolume>& volumes = checker.sweptVolumes();
  std::vector<std::vector<int>> chains(model.bodies.size());
  for (std::size_t v = 0; v < volumes.size(); ++v) {
    chains[volumes[v].body].push_back(static_cast<int>(v));
    counts.max_volume_points =
        std::max(counts.max_volume_points, static_cast<int>(volumes[v].count));
  }
  ASSERT_EQ(checker.pairs().size(), 1u);
  const BodyPair& pair = checker.pairs()[0];
  const double bound = checker.bound(0);

  std::vector<ExactRotation> origins(k.frameCount());
  std::vector<ExactPoint> translations(k.frameCount());
  for (int f = 0; f < k.frameCount(); ++f) {
    origins[f] = originRotation(k.frame(f).origin.rpy);
    const Vec3& t = k.frame(f).origin.xyz;
    translations[f] = {ET(t.x()), ET(t.y()), ET(t.z())};
  }
  for (int config = 0; config < kConfigurations; ++config) {
    // Each joint: a touching value (corners included) or, a quarter of the time, a random one.
    std::vector<ExactMotion> motion(k.frameCount());
    bool certified = true;
    for (int f = 0; f < k.frameCount(); ++f) {
      const auto& joint = k.frame(f).joint;
      if (!joint) continue;
      const Interval& i = intervals[f];
      const std::vector<Big> touching = touchingValues(*joint, i);
      const Big value = random.unit() < 0.25
                            ? add(Big(i.lo), mul(sub(Big(i.hi), Big(i.lo)), Big(random.unit())))
                            : touching[random.integer(0, static_cast<int>(touching.size()) - 1)];
      certified = certified && jointMotion(*joint, value, i.lo, i.hi, motion[f]);
    }
    if (!certified) {
      ++counts.skipped;
      continue;
    }
    ++counts.configurations;
    std::vector<Homogeneous> placed_a;
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const Ssch& shape = model.bodies[b].shape;
      for (const Vec3& p : shape.points()) {
        Homogeneous x{{ET(p.x()), ET(p.y()), ET(p.z())}, ET(1)};
        for (std::size_t step = 0; step < chains[b].size(); ++step) {
          const int v = chains[b][step];
          if (step > 0) {  // the frame below: its joint's motion, then its origin
            const int f = volumes[chains[b][step - 1]].frame;
            rotate(x, motion[f].rotation);
            translate(x, motion[f].shift);
            rotate(x, origins[f]);
            if (!origins[f].identity) x.delta += kOriginDelta * (approx(x).norm() + 1e-300);
            translate(x, translations[f]);
          }
          ASSERT_LT(approx(x).norm(), 1e4);
          if (step == 0) continue;  // the body itself
          const SschView view = checker.sweptVolume(v);
          if (!contained(x, view.points, view.radius, shape.radius(), counts)) {
            if (++counts.containment_violations <= 3 && rounding::kOn) {
              ADD_FAILURE() << "cycle " << index << " body " << b << " volume " << v
                            << ": an exact point lies outside the swept volume";
            }
          }
        }
        if (static_cast<int>(b) == pair.body_a) placed_a.push_back(x);
      }
    }
    if (bound > 0.0) {
      const std::vector<Vec3>& b_points = model.bodies[pair.body_b].shape.points();
      if (!boundHolds(placed_a, b_points, model.bodies[pair.body_a].shape.radius(),
                      model.bodies[pair.body_b].shape.radius(), bound, counts)) {
        if (++counts.distance_violations <= 3 && rounding::kOn) {
          ADD_FAILURE() << "cycle " << index << ": reported bound " << bound
                        << " exceeds the exact distance";
        }
      }
    }
  }
}

TEST(SweepRoundingExact, NearTouchingSweepsAreExactSupersetsAndBoundsHold) {
  const char* env = std::getenv("SSCH_ROUNDING_SWEEPS");
  const int sweeps = env ? std::atoi(env) : kDefaultSweeps;
  Counts counts;
  for (int i = 0; i < sweeps; ++i) {
    runCycle(i, 70000 + i, counts);
    if (HasFatalFailure()) return;
  }
  std::printf(
      "[ rounding ] budget %s: %ld sweeps (%ld real-time), %ld configurations (%ld skipped), "
      "%ld containment checks (%ld exact, %ld within 1e3 u of the boundary, min exact slack "
      "%.3g u), %ld containment violations; %ld positive pair bounds (%ld exact, %ld within 1e3 "
      "u), %ld "
      "distance violations; largest volume %d points\n",
      rounding::kOn ? "on" : "OFF", counts.sweeps, counts.realtime, counts.configurations,
      counts.skipped, counts.containment, counts.containment_exact, counts.near_touching,
      counts.min_slack_ulps, counts.containment_violations, counts.pairs, counts.pairs_exact,
      counts.pair_tight, counts.distance_violations, counts.max_volume_points);
  EXPECT_EQ(counts.sweeps, sweeps);
  EXPECT_EQ(counts.skipped, 0);
  EXPECT_GE(counts.configurations, sweeps * kConfigurations);
  if (rounding::kOn) {
    EXPECT_EQ(counts.containment_violations, 0);
    EXPECT_EQ(counts.distance_violations, 0);
  } else {
    // Without the budget the same exact oracles must find both kinds of violation.
    EXPECT_GT(counts.containment_violations, 0);
    EXPECT_GT(counts.distance_violations, 0);
  }
}

// The budget's cost on the sample humanoid: the radius inflation of every swept volume over
// hands-approach.csv (plain mode, the paper's parameters), against the same sweeps with their
// budget terms zeroed (rounding::SweepBudget{}; the final 1 + 8u factor, <= 2e-16 r, stays).
// The points must not change at all: the budget only ever enlarges radii.
TEST(SweepRoundingExact, BudgetCostOnTheSampleHumanoid) {
  if (!rounding::kOn) GTEST_SKIP() << "built without the budget";
  const std::filesystem::path data = ssch::test::sourceDir() / "data/humanoid";
  if (!std::filesystem::exists(data / "model.json")) GTEST_SKIP() << "no " << data;
  CheckerSettings settings;
  settings.intervals.latency = 0.01;
  Checker checker(readModel(data / "model.json"), settings);
  const Kinematics& k = checker.kinematics();
  const Trajectory trajectory = readTrajectory(data / "hands-approach.csv", k);
  const std::vector<SweptVolume>& volumes = checker.sweptVolumes();
  std::vector<double> inflation;
  std::vector<double> relative;  // inflation / (largest point norm), in units of u
  long point_mismatches = 0;
  for (std::size_t c = 0; c < trajectory.time.size(); ++c) {
    checker.cycle(trajectory.position[c], trajectory.velocity[c], CheckMode::kPlain);
    std::vector<std::vector<Vec3>> points(volumes.size());
    std::vector<double> radius(volumes.size());
    for (std::size_t v = 0; v < volumes.size(); ++v) {
      const SschView view = checker.sweptVolume(static_cast<int>(v));
      const bool first = v == 0 || volumes[v - 1].body != volumes[v].body;
      if (first) {
        points[v].assign(view.points.begin(), view.points.end());
        radius[v] = view.radius;
        continue;
      }
      const int f = volumes[v - 1].frame;
      const Pose origin = originPose(k.frame(f).origin);
      std::uint64_t flops = 0;
      JointSweep sweep =
          k.frame(f).joint
              ? prepareJointSweep(*k.frame(f).joint, checker.frameIntervals()[f], origin, flops)
              : prepareFixed(origin);
      sweep.budget = rounding::SweepBudget{};
      points[v].resize(volumes[v].count);
      radius[v] = applySweep(sweep, points[v - 1], radius[v - 1], 1.0, points[v], flops).radius;
      for (std::size_t i = 0; i < points[v].size(); ++i)
        point_mismatches += points[v][i] != view.points[i];
      inflation.push_back(view.radius - radius[v]);
      relative.push_back(inflation.back() / (kU * maxNorm(view.points)));
    }
  }
  ASSERT_FALSE(inflation.empty());
  EXPECT_EQ(point_mismatches, 0);
  std::vector<double> sorted = inflation;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> sorted_relative = relative;
  std::sort(sorted_relative.begin(), sorted_relative.end());
  std::printf(
      "[ cost     ] %zu cycles, %zu swept volumes (not the bodies themselves): radius inflation "
      "max "
      "%.3g um, median %.3g um, min %.3g um; in units of u max |p|: max %.0f, median %.0f\n",
      trajectory.time.size(), inflation.size(), sorted.back() * 1e6,
      sorted[sorted.size() / 2] * 1e6, sorted.front() * 1e6, sorted_relative.back(),
      sorted_relative[sorted_relative.size() / 2]);
  EXPECT_GT(sorted.front(), 0.0);  // every sweep step pays
  EXPECT_LT(sorted.back(), 1e-9);  // and none more than a nanometre on this robot
}

}  // namespace
}  // namespace ssch
