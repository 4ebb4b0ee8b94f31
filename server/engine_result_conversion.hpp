#pragma once
// Engine results → frogger.v1.GraspResult. q is reported in the API's canonical form: a floating
// base's rotation vector is absolute (R_WB = exp([ω]×)), not relative to the engine's chart R_ref.

#include <Eigen/Core>

#include "frogger/v1/frogger.pb.h"
#include "refine/grasp_validation.hpp"
#include "refine/refine_result.hpp"
#include "robot/base_pose.hpp"
#include "robot/robot_model.hpp"

namespace frogger::server {

/// The engine's absolute_q (robot/base_pose.hpp), kept under its server name.
using frogger::absolute_q;

/// Feasibility, violations, m·l*, ε and contacts (object frame) of an evaluation.
void fill_evaluation(const RobotModel& robot, const GraspEvaluation& evaluation,
                     frogger::v1::GraspResult* result);

/// Everything a RefineResult carries: q*, X_WB, the evaluation, NLopt status and counters.
void fill_refine_result(const RobotModel& robot, const RefineResult& refined,
                        frogger::v1::GraspResult* result);

}  // namespace frogger::server
