#include "metrics/ferrari_canny.hpp"

#include <libqhull_r/libqhull_r.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "common/error.hpp"

namespace frogger {

const char* to_string(EpsilonStatus status) {
  switch (status) {
    case EpsilonStatus::kForceClosure: return "force_closure";
    case EpsilonStatus::kNotForceClosure: return "not_force_closure";
    case EpsilonStatus::kNotFullDimensional: return "not_full_dimensional";
    case EpsilonStatus::kQhullFailure: return "qhull_failure";
  }
  return "unknown";
}
namespace {

struct HullOutcome {
  bool ok = false;
  double min_origin_distance = std::numeric_limits<double>::infinity();
  std::string message;
};

// Runs qhull on `points` (6 x m, column-major = one point per column) and returns the smallest
// signed distance from the origin to a facet hyperplane (positive when the origin is inside).
HullOutcome run_qhull(std::vector<double>& points, int num_points, const char* options) {
  HullOutcome outcome;
  char* buffer = nullptr;
  size_t buffer_size = 0;
  // Capture qhull's messages instead of letting it write to stderr.
  FILE* err = open_memstream(&buffer, &buffer_size);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, err);
  std::string command = std::string("qhull ") + options;
  const int exit_code =
      qh_new_qhull(qh, 6, num_points, points.data(), False, command.data(), nullptr, err);
  if (exit_code == 0) {
    outcome.ok = true;
    facetT* facet;
    FORALLfacets {
      // qhull hyperplanes: normal . x + offset = 0 with outward unit normals, so the origin's
      // signed distance to the inside is -offset.
      outcome.min_origin_distance = std::min(outcome.min_origin_distance, -facet->offset);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  if (err != nullptr) {
    std::fclose(err);
    if (!outcome.ok && buffer != nullptr) outcome.message.assign(buffer, buffer_size);
    std::free(buffer);
  }
  return outcome;
}

}  // namespace

EpsilonResult ferrari_canny_epsilon(const Eigen::Ref<const Matrix6X>& W) {
  if (W.cols() < 1) throw InputError("ferrari_canny_epsilon: field 'W' has no columns");
  if (!W.allFinite()) throw InputError("ferrari_canny_epsilon: field 'W' has non-finite entries");
  EpsilonResult result;
  const int m = static_cast<int>(W.cols());
  const double scale = W.colwise().norm().maxCoeff();
  if (m < 7 || scale == 0.0) {
    result.status = EpsilonStatus::kNotFullDimensional;
    return result;
  }
  // Affine dimension check before qhull: a flat hull makes qhull fail with a singular initial
  // simplex, which is a legitimate answer (not force closure), not an error.
  const Eigen::Matrix<double, 6, Eigen::Dynamic> centred = W.colwise() - W.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, Eigen::Dynamic>> svd(centred);
  const double thinnest = svd.singularValues()[5];
  if (thinnest <= kEpsilonRelativeTolerance * scale * std::sqrt(static_cast<double>(m))) {
    result.status = EpsilonStatus::kNotFullDimensional;
    return result;
  }
  std::vector<double> points(W.data(), W.data() + 6 * m);
  if (W.outerStride() != 6) {
    for (int j = 0; j < m; ++j) {
      for (int r = 0; r < 6; ++r) points[static_cast<size_t>(6 * j + r)] = W(r, j);
    }
  }
  HullOutcome hull = run_qhull(points, m, "");
  if (!hull.ok) {
    std::vector<double> retry(points);
    hull = run_qhull(retry, m, "QJ");
  }
  if (!hull.ok) {
    result.status = EpsilonStatus::kQhullFailure;
    result.qhull_message = hull.message;
    return result;
  }
  if (hull.min_origin_distance <= kEpsilonRelativeTolerance * scale) {
    result.status = EpsilonStatus::kNotForceClosure;
    return result;
  }
  result.status = EpsilonStatus::kForceClosure;
  result.epsilon = hull.min_origin_distance;
  return result;
}

}  // namespace frogger
