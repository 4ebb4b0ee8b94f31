#include "robot/urdf_validation.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <tinyxml2.h>

#include "common/error.hpp"

namespace frogger {
namespace {

using tinyxml2::XMLElement;

constexpr double kMaxUrdfNumber = 1e6;

class UrdfChecker {
 public:
  explicit UrdfChecker(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const XMLElement* element, const std::string& what,
                         const std::string& reason) const {
    std::string message = source_;
    if (element != nullptr) message += ":" + std::to_string(element->GetLineNum());
    throw InputError(message + ": " + what + ": " + reason);
  }

  // Parses a whitespace-separated list of exactly `count` finite numbers.
  std::vector<double> numbers(const XMLElement* element, const char* attribute, size_t count,
                              const std::string& what) const {
    const char* text = element->Attribute(attribute);
    const std::string where = what + " attribute '" + attribute + "'";
    if (text == nullptr) fail(element, where, "is missing");
    std::vector<double> values;
    std::istringstream stream(text);
    std::string token;
    bool extra = false;
    while (stream >> token) {
      if (values.size() == count) {  // reported below without reading the rest
        extra = true;
        break;
      }
      double value = 0.0;
      const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (error != std::errc() || end != token.data() + token.size()) {
        fail(element, where, "'" + token + "' is not a number");
      }
      if (!std::isfinite(value)) fail(element, where, "'" + token + "' is not finite (NaN or inf)");
      if (std::abs(value) > kMaxUrdfNumber) fail(element, where, "'" + token + "' is beyond ±1e6");
      values.push_back(value);
    }
    if (extra || values.size() != count) {
      fail(element, where, "expected " + std::to_string(count) + " numbers, got " +
                               (extra ? std::string("more") : std::to_string(values.size())));
    }
    return values;
  }

  double number(const XMLElement* element, const char* attribute, const std::string& what) const {
    return numbers(element, attribute, 1, what)[0];
  }

  void check_origin(const XMLElement* parent, const std::string& what) const {
    const XMLElement* origin = parent->FirstChildElement("origin");
    if (origin == nullptr) return;
    if (origin->Attribute("xyz") != nullptr) numbers(origin, "xyz", 3, what + " <origin>");
    if (origin->Attribute("rpy") != nullptr) numbers(origin, "rpy", 3, what + " <origin>");
  }

  void check_positive(const XMLElement* element, const char* attribute, size_t count,
                      const std::string& what) const {
    for (const double v : numbers(element, attribute, count, what)) {
      if (!(v > 0.0)) fail(element, what + " attribute '" + attribute + "'", "must be positive");
    }
  }

  void check_collision(const XMLElement* collision, const std::string& link_what) const {
    const std::string what = link_what + " <collision>";
    check_origin(collision, what);
    const XMLElement* geometry = collision->FirstChildElement("geometry");
    if (geometry == nullptr) fail(collision, what, "has no <geometry>");
    const XMLElement* shape = geometry->FirstChildElement();
    if (shape == nullptr) fail(geometry, what + " <geometry>", "is empty");
    const std::string type = shape->Name();
    const std::string shape_what = what + " <" + type + ">";
    if (type == "box") {
      check_positive(shape, "size", 3, shape_what);
    } else if (type == "sphere") {
      check_positive(shape, "radius", 1, shape_what);
    } else if (type == "cylinder") {
      check_positive(shape, "radius", 1, shape_what);
      check_positive(shape, "length", 1, shape_what);
    } else if (type == "mesh") {
      const char* filename = shape->Attribute("filename");
      if (filename == nullptr || *filename == '\0') fail(shape, shape_what, "has no filename");
      if (shape->Attribute("scale") != nullptr) check_positive(shape, "scale", 3, shape_what);
    } else {
      fail(shape, what + " <geometry>", "unknown geometry <" + type + ">");
    }
  }

  // Counts the elements first, so that absurd sizes are refused before any work that grows
  // faster than the document (collision pairs are quadratic in the links).
  void check_sizes(const XMLElement* robot) const {
    std::size_t links = 0;
    std::size_t joints = 0;
    std::size_t collisions = 0;
    for (const XMLElement* child = robot->FirstChildElement(); child != nullptr;
         child = child->NextSiblingElement()) {
      const std::string name = child->Name();
      if (name == "link") {
        if (++links > kMaxUrdfLinks) {
          fail(child, "<robot>", "more than " + std::to_string(kMaxUrdfLinks) + " links");
        }
        std::size_t here = 0;
        for (const XMLElement* c = child->FirstChildElement("collision"); c != nullptr;
             c = c->NextSiblingElement("collision")) {
          if (++here > kMaxUrdfCollisionsPerLink) {
            fail(c, "<link>", "more than " + std::to_string(kMaxUrdfCollisionsPerLink) +
                                  " <collision> elements");
          }
          if (++collisions > kMaxUrdfCollisions) {
            fail(c, "<robot>", "more than " + std::to_string(kMaxUrdfCollisions) +
                                   " <collision> elements in all");
          }
        }
      } else if (name == "joint") {
        if (++joints > kMaxUrdfJoints) {
          fail(child, "<robot>", "more than " + std::to_string(kMaxUrdfJoints) + " joints");
        }
      }
    }
  }

  UrdfDocumentFacts check(const std::string& text) const {
    if (text.size() > kMaxUrdfBytes) {
      throw InputError(source_ + ": " + std::to_string(text.size()) + " bytes, more than " +
                       std::to_string(kMaxUrdfBytes) + " (the URDF size limit)");
    }
    tinyxml2::XMLDocument document;
    if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      throw InputError(source_ + ":" + std::to_string(document.ErrorLineNum()) +
                       ": malformed XML: " + document.ErrorStr());
    }
    const XMLElement* robot = document.RootElement();
    if (robot == nullptr || std::string(robot->Name()) != "robot") {
      fail(robot, "root element", "must be <robot>");
    }
    if (const char* name = robot->Attribute("name"); name == nullptr || *name == '\0') {
      fail(robot, "<robot>", "has no name attribute");
    }
    check_sizes(robot);

    std::set<std::string> links;
    for (const XMLElement* link = robot->FirstChildElement("link"); link != nullptr;
         link = link->NextSiblingElement("link")) {
      const char* name = link->Attribute("name");
      if (name == nullptr || *name == '\0') fail(link, "<link>", "has no name");
      const std::string what = "link '" + std::string(name) + "'";
      if (!links.insert(name).second) fail(link, what, "is defined twice");
      for (const XMLElement* collision = link->FirstChildElement("collision"); collision != nullptr;
           collision = collision->NextSiblingElement("collision")) {
        check_collision(collision, what);
      }
    }
    if (links.empty()) fail(robot, "<robot>", "has no <link>");

    UrdfDocumentFacts facts;
    std::set<std::string> joint_names;
    std::map<std::string, std::string> parent_of;  // child link -> parent link
    std::map<std::string, const XMLElement*> mimics;  // joint -> its <mimic>
    std::set<std::string> fixed_joints;
    for (const XMLElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
         joint = joint->NextSiblingElement("joint")) {
      const char* name = joint->Attribute("name");
      if (name == nullptr || *name == '\0') fail(joint, "<joint>", "has no name");
      const std::string what = "joint '" + std::string(name) + "'";
      if (!joint_names.insert(name).second) fail(joint, what, "is defined twice");
      facts.joint_names_in_document_order.emplace_back(name);

      const char* type_text = joint->Attribute("type");
      if (type_text == nullptr) fail(joint, what, "has no type");
      const std::string type = type_text;
      if (type == "floating" || type == "planar") {
        fail(joint, what,
             "type '" + type + "' is not supported; declare a floating base in the hand spec "
             "(\"base\": \"floating\") instead");
      }
      if (type != "revolute" && type != "continuous" && type != "prismatic" && type != "fixed") {
        fail(joint, what, "unknown joint type '" + type + "'");
      }
      if (type == "fixed") fixed_joints.insert(name);

      std::string endpoint[2];
      const char* const roles[2] = {"parent", "child"};
      for (int r = 0; r < 2; ++r) {
        const XMLElement* element = joint->FirstChildElement(roles[r]);
        const char* link = element != nullptr ? element->Attribute("link") : nullptr;
        if (link == nullptr || *link == '\0') {
          fail(joint, what, std::string("has no <") + roles[r] + " link=...>");
        }
        if (!links.contains(link)) {
          fail(element, what, std::string(roles[r]) + " link '" + link + "' does not exist");
        }
        endpoint[r] = link;
      }
      if (endpoint[0] == endpoint[1]) fail(joint, what, "parent and child are the same link");
      if (!parent_of.emplace(endpoint[1], endpoint[0]).second) {
        fail(joint, what, "child link '" + endpoint[1] + "' already has a parent joint "
                          "(kinematic loop)");
      }

      check_origin(joint, what);
      if (const XMLElement* axis = joint->FirstChildElement("axis"); axis != nullptr) {
        const std::vector<double> a = numbers(axis, "xyz", 3, what + " <axis>");
        if (type != "fixed" && std::hypot(a[0], a[1], a[2]) < 1e-9) {
          fail(axis, what + " <axis>", "axis is zero");
        }
      }
      if (type == "revolute" || type == "prismatic") {
        const XMLElement* limit = joint->FirstChildElement("limit");
        if (limit == nullptr) fail(joint, what, "a " + type + " joint needs a <limit>");
        const double lower = number(limit, "lower", what + " <limit>");
        const double upper = number(limit, "upper", what + " <limit>");
        // urdfdom requires both; say so here rather than on its console.
        number(limit, "effort", what + " <limit>");
        number(limit, "velocity", what + " <limit>");
        if (lower > upper) {
          fail(limit, what + " <limit>", "lower (" + std::to_string(lower) + ") > upper (" +
                                             std::to_string(upper) + ")");
        }
      }
      if (const XMLElement* limit = joint->FirstChildElement("limit"); limit != nullptr) {
        for (const char* attribute : {"effort", "velocity", "lower", "upper"}) {
          if (limit->Attribute(attribute) != nullptr) number(limit, attribute, what + " <limit>");
        }
      }
      if (const XMLElement* mimic = joint->FirstChildElement("mimic"); mimic != nullptr) {
        mimics.emplace(name, mimic);
      }
    }

    for (const auto& [joint, mimic] : mimics) {
      const std::string what = "joint '" + joint + "' <mimic>";
      const char* leader = mimic->Attribute("joint");
      if (leader == nullptr || *leader == '\0') fail(mimic, what, "has no joint attribute");
      const bool known = joint_names.contains(leader);
      if (!known) fail(mimic, what, "leader joint '" + std::string(leader) + "' does not exist");
      if (leader == joint) fail(mimic, what, "a joint cannot mimic itself");
      if (fixed_joints.contains(joint) || fixed_joints.contains(leader)) {
        fail(mimic, what, "fixed joints cannot take part in a mimic coupling");
      }
      if (mimic->Attribute("multiplier") != nullptr) number(mimic, "multiplier", what);
      if (mimic->Attribute("offset") != nullptr) number(mimic, "offset", what);
    }

    // With at most one parent per link, a tree has exactly one root and reaches every link.
    std::vector<std::string> roots;
    for (const std::string& link : links) {
      if (!parent_of.contains(link)) roots.push_back(link);
    }
    if (roots.empty()) fail(robot, "<robot>", "no root link: the joints form a kinematic loop");
    if (roots.size() > 1) {
      fail(robot, "<robot>", "several root links ('" + roots[0] + "', '" + roots[1] +
                                 "'): every link but one must be the child of a joint");
    }
    for (const std::string& link : links) {
      std::string current = link;
      for (size_t steps = 0; parent_of.contains(current); ++steps) {
        if (steps > links.size()) {
          fail(robot, "link '" + link + "'", "lies on a kinematic loop");
        }
        current = parent_of.at(current);
      }
    }
    return facts;
  }

 private:
  std::string source_;
};

}  // namespace

UrdfDocumentFacts check_urdf_document(const std::string& urdf_text, const std::string& source) {
  return UrdfChecker(source).check(urdf_text);
}

}  // namespace frogger
