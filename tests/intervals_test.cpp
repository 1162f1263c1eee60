// Tests of the braking intervals (paper eq. 35-37) and the per-frame joint intervals.
//
// Oracles: closed forms derived by hand for the cases below, evaluated in long double, and a
// simulation of admissible braking motions (piecewise-constant acceleration in [-a_max, a_max]
// during the latency, then any deceleration of at least a_B until standstill), integrated
// exactly per piece (positions are quadratics) in long double. Neither uses ssch's formulas.
#include "ssch/intervals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "test_random.hpp"

namespace ssch {
namespace {

using L = long double;

// -------------------------------------------------------------------------------------------
// Closed forms.

TEST(BrakingInterval, StandstillIsSymmetric) {
  // qd = 0: qd+- = +-a t, q+- = q +- (a t^2 / 2 + (a t)^2 / (2 aB)).
  test::Random random(101);
  for (int trial = 0; trial < 500; ++trial) {
    const double q = random.uniform(-5, 5);
    const double a = random.uniform(0.01, 50);
    const double ab = random.uniform(0.01, 50);
    const double t = random.uniform(0, 0.2);
    const Interval r = brakingInterval(q, 0.0, a, ab, t);
    const L half = L(a) * t * t / 2 + (L(a) * t) * (L(a) * t) / (2 * L(ab));
    const L lo = q - half;
    const L hi = q + half;
    const L scale = 1 + std::abs(lo) + std::abs(hi);
    EXPECT_LE(r.lo, lo);
    EXPECT_GE(r.hi, hi);
    EXPECT_LE(lo - r.lo, 1e-14 * scale);
    EXPECT_LE(r.hi - hi, 1e-14 * scale);
  }
}

TEST(BrakingInterval, FastForwardMotionStartsAtQ) {
  // qd >= a t: both qd+- >= 0, the joint never moves backwards: [q, q+] with
  // q+ = q + (qd + a t / 2) t + (qd + a t)^2 / (2 aB). Symmetric for qd <= -a t.
  test::Random random(102);
  for (int trial = 0; trial < 500; ++trial) {
    const double q = random.uniform(-5, 5);
    const double a = random.uniform(0.01, 20);
    const double ab = random.uniform(0.01, 20);
    const double t = random.uniform(0, 0.1);
    const double qd = a * t * random.uniform(1.0, 100.0) + 1e-9;
    const L plus = q + (qd + L(a) * t / 2) * t + (qd + L(a) * t) * (qd + L(a) * t) / (2 * L(ab));
    const L minus = q - (qd + L(a) * t / 2) * t - (qd + L(a) * t) * (qd + L(a) * t) / (2 * L(ab));
    const Interval fwd = brakingInterval(q, qd, a, ab, t);
    const Interval bwd = brakingInterval(q, -qd, a, ab, t);
    const L scale = 1 + std::abs(plus) + std::abs(minus);
    EXPECT_LE(fwd.lo, L(q));
    EXPECT_GE(fwd.lo, q - 1e-14 * scale);
    EXPECT_GE(fwd.hi, plus);
    EXPECT_LE(fwd.hi - plus, 1e-14 * scale);
    EXPECT_GE(bwd.hi, L(q));
    EXPECT_LE(bwd.hi, q + 1e-14 * scale);
    EXPECT_LE(bwd.lo, minus);
    EXPECT_LE(minus - bwd.lo, 1e-14 * scale);
  }
}

TEST(BrakingInterval, SlowMotionCanReverse) {
  // 0 < qd < a t: qd- = qd - a t < 0, so the -a_max motion reverses:
  // q- = q + (qd - a t / 2) t - (a t - qd)^2 / (2 aB); lo = min(q, q-), hi = q+.
  const double q = 0.5;
  const double a = 10.0;
  const double ab = 4.0;
  const double t = 0.1;
  const double qd = 0.3;
  const L minus = q + (qd - L(a) * t / 2) * t - (L(a) * t - qd) * (L(a) * t - qd) / (2 * L(ab));
  const L plus = q + (qd + L(a) * t / 2) * t + (qd + L(a) * t) * (qd + L(a) * t) / (2 * L(ab));
  ASSERT_LT(minus, L(q));  // 0.5 - 0.02 - 0.06125
  const Interval r = brakingInterval(q, qd, a, ab, t);
  EXPECT_LE(r.lo, minus);
  EXPECT_NEAR(r.lo, static_cast<double>(minus), 1e-14);
  EXPECT_GE(r.hi, plus);
  EXPECT_NEAR(r.hi, static_cast<double>(plus), 1e-14);
  EXPECT_NEAR(r.lo, 0.41875, 1e-14);
  EXPECT_NEAR(r.hi, 0.5 + 0.08 + 1.69 / 8.0, 1e-14);
}

TEST(BrakingInterval, ZeroLatencyIsTheStoppingDistance) {
  for (const double qd : {-2.0, -0.5, 0.0, 0.25, 3.0}) {
    const Interval r = brakingInterval(1.0, qd, 5.0, 2.0, 0.0);
    const double stop = qd * std::abs(qd) / 4.0;
    EXPECT_NEAR(r.lo, std::min(1.0, 1.0 + stop), 1e-14);  // 8 eps (|lo| + |hi|) widening
    EXPECT_NEAR(r.hi, std::max(1.0, 1.0 + stop), 1e-14);
    EXPECT_LE(r.lo, std::min(1.0, 1.0 + stop));
    EXPECT_GE(r.hi, std::max(1.0, 1.0 + stop));
  }
}

// Speeds, accelerations and latencies at the ends of the double range, and at the ends of the
// range that intervals.cpp computes in double (1e-50 to 1e50): eq. 35-37 in long double (whose
// exponent reaches 1e4932, so nothing overflows or underflows there) must lie inside the
// interval, which is never NaN. With qd = 1e308 and no latency, (qd + qd_end) / 2 overflowed to
// inf, inf x 0 was NaN and the interval shrank to q: a "safe" verdict for a joint that cannot stop.
TEST(BrakingInterval, ExtremeInputsNeverShrinkTheInterval) {
  const double most = std::numeric_limits<double>::max();
  const double tiny = std::numeric_limits<double>::denorm_min();
  long cases = 0;
  for (const double q : {0.0, 1.0, -3e5})
    for (const double qd : {0.0, tiny, 1e-300, 1e-50, 2.5, 1e50, 1e200, 1e308, most, -most})
      for (const double a_max : {1e-300, 1e-50, 1.0, 1e50, 1e300, most})
        for (const double a_brake : {1e-300, 1e-50, 1.0, 1e50, most})
          for (const double latency : {0.0, 1e-300, 1e-50, 0.01, 1e50, 1e300}) {
            const Interval r = brakingInterval(q, qd, a_max, a_brake, latency);
            ASSERT_FALSE(std::isnan(r.lo) || std::isnan(r.hi))
                << q << " " << qd << " " << a_max << " " << a_brake << " " << latency;
            L lo = q;
            L hi = q;
            for (const int sign : {-1, 1}) {
              const L qd_end = L(qd) + sign * L(a_max) * L(latency);
              const L q_end = L(q) + (L(qd) + qd_end) / 2 * L(latency) +
                              qd_end * std::abs(qd_end) / (2 * L(a_brake));
              lo = std::min(lo, q_end);
              hi = std::max(hi, q_end);
            }
            EXPECT_LE(L(r.lo), lo)
                << q << " " << qd << " " << a_max << " " << a_brake << " " << latency;
            EXPECT_GE(L(r.hi), hi)
                << q << " " << qd << " " << a_max << " " << a_brake << " " << latency;
            ++cases;
          }
  EXPECT_EQ(cases, 3 * 10 * 6 * 5 * 6);
  // The case that was found: all the way to +inf, not [0, 0].
  EXPECT_EQ(brakingInterval(0.0, 1e308, 1.0, 1.0, 0.0).hi, std::numeric_limits<double>::infinity());
}

// -------------------------------------------------------------------------------------------
// Simulation of admissible motions.

struct Piece {
  L duration;
  L acceleration;
};

struct Sim {
  L lo = 0;
  L hi = 0;
  L final_position = 0;
  long samples = 0;
};

// Integrates the pieces exactly from (q, qd), sampling each piece at `per_piece` interior times,
// its ends, and the turning point (v = 0) when it lies inside the piece.
Sim integrate(L q, L qd, const std::vector<Piece>& pieces, int per_piece) {
  Sim s;
  s.lo = s.hi = q;
  L x = q;
  L v = qd;
  const auto sample = [&](L y) {
    s.lo = std::min(s.lo, y);
    s.hi = std::max(s.hi, y);
    ++s.samples;
  };
  for (const Piece& p : pieces) {
    const auto at = [&](L t) { return x + v * t + p.acceleration * t * t / 2; };
    for (int k = 1; k <= per_piece; ++k) sample(at(p.duration * k / (per_piece + 1)));
    if (p.acceleration != 0) {
      const L turn = -v / p.acceleration;
      if (turn > 0 && turn < p.duration) sample(at(turn));
    }
    x = at(p.duration);
    v += p.acceleration * p.duration;
    sample(x);
  }
  s.final_position = x;
  return s;
}

// Braking pieces from velocity v: each decelerates by a magnitude in [a_b, 4 a_b] (a_b itself half
// of the time), the last one ends exactly at standstill.
void appendBraking(test::Random& random, L v, double a_b, bool extreme, std::vector<Piece>& out) {
  while (v != 0) {
    const L magnitude = extreme || random.unit() < 0.5 ? L(a_b) : L(random.uniform(a_b, 4 * a_b));
    const L to_stop = std::abs(v) / magnitude;
    const L duration = extreme || random.unit() < 0.3 ? to_stop : to_stop * random.unit();
    const L acceleration = v > 0 ? -magnitude : magnitude;
    out.push_back({duration, acceleration});
    v = duration == to_stop ? 0 : v + acceleration * duration;
  }
}

TEST(BrakingInterval, ContainsEveryAdmissibleMotionAndIsTight) {
  test::Random random(103);
  long motions = 0;
  long samples = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    SCOPED_TRACE(trial);
    const double q = random.uniform(-4, 4);
    double qd = random.uniform(-3, 3);
    if (trial % 10 == 0) qd = 0.0;
    const double a_max = random.uniform(0.1, 30);
    const double a_b = random.uniform(0.1, 30);
    double t_l = random.uniform(0, 0.1);
    if (trial % 13 == 0) t_l = 0.0;
    if (trial % 7 == 0) qd = random.uniform(-1, 1) * a_max * t_l;  // reversal possible
    const Interval r = brakingInterval(q, qd, a_max, a_b, t_l);
    ASSERT_LE(r.lo, q);
    ASSERT_GE(r.hi, q);
    L reached_lo = q;
    L reached_hi = q;
    for (int m = 0; m < 60; ++m) {
      std::vector<Piece> pieces;
      // Latency phase: the extremes (+-a_max throughout), bang-bang switches, random levels.
      const int kind = m < 2 ? m : random.integer(2, 4);
      if (kind <= 1) {
        pieces.push_back({t_l, kind == 0 ? L(a_max) : L(-a_max)});
      } else {
        const int count = random.integer(1, 6);
        std::vector<double> cuts{0.0, 1.0};
        for (int c = 1; c < count; ++c) cuts.push_back(random.unit());
        std::sort(cuts.begin(), cuts.end());
        for (std::size_t c = 1; c < cuts.size(); ++c) {
          L acc = kind == 2 ? (random.unit() < 0.5 ? L(a_max) : L(-a_max))  // bang-bang
                            : L(random.uniform(-a_max, a_max));
          if (kind == 4 && random.unit() < 0.3) acc = 0;
          pieces.push_back({L(t_l) * L(cuts[c] - cuts[c - 1]), acc});
        }
      }
      L v = qd;
      for (const Piece& p : pieces) v += p.acceleration * p.duration;
      appendBraking(random, v, a_b, kind <= 1, pieces);
      const Sim s = integrate(q, qd, pieces, 25);
      ++motions;
      samples += s.samples;
      if (!(r.lo <= s.lo && s.hi <= r.hi)) {
        ADD_FAILURE() << "motion leaves the interval: q=" << q << " qd=" << qd << " a_max=" << a_max
                      << " a_b=" << a_b << " t_l=" << t_l << " [" << r.lo << ", " << r.hi
                      << "] reached [" << static_cast<double>(s.lo) << ", "
                      << static_cast<double>(s.hi) << "]";
      }
      if (kind <= 1) {
        reached_lo = std::min(reached_lo, s.lo);
        reached_hi = std::max(reached_hi, s.hi);
      }
    }
    // The two extreme motions reach both ends (up to the rounding widening).
    const double scale = 1.0 + std::abs(r.lo) + std::abs(r.hi);
    EXPECT_LE(reached_lo - r.lo, 1e-9 * scale);
    EXPECT_LE(r.hi - reached_hi, 1e-9 * scale);
    EXPECT_LE(reached_lo - r.lo, 1e-14 * scale);  // in fact to rounding
    EXPECT_LE(r.hi - reached_hi, 1e-14 * scale);
  }
  std::printf("[ braking  ] %ld motions, %ld sampled positions, all inside\n", motions, samples);
}

// -------------------------------------------------------------------------------------------
// JointIntervals.

Joint revolute(const std::string& name, double lower, double upper) {
  Joint j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.lower = lower;
  j.upper = upper;
  j.velocity = 1.0;
  return j;
}

Frame frame(const std::string& name, const std::string& parent, std::optional<Joint> joint) {
  Frame f;
  f.name = name;
  f.parent = parent;
  f.joint = std::move(joint);
  return f;
}

// base -> f1 (j1 revolute, own a_max / a_B) -> f2 (j2 mimic of j1, multiplier -2, offset 0.3)
//      -> f3 (fixed) -> f4 (j4 continuous, no a_max / a_B) -> f5 (j5 prismatic, only a_max)
Model testModel() {
  Model m;
  m.frames.push_back(frame("base", "", std::nullopt));
  Joint j1 = revolute("j1", -1.0, 1.0);
  j1.acceleration = 2.0;
  j1.deceleration = 3.0;
  j1.uncertainty = 0.01;
  m.frames.push_back(frame("f1", "base", j1));
  Joint j2 = revolute("j2", -10.0, 10.0);
  j2.mimic = Mimic{"j1", -2.0, 0.3};
  j2.uncertainty = 0.02;
  m.frames.push_back(frame("f2", "f1", j2));
  m.frames.push_back(frame("f3", "f2", std::nullopt));
  Joint j4 = revolute("j4", 0.0, 0.0);
  j4.type = JointType::kContinuous;
  m.frames.push_back(frame("f4", "f3", j4));
  Joint j5 = revolute("j5", -0.5, 0.5);
  j5.type = JointType::kPrismatic;
  j5.sweep.kind = SweepOperator::Kind::kTrans2;
  j5.acceleration = 1.5;
  m.frames.push_back(frame("f5", "f4", j5));
  validateModel(m, "test");
  return m;
}

IntervalSettings defaults(double latency) {
  IntervalSettings s;
  s.latency = latency;
  s.default_acceleration = 7.0;
  s.default_deceleration = 5.0;
  return s;
}

// q +- (a t^2 / 2 + (a t)^2 / (2 aB)) for qd = 0.
double standstillHalfWidth(double a, double ab, double t) {
  return a * t * t / 2 + (a * t) * (a * t) / (2 * ab);
}

TEST(JointIntervals, DefaultsOnlyWhereTheModelHasNoValue) {
  const Model m = testModel();
  const Kinematics k(m);
  const JointIntervals ji(k, defaults(0.02));
  ASSERT_EQ(k.jointCount(), 3);  // j1, j4, j5 (j2 is a mimic)
  EXPECT_EQ(ji.acceleration(k.jointIndex("j1")), 2.0);
  EXPECT_EQ(ji.deceleration(k.jointIndex("j1")), 3.0);
  EXPECT_EQ(ji.acceleration(k.jointIndex("j4")), 7.0);
  EXPECT_EQ(ji.deceleration(k.jointIndex("j4")), 5.0);
  EXPECT_EQ(ji.acceleration(k.jointIndex("j5")), 1.5);
  EXPECT_EQ(ji.deceleration(k.jointIndex("j5")), 5.0);
  EXPECT_EQ(ji.latency(), 0.02);
}

TEST(JointIntervals, MimicUncertaintyLimitsAndFixedFrames) {
  const Model m = testModel();
  const Kinematics k(m);
  const double t = 0.02;
  const JointIntervals ji(k, defaults(t));
  std::vector<double> q(3, 0.0);
  std::vector<double> qd(3, 0.0);
  q[k.jointIndex("j1")] = 0.2;
  q[k.jointIndex("j4")] = 40.0;  // continuous: no limits apply
  q[k.jointIndex("j5")] = 0.1;
  std::vector<Interval> out(k.frameCount());
  ji.compute(q, qd, out);
  const double tol = 1e-13;

  // j1: standstill interval, widened by its uncertainty 0.01 (limits [-1, 1] far away).
  const double w1 = standstillHalfWidth(2.0, 3.0, t) + 0.01;
  const Interval i1 = out[k.frameIndex("f1")];
  EXPECT_LE(i1.lo, 0.2 - w1);
  EXPECT_GE(i1.hi, 0.2 + w1);
  EXPECT_NEAR(i1.lo, 0.2 - w1, tol);
  EXPECT_NEAR(i1.hi, 0.2 + w1, tol);

  // j2 = -2 j1 + 0.3: the ends swap; widened by its own uncertainty 0.02.
  const Interval i2 = out[k.frameIndex("f2")];
  const double lo2 = -2.0 * i1.hi + 0.3 - 0.02;
  const double hi2 = -2.0 * i1.lo + 0.3 + 0.02;
  EXPECT_LE(i2.lo, lo2 + 1e-15);
  EXPECT_GE(i2.hi, hi2 - 1e-15);
  EXPECT_NEAR(i2.lo, lo2, tol);
  EXPECT_NEAR(i2.hi, hi2, tol);

  // Fixed frames: [0, 0].
  for (const char* name : {"base", "f3"}) {
    EXPECT_EQ(out[k.frameIndex(name)].lo, 0.0);
    EXPECT_EQ(out[k.frameIndex(name)].hi, 0.0);
  }

  // j4 continuous: no limit intersection although lower = upper = 0.
  const double w4 = standstillHalfWidth(7.0, 5.0, t);
  const Interval i4 = out[k.frameIndex("f4")];
  EXPECT_NEAR(i4.lo, 40.0 - w4, 40 * tol);  // the rounding widening is relative to |q|
  EXPECT_NEAR(i4.hi, 40.0 + w4, 40 * tol);

  // j5 prismatic: a_max 1.5 from the model, a_B 5 from the defaults.
  const double w5 = standstillHalfWidth(1.5, 5.0, t);
  const Interval i5 = out[k.frameIndex("f5")];
  EXPECT_NEAR(i5.lo, 0.1 - w5, tol);
  EXPECT_NEAR(i5.hi, 0.1 + w5, tol);
}

TEST(JointIntervals, LimitIntersectionKeepsQ) {
  const Model m = testModel();
  const Kinematics k(m);
  const JointIntervals ji(k, defaults(0.05));
  const int j1 = k.jointIndex("j1");
  const int j5 = k.jointIndex("j5");
  std::vector<Interval> out(k.frameCount());
  std::vector<double> q(3, 0.0);
  std::vector<double> qd(3, 0.0);

  // Near the upper limit moving up fast: clipped at the limit.
  q[j1] = 0.95;
  qd[j1] = 1.0;
  ji.compute(q, qd, out);
  EXPECT_EQ(out[k.frameIndex("f1")].hi, 1.0);
  EXPECT_LE(out[k.frameIndex("f1")].lo, 0.95);

  // Beyond the upper limit: the interval still holds q, and nothing above it.
  q[j1] = 1.2;
  qd[j1] = 0.0;
  ji.compute(q, qd, out);
  const Interval beyond = out[k.frameIndex("f1")];
  EXPECT_EQ(beyond.hi, 1.2);
  EXPECT_TRUE(beyond.contains(1.2));
  EXPECT_NEAR(beyond.lo, 1.2 - standstillHalfWidth(2.0, 3.0, 0.05) - 0.01, 1e-13);
  // Its mimic j2 = -2 j1 + 0.3 = -2.1 lies inside its own limits [-10, 10].
  EXPECT_TRUE(out[k.frameIndex("f2")].contains(-2.0 * 1.2 + 0.3));

  // Below the lower limit, moving further down: the braking interval lies below q and is clipped
  // away entirely, leaving [q, q] (up to the rounding widening above q).
  q[j5] = -0.7;
  qd[j5] = -0.3;
  ji.compute(q, qd, out);
  const Interval low = out[k.frameIndex("f5")];
  EXPECT_EQ(low.lo, -0.7);
  EXPECT_TRUE(low.contains(-0.7));
  EXPECT_NEAR(low.hi, -0.7, 1e-14);
  // Below the lower limit, moving up: from q up to where the braking motion ends.
  qd[j5] = 0.3;
  ji.compute(q, qd, out);
  const Interval up = out[k.frameIndex("f5")];
  EXPECT_EQ(up.lo, -0.7);
  const double qd_plus = 0.3 + 1.5 * 0.05;  // a_max 1.5, t_L 0.05, a_B 5 (default)
  EXPECT_NEAR(up.hi, -0.7 + (0.3 + qd_plus) / 2 * 0.05 + qd_plus * qd_plus / 10.0, 1e-14);
}

TEST(JointIntervals, MimicValuesStayInsideTheirIntervals) {
  // Random states; sampled master values inside the master interval map into the mimic interval.
  const Model m = testModel();
  const Kinematics k(m);
  test::Random random(104);
  const JointIntervals ji(k, defaults(0.03));
  const int j1 = k.jointIndex("j1");
  const int f2 = k.frameIndex("f2");
  std::vector<Interval> out(k.frameCount());
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> q = {random.uniform(-1.1, 1.1), random.uniform(-9, 9),
                             random.uniform(-0.6, 0.6)};
    std::vector<double> qd = {random.uniform(-3, 3), random.uniform(-3, 3), random.uniform(-1, 1)};
    ji.compute(q, qd, out);
    const Interval master = out[k.jointFrame(j1)];
    for (int s = 0; s <= 50; ++s) {
      std::vector<double> sample = q;
      sample[j1] = s == 50 ? master.hi : master.lo + (master.hi - master.lo) * s / 50.0;
      const double value = k.frameJointValue(f2, sample);
      EXPECT_EQ(value, -2.0 * sample[j1] + 0.3);
      EXPECT_TRUE(out[f2].contains(value))
          << value << " not in [" << out[f2].lo << ", " << out[f2].hi << "]";
    }
  }
}

// A mimic with multiplier 0 stays at its offset, even when its continuous master's interval is
// unbounded (0 x inf is NaN), and such a master's interval is unbounded, not NaN.
TEST(JointIntervals, AMimicOfAnUnboundedMasterIsNeverNaN) {
  Model m;
  m.frames.push_back(frame("base", "", std::nullopt));
  Joint master = revolute("master", 0.0, 0.0);
  master.type = JointType::kContinuous;
  m.frames.push_back(frame("f1", "base", master));
  for (const double multiplier : {0.0, 2.0}) {
    Joint pinned = revolute("pinned", -1.0, 1.0);
    pinned.mimic = Mimic{"master", multiplier, 0.25};
    if (m.frames.size() == 3) m.frames.pop_back();
    m.frames.push_back(frame("f2", "f1", pinned));
    validateModel(m, "test");
    const Kinematics k(m);
    const JointIntervals ji(k, defaults(0.0));
    std::vector<Interval> out(k.frameCount());
    const std::vector<double> q = {0.0};
    const std::vector<double> qd = {std::numeric_limits<double>::max()};
    ji.compute(q, qd, out);
    const Interval unbounded = out[k.frameIndex("f1")];
    EXPECT_EQ(unbounded.hi, std::numeric_limits<double>::infinity());
    const Interval mimic = out[k.frameIndex("f2")];
    ASSERT_FALSE(std::isnan(mimic.lo) || std::isnan(mimic.hi));
    if (multiplier == 0.0) {
      EXPECT_TRUE(mimic.contains(0.25));
      EXPECT_LT(mimic.width(), 1e-12);
    } else {
      EXPECT_EQ(mimic.lo, -1.0);  // unbounded, then limited to the mimic's own limits
      EXPECT_EQ(mimic.hi, 1.0);
    }
  }
}

TEST(JointIntervals, MissingAccelerationOrDecelerationNamesTheJoint) {
  Model m = testModel();
  const auto expectError = [](const Model& model, const IntervalSettings& s, const char* word) {
    const Kinematics k(model);
    try {
      const JointIntervals ji(k, s);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'j4'"), std::string::npos) << what;
      EXPECT_NE(what.find(word), std::string::npos) << what;
    }
  };
  IntervalSettings none;
  none.latency = 0.01;
  // j4 has neither value: the acceleration is reported first.
  expectError(m, none, "acceleration");
  // Only a default acceleration: j4's deceleration is missing (j5 has its own a_max but also
  // lacks a_B; j4 comes first in frame order).
  IntervalSettings only_a = none;
  only_a.default_acceleration = 1.0;
  expectError(m, only_a, "deceleration");
  // With both values on j4 and j5, the mimic j2 (no values of its own) does not need any.
  m.frames[4].joint->acceleration = 1.0;
  m.frames[4].joint->deceleration = 1.0;
  m.frames[5].joint->deceleration = 1.0;
  const Kinematics k(m);
  EXPECT_NO_THROW(JointIntervals(k, none));
  IntervalSettings negative = none;
  negative.latency = -1e-3;
  EXPECT_THROW(JointIntervals(k, negative), InputError);
}

}  // namespace
}  // namespace ssch
