#pragma once
// Parameters of the collision constraints φ_k(q) ≥ d_k of the refinement problem (method.md §6).

namespace frogger {

struct CollisionSettings {
  /// Clearance required for every pair except fingertip link vs object (m).
  double d_min = 1e-3;
  /// Depth a fingertip link's own geometry may sink into the object (m): its contact point is
  /// already held on the surface by the equality constraint. The authors use 1–5 mm.
  double d_pen = 2e-3;
  /// Pairs whose true distance is at least this far are inactive: their constraint value is the
  /// constant activation_distance − d_k with a zero gradient (m). Must exceed d_min.
  double activation_distance = 0.03;
  /// Non-sphere shapes vs a mesh object use a conservative sphere cover (sphere_cover.hpp).
  /// Below this distance (m) it is resolved to its finest spheres (error at most the cover's
  /// bulge, ~1 mm); beyond it a coarser sphere of the cover may decide, still a lower bound
  /// of the true distance: a pair that far is well clear of its limit, and the coarse value
  /// saves most of the SDF queries. 0 always resolves fully.
  double cover_detail_distance = 0.01;
  /// Adds the plane z = 0 of the world as an obstacle (arm on a table); the links of a fixed
  /// base's root rigid body stand on it and are exempt.
  bool table = false;
  /// Leaves out of the solver's rows the self pairs proven to stay at least activation_distance
  /// apart over the joint limits (self_pair_reach.hpp): their row is that constant anyway.
  /// The independent check (exact_signed_distances) still measures every pair.
  bool prune_far_self_pairs = true;
};

}  // namespace frogger
