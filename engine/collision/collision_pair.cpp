#include "collision/collision_pair.hpp"

namespace frogger {

const char* to_string(PairKind kind) {
  switch (kind) {
    case PairKind::kSelf:
      return "self";
    case PairKind::kObject:
      return "object";
    case PairKind::kTable:
      return "table";
  }
  return "unknown";
}

}  // namespace frogger
