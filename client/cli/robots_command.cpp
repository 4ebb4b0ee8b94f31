#include "robots_command.hpp"

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"

namespace frogger::cli {
namespace {

struct RobotsOptions {
  std::string robot;
  std::string urdf;
  std::string hand;
};

std::string vector_text(const Eigen::Vector3d& v, int precision = 4) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << "(" << v.x() << ", " << v.y() << ", "
      << v.z() << ")";
  return out.str();
}

std::string number_text(double value) {
  std::ostringstream out;
  if (std::isinf(value)) {
    out << (value > 0 ? "inf" : "-inf");
  } else {
    out << std::fixed << std::setprecision(4) << value;
  }
  return out.str();
}

void print_summary(const std::string& origin, const RobotModel& model, std::ostream& out) {
  out << "== " << model.name() << "  (" << origin << ")\n";
  out << "base " << to_string(model.base_type()) << ", nq " << model.nq() << ", links "
      << model.links().size() << ", joints " << model.joints().size() << ", collision shapes "
      << model.num_collision_shapes() << ", candidate self-collision pairs "
      << model.collision_pairs().size() << "\n";

  out << "joints (rad or m; * = not a coordinate):\n";
  out << "  " << std::left << std::setw(4) << "q" << std::setw(24) << "name" << std::setw(12)
      << "type" << std::right << std::setw(10) << "lower" << std::setw(10) << "upper"
      << std::setw(10) << "nominal" << "\n";
  for (const Joint& joint : model.joints()) {
    const bool coordinate = joint.q_index >= 0;
    out << "  " << std::left << std::setw(4) << (coordinate ? std::to_string(joint.q_index) : "*")
        << std::setw(24) << joint.name << std::setw(12) << to_string(joint.type) << std::right;
    if (coordinate) {
      out << std::setw(10) << number_text(joint.lower) << std::setw(10) << number_text(joint.upper)
          << std::setw(10) << number_text(model.nominal_q()[joint.q_index]);
    }
    out << "\n";
  }

  // Nominal configuration with the base at the identity (q's base part of nominal_q is 0).
  KinematicsData data(model);
  forward_kinematics(model, data, model.nominal_q());
  out << "fingertips (world position of the contact point at the nominal configuration, base at "
         "identity, m):\n";
  for (const Fingertip& tip : model.fingertips()) {
    out << "  " << std::left << std::setw(10) << tip.name << std::setw(20)
        << model.link(tip.link).name << std::right << " radius " << number_text(tip.radius)
        << "  p_W " << vector_text(point_position(data, tip.link, tip.p_LC)) << "\n";
  }
  const PalmFrame& palm = model.palm();
  out << "palm: link " << model.link(palm.link).name << ", origin " << vector_text(palm.p_LO)
      << ", normal " << vector_text(palm.normal_L, 3) << ", finger direction "
      << vector_text(palm.finger_direction_L, 3) << "\n";

  out << "coupling constraints (A q + b = 0):";
  if (model.couplings().empty()) out << " none";
  out << "\n";
  for (const CouplingConstraint& c : model.couplings()) {
    out << "  " << model.joint(c.follower_joint).name << " = " << c.multiplier << " * "
        << model.joint(c.leader_joint).name << " + " << c.offset << "\n";
  }
  for (const std::string& warning : model.warnings()) out << "warning: " << warning << "\n";
  out << "\n";
}

int run_robots(const RobotsOptions& options) {
  try {
    if (!options.urdf.empty()) {
      print_summary(options.urdf, *RobotModel::from_files(options.urdf, options.hand), std::cout);
      return 0;
    }
    std::vector<std::string> names;
    if (!options.robot.empty()) {
      names.push_back(options.robot);
    } else {
      names = builtin_robot_names();
      if (names.empty()) {
        std::cerr << "no robots found in " << assets_directory() << "/robots\n";
        return 2;
      }
    }
    int status = 0;
    for (const std::string& name : names) {
      try {
        print_summary(assets_directory() + "/robots/" + name, *load_builtin_robot(name), std::cout);
      } catch (const InputError& e) {
        std::cerr << "error: " << e.what() << "\n\n";
        status = 2;
      }
    }
    return status;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void add_robots_command(CLI::App& app, int& exit_status) {
  auto options = std::make_shared<RobotsOptions>();
  CLI::App* command = app.add_subcommand(
      "robots", "Print a kinematic summary of the built-in robots (or of one URDF + hand spec)");
  command->add_option("--robot", options->robot, "Only this built-in robot");
  CLI::Option* urdf = command->add_option("--urdf", options->urdf, "A URDF file")->check(CLI::ExistingFile);
  CLI::Option* hand =
      command->add_option("--hand", options->hand, "Its hand spec (.hand.json)")->check(CLI::ExistingFile);
  urdf->needs(hand);
  hand->needs(urdf);
  urdf->excludes("--robot");
  command->callback([options, &exit_status] { exit_status = run_robots(*options); });
}

}  // namespace frogger::cli
