#include "grasp_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "trial_json.hpp"

namespace frogger::cli {
namespace {

Eigen::VectorXd numbers(const nlohmann::json& value, const std::string& field) {
  require(value.is_array(), field + ": missing or not an array");
  Eigen::VectorXd v(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i) {
    require(value[i].is_number(), field + "[" + std::to_string(i) + "]: not a finite number");
    v[static_cast<Eigen::Index>(i)] = value[i].get<double>();
  }
  require(v.allFinite(), field + ": entries must be finite");
  return v;
}

Eigen::Matrix3d rotation_rows(const nlohmann::json& rows, const std::string& field) {
  require(rows.is_array() && rows.size() == 3, field + ": expected 3 rows");
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    const Eigen::VectorXd row = numbers(rows[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
    require(row.size() == 3, field + ": each row needs 3 entries");
    R.row(i) = row.transpose();
  }
  require((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0,
          field + ": not a rotation matrix");
  return R;
}

std::string string_field(const nlohmann::json& document, const char* field, const std::string& fallback) {
  if (!document.contains(field)) return fallback;
  require(document[field].is_string(), std::string(field) + ": not a string");
  return document[field].get<std::string>();
}

}  // namespace

GraspFile parse_grasp_file(const nlohmann::json& document, const std::string& source) {
  try {
    require(document.is_object(), "the top level is not a JSON object");
    GraspFile file;
    file.robot = string_field(document, "robot", "");
    file.object_spec = string_field(document, "object_spec", "");
    file.method = string_field(document, "method", "frogger");
    if (document.contains("options") && document["options"].contains("scale")) {
      require(document["options"]["scale"].is_number(), "options.scale: not a number");
      file.scale = document["options"]["scale"].get<double>();
    }
    if (document.contains("options") && document["options"].contains("edge_margin")) {
      require(document["options"]["edge_margin"].is_number(), "options.edge_margin: not a number");
      file.edge_margin = document["options"]["edge_margin"].get<double>();
    }
    if (document.contains("options") && document["options"].contains("torque_reference")) {
      const nlohmann::json& reference = document["options"]["torque_reference"];
      require(reference.is_string() && (reference == "com" || reference == "origin"),
              "options.torque_reference: must be \"com\" or \"origin\"");
      file.torque_reference = reference.get<std::string>();
    }
    const bool local = document.contains("trials");
    const char* list = local ? "trials" : "results";
    require(document.contains(list) && document[list].is_array(), "neither 'trials' nor 'results' is an array");
    for (std::size_t i = 0; i < document[list].size(); ++i) {
      const nlohmann::json& record = document[list][i];
      const std::string where = std::string(list) + "[" + std::to_string(i) + "].";
      SavedGrasp grasp;
      grasp.index = static_cast<int>(i);
      if (record.contains("trial") && record["trial"].is_number_integer()) grasp.index = record["trial"].get<int>();
      if (record.contains("candidate_index") && record["candidate_index"].is_number_integer()) {
        grasp.index = record["candidate_index"].get<int>();
      }
      try {
        grasp.q = numbers(record.value("q", nlohmann::json()), "q");
        if (local) grasp.R_ref = rotation_rows(record.value("R_ref", nlohmann::json()), "R_ref");
        if (record.contains("feasible")) {
          require(record["feasible"].is_boolean(), "feasible: not a boolean");
          grasp.feasible = record["feasible"].get<bool>();
        }
        const char* quality = local ? "l_norm" : "normalized_min_weight";
        if (record.contains(quality) && record[quality].is_number()) grasp.l_norm = record[quality].get<double>();
        if (local && record.contains("contacts")) {
          const nlohmann::json& contacts = record["contacts"];
          require(contacts.is_array(), "contacts: not an array");
          grasp.contact_points_O.resize(3, static_cast<Eigen::Index>(contacts.size()));
          grasp.contact_normals_O.resize(3, static_cast<Eigen::Index>(contacts.size()));
          for (std::size_t k = 0; k < contacts.size(); ++k) {
            const std::string at = "contacts[" + std::to_string(k) + "].";
            const Eigen::VectorXd p = numbers(contacts[k].value("p_O", nlohmann::json()), at + "p_O");
            const Eigen::VectorXd n = numbers(contacts[k].value("n_O", nlohmann::json()), at + "n_O");
            require(p.size() == 3 && n.size() == 3, at + "p_O / n_O: need 3 entries each");
            grasp.contact_points_O.col(static_cast<Eigen::Index>(k)) = p;
            grasp.contact_normals_O.col(static_cast<Eigen::Index>(k)) = n;
          }
        }
      } catch (const InputError& e) {
        throw InputError(where + e.what());
      }
      file.grasps.push_back(std::move(grasp));
    }
    return file;
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

GraspFile read_grasp_file(const std::string& path) {
  std::ifstream in(path);
  require(static_cast<bool>(in), path + ": cannot open the grasp file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_grasp_file(parse_json_text(text.str(), path), path);
}

RefineOptions saved_refine_options(const GraspFile& file, const std::string& method) {
  require(method == "frogger" || method == "wu", "--method: '" + method + "' is not a method (frogger, wu)");
  RefineOptions options;
  options.method = method == "wu" ? RefineMethod::kWu : RefineMethod::kFrogger;
  options.edge_margin = file.edge_margin;  // checked again as it was refined
  options.torque_reference = parse_torque_reference(file.torque_reference, "options.torque_reference");
  return options;
}

}  // namespace frogger::cli
