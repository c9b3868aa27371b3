#include "capture/random.hpp"

#include <array>
#include <cmath>

namespace plantrec {
namespace {

constexpr int kTable = 8192;

// Φ⁻¹ at the midpoints of kTable equal-probability cells, by Newton on erfc, once.
std::array<double, kTable + 1> makeInverseCdf() {
  std::array<double, kTable + 1> t{};
  for (int i = 0; i <= kTable; ++i) {
    const double p = std::clamp((i + 0.0) / kTable, 3.4e-6, 1 - 3.4e-6);  // clips at about ±4.5σ
    double x = 0;
    for (int it = 0; it < 60; ++it) {
      const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
      const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
      const double step = (cdf - p) / std::max(pdf, 1e-300);
      x -= std::clamp(step, -1.0, 1.0);
      if (std::abs(step) < 1e-13) break;
    }
    t[size_t(i)] = x;
  }
  return t;
}

}  // namespace

double normalFromUniform(double u) {
  static const std::array<double, kTable + 1> table = makeInverseCdf();
  const double f = u * kTable;
  const int i = std::min(int(f), kTable - 1);
  return table[size_t(i)] + (f - i) * (table[size_t(i) + 1] - table[size_t(i)]);
}

}  // namespace plantrec
