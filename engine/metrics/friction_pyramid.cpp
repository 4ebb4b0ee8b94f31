#include "metrics/friction_pyramid.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"

namespace frogger {

FrictionPyramid::FrictionPyramid(double mu, int num_sides) : mu_(mu) {
  if (!(std::isfinite(mu) && mu > 0.0))
    throw InputError("FrictionPyramid: field 'mu' must be finite and > 0, got " +
                     std::to_string(mu));
  if (!(num_sides >= 3))
    throw InputError("FrictionPyramid: field 'num_sides' must be >= 3, got " +
                     std::to_string(num_sides));
  edges_C_.resize(3, num_sides);
  const double inv_norm = 1.0 / std::sqrt(1.0 + mu * mu);
  for (int k = 0; k < num_sides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / num_sides;
    edges_C_.col(k) << mu * std::cos(angle) * inv_norm, mu * std::sin(angle) * inv_norm, inv_norm;
  }
}

}  // namespace frogger
