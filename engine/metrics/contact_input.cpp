#include "metrics/contact_input.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"

namespace frogger {

void validate_contacts(std::string_view context, const Eigen::Ref<const Eigen::Matrix3Xd>& p_OC,
                       const Eigen::Ref<const Eigen::Matrix3Xd>& n_OC) {
  // Built only on failure: validation runs on every evaluation and must not allocate.
  const auto where = [context] { return std::string(context); };
  if (!(p_OC.cols() >= 1))
    throw InputError(where() + ": field 'p_OC' must have at least one contact column");
  if (!(n_OC.cols() == p_OC.cols()))
    throw InputError(where() + ": field 'n_OC' has " + std::to_string(n_OC.cols()) +
                     " columns but 'p_OC' has " + std::to_string(p_OC.cols()));
  for (Eigen::Index i = 0; i < p_OC.cols(); ++i) {
    if (!(p_OC.col(i).allFinite()))
      throw InputError(where() + ": field 'p_OC' contact " + std::to_string(i) + " is not finite");
    if (!(n_OC.col(i).allFinite()))
      throw InputError(where() + ": field 'n_OC' contact " + std::to_string(i) + " is not finite");
    const double norm = n_OC.col(i).norm();
    if (!(std::abs(norm - 1.0) <= kUnitNormalTolerance))
      throw InputError(where() + ": field 'n_OC' contact " + std::to_string(i) +
                       " is not a unit vector (norm " + std::to_string(norm) + ")");
  }
}

}  // namespace frogger
