#pragma once
// Ferrari-Canny epsilon (L2): the radius of the largest origin-centred ball inside the convex hull
// of the primitive wrenches (columns of W), i.e. the distance from the origin to the nearest facet
// of the 6-D hull. Computed with qhull (reentrant libqhull_r: no global state, thread-safe when
// each call has its own qhT, which this function keeps on its stack).

#include <Eigen/Core>
#include <string>

#include "metrics/grasp_map.hpp"

namespace frogger {

enum class EpsilonStatus {
  kForceClosure,        ///< origin strictly inside a full-dimensional hull: epsilon > 0
  kNotForceClosure,     ///< origin outside or on the boundary: epsilon = -1
  kNotFullDimensional,  ///< columns span less than 6 affine dimensions (or m < 7): epsilon = -1
  kQhullFailure,        ///< qhull reported an error even with joggled input: epsilon = -1
};

/// "force_closure", "not_force_closure", "not_full_dimensional" or "qhull_failure" (the API's
/// and the JSON reports' epsilon_status).
const char* to_string(EpsilonStatus status);

struct EpsilonResult {
  double epsilon = -1.0;  ///< same units as W (mixed N / N m for unit forces)
  EpsilonStatus status = EpsilonStatus::kQhullFailure;
  std::string qhull_message;  ///< qhull's error text when status == kQhullFailure
};

/// Relative tolerance (of the largest column norm) under which the origin counts as on the hull
/// boundary and the hull's thinnest direction counts as flat.
inline constexpr double kEpsilonRelativeTolerance = 1e-10;

/// Epsilon of the columns of W (6 x m, finite; throws InputError naming 'W' otherwise).
/// qhull runs with its default merged facets ("Qx" pre-merging in 6-D), which keep exact
/// hyperplanes when pyramid edges are coplanar; only if that raises a precision error does it
/// retry with "QJ" (joggled input, fixed seed), whose perturbation is of order 1e-11.
EpsilonResult ferrari_canny_epsilon(const Eigen::Ref<const Matrix6X>& W);

}  // namespace frogger
