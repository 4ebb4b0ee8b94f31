#include "paper_trials.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "common/error.hpp"

namespace frogger::paper {
namespace {

using nlohmann::json;

const json& field(const json& object, const std::string& key, const std::string& where) {
  require(object.is_object() && object.contains(key), where + ": missing field '" + key + "'");
  return object.at(key);
}

double number(const json& value, const std::string& where) {
  require(value.is_number(), where + ": not a number");
  const double v = value.get<double>();
  require(std::isfinite(v), where + ": not finite");
  return v;
}

Eigen::VectorXd vector(const json& value, const std::string& where) {
  require(value.is_array(), where + ": not an array of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(value.size()));
  for (size_t i = 0; i < value.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = number(value[i], where + "[" + std::to_string(i) + "]");
  }
  return v;
}

Eigen::Vector3d point(const json& value, const std::string& where) {
  const Eigen::VectorXd v = vector(value, where);
  require(v.size() == 3, where + ": needs 3 numbers, has " + std::to_string(v.size()));
  return v;
}

// X_WO as their 3 × 4 [R | p] rows.
Eigen::Isometry3d pose(const json& value, const std::string& where) {
  require(value.is_array() && (value.size() == 3 || value.size() == 4), where + ": needs 3 (or 4) rows of 4 numbers");
  Eigen::Matrix<double, 3, 4> rows;
  for (int r = 0; r < 3; ++r) {
    const Eigen::VectorXd row = vector(value[static_cast<size_t>(r)], where + "[" + std::to_string(r) + "]");
    require(row.size() == 4, where + "[" + std::to_string(r) + "]: needs 4 numbers");
    rows.row(r) = row.transpose();
  }
  const Eigen::Matrix3d R = rows.leftCols<3>();
  require((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0,
          where + ": the rotation is not a proper rotation");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = rows.col(3);
  return X;
}

// Their pick_success entries: true/false, 1.0/0.0 or null.
std::optional<bool> pick(const json& value, const std::string& where) {
  if (value.is_null()) return std::nullopt;
  if (value.is_boolean()) return value.get<bool>();
  const double v = number(value, where);
  require(v == 0.0 || v == 1.0, where + ": a pick outcome is 0, 1, true, false or null");
  return v == 1.0;
}

PaperMethod read_method(const std::string& name, const json& m, const std::string& where, int expected_nq) {
  PaperMethod method;
  method.method = name;
  const json& settings = field(m, "settings", where);
  const std::string model_where = where + ".settings.model_settings";
  const json& model = field(settings, "model_settings", where + ".settings");
  method.num_contacts = static_cast<int>(number(field(model, "nc", model_where), model_where + ".nc"));
  method.pyramid_sides = static_cast<int>(number(field(model, "ns", model_where), model_where + ".ns"));
  method.friction_coefficient = number(field(model, "mu", model_where), model_where + ".mu");
  if (model.contains("l_cutoff")) method.min_normalized_min_weight = number(model.at("l_cutoff"), model_where + ".l_cutoff");
  method.min_distance = number(field(model, "d_min", model_where), model_where + ".d_min");
  method.fingertip_penetration = number(field(model, "d_pen", model_where), model_where + ".d_pen");
  method.fingertip_theta = number(field(model, "th_t", model_where), model_where + ".th_t");
  const json& simplified = field(model, "simplified", model_where);
  require(simplified.is_boolean(), model_where + ".simplified: not a boolean");
  method.simplified = simplified.get<bool>();
  const std::string obj_where = where + ".settings.obj_settings";
  const json& obj = field(settings, "obj_settings", where + ".settings");
  method.X_WO = pose(field(obj, "X_WO", obj_where), obj_where + ".X_WO");
  method.lower_O = point(field(obj, "lb_O", obj_where), obj_where + ".lb_O");
  method.upper_O = point(field(obj, "ub_O", obj_where), obj_where + ".ub_O");
  method.mass = number(field(obj, "mass", obj_where), obj_where + ".mass");
  require(std::isfinite(method.mass) && method.mass > 0.0, obj_where + ".mass: must be finite and > 0");
  {
    const std::string at = obj_where + ".inertia";
    const json& rows = field(obj, "inertia", obj_where);
    require(rows.is_array() && rows.size() == 3, at + ": must be a 3x3 array");
    for (size_t r = 0; r < 3; ++r) {
      require(rows[r].is_array() && rows[r].size() == 3, at + ": must be a 3x3 array");
      for (size_t c = 0; c < 3; ++c) {
        method.inertia(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            number(rows[r][c], at + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
      }
    }
    require(method.inertia.allFinite() && (method.inertia - method.inertia.transpose()).norm() <= 1e-9 * method.inertia.norm(),
            at + ": not a finite symmetric matrix");
  }
  if (settings.contains("opt_settings") && settings.at("opt_settings").contains("tol_surf")) {
    method.surface_tolerance = number(settings.at("opt_settings").at("tol_surf"), where + ".settings.opt_settings.tol_surf");
  }

  const json& q_stars = field(m, "q_stars", where);
  const json& picks = field(m, "pick_success", where);
  const json& l_stars = field(m, "l_stars", where);
  require(q_stars.is_array() && picks.is_array() && l_stars.is_array(),
          where + ": q_stars, pick_success and l_stars must be arrays");
  require(picks.size() == q_stars.size() && l_stars.size() == q_stars.size(),
          where + ": q_stars, pick_success and l_stars differ in length");
  const double m_count = method.num_contacts * method.pyramid_sides;
  const json* surface_violations = m.contains("surf_cons_vio") && m.at("surf_cons_vio").is_array() ? &m.at("surf_cons_vio") : nullptr;
  for (size_t i = 0; i < q_stars.size(); ++i) {
    const std::string at = where + ".q_stars[" + std::to_string(i) + "]";
    PaperGrasp grasp;
    grasp.index = static_cast<int>(i);
    grasp.their_pick_success = pick(picks[i], where + ".pick_success[" + std::to_string(i) + "]");
    grasp.converged = grasp.their_pick_success.has_value();
    // A trial that found no grasp records q* as nulls: q stays empty.
    const bool all_null = q_stars[i].is_array() && std::all_of(q_stars[i].begin(), q_stars[i].end(),
                                                                [](const json& v) { return v.is_null(); });
    require(!(all_null && grasp.converged), at + ": null, but the trial has a pick outcome");
    if (!all_null) {
      grasp.q = vector(q_stars[i], at);
      require(grasp.q.size() == expected_nq, at + ": has " + std::to_string(grasp.q.size()) + " values, the robot " +
                                                 std::to_string(expected_nq));
    }
    if (surface_violations != nullptr && i < surface_violations->size() && (*surface_violations)[i].is_number()) {
      grasp.their_surface_violation = number((*surface_violations)[i], where + ".surf_cons_vio[" + std::to_string(i) + "]");
    }
    if (!l_stars[i].is_null()) {
      grasp.their_normalized_l = m_count * number(l_stars[i], where + ".l_stars[" + std::to_string(i) + "]");
    }
    method.grasps.push_back(std::move(grasp));
  }
  return method;
}

}  // namespace

PaperTrials read_paper_trials(const std::string& path, int expected_nq) {
  std::ifstream stream(path);
  require(stream.good(), path + ": cannot read the paper-trials file");
  std::ostringstream text;
  text << stream.rdbuf();
  json document;
  try {
    document = json::parse(text.str());
  } catch (const json::exception& e) {
    throw InputError(path + ": not JSON (" + e.what() + ")");
  }
  PaperTrials trials;
  const json& object = field(document, "object", path);
  require(object.is_string(), path + ".object: not a string");
  trials.object = object.get<std::string>();
  const json& methods = field(document, "methods", path);
  require(methods.is_object() && !methods.empty(), path + ".methods: not an object of methods");
  for (const auto& [name, m] : methods.items()) {
    require(name == "frogger" || name == "wu", path + ".methods: unknown method '" + name + "' (frogger, wu)");
    trials.methods.push_back(read_method(name, m, path + ".methods." + name, expected_nq));
  }
  return trials;
}

std::string object_mesh_path(const std::string& ycb_dir, const std::string& name) {
  std::error_code error;
  for (const std::string& candidate : {name + "_clean.obj", name + ".obj"}) {
    const std::filesystem::path path = std::filesystem::path(ycb_dir) / name / candidate;
    if (std::filesystem::is_regular_file(path, error)) return path.string();
  }
  return {};
}

Eigen::Isometry3d paper_object_pose(const PaperMethod& method, const ObjectModel& object, double& lift_m) {
  Eigen::Isometry3d X_WO = method.X_WO;
  // Lowest point of our mesh's bounding box at their pose (rotation included).
  const AxisAlignedBox& box = object.bounding_box();
  double lowest = std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? box.upper.x() : box.lower.x(), (corner & 2) ? box.upper.y() : box.lower.y(),
                            (corner & 4) ? box.upper.z() : box.lower.z());
    lowest = std::min(lowest, (X_WO * p).z());
  }
  lift_m = std::max(0.0, -lowest);
  X_WO.translation().z() += lift_m;
  return X_WO;
}

RefineOptions paper_refine_options(const PaperMethod& method) {
  RefineOptions options;
  options.method = method.method == "wu" ? RefineMethod::kWu : RefineMethod::kFrogger;
  options.friction_coefficient = method.friction_coefficient;
  options.pyramid_sides = method.pyramid_sides;
  if (method.min_normalized_min_weight) options.min_normalized_min_weight = *method.min_normalized_min_weight;
  options.min_distance = method.min_distance;
  options.fingertip_penetration = method.fingertip_penetration;
  options.table = true;
  return options;
}

RefineScenePtr paper_scene(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object, const PaperMethod& method,
                           double& lift_m) {
  require(robot != nullptr && object != nullptr, "paper_scene: null robot or object");
  require(!robot->has_floating_base(), "paper_scene: their grasps are of an arm-mounted hand (fixed base); robot '" +
                                           robot->name() + "' has a floating base");
  const Eigen::Isometry3d X_WO = paper_object_pose(method, *object, lift_m);
  return RefineScene::create(std::move(robot), std::move(object), X_WO, paper_refine_options(method));
}

}  // namespace frogger::paper
