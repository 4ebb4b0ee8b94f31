#include "percentiles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.hpp"

namespace frogger::cli {

double percentile(std::vector<double> values, double p) {
  require(p >= 0.0 && p <= 1.0, "percentile: p must be in [0, 1], got " + std::to_string(p));
  std::erase_if(values, [](double v) { return std::isnan(v); });
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * p;
  const auto lower = static_cast<std::size_t>(std::floor(h));
  const std::size_t upper = std::min(lower + 1, values.size() - 1);
  const double fraction = h - static_cast<double>(lower);
  // An exact rank needs no interpolation (and must not produce inf − inf).
  if (fraction == 0.0) return values[lower];
  return values[lower] + fraction * (values[upper] - values[lower]);
}

Quartiles quartiles(const std::vector<double>& values) {
  Quartiles q;
  q.median = percentile(values, 0.5);
  q.q1 = percentile(values, 0.25);
  q.q3 = percentile(values, 0.75);
  q.count = static_cast<int>(std::count_if(values.begin(), values.end(),
                                           [](double v) { return !std::isnan(v); }));
  return q;
}

}  // namespace frogger::cli
