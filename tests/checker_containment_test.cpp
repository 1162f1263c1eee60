// Strict conservativeness of the checker on random kinematic trees: for configurations sampled
// inside the checker's joint intervals (corners included),
//   * every body lies in every swept volume of its chain: for each generating point p of the body
//     and each volume V(r'; P') in frame k, d(T_{k<-body}(q) p, conv P') <= r' - r_body;
//   * every mimic joint's value lies in its own frame interval;
//   * every pair's plain lower bound is <= max(0, d(body a, body b) - ra - rb).
//
// Oracles: the transforms are the test's own (explicit Rz Ry Rx origins, Eigen::AngleAxisd joint
// rotations, checked once per tree against Kinematics::localPose); containment is certified by
// oracle/exact_certificate (interval / exact rational verification of a convex combination), the
// distance bound by a separating direction in interval arithmetic or CGAL's exact
// Polytope_distance_d. ssch::pointDistance and ssch::gjkDistance only propose witnesses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "oracle/exact_certificate.hpp"
#include "oracle/exact_distance.hpp"
#include "ssch/checker.hpp"
#include "ssch/gjk.hpp"
#include "ssch/point_distance.hpp"
#include "support/rpy_matrix.hpp"
#include "test_random.hpp"

namespace ssch {
namespace {

using Kind = SweepOperator::Kind;
using Matrix3 = Eigen::Matrix3d;
constexpr double kPi = std::numbers::pi;

// Swept volumes stay small: the product of the sweep multipliers along any path is at most this.
constexpr int kMaxMultiplierProduct = 32;
constexpr int kTrees = 40;
constexpr int kConfigurationsPerTree = 520;  // >= 10,000 in total
constexpr int kExactDistanceEvery = 10;      // every 10th configuration: CGAL on every pair

Vec3 randomAxis(test::Random& random) {
  switch (random.integer(0, 4)) {
    case 0:
      return Vec3::UnitX();
    case 1:
      return -Vec3::UnitY();
    case 2:
      return Vec3::UnitZ();
    default:
      return random.onSphere();
  }
}

SweepOperator randomOperator(test::Random& random, bool prismatic, int budget) {
  if (prismatic) {
    return budget >= 2 && random.unit() < 0.4 ? SweepOperator{Kind::kTrans2, 0}
                                              : SweepOperator{Kind::kTrans1, 0};
  }
  const double u = random.unit();
  if (u < 0.25 && budget >= 3) {
    const int n = random.integer(1, std::min(kMaxCircSegments, budget - 2));
    return {Kind::kCircS, n};
  }
  if (u < 0.55 && budget >= 2) return {Kind::kCirc2, 0};
  return {Kind::kCirc1, 0};
}

struct Tree {
  Model model;
  CheckerSettings settings;
  int mimics = 0;
};

Tree randomTree(test::Random& random, int index) {
  Tree tree;
  Model& m = tree.model;
  m.name = "random" + std::to_string(index);
  Frame root;
  root.name = "world";
  m.frames.push_back(root);
  std::vector<int> product = {1};  // sweep multiplier product from the frame to the root
  std::vector<int> independent;    // frames with an independent joint
  const int joints = index == 0 ? 30 : random.integer(3, 30);
  const bool chain = index % 3 == 0;  // every third tree a pure chain
  int joint_count = 0;
  while (joint_count < joints) {
    const int f = static_cast<int>(m.frames.size());
    Frame frame;
    frame.name = "f" + std::to_string(f);
    const int parent = chain || random.unit() < 0.6 ? f - 1 : random.integer(0, f - 1);
    frame.parent = m.frames[parent].name;
    frame.origin.xyz = random.inBox(0.25);
    frame.origin.rpy = random.unit() < 0.2 ? Vec3::Zero() : random.inBox(kPi);
    int multiplier = 1;
    if (random.unit() > 0.12) {  // otherwise a fixed frame
      Joint j;
      j.name = "j" + std::to_string(f);
      j.axis = randomAxis(random);
      j.velocity = 1.0;
      const bool mimic = !independent.empty() && random.unit() < 0.18;
      if (mimic) {
        const Joint& master =
            *m.frames[independent[random.integer(0, static_cast<int>(independent.size()) - 1)]]
                 .joint;
        j.type = master.type;
        j.mimic = Mimic{master.name, random.uniform(-2, 2), random.uniform(-0.5, 0.5)};
        if (random.unit() < 0.1) j.mimic->multiplier = random.unit() < 0.5 ? 1.0 : -1.0;
        // Its limits hold the mapped master limits (a consistent model), plus some margin.
        const double a = j.mimic->multiplier * master.lower + j.mimic->offset;
        const double b = j.mimic->multiplier * master.upper + j.mimic->offset;
        const double margin = random.unit() < 0.5 ? 1e-9 : random.uniform(0, 0.5);
        j.lower = std::min(a, b) - margin;
        j.upper = std::max(a, b) + margin;
        ++tree.mimics;
      } else {
        const double u = random.unit();
        j.type = u < 0.5   ? JointType::kRevolute
                 : u < 0.7 ? JointType::kContinuous
                           : JointType::kPrismatic;
        if (j.type == JointType::kPrismatic) {
          j.lower = random.uniform(-0.3, 0.0);
          j.upper = j.lower + random.uniform(0.01, 0.5);
        } else if (j.type == JointType::kRevolute) {
          j.lower = random.uniform(-3, 0);
          j.upper = j.lower + random.uniform(0.1, 4);
        }
        if (random.unit() < 0.5) j.acceleration = random.uniform(1, 30);
        if (random.unit() < 0.5) j.deceleration = random.uniform(1, 30);
        independent.push_back(f);
      }
      if (random.unit() < 0.3) j.uncertainty = random.uniform(0, 0.01);
      j.sweep = randomOperator(random, j.type == JointType::kPrismatic,
                               kMaxMultiplierProduct / product[parent]);
      multiplier = sweepMultiplier(j.sweep);
      frame.joint = j;
      ++joint_count;
    }
    product.push_back(product[parent] * multiplier);
    m.frames.push_back(frame);
  }
  // Bodies: 1-4 points, radius 0-0.05, on about half of the frames (the root too).
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    const int count = random.unit() < 0.45 ? random.integer(1, 2) : 0;
    for (int b = 0; b < count; ++b) {
      Body body;
      body.name = "b" + std::to_string(m.bodies.size());
      body.frame = m.frames[f].name;
      const Vec3 centre = random.inBox(0.15);
      std::vector<Vec3> points;
      const int n = random.integer(1, 4);
      for (int i = 0; i < n; ++i) points.push_back(centre + random.inBox(0.05));
      const double radius = random.unit() < 0.15 ? 0.0 : random.uniform(0, 0.05);
      body.shape = Ssch(points, radius);
      m.bodies.push_back(body);
    }
  }
  if (m.bodies.size() < 2) {
    for (int b = 0; b < 2; ++b) {
      Body body;
      body.name = "extra" + std::to_string(b);
      body.frame = m.frames[b == 0 ? 0 : m.frames.size() - 1].name;
      body.shape = Ssch({random.inBox(0.1)}, 0.01);
      m.bodies.push_back(body);
    }
  }
  for (int k = 0; k < 3; ++k) {
    const int a = random.integer(0, static_cast<int>(m.bodies.size()) - 1);
    const int b = random.integer(0, static_cast<int>(m.bodies.size()) - 1);
    if (a != b) m.ignore_pairs.push_back({m.bodies[a].name, m.bodies[b].name, "test"});
  }
  validateModel(m, m.name);

  tree.settings.intervals.latency = random.uniform(0.002, 0.05);
  tree.settings.intervals.default_acceleration = random.uniform(1, 20);
  tree.settings.intervals.default_deceleration = random.uniform(1, 20);
  return tree;
}

struct Counts {
  long configurations = 0;
  long containment_checks = 0;
  long witness = 0;         // certificates that needed the witness search or the exact distance
  long exact_rational = 0;  // decided by Gmpq rather than intervals
  long mimic_checks = 0;
  long pair_checks = 0;       // pairs with a positive bound, certified
  long pair_exact = 0;        // of which needed CGAL (separating direction did not suffice)
  long pair_cgal_checks = 0;  // cross-checks of every pair against CGAL
  long full_circle_frames = 0;
  long failures = 0;
  double max_ratio = 0.0;        // containment: distance / budget over budgets > 1e-9
  double max_bound_ratio = 0.0;  // bound / (exact - ra - rb) over the CGAL cross-checks
  int max_volume_points = 0;
};

// The test's own maps for one frame at joint value `value`: motion, then origin.
void frameMaps(const Frame& frame, double value, oracle::AffineMap& motion,
               oracle::AffineMap& origin) {
  origin.linear = test::rpyMatrix(frame.origin.rpy);
  origin.translation = frame.origin.xyz;
  motion = oracle::AffineMap{};
  if (!frame.joint) return;
  const Vec3 axis = frame.joint->axis.normalized();
  if (frame.joint->type == JointType::kPrismatic) {
    motion.translation = value * axis;
  } else {
    motion.linear = Eigen::AngleAxisd(value, axis).toRotationMatrix();
  }
}

void checkTree(int index, std::uint64_t seed, Counts& counts) {
  test::Random random(seed);
  const Tree tree = randomTree(random, index);
  Checker checker(tree.model, tree.settings);
  const Kinematics& k = checker.kinematics();
  const Model& model = checker.model();
  const int nj = k.jointCount();
  const int nf = k.frameCount();

  // The state: some joints beyond their limits, some at rest, some fast.
  std::vector<double> q(nj);
  std::vector<double> qd(nj);
  for (int j = 0; j < nj; ++j) {
    const Joint& joint = *k.frame(k.jointFrame(j)).joint;
    const double span = joint.upper - joint.lower;
    q[j] = joint.type == JointType::kContinuous
               ? random.uniform(-10, 10)
               : random.uniform(joint.lower - 0.05 * span, joint.upper + 0.05 * span);
    const double u = random.unit();
    qd[j] = u < 0.15 ? 0.0 : u < 0.85 ? random.uniform(-2, 2) : random.uniform(-15, 15);
    // Fast continuous joints: intervals wider than pi (full-circle sweeps).
    if (joint.type == JointType::kContinuous && random.unit() < 0.4)
      qd[j] = random.uniform(-30, 30);
  }
  checker.cycle(q, qd, CheckMode::kPlain);
  const std::span<const Interval> intervals = checker.frameIntervals();
  ASSERT_EQ(static_cast<int>(intervals.size()), nf);
  for (int j = 0; j < nj; ++j) EXPECT_TRUE(intervals[k.jointFrame(j)].contains(q[j]));

  // Structure: each body's volumes run from its frame down its path; pairs use the lca volumes.
  const std::vector<SweptVolume>& volumes = checker.sweptVolumes();
  std::vector<std::vector<int>> chains(model.bodies.size());
  for (std::size_t v = 0; v < volumes.size(); ++v) {
    std::vector<int>& chain = chains[volumes[v].body];
    const int frame = volumes[v].frame;
    if (chain.empty()) {
      EXPECT_EQ(frame, k.frameIndex(model.bodies[volumes[v].body].frame));
    } else {
      EXPECT_EQ(frame, k.parent(volumes[chain.back()].frame));
    }
    chain.push_back(static_cast<int>(v));
    counts.max_volume_points =
        std::max(counts.max_volume_points, static_cast<int>(volumes[v].count));
  }
  for (const BodyPair& pair : checker.pairs()) {
    const int fa = k.frameIndex(model.bodies[pair.body_a].frame);
    const int fb = k.frameIndex(model.bodies[pair.body_b].frame);
    EXPECT_EQ(pair.lca, k.lowestCommonAncestor(fa, fb));
    EXPECT_EQ(volumes[pair.volume_a].frame, pair.lca);
    EXPECT_EQ(volumes[pair.volume_b].frame, pair.lca);
    EXPECT_EQ(volumes[pair.volume_a].body, pair.body_a);
    EXPECT_EQ(volumes[pair.volume_b].body, pair.body_b);
  }
  for (int f = 0; f < nf; ++f) {
    const auto& joint = k.frame(f).joint;
    if (!joint || joint->type == JointType::kPrismatic) continue;
    const double w = intervals[f].width();
    if (joint->sweep.kind == Kind::kCircS ? w > 2 * joint->sweep.segments * kPi / 3 : w >= kPi) {
      ++counts.full_circle_frames;
    }
  }

  // Configurations: all 2^nj corners when few joints, else random corners; then random points
  // inside, some with a mix of ends and interior values.
  std::vector<std::vector<double>> samples;
  if (nj <= 9) {
    for (int mask = 0; mask < (1 << nj); ++mask) {
      std::vector<double> s(nj);
      for (int j = 0; j < nj; ++j) {
        const Interval& i = intervals[k.jointFrame(j)];
        s[j] = mask & (1 << j) ? i.hi : i.lo;
      }
      samples.push_back(s);
    }
  }
  while (static_cast<int>(samples.size()) < kConfigurationsPerTree) {
    const int kind = static_cast<int>(samples.size()) % 3;  // 0 corner, 1 interior, 2 mixed
    std::vector<double> s(nj);
    for (int j = 0; j < nj; ++j) {
      const Interval& i = intervals[k.jointFrame(j)];
      const bool end = kind == 0 || (kind == 2 && random.unit() < 0.5);
      s[j] = end ? (random.unit() < 0.5 ? i.lo : i.hi)
                 : std::clamp(i.lo + i.width() * random.unit(), i.lo, i.hi);
    }
    samples.push_back(s);
  }

  std::vector<oracle::AffineMap> motion(nf);
  std::vector<oracle::AffineMap> origin(nf);
  std::vector<std::vector<oracle::PointEnclosure>> placed(volumes.size());
  for (std::size_t c = 0; c < samples.size(); ++c) {
    const std::vector<double>& s = samples[c];
    ++counts.configurations;
    for (int f = 0; f < nf; ++f) {
      const Frame& frame = k.frame(f);
      double value = 0.0;
      if (frame.joint) {
        value = k.frameJointValue(f, s);
        if (frame.joint->mimic) {
          const int master = k.jointIndex(frame.joint->mimic->joint);
          EXPECT_EQ(value, frame.joint->mimic->multiplier * s[master] + frame.joint->mimic->offset);
          ++counts.mimic_checks;
          if (!intervals[f].contains(value)) {
            ++counts.failures;
            ADD_FAILURE() << "mimic " << frame.joint->name << " = " << value << " outside ["
                          << intervals[f].lo << ", " << intervals[f].hi << "]";
          }
        } else {
          EXPECT_TRUE(intervals[f].contains(value));
        }
      }
      frameMaps(frame, value, motion[f], origin[f]);
      if (c == 0) {  // the test's transforms agree with Kinematics::localPose
        const Pose core = k.localPose(f, s);
        const Matrix3 linear = origin[f].linear * motion[f].linear;
        const Vec3 translation = origin[f].linear * motion[f].translation + origin[f].translation;
        EXPECT_LE((linear - core.linear()).cwiseAbs().maxCoeff(), 1e-14);
        EXPECT_LE((translation - core.translation()).cwiseAbs().maxCoeff(), 1e-14);
      }
    }

    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const Ssch& shape = model.bodies[b].shape;
      oracle::MappedPoints mp(shape.points());
      for (std::size_t step = 0; step < chains[b].size(); ++step) {
        const int v = chains[b][step];
        if (step > 0) {
          const int below = volumes[chains[b][step - 1]].frame;
          mp.apply(motion[below]);
          mp.apply(origin[below]);
        }
        const SschView view = checker.sweptVolume(v);
        for (std::size_t i = 0; i < mp.size(); ++i) {
          const PointDistance pd = pointDistance({view.points, 0.0}, mp.point(i).approx);
          const oracle::ContainmentCertificate cert =
              oracle::certifyContainment(mp, i, view.points, view.radius, shape.radius(),
                                         std::span<const std::uint32_t>(pd.index.data(), pd.count),
                                         std::span<const double>(pd.weight.data(), pd.count));
          ++counts.containment_checks;
          if (cert.stage == oracle::CertificateStage::kExact ||
              cert.stage == oracle::CertificateStage::kWitnessExact) {
            ++counts.exact_rational;
          }
          if (cert.stage != oracle::CertificateStage::kFilter &&
              cert.stage != oracle::CertificateStage::kExact) {
            ++counts.witness;
          }
          if (cert.budget > 1e-9) {
            counts.max_ratio = std::max(counts.max_ratio, cert.distance / cert.budget);
          }
          if (!cert.ok()) {
            if (++counts.failures <= 5) {
              char line[200];
              std::snprintf(line, sizeof line,
                            "tree %d configuration %zu body %zu volume %d (frame %d): distance "
                            "%.17g > budget %.17g\n",
                            index, c, b, v, volumes[v].frame, cert.distance, cert.budget);
              ADD_FAILURE() << "containment not certified: " << line
                            << oracle::describeContainmentCase(mp, i, view.points, view.radius,
                                                               shape.radius());
            }
          }
        }
        placed[v].assign(mp.size(), {});
        for (std::size_t i = 0; i < mp.size(); ++i) placed[v][i] = mp.point(i);
      }
    }

    for (std::size_t p = 0; p < checker.pairs().size(); ++p) {
      const BodyPair& pair = checker.pairs()[p];
      const double bound = checker.bound(static_cast<int>(p));
      const double ra = model.bodies[pair.body_a].shape.radius();
      const double rb = model.bodies[pair.body_b].shape.radius();
      const std::vector<oracle::PointEnclosure>& a = placed[pair.volume_a];
      const std::vector<oracle::PointEnclosure>& b = placed[pair.volume_b];
      std::vector<Vec3> pa;
      std::vector<Vec3> pb;
      for (const auto& e : a) pa.push_back(e.approx);
      for (const auto& e : b) pb.push_back(e.approx);
      if (bound > 0.0) {
        const GjkResult g = gjkDistance({pa, 0.0}, {pb, 0.0});
        const oracle::DistanceCertificate d =
            oracle::certifyDistanceBound(a, b, bound, ra, rb, g.closest_b - g.closest_a);
        ++counts.pair_checks;
        counts.pair_exact += d.used_exact;
        if (!d.proven) {
          ++counts.failures;
          ADD_FAILURE() << "tree " << index << " configuration " << c << " pair " << p << ": bound "
                        << bound << " exceeds the distance "
                        << oracle::exactHullDistance(pa, pb) - ra - rb;
        }
      }
      if (c % kExactDistanceEvery == 0) {
        // Cross-check every pair with CGAL directly (the rounding of the placed points added).
        double ea = 0.0;
        double eb = 0.0;
        for (const auto& e : a) ea = std::max(ea, e.error);
        for (const auto& e : b) eb = std::max(eb, e.error);
        const oracle::HullDistance exact = oracle::exactHullDistanceDetail(pa, pb);
        ++counts.pair_cgal_checks;
        if (bound > 0.0) {
          EXPECT_LE(exact.compareSum({bound, ra, rb, ea, eb}), 0)
              << "tree " << index << " pair " << p << " bound " << bound;
          counts.max_bound_ratio =
              std::max(counts.max_bound_ratio, bound / (exact.nearest - ra - rb));
        }
      }
    }
  }
}

TEST(CheckerContainment, RandomTreesAreStrictlyConservative) {
  Counts counts;
  for (int t = 0; t < kTrees; ++t) {
    SCOPED_TRACE(t);
    checkTree(t, 9000 + t, counts);
  }
  std::printf(
      "[ trees    ] %d trees, %ld configurations, %ld containment checks (%ld by exact rationals, "
      "%ld needed the witness search), max slack ratio %.15f (budget > 1e-9), largest volume %d "
      "points, %ld full-circle frame intervals\n",
      kTrees, counts.configurations, counts.containment_checks, counts.exact_rational,
      counts.witness, counts.max_ratio, counts.max_volume_points, counts.full_circle_frames);
  std::printf(
      "[ pairs    ] %ld positive bounds certified (%ld needed CGAL), %ld CGAL cross-checks, max "
      "bound / (d - ra - rb) %.15f; %ld mimic values checked\n",
      counts.pair_checks, counts.pair_exact, counts.pair_cgal_checks, counts.max_bound_ratio,
      counts.mimic_checks);
  EXPECT_EQ(counts.failures, 0);
  EXPECT_GE(counts.configurations, 10000);
}

}  // namespace
}  // namespace ssch
