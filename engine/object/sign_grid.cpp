#include "object/sign_grid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.hpp"

namespace frogger {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

// The block's closest surface point must lie this much beyond its half diagonal (relative), so
// rounding in the distance cannot hide a triangle touching the block.
constexpr double kSurfaceFreeSlack = 1.001;

bool is_power_of_two(int v) { return v > 0 && (v & (v - 1)) == 0; }

class Builder {
 public:
  Builder(const TriangleBvh& bvh, const WindingNumberField& winding, const Vector3d& lower, double h,
          const Vector3i& cells, double margin, std::vector<std::int8_t>& signs)
      : bvh_(bvh), winding_(winding), lower_(lower), h_(h), cells_(cells), margin_(margin), signs_(signs),
        corners_(static_cast<std::size_t>(cells.x() + 1) * static_cast<std::size_t>(cells.y() + 1) *
                     static_cast<std::size_t>(cells.z() + 1),
                 std::numeric_limits<float>::quiet_NaN()) {}

  void decide(const Vector3i& first, int size) {
    const Vector3d centre = lower_ + h_ * (first.cast<double>() + Vector3d::Constant(0.5 * size));
    const double half_diagonal = 0.5 * std::sqrt(3.0) * h_ * size;
    ++closest_queries;
    const double squared = bvh_.closest_point(centre).squared_distance;
    const double free_radius = kSurfaceFreeSlack * half_diagonal;
    if (squared > free_radius * free_radius) {
      bool all_inside = true;
      bool all_outside = true;
      for (int corner = 0; corner < 8 && (all_inside || all_outside); ++corner) {
        const Vector3i c = first + size * Vector3i(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
        const double w = std::abs(corner_value(c));
        all_inside = all_inside && w >= 0.5 + margin_;
        all_outside = all_outside && w <= 0.5 - margin_;
      }
      if (all_inside || all_outside) {
        fill(first, size, all_inside ? std::int8_t{-1} : std::int8_t{1});
        return;
      }
    }
    if (size == 1) return;  // stays undecided
    const int half = size / 2;
    for (int child = 0; child < 8; ++child) {
      decide(first + half * Vector3i(child & 1, (child >> 1) & 1, (child >> 2) & 1), half);
    }
  }

  std::size_t closest_queries = 0;
  std::size_t winding_evaluations = 0;

 private:
  double corner_value(const Vector3i& c) {
    const std::size_t index = static_cast<std::size_t>(c.x()) +
                              static_cast<std::size_t>(cells_.x() + 1) *
                                  (static_cast<std::size_t>(c.y()) +
                                   static_cast<std::size_t>(cells_.y() + 1) * static_cast<std::size_t>(c.z()));
    float& value = corners_[index];
    if (std::isnan(value)) {
      ++winding_evaluations;
      value = static_cast<float>(winding_.evaluate(lower_ + h_ * c.cast<double>()));
    }
    return value;
  }

  void fill(const Vector3i& first, int size, std::int8_t sign) {
    for (int k = first.z(); k < first.z() + size; ++k) {
      for (int j = first.y(); j < first.y() + size; ++j) {
        const std::size_t row = static_cast<std::size_t>(cells_.x()) *
                                (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells_.y()) *
                                                                   static_cast<std::size_t>(k));
        std::fill_n(signs_.begin() + static_cast<std::ptrdiff_t>(row + static_cast<std::size_t>(first.x())),
                    size, sign);
      }
    }
  }

  const TriangleBvh& bvh_;
  const WindingNumberField& winding_;
  Vector3d lower_;
  double h_;
  Vector3i cells_;
  double margin_;
  std::vector<std::int8_t>& signs_;
  std::vector<float> corners_;  // memoised winding numbers at cell corners (NaN: not yet)
};

}  // namespace

SignGrid::SignGrid(const TriangleBvh& bvh, const WindingNumberField& winding, const SignGridSettings& settings) {
  require(settings.max_cells_per_axis >= 8 && settings.max_cells_per_axis <= 256,
          "SignGridSettings.max_cells_per_axis: must be in [8, 256], got " +
              std::to_string(settings.max_cells_per_axis));
  require(is_power_of_two(settings.block_cells) && settings.block_cells <= settings.max_cells_per_axis &&
              settings.max_cells_per_axis % settings.block_cells == 0,
          "SignGridSettings.block_cells: must be a power of two dividing max_cells_per_axis, got " +
              std::to_string(settings.block_cells));
  require(std::isfinite(settings.padding_fraction) && settings.padding_fraction >= 0.0 &&
              settings.padding_fraction <= 1.0,
          "SignGridSettings.padding_fraction: must be in [0, 1]");
  require(settings.margin > 0.0 && settings.margin < 0.5, "SignGridSettings.margin: must be in (0, 0.5)");
  const auto start = std::chrono::steady_clock::now();
  const auto& nodes = bvh.nodes();
  if (nodes.empty()) return;
  const Vector3d extent = nodes.front().upper - nodes.front().lower;
  const double longest = extent.maxCoeff();
  if (!(longest > 0.0) || !std::isfinite(longest)) return;  // degenerate: everything undecided
  const double padding = settings.padding_fraction * longest;
  const double padded_longest = longest + 2.0 * padding;
  cell_size_ = padded_longest / settings.max_cells_per_axis;
  inverse_cell_size_ = 1.0 / cell_size_;
  const int block = settings.block_cells;
  for (int i = 0; i < 3; ++i) {
    const double padded = extent[i] + 2.0 * padding;
    const int blocks = std::max(1, static_cast<int>(std::ceil(padded / (cell_size_ * block) - 1e-9)));
    cells_[i] = std::min(settings.max_cells_per_axis, blocks * block);
  }
  // Centre the (rounded-up) grid on the bounding box.
  const Vector3d centre = 0.5 * (nodes.front().lower + nodes.front().upper);
  lower_ = centre - 0.5 * cell_size_ * cells_.cast<double>();
  signs_.assign(static_cast<std::size_t>(cells_.prod()), std::int8_t{0});

  Builder builder(bvh, winding, lower_, cell_size_, cells_, settings.margin, signs_);
  for (int k = 0; k < cells_.z(); k += block) {
    for (int j = 0; j < cells_.y(); j += block) {
      for (int i = 0; i < cells_.x(); i += block) builder.decide(Vector3i(i, j, k), block);
    }
  }
  build_closest_queries_ = builder.closest_queries;
  build_winding_evaluations_ = builder.winding_evaluations;
  const auto decided = static_cast<double>(std::count_if(signs_.begin(), signs_.end(), [](std::int8_t s) {
    return s != 0;
  }));
  decided_fraction_ = decided / static_cast<double>(signs_.size());
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int SignGrid::sign(const Vector3d& p) const {
  if (signs_.empty()) return 0;
  const Vector3d x = (p - lower_) * inverse_cell_size_;
  // Written so that NaN fails every test.
  if (!(x.x() >= 0.0 && x.y() >= 0.0 && x.z() >= 0.0 && x.x() < cells_.x() && x.y() < cells_.y() &&
        x.z() < cells_.z())) {
    return 0;
  }
  const auto i = static_cast<std::size_t>(x.x());
  const auto j = static_cast<std::size_t>(x.y());
  const auto k = static_cast<std::size_t>(x.z());
  return signs_[i + static_cast<std::size_t>(cells_.x()) * (j + static_cast<std::size_t>(cells_.y()) * k)];
}

}  // namespace frogger
