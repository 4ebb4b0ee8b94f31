#pragma once
// MJCF text of a grasp scene (see sim_scene_spec.hpp for what it contains). Element names:
// links keep their URDF names as bodies, joints their URDF names, hand actuators "servo:<joint>" (position servos, or
// torque motors under the grasp controller),
// fingertip contact points are sites "tip:<fingertip>", the object body "frogger_object", its
// kinematic base target "frogger_base_target", the table plane "frogger_table".

#include <string>

#include "sim/sim_scene_spec.hpp"

namespace frogger {

inline constexpr const char* kSimObjectBody = "frogger_object";
inline constexpr const char* kSimBaseTargetBody = "frogger_base_target";
inline constexpr const char* kSimTableGeom = "frogger_table";
inline constexpr const char* kSimServoPrefix = "servo:";
inline constexpr const char* kSimTipSitePrefix = "tip:";

/// The MJCF document. Validates the spec first (InputError).
std::string write_mjcf(const SimSceneSpec& spec);

}  // namespace frogger
