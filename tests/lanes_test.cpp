// Tests of the vector-lane loops (core/src/lanes.hpp): the support scan and applySweep's point
// loop, each in both of its implementations (two-lane baseline, four-lane AVX2 where the CPU has
// it), against a single scalar scan, the one-point formula and a brute-force rho and eq. 30.
// Partial last groups repeat the last point, so every count from 1 to 9 is covered.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ssch/ssch.hpp"
#include "ssch/sweep.hpp"
#include "test_random.hpp"

namespace ssch {
namespace {

// The single scan: largest p . d, lowest index on ties (the dot product written out in the order
// the lanes use, so that rounding cannot separate near-ties differently).
std::size_t singleScan(const std::vector<Vec3>& points, const Vec3& d) {
  const auto dot = [&](const Vec3& p) { return p.x() * d.x() + p.y() * d.y() + p.z() * d.z(); };
  std::size_t best = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (dot(points[i]) > dot(points[best])) best = i;
  }
  return best;
}

// The support scans (supportIndex, and supportIndices' two scans of A - B in one call) in both
// implementations, n = 1 .. 70 (fewer points than lanes take a scalar path).
TEST(Lanes, SupportIndexImplementationsEqualASingleScan) {
  test::Random random(29);
  int avx2_checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const bool coarse = trial % 2 == 0;  // coarse coordinates make exact ties frequent
    const auto randomPoints = [&] {
      const int n = random.integer(1, 70);
      std::vector<Vec3> points;
      for (int i = 0; i < n; ++i) {
        points.push_back(
            coarse ? Vec3(random.integer(-2, 2), random.integer(-2, 2), random.integer(-2, 2))
                   : random.inBox(1e3 * random.unit()));
      }
      return points;
    };
    const std::vector<Vec3> points = randomPoints();
    const std::vector<Vec3> other = randomPoints();
    const Vec3 d = coarse
                       ? Vec3(random.integer(-1, 1), random.integer(-1, 1), random.integer(-1, 1))
                       : random.onSphere();
    const std::size_t expected = singleScan(points, d);
    const std::size_t expected_a = singleScan(other, -d);  // supportIndices(other, points, d)
    ASSERT_EQ(detail::supportIndexBaseline(points, d), expected) << "trial " << trial;
    ASSERT_EQ(supportIndex(points, d), expected) << "trial " << trial;
    const detail::SupportPair baseline = detail::supportPairBaseline(other, points, d);
    ASSERT_EQ(baseline.a, expected_a) << "trial " << trial;
    ASSERT_EQ(baseline.b, expected) << "trial " << trial;
    const detail::SupportPair chosen = supportIndices(other, points, d);
    ASSERT_EQ(chosen.a, expected_a) << "trial " << trial;
    ASSERT_EQ(chosen.b, expected) << "trial " << trial;
    if (detail::hasAvx2()) {
      ASSERT_EQ(detail::supportIndexAvx2(points, d), expected) << "trial " << trial;
      const detail::SupportPair avx2 = detail::supportPairAvx2(other, points, d);
      ASSERT_EQ(avx2.a, expected_a) << "trial " << trial;
      ASSERT_EQ(avx2.b, expected) << "trial " << trial;
      ++avx2_checked;
    }
  }
  if (!detail::hasAvx2()) GTEST_SKIP() << "no AVX2 here: only the baseline scan was checked";
  EXPECT_EQ(avx2_checked, 20000);
}

Joint revolute(SweepOperator op, const Vec3& axis) {
  static const std::string kName = "joint";
  Joint j;
  j.name = kName;
  j.type = JointType::kRevolute;
  j.axis = axis;
  j.lower = -10;
  j.upper = 10;
  j.velocity = 1;
  j.sweep = op;
  return j;
}

Pose randomPose(test::Random& random) {
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::AngleAxisd(random.uniform(-3, 3), random.onSphere()).toRotationMatrix();
  pose.translation() = random.inBox(0.5);
  return pose;
}

TEST(Lanes, ApplySweepIsTheOnePointFormulaAndMeasuresEq30) {
  test::Random random(31);
  const SweepOperator ops[] = {{SweepOperator::Kind::kCirc1, 0},
                               {SweepOperator::Kind::kCirc2, 0},
                               {SweepOperator::Kind::kCircS, 3}};
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 9;
    std::vector<Vec3> points;
    double norm = 0.0;
    for (int i = 0; i < n; ++i) {
      points.push_back(random.inBox(0.3));
      norm = std::max(norm, points.back().norm());
    }
    const Joint joint = revolute(ops[trial % 3], random.onSphere());
    const Pose origin = randomPose(random);
    std::uint64_t flops = 0;
    const double lo = random.uniform(-1, 1);
    const JointSweep first =
        prepareJointSweep(joint, {lo, lo + random.uniform(0, 0.5)}, origin, flops);
    const double lo2 = lo + random.uniform(-0.1, 0.1);
    const JointSweep second =
        prepareJointSweep(joint, {lo2, lo2 + random.uniform(0, 0.5)}, origin, flops);
    const std::size_t m = static_cast<std::size_t>(first.count);
    std::vector<Vec3> out(points.size() * m);
    applySweep(first, points, 0.01, norm, out, flops);
    const std::vector<Vec3> before = out;
    double max_move = -1.0;
    applySweep(second, points, 0.01, norm, out, flops, &max_move);
    // Both implementations of the point loop, from the same previous output: identical bits.
    std::vector<Vec3> baseline = before;
    double rho2_baseline = -1.0, move2_baseline = -1.0;
    detail::sweepPointsBaseline(second, points.data()->data(), points.size(),
                                baseline.data()->data(), true, rho2_baseline, move2_baseline);
    if (detail::hasAvx2()) {
      std::vector<Vec3> avx2 = before;
      double rho2_avx2 = -1.0, move2_avx2 = -1.0;
      detail::sweepPointsAvx2(second, points.data()->data(), points.size(), avx2.data()->data(),
                              true, rho2_avx2, move2_avx2);
      ASSERT_EQ(avx2, baseline) << "trial " << trial;
      ASSERT_EQ(rho2_avx2, rho2_baseline) << "trial " << trial;
      ASSERT_EQ(move2_avx2, move2_baseline) << "trial " << trial;
    }
    ASSERT_EQ(out, baseline) << "trial " << trial;
    EXPECT_EQ(max_move, std::sqrt(move2_baseline)) << "trial " << trial;
    double expected_rho2 = 0.0;
    for (const Vec3& p : points) {
      const Vec3& axis = second.axis;
      const double along = p.x() * axis.x() + p.y() * axis.y() + p.z() * axis.z();
      const Vec3 u(p.x() - along * axis.x(), p.y() - along * axis.y(), p.z() - along * axis.z());
      expected_rho2 = std::max(expected_rho2, u.x() * u.x() + u.y() * u.y() + u.z() * u.z());
    }
    EXPECT_EQ(rho2_baseline, expected_rho2) << "trial " << trial;

    double expected_move2 = 0.0;
    for (std::size_t l = 0; l < points.size(); ++l) {
      const Vec3& p = points[l];
      for (std::size_t k = 0; k < m; ++k) {
        const Eigen::Matrix3d& a = second.linear[k];
        const Vec3& t = second.translation[k];
        // Bitwise: both lanes and the spare lane of an odd count round as this expression does.
        const Vec3 expected(a(0, 0) * p.x() + a(0, 1) * p.y() + a(0, 2) * p.z() + t.x(),
                            a(1, 0) * p.x() + a(1, 1) * p.y() + a(1, 2) * p.z() + t.y(),
                            a(2, 0) * p.x() + a(2, 1) * p.y() + a(2, 2) * p.z() + t.z());
        const Vec3& got = out[l * m + k];
        ASSERT_EQ(got.x(), expected.x()) << "trial " << trial << " point " << l << " map " << k;
        ASSERT_EQ(got.y(), expected.y()) << "trial " << trial << " point " << l << " map " << k;
        ASSERT_EQ(got.z(), expected.z()) << "trial " << trial << " point " << l << " map " << k;
        const Vec3 d = got - before[l * m + k];
        expected_move2 = std::max(expected_move2, d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
      }
    }
    EXPECT_EQ(max_move, std::sqrt(expected_move2)) << "trial " << trial;
    EXPECT_GT(max_move, 0.0) << "trial " << trial;
  }
}

}  // namespace
}  // namespace ssch
