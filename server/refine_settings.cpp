#include "refine_settings.hpp"

namespace frogger::server {

const char* to_string(RefineMethod method) {
  switch (method) {
    case RefineMethod::kFrogger: return "frogger";
    case RefineMethod::kWu: return "wu";
  }
  return "unknown";
}

std::uint64_t candidate_seed(std::uint64_t request_seed, std::uint64_t index) {
  // SplitMix64 finaliser over a golden-ratio-spaced sequence: distinct, well-mixed streams.
  std::uint64_t z = request_seed + (index + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace frogger::server
