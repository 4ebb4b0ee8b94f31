#include "refine_settings.hpp"

#include "refine/trial_loop.hpp"

namespace frogger::server {

const char* to_string(RefineMethod method) {
  switch (method) {
    case RefineMethod::kFrogger: return "frogger";
    case RefineMethod::kWu: return "wu";
  }
  return "unknown";
}

std::uint64_t candidate_seed(std::uint64_t request_seed, std::uint64_t index) {
  return frogger::candidate_seed(request_seed, index);
}

}  // namespace frogger::server
