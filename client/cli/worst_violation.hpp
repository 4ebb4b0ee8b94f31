#pragma once
// Which constraint group is furthest out of tolerance, for one-line reports.

#include <string>

#include "refine/grasp_validation.hpp"
#include "refine/refine_options.hpp"

namespace frogger::cli {

struct WorstViolation {
  std::string group;   ///< "joint_limits", "surface", ... (the largest ratio wins)
  double value = 0.0;  ///< its violation, in the group's units (m, rad, dimensionless)
  double ratio = 0.0;  ///< value / tolerance: ≤ 1 means within tolerance
};

/// The group with the largest violation relative to its tolerance; "none" with zeros when
/// nothing is violated at all.
WorstViolation worst_violation(const ConstraintViolations& violations, const RefineTolerances& tolerances);

}  // namespace frogger::cli
