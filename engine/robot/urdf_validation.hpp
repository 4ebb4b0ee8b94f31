#pragma once
// Structural checks of URDF text before urdfdom parses it. urdfdom reports problems only on
// the console and returns null; this pass finds them first and names the file, the element
// and the reason, with the XML line.

#include <string>
#include <vector>

namespace frogger {

/// What the check learns that urdfdom does not keep.
struct UrdfDocumentFacts {
  std::vector<std::string> joint_names_in_document_order;
};

/// Throws InputError for: malformed XML, a missing <robot> root, links or joints without a
/// (unique) name, unknown or unsupported joint types (floating, planar), missing parent/child
/// links, a link with two parents, several or no root links, kinematic loops, non-numeric or
/// non-finite numbers in origins/axes/limits/geometry, a zero axis, missing or inverted limits,
/// mimic joints naming an unknown joint, and malformed collision geometry.
UrdfDocumentFacts check_urdf_document(const std::string& urdf_text, const std::string& source);

}  // namespace frogger
