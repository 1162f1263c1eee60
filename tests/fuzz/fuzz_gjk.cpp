// libFuzzer target: Ssch construction and GJK on fuzzed point sets.
//
// The bytes are read as two sets of 1..16 points and radii, at a scale from 1 nm to 1e9 m (what
// the fitter and models hold; see kMaxCoordinate in hull_points.hpp), with an offset between the
// sets so that separated, touching and overlapping pairs all occur. Checked, from outside GJK:
//   - the bounds are numbers with 0 <= lower <= upper;
//   - lower is a lower bound: no larger than the distance of the closest pair of generating
//     points minus both radii (an upper bound on the true distance), up to that brute-force
//     distance's own rounding;
//   - a warm start on the same geometry gives bounds that hold just as well.
// The tail of the input, read as raw doubles, must either build an Ssch or raise InputError
// (never anything else), and an Ssch that was built holds only finite numbers.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "fuzz_check.hpp"
#include "ssch/gjk.hpp"
#include "ssch/ssch.hpp"

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  /// In [-1, 1).
  double unit() {
    const auto high = static_cast<std::uint16_t>(byte() << 8);
    const auto raw = static_cast<std::int16_t>(high | byte());
    return raw / 32768.0;
  }
  std::size_t left() const { return size_ - std::min(at_, size_); }
  double rawDouble() {
    std::uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits = bits << 8 | byte();
    double x = 0.0;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

std::vector<ssch::Vec3> points(Bytes& in, int count, double scale, const ssch::Vec3& offset) {
  std::vector<ssch::Vec3> out;
  for (int i = 0; i < count; ++i) {
    out.push_back(offset + scale * ssch::Vec3(in.unit(), in.unit(), in.unit()));
  }
  return out;
}

void checkBounds(const ssch::GjkResult& r, const ssch::Ssch& a, const ssch::Ssch& b) {
  SSCH_FUZZ_CHECK(!std::isnan(r.lower) && !std::isnan(r.upper));
  SSCH_FUZZ_CHECK(r.lower >= 0.0 && r.lower <= r.upper);
  double closest = std::numeric_limits<double>::infinity();
  for (const ssch::Vec3& p : a.points()) {
    for (const ssch::Vec3& q : b.points()) closest = std::min(closest, (p - q).norm());
  }
  const double radii = a.radius() + b.radius();
  const double rounding = 8 * std::numeric_limits<double>::epsilon() * (closest + radii);
  SSCH_FUZZ_CHECK(r.lower <= std::max(0.0, closest - radii) + rounding);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const int na = 1 + in.byte() % 16;
  const int nb = 1 + in.byte() % 16;
  const double scale = std::pow(10.0, in.byte() % 19 - 9);
  const ssch::Vec3 offset = 3 * scale * ssch::Vec3(in.unit(), in.unit(), in.unit());
  const ssch::Ssch a(points(in, na, scale, ssch::Vec3::Zero()), scale * std::abs(in.unit()));
  const ssch::Ssch b(points(in, nb, scale, offset), scale * std::abs(in.unit()));

  const ssch::GjkResult cold = ssch::gjkDistance(a.view(), b.view());
  checkBounds(cold, a, b);
  ssch::GjkState state;
  ssch::gjkDistance(a.view(), b.view(), {}, &state);
  checkBounds(ssch::gjkDistance(a.view(), b.view(), {}, &state), a, b);

  // Untrusted raw numbers: an Ssch or an InputError, nothing else.
  if (in.left() >= 32) {
    const double radius = in.rawDouble();
    std::vector<ssch::Vec3> raw;
    while (in.left() >= 24) raw.emplace_back(in.rawDouble(), in.rawDouble(), in.rawDouble());
    try {
      const ssch::Ssch s(raw, radius, "fuzz");
      SSCH_FUZZ_CHECK(std::isfinite(s.radius()) && s.radius() >= 0.0 && s.size() > 0);
      for (const ssch::Vec3& p : s.points()) SSCH_FUZZ_CHECK(p.allFinite());
    } catch (const ssch::InputError&) {
    }
  }
  return 0;
}
