#pragma once
// Errors raised at the engine's API boundaries. Every message names the offending input
// (file, element, field) and the reason, so a server can hand it to the caller verbatim.

#include <stdexcept>
#include <string>

namespace frogger {

/// Bad user input: a malformed file, an out-of-range option, a vector of the wrong size.
/// Servers map it to INVALID_ARGUMENT.
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
};

/// Throws InputError(message) unless `condition` holds. Use at API boundaries only.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

}  // namespace frogger
