// Bad robot input: every case ends in an InputError whose message names the file, the element
// and the reason; randomly corrupted URDFs end in an InputError or a valid model, never a crash.

#include <filesystem>
#include <initializer_list>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "robot_test_support.hpp"

namespace frogger {
namespace {

using ::testing::HasSubstr;

const std::string kUrdf = R"(<?xml version="1.0"?>
<robot name="two_links">
  <link name="a">
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="b">
    <collision name="b_mesh"><geometry><mesh filename="part.obj"/></geometry></collision>
  </link>
</robot>
)";

const std::string kSpec = R"({
  "name": "two_links",
  "base": "floating",
  "fingertips": [{"name": "tip", "link": "b", "contact_point": [0, 0, 0.05], "radius": 0.01}],
  "palm": {"link": "a", "origin": [0, 0, 0], "normal": [1, 0, 0], "finger_direction": [0, 0, 1]},
  "nominal_joints": {"j1": 0.2}
})";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test bug: '" + from + "' not found");
  return text.replace(at, from.size(), to);
}

// Meshes by name: part.obj is a valid cube; a few broken ones; anything else does not exist.
std::string resolve_test_mesh(const std::string& filename) {
  const auto dir = test::robot_test_data();
  if (filename == "part.obj" || filename == "cube.obj") return test::read_text(dir / "cube.obj");
  if (filename == "flat.obj") return test::read_text(dir / "flat.obj");
  if (filename == "empty.obj") return "";
  if (filename == "garbage.stl") return "solid \x01\x02\x03 nonsense";
  throw InputError("no mesh named '" + filename + "'");
}

RobotModelPtr load(const std::string& urdf, const std::string& spec = kSpec) {
  return RobotModel::from_strings(urdf, spec, resolve_test_mesh, "two_links.urdf",
                                  "two_links.hand.json");
}

void expect_input_error(const std::string& urdf, const std::string& spec,
                        std::initializer_list<const char*> fragments) {
  try {
    load(urdf, spec);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    for (const char* fragment : fragments) EXPECT_THAT(e.what(), HasSubstr(fragment));
  }
}

void expect_urdf_error(const std::string& urdf, std::initializer_list<const char*> fragments) {
  expect_input_error(urdf, kSpec, fragments);
}

TEST(RobotInputErrors, TheValidBaseCaseLoads) { EXPECT_EQ(load(kUrdf)->nq(), 7); }

TEST(RobotInputErrors, MalformedXml) {
  expect_urdf_error(replaced(kUrdf, "</robot>", "</robt>"), {"two_links.urdf", "malformed XML"});
}

TEST(RobotInputErrors, MissingParentLink) {
  expect_urdf_error(replaced(kUrdf, "<parent link=\"a\"/>", "<parent link=\"ghost\"/>"),
                    {"two_links.urdf", "joint 'j1'", "parent link 'ghost' does not exist"});
}

TEST(RobotInputErrors, MissingChildLink) {
  expect_urdf_error(replaced(kUrdf, "<child link=\"b\"/>", "<child link=\"ghost\"/>"),
                    {"joint 'j1'", "child link 'ghost' does not exist"});
  expect_urdf_error(replaced(kUrdf, "<child link=\"b\"/>", ""), {"joint 'j1'", "<child"});
}

TEST(RobotInputErrors, KinematicLoop) {
  const std::string back = R"(<joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>)";
  expect_urdf_error(replaced(kUrdf, "</robot>", back), {"two_links.urdf", "loop"});
  // A second parent for the same child is a loop in the undirected graph.
  const std::string second = R"(<link name="c"/>
<joint name="j3" type="fixed"><parent link="c"/><child link="b"/></joint></robot>)";
  expect_urdf_error(replaced(kUrdf, "</robot>", second), {"joint 'j3'", "already has a parent"});
}

TEST(RobotInputErrors, UnknownJointType) {
  expect_urdf_error(replaced(kUrdf, "type=\"revolute\"", "type=\"screw\""),
                    {"joint 'j1'", "unknown joint type 'screw'"});
  expect_urdf_error(replaced(kUrdf, "type=\"revolute\"", "type=\"floating\""),
                    {"joint 'j1'", "'floating' is not supported", "hand spec"});
}

TEST(RobotInputErrors, NanOrInvertedLimits) {
  expect_urdf_error(replaced(kUrdf, "lower=\"-1\"", "lower=\"nan\""),
                    {"joint 'j1' <limit>", "lower", "not finite"});
  expect_urdf_error(replaced(kUrdf, "lower=\"-1\" upper=\"1\"", "lower=\"1\" upper=\"-1\""),
                    {"joint 'j1' <limit>", "lower", "> upper"});
  expect_urdf_error(replaced(kUrdf, "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>", ""),
                    {"joint 'j1'", "needs a <limit>"});
}

TEST(RobotInputErrors, NanInOriginOrAxis) {
  expect_urdf_error(replaced(kUrdf, "xyz=\"0 0 0.1\"", "xyz=\"0 NaN 0.1\""),
                    {"joint 'j1' <origin>", "xyz", "not finite"});
  expect_urdf_error(replaced(kUrdf, "rpy=\"0 0 0\"", "rpy=\"0 0 zero\""),
                    {"joint 'j1' <origin>", "rpy", "not a number"});
  expect_urdf_error(replaced(kUrdf, "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 nan\"/>"),
                    {"joint 'j1' <axis>", "not finite"});
  expect_urdf_error(replaced(kUrdf, "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>"),
                    {"joint 'j1' <axis>", "axis is zero"});
  expect_urdf_error(replaced(kUrdf, "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 1\"/>"),
                    {"joint 'j1' <axis>", "expected 3 numbers"});
}

TEST(RobotInputErrors, BadLinksAndGeometry) {
  expect_urdf_error(replaced(kUrdf, "<link name=\"b\">", "<link name=\"a\">"),
                    {"link 'a'", "defined twice"});
  expect_urdf_error(replaced(kUrdf, "size=\"0.1 0.1 0.1\"", "size=\"0.1 -0.1 0.1\""),
                    {"link 'a' <collision> <box>", "size", "positive"});
  expect_urdf_error(replaced(kUrdf, "<box size=\"0.1 0.1 0.1\"/>", "<cone radius=\"1\"/>"),
                    {"link 'a'", "unknown geometry <cone>"});
}

TEST(RobotInputErrors, HandSpecNamesUnknownLinkOrJoint) {
  expect_input_error(kUrdf, replaced(kSpec, "\"link\": \"b\"", "\"link\": \"ghost\""),
                     {"two_links.hand.json", "fingertips[0].link", "'ghost' does not exist"});
  expect_input_error(kUrdf, replaced(kSpec, "\"link\": \"a\"", "\"link\": \"ghost\""),
                     {"two_links.hand.json", "palm.link", "'ghost'"});
  expect_input_error(kUrdf, replaced(kSpec, "\"j1\": 0.2", "\"ghost_joint\": 0.2"),
                     {"nominal_joints.ghost_joint", "joint 'ghost_joint' does not exist"});
  expect_input_error(kUrdf, replaced(kSpec, "\"j1\": 0.2", "\"j1\": 3.0"),
                     {"nominal_joints.j1", "outside the limits"});
  expect_input_error(
      kUrdf, replaced(kSpec, "\"nominal_joints\"", "\"ignore_collision_pairs\": [[\"a\", \"zz\"]], \"nominal_joints\""),
      {"ignore_collision_pairs[0]", "'zz' does not exist"});
}

TEST(RobotInputErrors, HandSpecUnknownKeysAndBadValues) {
  expect_input_error(kUrdf, replaced(kSpec, "\"nominal_joints\"", "\"nominal_joint\""),
                     {"two_links.hand.json", "unknown key 'nominal_joint'"});
  expect_input_error(kUrdf, replaced(kSpec, "\"radius\": 0.01", "\"radius\": 0.01, \"colour\": 1"),
                     {"fingertips[0]", "unknown key 'colour'"});
  expect_input_error(kUrdf, replaced(kSpec, "\"radius\": 0.01", "\"radius\": -0.01"),
                     {"fingertips[0].radius", "positive"});
  expect_input_error(kUrdf, replaced(kSpec, "\"floating\"", "\"flying\""), {"'base'", "flying"});
  expect_input_error(kUrdf, replaced(kSpec, "\"normal\": [1, 0, 0]", "\"normal\": [0, 0, 1]"),
                     {"palm", "orthogonal"});
  expect_input_error(kUrdf, replaced(kSpec, "}\n}", "}"), {"two_links.hand.json", "not valid JSON"});
  for (const char* bad : {"-0.001", "0.02", "\"1mm\""}) {
    expect_input_error(kUrdf, replaced(kSpec, "\"base\"", std::string("\"fingertip_penetration\": ") + bad + ", \"base\""),
                       {"two_links.hand.json", "'fingertip_penetration'"});
  }
}

TEST(RobotInputErrors, HandSpecFingertipPenetration) {
  EXPECT_EQ(load(kUrdf)->fingertip_penetration(), 3e-3);  // absent: the paper's 3 mm
  EXPECT_EQ(load(kUrdf, replaced(kSpec, "\"base\"", "\"fingertip_penetration\": 0.0015, \"base\""))
                ->fingertip_penetration(),
            0.0015);
  EXPECT_EQ(load(kUrdf, replaced(kSpec, "\"base\"", "\"fingertip_penetration\": 0, \"base\""))
                ->fingertip_penetration(),
            0.0);
}

TEST(RobotInputErrors, MeshProblems) {
  expect_urdf_error(replaced(kUrdf, "part.obj", "missing.obj"),
                    {"two_links.urdf", "link 'b'", "b_mesh", "missing.obj"});
  expect_urdf_error(replaced(kUrdf, "part.obj", "empty.obj"), {"link 'b'", "empty.obj", "empty"});
  expect_urdf_error(replaced(kUrdf, "part.obj", "garbage.stl"), {"link 'b'", "garbage.stl"});
  expect_urdf_error(replaced(kUrdf, "part.obj", "flat.obj"), {"link 'b'", "flat.obj", "degenerate"});
}

TEST(RobotInputErrors, MissingMeshFileOnDisk) {
  const auto dir = std::filesystem::temp_directory_path() / ("frogger_robot_test_" +
                                                              std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "r.urdf") << replaced(kUrdf, "part.obj", "meshes/not_there.obj");
    std::ofstream(dir / "r.hand.json") << kSpec;
  }
  try {
    RobotModel::from_files((dir / "r.urdf").string(), (dir / "r.hand.json").string());
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "r.urdf").string()));
    EXPECT_THAT(e.what(), HasSubstr("meshes/not_there.obj"));
  }
  EXPECT_THROW(RobotModel::from_files((dir / "nope.urdf").string(), (dir / "r.hand.json").string()),
               InputError);
  std::filesystem::remove_all(dir);
}

// Corruptions of a valid URDF that covers every joint and shape type: byte flips, truncations
// and attribute deletions, from a fixed seed.
TEST(RobotInputErrors, CorruptedUrdfsNeverCrash) {
  const auto dir = test::robot_test_data();
  const std::string original = test::read_text(dir / "chain.urdf");
  const std::string spec = test::read_text(dir / "chain_floating.hand.json");
  // (offset, length) of every ` name="value"` attribute. Scanned by hand: std::regex trips a
  // false -Wmaybe-uninitialized in GCC 12 sanitizer builds.
  std::vector<std::pair<size_t, size_t>> attributes;
  for (size_t eq = original.find("=\""); eq != std::string::npos; eq = original.find("=\"", eq + 1)) {
    const size_t start = original.rfind(' ', eq);
    const size_t close = original.find('"', eq + 2);
    if (start == std::string::npos || close == std::string::npos) continue;
    attributes.emplace_back(start, close + 1 - start);
  }
  ASSERT_GT(attributes.size(), 50u);
  std::mt19937 rng(424242);
  int loaded = 0;
  int rejected = 0;
  const std::string alphabet = "<>/=\" abcxyz01-.9e\n\x01\xff";
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = original;
    const int kind = trial % 3;
    switch (kind) {
      case 0: {
        const int flips = 1 + static_cast<int>(rng() % 3);
        for (int f = 0; f < flips; ++f) text[rng() % text.size()] = alphabet[rng() % alphabet.size()];
        break;
      }
      case 1:
        text.resize(rng() % text.size());
        break;
      case 2: {
        const auto [at, length] = attributes[rng() % attributes.size()];
        text.erase(at, length);
        break;
      }
    }
    SCOPED_TRACE("trial " + std::to_string(trial) + (kind == 0 ? " (byte flips)" : kind == 1 ? " (truncation)" : " (attribute deleted)"));
    try {
      const RobotModelPtr model = RobotModel::from_strings(text, spec, resolve_test_mesh, "fuzz.urdf");
      // A file cut before its closing </robot> is not XML: it must be rejected.
      EXPECT_FALSE(kind == 1 && text.find("</robot>") == std::string::npos) << "a truncated URDF was accepted";
      // An accepted model passes the invariants every model has.
      EXPECT_EQ(static_cast<int>(model->coordinate_names().size()), model->nq());
      EXPECT_TRUE((model->q_lower().array() <= model->q_upper().array()).all());
      EXPECT_TRUE((model->nominal_q().array() >= model->q_lower().array()).all());
      EXPECT_TRUE((model->nominal_q().array() <= model->q_upper().array()).all());
      EXPECT_FALSE(model->fingertips().empty());
      KinematicsData data(*model);
      forward_kinematics(*model, data, model->nominal_q());
      for (int l = 0; l < static_cast<int>(model->links().size()); ++l) {
        EXPECT_TRUE(data.X_WL(l).matrix().allFinite()) << model->links()[static_cast<size_t>(l)].name;
        EXPECT_LT((data.X_WL(l).linear().transpose() * data.X_WL(l).linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
      }
      Eigen::Matrix3Xd J(3, model->nq());
      for (const Fingertip& tip : model->fingertips()) {
        point_jacobian(*model, data, tip.link, tip.p_LC, J);
        EXPECT_TRUE(J.allFinite());
      }
      ++loaded;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("fuzz.urdf"));
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
  // Both outcomes occur: the corpus reaches the accepting and the rejecting paths.
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace frogger
