#pragma once
// Options of the heuristic initial-guess sampler (method.md §8). Defaults are the authors'
// figures; lengths in m, angles as cosines.

#include <optional>

#include "sampler/palm_fingertip_ik.hpp"

namespace frogger {

struct SamplerOptions {
  /// vMF concentration of the noise on the palm's spread axis.
  double kappa = 20.0;

  /// Palm origin to the object's box surface along the palm normal, no table.
  double palm_distance = 0.05;

  /// World height (z) of a horizontal table plane the object rests on (normal +z), or nullopt
  /// for no table (floating hand, object alone at X_WO). With a table the palm distance depends
  /// on the object's height H above it:
  ///   H ≥ short_object_height:       table_palm_distance (4 cm);
  ///   H ≤ very_short_object_height:  very_short_palm_distance (7 cm);
  ///   in between: linear between the two (with the defaults: 4 cm + (6 cm − H)).
  /// Objects lower than short_object_height are approached from above only.
  std::optional<double> table_height;
  double table_palm_distance = 0.04;
  double short_object_height = 0.06;
  double very_short_object_height = 0.03;
  double very_short_palm_distance = 0.07;
  /// "From above": palm normal n with −n_z ≥ this (0.7 ≈ within 45° of straight down).
  double top_approach_min_cos = 0.7;
  /// With a table, palm origins lower than table_height + this are rejected (no approach from
  /// under or level with the table).
  double palm_table_clearance = 0.02;
  /// Axis draws per sample before falling back to a straight top-down approach (table only).
  int max_axis_attempts = 50;

  /// Fingertip targets: this far out of the palm along its normal, ...
  double fingertip_depth = 0.08;
  /// ... the non-thumb fingers spread evenly over ±this along the spread axis, ...
  double finger_spread_half_width = 0.04;
  /// ... thumb and fingers apart by the box width along the finger direction times this.
  double grasp_width_scale = 1.0;

  IkOptions ik;
};

}  // namespace frogger
