#include "worst_violation.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace frogger::cli {

WorstViolation worst_violation(const ConstraintViolations& v, const RefineTolerances& t) {
  const std::array<std::pair<const char*, std::pair<double, double>>, 7> groups{{
      {"joint_limits", {v.joint_limits, t.joint_limits}},
      {"surface", {v.surface, t.surface}},
      {"collision", {v.collision, t.collision}},
      {"min_weight", {v.min_weight, t.min_weight}},
      {"force_closure", {v.force_closure, t.force_closure}},
      {"coupling", {v.coupling, t.coupling}},
      {"edge_margin", {v.edge_margin, t.edge_margin}},
  }};
  WorstViolation worst{"none", 0.0, 0.0};
  for (const auto& [name, value_and_tolerance] : groups) {
    const auto [value, tolerance] = value_and_tolerance;
    // A NaN violation (a failed evaluation) is the worst there is.
    if (std::isnan(value)) return {name, value, std::numeric_limits<double>::infinity()};
    if (value <= 0.0) continue;
    const double ratio = tolerance > 0.0 ? value / tolerance : std::numeric_limits<double>::infinity();
    if (ratio > worst.ratio) worst = {name, value, ratio};
  }
  return worst;
}

}  // namespace frogger::cli
