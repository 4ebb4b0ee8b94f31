#include "robot/hand_spec.hpp"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "common/error.hpp"

namespace frogger {

const char* to_string(BaseType type) {
  return type == BaseType::kFloating ? "floating" : "fixed";
}

namespace {

using nlohmann::json;

// Sizes a hand spec cannot sensibly exceed; refused before any work grows with them.
constexpr std::size_t kMaxHandSpecBytes = std::size_t{1} << 20;
constexpr std::size_t kMaxFingertips = 32;
constexpr std::size_t kMaxIgnoredCollisionPairs = 65536;
constexpr double kMaxHandSpecNumber = 1e6;

// Reads typed values out of the JSON tree; every error names the source and the key path.
class SpecReader {
 public:
  explicit SpecReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& reason) const {
    throw InputError(source_ + ": hand spec " + where + ": " + reason);
  }

  void check_keys(const json& object, const std::string& where,
                  const std::set<std::string>& allowed) const {
    if (!object.is_object()) fail(where, "must be a JSON object");
    for (const auto& [key, value] : object.items()) {
      if (!allowed.contains(key)) fail(where, "unknown key '" + key + "'");
    }
  }

  const json& member(const json& object, const std::string& key, const std::string& where) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(where, "missing required key '" + key + "'");
    return *it;
  }

  std::string string(const json& value, const std::string& where) const {
    if (!value.is_string()) fail(where, "must be a string");
    return value.get<std::string>();
  }

  double number(const json& value, const std::string& where) const {
    if (!value.is_number()) fail(where, "must be a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(where, "must be finite");
    if (std::abs(x) > kMaxHandSpecNumber) fail(where, "must be within ±1e6");
    return x;
  }

  Eigen::Vector3d vector3(const json& value, const std::string& where) const {
    if (!value.is_array() || value.size() != 3) fail(where, "must be an array of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(value[static_cast<size_t>(i)], where);
    return v;
  }

  Eigen::Vector3d unit_vector3(const json& value, const std::string& where) const {
    const Eigen::Vector3d v = vector3(value, where);
    if (std::abs(v.norm() - 1.0) > 1e-3) fail(where, "must be a unit vector");
    return v.normalized();
  }

 private:
  std::string source_;
};

}  // namespace

HandSpec parse_hand_spec(const std::string& json_text, const std::string& source) {
  require(json_text.size() <= kMaxHandSpecBytes,
          source + ": hand spec has " + std::to_string(json_text.size()) + " bytes, more than " +
              std::to_string(kMaxHandSpecBytes));
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {
    throw InputError(source + ": hand spec is not valid JSON: " + e.what());
  }
  const SpecReader reader(source);
  reader.check_keys(root, "(top level)",
                    {"name", "urdf", "base", "fingertips", "palm", "nominal_joints",
                     "ignore_collision_pairs", "fingertip_penetration"});
  HandSpec spec;
  spec.name = reader.string(reader.member(root, "name", "(top level)"), "'name'");
  if (spec.name.empty()) reader.fail("'name'", "must not be empty");
  if (root.contains("urdf")) spec.urdf = reader.string(root["urdf"], "'urdf'");

  const std::string base = reader.string(reader.member(root, "base", "(top level)"), "'base'");
  if (base == "floating") {
    spec.base = BaseType::kFloating;
  } else if (base == "fixed") {
    spec.base = BaseType::kFixed;
  } else {
    reader.fail("'base'", "must be \"floating\" or \"fixed\", got \"" + base + "\"");
  }

  const json& fingertips = reader.member(root, "fingertips", "(top level)");
  if (!fingertips.is_array() || fingertips.empty()) {
    reader.fail("'fingertips'", "must be a non-empty array");
  }
  if (fingertips.size() > kMaxFingertips) {
    reader.fail("'fingertips'", "at most " + std::to_string(kMaxFingertips) + ", got " +
                                    std::to_string(fingertips.size()));
  }
  for (size_t i = 0; i < fingertips.size(); ++i) {
    const std::string where = "fingertips[" + std::to_string(i) + "]";
    const json& tip = fingertips[i];
    reader.check_keys(tip, where, {"name", "link", "contact_point", "radius"});
    FingertipSpec f;
    f.name = reader.string(reader.member(tip, "name", where), where + ".name");
    f.link = reader.string(reader.member(tip, "link", where), where + ".link");
    f.contact_point =
        reader.vector3(reader.member(tip, "contact_point", where), where + ".contact_point");
    f.radius = reader.number(reader.member(tip, "radius", where), where + ".radius");
    if (f.radius <= 0.0 || f.radius > 0.1) reader.fail(where + ".radius", "must be positive and at most 0.1 m");
    spec.fingertips.push_back(std::move(f));
  }

  const json& palm = reader.member(root, "palm", "(top level)");
  reader.check_keys(palm, "'palm'", {"link", "origin", "normal", "finger_direction"});
  spec.palm.link = reader.string(reader.member(palm, "link", "'palm'"), "palm.link");
  spec.palm.origin = reader.vector3(reader.member(palm, "origin", "'palm'"), "palm.origin");
  spec.palm.normal = reader.unit_vector3(reader.member(palm, "normal", "'palm'"), "palm.normal");
  spec.palm.finger_direction = reader.unit_vector3(
      reader.member(palm, "finger_direction", "'palm'"), "palm.finger_direction");
  if (std::abs(spec.palm.normal.dot(spec.palm.finger_direction)) > 1e-3) {
    reader.fail("'palm'", "normal and finger_direction must be orthogonal");
  }

  if (root.contains("fingertip_penetration")) {
    spec.fingertip_penetration = reader.number(root["fingertip_penetration"], "'fingertip_penetration'");
    if (!(spec.fingertip_penetration >= 0.0 && spec.fingertip_penetration <= 0.01)) {
      reader.fail("'fingertip_penetration'", "must be in [0, 0.01] m");
    }
  }

  if (root.contains("nominal_joints")) {
    const json& nominal = root["nominal_joints"];
    if (!nominal.is_object()) reader.fail("'nominal_joints'", "must be an object {joint: value}");
    for (const auto& [joint, value] : nominal.items()) {
      spec.nominal_joints.emplace_back(joint,
                                       reader.number(value, "nominal_joints." + joint));
    }
  }

  if (root.contains("ignore_collision_pairs")) {
    const json& pairs = root["ignore_collision_pairs"];
    if (!pairs.is_array()) reader.fail("'ignore_collision_pairs'", "must be an array of pairs");
    if (pairs.size() > kMaxIgnoredCollisionPairs) {
      reader.fail("'ignore_collision_pairs'", "at most " + std::to_string(kMaxIgnoredCollisionPairs) +
                                                  " pairs, got " + std::to_string(pairs.size()));
    }
    for (size_t i = 0; i < pairs.size(); ++i) {
      const std::string where = "ignore_collision_pairs[" + std::to_string(i) + "]";
      if (!pairs[i].is_array() || pairs[i].size() != 2) {
        reader.fail(where, "must be a pair [link_a, link_b]");
      }
      spec.ignore_collision_pairs.emplace_back(reader.string(pairs[i][0], where),
                                               reader.string(pairs[i][1], where));
    }
  }
  return spec;
}

}  // namespace frogger
