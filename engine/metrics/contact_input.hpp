#pragma once
// Validation of the per-contact inputs shared by every metric (API-boundary checks).

#include <Eigen/Core>
#include <string_view>

namespace frogger {

/// Normals must satisfy | ||n|| - 1 | <= this.
inline constexpr double kUnitNormalTolerance = 1e-5;

/// Throws InputError (prefixed with `context`) unless p_OC and n_OC are both 3 x nc with nc >= 1,
/// all entries finite, and every column of n_OC a unit vector. Names the field and contact index.
void validate_contacts(std::string_view context, const Eigen::Ref<const Eigen::Matrix3Xd>& p_OC,
                       const Eigen::Ref<const Eigen::Matrix3Xd>& n_OC);

}  // namespace frogger
