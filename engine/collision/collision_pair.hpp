#pragma once
// One collision constraint φ_k(q) ≥ d_k between two bodies.

namespace frogger {

enum class PairKind {
  kSelf,    ///< two robot links
  kObject,  ///< a robot link vs the object
  kTable,   ///< a robot link vs the table plane z = 0 of the world
};

/// "self", "object" or "table".
const char* to_string(PairKind kind);

/// A link-level pair: φ is the minimum over the pairs of their collision shapes.
struct CollisionPair {
  PairKind kind = PairKind::kSelf;
  int link_a = -1;  ///< index into RobotModel::links()
  int link_b = -1;  ///< second link for kSelf, −1 for kObject / kTable
  /// d_k (m): d_min, or −d_pen for a fingertip link vs the object.
  double required_distance = 0.0;
};

}  // namespace frogger
