#pragma once
// Structural checks of URDF text before urdfdom parses it. urdfdom reports problems only on
// the console and returns null; this pass finds them first and names the file, the element
// and the reason, with the XML line.

#include <cstddef>
#include <string>
#include <vector>

namespace frogger {

// Sizes beyond any real hand or arm: refused (InputError) after one linear pass over the
// document, before any work that grows faster than it.
inline constexpr std::size_t kMaxUrdfBytes = std::size_t{8} << 20;
inline constexpr std::size_t kMaxUrdfLinks = 256;
inline constexpr std::size_t kMaxUrdfJoints = 256;
inline constexpr std::size_t kMaxUrdfCollisionsPerLink = 64;
inline constexpr std::size_t kMaxUrdfCollisions = 1024;

/// What the check learns that urdfdom does not keep.
struct UrdfDocumentFacts {
  std::vector<std::string> joint_names_in_document_order;
};

/// Throws InputError for: malformed XML, a missing <robot> root, links or joints without a
/// (unique) name, unknown or unsupported joint types (floating, planar), missing parent/child
/// links, a link with two parents, several or no root links, kinematic loops, non-numeric or
/// non-finite numbers in origins/axes/limits/geometry, a zero axis, missing or inverted limits,
/// mimic joints naming an unknown joint, malformed collision geometry, numbers beyond ±1e6,
/// and documents beyond the size limits above.
UrdfDocumentFacts check_urdf_document(const std::string& urdf_text, const std::string& source);

}  // namespace frogger
