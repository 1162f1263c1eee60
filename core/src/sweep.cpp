// Sweep operators, eq. 18 and 24-28, each written as affine maps of the input points.
//
// With A = a a^T the projection on the axis, R(x) the rotation about a by x and (O, t) the fixed
// origin, an input point p has axial part A p and radial part (I - A) p, and:
//   circ1  (eq. 24)  O (R(lo) + R(hi)) / 2 p + t                       r' = r + sin(phi) rho_max
//   circ2  (eq. 25)  O (R(lo) + f R(mid) (I - A)) p + t, same with hi   r' = r + f rho_max
//   circS  (eq. 26)  O R(lo) p + t, O R(hi) p + t,
//                    O (A + (1 / cos da) R(lo + (2s+1) da) (I - A)) p + t, s < N
//   trans1 (eq. 27)  O p + O (lo + hi) / 2 a + t                        r' = r + (hi - lo) / 2
//   trans2 (eq. 28)  O p + O lo a + t, O p + O hi a + t
// with phi = (hi - lo) / 2, f = (1 - cos phi) / 2, mid = lo + phi, da = (hi - lo) / (2N).
// Full-circle bounds (interval too wide): circ1 and circ2 map every point to its circle's centre
// O A p + t with r' = r + rho_max; circS uses the regular (N+2)-gon around the circle,
// O (A + (1 / cos(pi / (N+2))) R(2 pi k / (N+2)) (I - A)) p + t.
//
// FLOPs: 70 per rotation matrix and 45 per 3x3 product while preparing a joint (once per cycle);
// per input point 17 (rho) and per output point 18 (one affine map), plus 9 when the point's move
// since the last cycle is measured (eq. 30, fused into the sweep by the real-time checker).
#include "ssch/sweep.hpp"

#include "lanes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

namespace ssch {
namespace {

using Matrix3 = Eigen::Matrix3d;
constexpr std::uint64_t kFlopsRotationMatrix = 70;
constexpr std::uint64_t kFlopsMatrixProduct = 45;
constexpr std::uint64_t kFlopsRho = 17;  // dot 5, radial part 6, squared norm 5, max 1
constexpr std::uint64_t kFlopsAffinePoint = 18;
constexpr std::uint64_t kFlopsMovePoint = 9;  // eq. 30: difference 3, squared norm 5, max 1

Matrix3 rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

using lanes::Pair;

void setMap(JointSweep& s, int k, const Pose& origin, const Matrix3& linear, const Vec3& shift) {
  s.linear[k] = origin.linear() * linear;
  s.translation[k] = origin.linear() * shift + origin.translation();
  s.translation_norm = std::max(s.translation_norm, s.translation[k].norm());
}

rounding::SweepFormula revoluteFormula(SweepOperator::Kind kind, bool full_circle) {
  using Formula = rounding::SweepFormula;
  if (kind == SweepOperator::Kind::kCircS)
    return full_circle ? Formula::kCircSFull : Formula::kCircS;
  if (full_circle) return Formula::kCircleCentre;
  return kind == SweepOperator::Kind::kCirc2 ? Formula::kCirc2 : Formula::kCirc1;
}

}  // namespace

int sweepMultiplier(const SweepOperator& op) {
  switch (op.kind) {
    case SweepOperator::Kind::kCirc1:
    case SweepOperator::Kind::kTrans1:
      return 1;
    case SweepOperator::Kind::kCirc2:
    case SweepOperator::Kind::kTrans2:
      return 2;
    case SweepOperator::Kind::kCircS:
      return op.segments + 2;
  }
  return 1;
}

JointSweep prepareFixed(const Pose& origin) {
  JointSweep s;
  setMap(s, 0, origin, Matrix3::Identity(), Vec3::Zero());
  s.budget = rounding::sweepBudget(rounding::SweepFormula::kFixed, 0.0, 0.0, s.translation_norm);
  s.linear_norm = rounding::mapGainBound(1.0);
  return s;
}

void prepareJointSweep(const Joint& joint, const Interval& interval, const Pose& origin,
                       std::uint64_t& flops, JointSweep& s) {
  using Kind = SweepOperator::Kind;
  // Every member but the maps beyond `count` (never read) is set anew.
  s.radius_per_rho = 0.0;
  s.radius_offset = 0.0;
  s.translation_norm = 0.0;
  s.full_circle = false;
  s.count = sweepMultiplier(joint.sweep);
  s.axis = joint.axis.normalized();
  const double lo = interval.lo;
  const double hi = interval.hi;
  const Vec3 zero = Vec3::Zero();
  const Matrix3 identity = Matrix3::Identity();
  flops += s.count * kFlopsMatrixProduct;
  if (joint.type == JointType::kPrismatic) {
    if (joint.sweep.kind == Kind::kTrans1) {
      setMap(s, 0, origin, identity, 0.5 * (lo + hi) * s.axis);
      s.radius_offset = 0.5 * (hi - lo);
    } else {
      setMap(s, 0, origin, identity, lo * s.axis);
      setMap(s, 1, origin, identity, hi * s.axis);
    }
    s.budget =
        rounding::sweepBudget(rounding::SweepFormula::kPrismatic, lo, hi, s.translation_norm);
    s.linear_norm = rounding::mapGainBound(1.0);
    return;
  }
  const Matrix3 axial = s.axis * s.axis.transpose();
  const Matrix3 radial = identity - axial;
  const double width = hi - lo;
  const double phi = 0.5 * width;
  double gain = 1.0;  // operator norm of the maps in exact arithmetic: rotations and A have 1
  switch (joint.sweep.kind) {
    case Kind::kCirc1:
    case Kind::kCirc2: {
      s.full_circle = !(width < std::numbers::pi);
      if (s.full_circle) {
        for (int k = 0; k < s.count; ++k) setMap(s, k, origin, axial, zero);
        s.radius_per_rho = 1.0;
        break;
      }
      const Matrix3 r_lo = rotation(s.axis, lo);
      const Matrix3 r_hi = rotation(s.axis, hi);
      flops += 2 * kFlopsRotationMatrix;
      if (joint.sweep.kind == Kind::kCirc1) {
        setMap(s, 0, origin, 0.5 * (r_lo + r_hi), zero);  // eq. 24
        s.radius_per_rho = std::sin(phi);
      } else {
        const double f = 0.5 * (1.0 - std::cos(phi));  // eq. 25
        const Matrix3 shift = f * rotation(s.axis, lo + phi) * radial;
        flops += kFlopsRotationMatrix + kFlopsMatrixProduct;
        setMap(s, 0, origin, r_lo + shift, zero);
        setMap(s, 1, origin, r_hi + shift, zero);
        s.radius_per_rho = f;
        gain = 1.0 + f;
      }
      break;
    }
    case Kind::kCircS: {
      const int segments = joint.sweep.segments;
      const double step = width / (2.0 * segments);  // eq. 26: Delta alpha
      s.full_circle = !(step <= std::numbers::pi / 3.0);
      if (s.full_circle) {
        const int corners = segments + 2;
        const double scale = 1.0 / std::cos(std::numbers::pi / corners);
        gain = scale;  // A + scale R (I - A): 1 on the axis, scale across it
        for (int k = 0; k < corners; ++k) {
          setMap(s, k, origin,
                 axial + scale * rotation(s.axis, 2.0 * std::numbers::pi * k / corners) * radial,
                 zero);
        }
      } else {
        setMap(s, 0, origin, rotation(s.axis, lo), zero);
        setMap(s, 1, origin, rotation(s.axis, hi), zero);
        const double scale = 1.0 / std::cos(step);
        gain = scale;
        for (int k = 0; k < segments; ++k) {
          setMap(s, 2 + k, origin,
                 axial + scale * rotation(s.axis, lo + (2 * k + 1) * step) * radial, zero);
        }
      }
      flops += (segments + 2) * (kFlopsRotationMatrix + kFlopsMatrixProduct);
      break;
    }
    default:
      break;
  }
  s.budget = rounding::sweepBudget(revoluteFormula(joint.sweep.kind, s.full_circle), lo, hi,
                                   s.translation_norm);
  s.linear_norm = rounding::mapGainBound(gain);
}

JointSweep prepareJointSweep(const Joint& joint, const Interval& interval, const Pose& origin,
                             std::uint64_t& flops) {
  JointSweep s;
  prepareJointSweep(joint, interval, origin, flops, s);
  return s;
}

namespace {

// The point loop of applySweeps in the W lanes of vector type V: the tasks of one batch (volumes
// swept by the same joint sweep), W input points at a time, on the raw coordinates (Vec3 is three
// packed doubles). Eigen's fixed-size 3x3 product on unaligned vectors cost about three times as
// many instructions, and this loop is most of a real-time cycle's fixed part. A batch loads the
// maps' entries once for all its tasks: most volumes have 2 to 32 points, and setting the entries
// up cost about as much as sweeping such a volume (callgrind).
// One pass applies one map, or both maps of a two-map sweep (circ2, trans2): each input group is
// then loaded and its rho taken once, and the group's 2 W outputs, which are consecutive in `dst`
// (point by point, map by map), are interleaved in registers and stored (and, for eq. 30, their
// old values loaded) with whole-vector moves instead of one coordinate at a time.
// A partial last group repeats the last point in its spare lanes (computed and stored again,
// identically), so every point takes the same path, and every lane evaluates the same expressions
// in the same order: each output is what the one-point formula rounds to, whatever W, the pass
// structure, the batch and the instruction set. Each task receives max rho^2 and, with `measure`,
// max |p - p'|^2 over its overwritten points (eq. 30; maxima, so the order of the points and of
// the passes does not matter: a NaN never wins the comparison, so no lane ever holds one).
template <typename V, int W>
[[gnu::always_inline]] inline void sweepPoints(const JointSweep& s, detail::SweepTask* tasks,
                                               std::size_t count) {
  const std::size_t m = static_cast<std::size_t>(s.count);
  const double ax = s.axis.x(), ay = s.axis.y(), az = s.axis.z();
  // Maps k0 .. k0 + M - 1 (M = 1 or 2) over all points of every task; the pass of map 0 also
  // takes rho, and every pass takes eq. 30's moves of the outputs it overwrites for the tasks
  // that measure them.
  const auto pass = [&](std::size_t k0, auto maps, auto with_rho) __attribute__((always_inline)) {
    constexpr int M = decltype(maps)::value;
    // The maps' entries in locals: stores to `dst` could otherwise alias them for the compiler.
    struct Map {
      double a00, a01, a02, a10, a11, a12, a20, a21, a22, tx, ty, tz;
    };
    const auto load = [&](std::size_t k) {
      const Matrix3& a = s.linear[k];
      const Vec3& t = s.translation[k];
      return Map{a(0, 0), a(0, 1), a(0, 2), a(1, 0), a(1, 1), a(1, 2),
                 a(2, 0), a(2, 1), a(2, 2), t.x(),   t.y(),   t.z()};
    };
    const Map f = load(k0);
    [[maybe_unused]] const Map g = load(M == 2 ? k0 + 1 : k0);
    const auto apply =
        [](const Map& c, V x, V y, V z, V& ox, V& oy, V& oz) __attribute__((always_inline)) {
      ox = c.a00 * x + c.a01 * y + c.a02 * z + c.tx;
      oy = c.a10 * x + c.a11 * y + c.a12 * z + c.ty;
      oz = c.a20 * x + c.a21 * y + c.a22 * z + c.tz;
    };
    // This pass writes every output of its points: a group's W M outputs are consecutive.
    const bool whole = static_cast<std::size_t>(M) == m;
    // One task's points, with or without eq. 30's moves.
    const auto sweepTask = [&](detail::SweepTask & task, auto with_move)
        __attribute__((always_inline)) {
      const double* __restrict in = task.in;
      double* __restrict dst = task.out;
      const std::size_t n = task.n;
      V max_rho2 = V{} + 0.0;
      V max_move2 = V{} + 0.0;
      // eq. 30's move of the W consecutive output points from `first` on (new values nx, ny,
      // nz), then their store.
      const auto emit = [&](std::size_t first, V nx, V ny, V nz) __attribute__((always_inline)) {
        double* o = dst + 3 * first;
        if constexpr (decltype(with_move)::value) {
          V old_x, old_y, old_z;
          lanes::loadPoints<V, W>(o, old_x, old_y, old_z);
          const V dx = nx - old_x, dy = ny - old_y, dz = nz - old_z;
          const V d2 = dx * dx + dy * dy + dz * dz;
          max_move2 = d2 > max_move2 ? d2 : max_move2;
        }
        lanes::storePoints<V, W>(o, nx, ny, nz);
      };
      // One group of W points: `at` their indices, `full` when they are l .. l + W - 1
      // (n - l >= W), which loads them, and stores their outputs when the pass is whole, with
      // whole-vector moves.
      const auto group = [&](std::size_t l, bool full) __attribute__((always_inline)) {
        std::size_t at[W];
        V x, y, z;
        for (int j = 0; j < W; ++j) at[j] = std::min(l + j, n - 1);
        if (full) {
          lanes::loadPoints<V, W>(in + 3 * l, x, y, z);
        } else {
          for (int j = 0; j < W; ++j) {
            x[j] = in[3 * at[j]];
            y[j] = in[3 * at[j] + 1];
            z[j] = in[3 * at[j] + 2];
          }
        }
        if constexpr (decltype(with_rho)::value) {
          // rho from the radial part itself: |p|^2 - (p . a)^2 would cancel near the axis.
          const V along = x * ax + y * ay + z * az;
          const V ux = x - along * ax, uy = y - along * ay, uz = z - along * az;
          const V r2 = ux * ux + uy * uy + uz * uz;
          max_rho2 = r2 > max_rho2 ? r2 : max_rho2;
        }
        V o[M][3];
        apply(f, x, y, z, o[0][0], o[0][1], o[0][2]);
        if constexpr (M == 2) apply(g, x, y, z, o[1][0], o[1][1], o[1][2]);
        if (full && whole) {
          if constexpr (M == 1) {
            emit(l, o[0][0], o[0][1], o[0][2]);
          } else {
            V lo[3], hi[3];  // outputs 0 .. W - 1 and W .. 2 W - 1 of the group
            for (int c = 0; c < 3; ++c) lanes::interleave<V, W>(o[0][c], o[1][c], lo[c], hi[c]);
            emit(l * m, lo[0], lo[1], lo[2]);
            emit(l * m + W, hi[0], hi[1], hi[2]);
          }
          return;
        }
        // One output point at a time; every old value is read before any is overwritten, since
        // the spare lanes of a partial group write the last point's outputs again.
        if constexpr (decltype(with_move)::value) {
          for (int q = 0; q < M; ++q) {
            V old_x, old_y, old_z;
            for (int j = 0; j < W; ++j) {
              const double* old = dst + 3 * (at[j] * m + k0 + q);
              old_x[j] = old[0];
              old_y[j] = old[1];
              old_z[j] = old[2];
            }
            const V dx = o[q][0] - old_x, dy = o[q][1] - old_y, dz = o[q][2] - old_z;
            const V d2 = dx * dx + dy * dy + dz * dz;
            max_move2 = d2 > max_move2 ? d2 : max_move2;
          }
        }
        for (int q = 0; q < M; ++q) {
          for (int j = 0; j < W; ++j) {
            double* out = dst + 3 * (at[j] * m + k0 + q);
            out[0] = o[q][0][j];
            out[1] = o[q][1][j];
            out[2] = o[q][2][j];
          }
        }
      };
      std::size_t l = 0;
      for (; l + W <= n; l += W) group(l, true);
      if (l < n) group(l, false);
      double rho2 = 0.0;
      double move2 = 0.0;
      for (int j = 0; j < W; ++j) {
        rho2 = std::max(rho2, max_rho2[j]);
        move2 = std::max(move2, max_move2[j]);
      }
      if constexpr (decltype(with_rho)::value) {
        task.rho2 = rho2;
        task.move2 = move2;
      } else {
        task.move2 = std::max(task.move2, move2);
      }
    };
    for (std::size_t t = 0; t < count; ++t) {
      if (tasks[t].measure) {
        sweepTask(tasks[t], std::true_type{});
      } else {
        sweepTask(tasks[t], std::false_type{});
      }
    }
  };
  using One = std::integral_constant<int, 1>;
  if (m == 2) {
    pass(0, std::integral_constant<int, 2>{}, std::true_type{});
    return;
  }
  pass(0, One{}, std::true_type{});
  for (std::size_t k = 1; k < m; ++k) pass(k, One{}, std::false_type{});
}

}  // namespace

namespace detail {

void sweepTasksBaseline(const JointSweep& s, SweepTask* tasks, std::size_t count) {
  sweepPoints<Pair, 2>(s, tasks, count);
}

#if defined(__x86_64__)
// Four lanes, compiled for AVX2 without FMA (so it rounds exactly as the baseline does).
using Quad = double __attribute__((vector_size(32)));

__attribute__((target("avx2"))) void sweepTasksAvx2(const JointSweep& s, SweepTask* tasks,
                                                    std::size_t count) {
  sweepPoints<Quad, 4>(s, tasks, count);
}
#else
void sweepTasksAvx2(const JointSweep& s, SweepTask* tasks, std::size_t count) {
  sweepTasksBaseline(s, tasks, count);
}
#endif

namespace {

// One task through `loop` (sweepTasksBaseline or sweepTasksAvx2).
void sweepOne(void (*loop)(const JointSweep&, SweepTask*, std::size_t), const JointSweep& s,
              const double* in, std::size_t n, double* dst, bool measure, double& rho2,
              double& move2) {
  SweepTask task;
  task.in = in;
  task.n = n;
  task.out = dst;
  task.measure = measure;
  loop(s, &task, 1);
  rho2 = task.rho2;
  move2 = task.move2;
}

}  // namespace

void sweepPointsBaseline(const JointSweep& s, const double* in, std::size_t n, double* dst,
                         bool measure, double& rho2, double& move2) {
  sweepOne(sweepTasksBaseline, s, in, n, dst, measure, rho2, move2);
}

void sweepPointsAvx2(const JointSweep& s, const double* in, std::size_t n, double* dst,
                     bool measure, double& rho2, double& move2) {
  sweepOne(sweepTasksAvx2, s, in, n, dst, measure, rho2, move2);
}

}  // namespace detail

void applySweeps(const JointSweep& s, std::span<SweepJob> jobs, std::uint64_t& flops) {
  const std::size_t m = static_cast<std::size_t>(s.count);
  const auto loop = detail::hasAvx2() ? detail::sweepTasksAvx2 : detail::sweepTasksBaseline;
  // The point loop's tasks in chunks on the stack (no allocation).
  constexpr std::size_t kChunk = 32;
  detail::SweepTask tasks[kChunk];
  for (std::size_t first = 0; first < jobs.size(); first += kChunk) {
    const std::size_t count = std::min(kChunk, jobs.size() - first);
    for (std::size_t t = 0; t < count; ++t) {
      SweepJob& job = jobs[first + t];
      tasks[t].in = job.points.data()->data();
      tasks[t].n = job.points.size();
      tasks[t].out = job.out.data()->data();
      tasks[t].measure = job.measure;
    }
    loop(s, tasks, count);
    for (std::size_t t = 0; t < count; ++t) {
      SweepJob& job = jobs[first + t];
      const std::size_t n = job.points.size();
      flops += n * (kFlopsRho + m * (kFlopsAffinePoint + (job.measure ? kFlopsMovePoint : 0)));
      if (job.measure) job.max_move = std::sqrt(tasks[t].move2);
      const double rho = std::sqrt(tasks[t].rho2);
      const double radius_out = job.radius + s.radius_per_rho * rho + s.radius_offset;
      // The rounding budget (rounding.hpp): the output contains the exact swept volume of the
      // double inputs, and norm_bound is a true bound on the output points' norms for the next
      // step.
      job.result.radius = rounding::sweepRadius(radius_out, s.budget, job.norm_bound, rho);
      job.result.norm_bound =
          rounding::sweepNormBound(s.linear_norm, job.norm_bound, s.translation_norm);
    }
  }
}

SweepOutput applySweep(const JointSweep& s, std::span<const Vec3> points, double radius,
                       double norm_bound, std::span<Vec3> out, std::uint64_t& flops,
                       double* max_move) {
  SweepJob job;
  job.points = points;
  job.radius = radius;
  job.norm_bound = norm_bound;
  job.out = out;
  job.measure = max_move != nullptr;
  applySweeps(s, {&job, 1}, flops);
  if (max_move) *max_move = job.max_move;
  return job.result;
}

}  // namespace ssch
