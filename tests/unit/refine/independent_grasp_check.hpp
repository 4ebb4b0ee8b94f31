#pragma once
// The test's own verdict on a grasp the refiner reported feasible, written from scratch on
// independent libraries where one exists, so that a bug shared by the refiner and its validator
// cannot pass unnoticed:
//   - joint limits and mimic couplings (Barrett) read from the URDF with urdfdom;
//   - every link pose by KDL (kdl_parser on the URDF text), the floating base applied here with
//     Eigen's angle-axis (the engine's FK is compared with it, then not used);
//   - contact distances: hand-written SDFs of the primitives, brute force over the mesh's
//     triangles (tests/unit/object/test_helpers: barycentric projection, L'Huilier solid angles
//     for the sign) for meshes;
//   - contact normals: central differences of the hand-written SDF (primitives); on meshes the
//     validator's normal, checked against the nearest triangle's face normal;
//   - the torque reference point (RefineOptions::torque_reference): the origin, or the centre of
//     mass — zero for the primitives (symmetric about O), a tetrahedron sum about O (not the
//     engine's reference point) for a closed mesh, the engine's value for an open one (its
//     fallbacks are tested in tests/unit/object);
//   - the wrench matrix from method.md §2 (contact frame from ζ = (1.2, 2.3, 3.4)), the
//     min-weight LP by GLPK (FRoGGeR), or for the Wu baseline a GLPK LP that bounds
//     min ‖G f‖∞ over a pyramid circumscribing the friction cone (a necessary condition of
//     h_fc ≤ its tolerance);
//   - collisions by FCL on the exact geometry (the object as FCL primitives or a BVH of its
//     triangles, plus a containment test by winding number), sampled penetration depths for the
//     fingertip links, the table plane by exact support functions.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <glpk.h>
#include <kdl/frames.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

#include "object/primitive.hpp"
#include "refine/refine_result.hpp"
#include "refine/refine_scene.hpp"
#include "robot/kinematics.hpp"
#include "glpk_oracle.hpp"   // tests/unit/metrics: the min-weight LP oracle
#include "test_helpers.hpp"  // tests/unit/object: the independent mesh oracles

namespace frogger::test {

// ---------------------------------------------------------------------------------------------
// Hand-written signed distances of the primitives (the engine's primitive.cpp is not used).
inline double hand_sdf(const Primitive& p, const Eigen::Vector3d& q) {
  switch (p.shape) {
    case PrimitiveShape::kSphere: return q.norm() - p.radius;
    case PrimitiveShape::kBox: {
      const Eigen::Vector3d d = q.cwiseAbs() - p.size / 2.0;
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
    case PrimitiveShape::kCylinder: {
      const Eigen::Vector2d d(std::hypot(q.x(), q.y()) - p.radius, std::abs(q.z()) - p.length / 2.0);
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
    case PrimitiveShape::kCapsule: {
      const double z = std::clamp(q.z(), -p.length / 2.0, p.length / 2.0);
      return (q - Eigen::Vector3d(0, 0, z)).norm() - p.radius;
    }
    default: return std::numeric_limits<double>::quiet_NaN();  // not used by these tests
  }
}

inline Eigen::Vector3d hand_sdf_gradient(const Primitive& p, const Eigen::Vector3d& q) {
  constexpr double h = 1e-7;
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
    g[k] = (hand_sdf(p, q + e) - hand_sdf(p, q - e)) / (2 * h);
  }
  return g;
}

// Signed distance to a mesh by brute force: unsigned distance over every triangle, inside where
// the (independent) winding number exceeds 1/2. Also the nearest triangle's unit normal.
inline double mesh_signed_distance(const TriangleMesh& mesh, const Eigen::Vector3d& q,
                                   Eigen::Vector3d* nearest_normal = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  int best_face = -1;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Eigen::Vector3i& t = mesh.faces[static_cast<size_t>(f)];
    const double d = (oracle_closest_point_on_triangle(q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]) - q)
                         .squaredNorm();
    if (d < best) {
      best = d;
      best_face = f;
    }
  }
  if (nearest_normal != nullptr && best_face >= 0) {
    const Eigen::Vector3i& t = mesh.faces[static_cast<size_t>(best_face)];
    *nearest_normal =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).normalized();
  }
  const double sign = brute_force_winding_number(mesh, q) > 0.5 ? -1.0 : 1.0;
  return sign * std::sqrt(best);
}

// Points on a link shape's surface, in its geometry frame (spacing about 1.5 mm).
inline std::vector<Eigen::Vector3d> shape_surface_points(const CollisionShape& shape) {
  std::vector<Eigen::Vector3d> points;
  constexpr int kSteps = 16;
  const auto fibonacci = [&](const Eigen::Vector3d& centre, double radius, int n) {
    for (int k = 0; k < n; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / n;
      const double r = std::sqrt(1.0 - z * z);
      const double phi = k * 2.399963229728653;
      points.push_back(centre + radius * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z));
    }
  };
  switch (shape.type) {
    case ShapeType::kBox: {
      const Eigen::Vector3d half = shape.box_size / 2.0;
      for (int axis = 0; axis < 3; ++axis) {
        for (int sign : {-1, 1}) {
          for (int a = 0; a <= kSteps; ++a) {
            for (int b = 0; b <= kSteps; ++b) {
              Eigen::Vector3d u;
              u[axis] = sign;
              u[(axis + 1) % 3] = -1.0 + 2.0 * a / kSteps;
              u[(axis + 2) % 3] = -1.0 + 2.0 * b / kSteps;
              points.push_back(half.cwiseProduct(u));
            }
          }
        }
      }
      break;
    }
    case ShapeType::kSphere: fibonacci(Eigen::Vector3d::Zero(), shape.radius, 800); break;
    case ShapeType::kCylinder:
    case ShapeType::kCapsule: {
      const double half_length = shape.length / 2.0;
      for (int k = 0; k < 64; ++k) {
        const double phi = 2.0 * M_PI * k / 64.0;
        const Eigen::Vector2d ring(std::cos(phi), std::sin(phi));
        for (int a = 0; a <= kSteps; ++a) {
          const double z = -half_length + 2.0 * half_length * a / kSteps;
          points.emplace_back(shape.radius * ring.x(), shape.radius * ring.y(), z);
          if (shape.type == ShapeType::kCylinder) {  // the caps
            const double r = shape.radius * a / kSteps;
            points.emplace_back(r * ring.x(), r * ring.y(), half_length);
            points.emplace_back(r * ring.x(), r * ring.y(), -half_length);
          }
        }
      }
      if (shape.type == ShapeType::kCapsule) {
        for (double end : {-half_length, half_length}) fibonacci(Eigen::Vector3d(0, 0, end), shape.radius, 400);
      }
      break;
    }
    case ShapeType::kConvexMesh:
      for (const Eigen::Vector3d& v : *shape.hull_vertices) points.push_back(v);
      break;
  }
  return points;
}

// Exact lowest world z of a link shape at X_WG (its support function along −z).
inline double lowest_z(const CollisionShape& shape, const Eigen::Isometry3d& X_WG) {
  const double c = X_WG.translation().z();
  const Eigen::Vector3d z_in_G = X_WG.linear().row(2).transpose();  // world z in G
  switch (shape.type) {
    case ShapeType::kSphere: return c - shape.radius;
    case ShapeType::kBox: return c - z_in_G.cwiseAbs().dot(shape.box_size / 2.0);
    case ShapeType::kCylinder:
      return c - std::abs(z_in_G.z()) * shape.length / 2.0 -
             shape.radius * std::sqrt(std::max(0.0, 1.0 - z_in_G.z() * z_in_G.z()));
    case ShapeType::kCapsule: return c - std::abs(z_in_G.z()) * shape.length / 2.0 - shape.radius;
    case ShapeType::kConvexMesh: {
      double lowest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& v : *shape.hull_vertices) lowest = std::min(lowest, (X_WG * v).z());
      return lowest;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// ---------------------------------------------------------------------------------------------
// Contact frames, primitive wrenches (method.md §2) and the two LPs, on GLPK.
inline Eigen::Matrix3d method_contact_frame(const Eigen::Vector3d& n) {
  Eigen::Vector3d zeta(1.2, 2.3, 3.4);
  if (n.cross(zeta).norm() < 1e-6 * zeta.norm()) zeta = Eigen::Vector3d(3.4, 2.3, 1.2);
  const Eigen::Vector3d t_x = (zeta - n.dot(zeta) * n).normalized();
  Eigen::Matrix3d R;
  R << t_x, n.cross(t_x), n;
  return R;
}

// l* = max l s.t. W w = 0, 1ᵀw = 1, w ≥ l, by the metrics tests' GLPK oracle (primal simplex,
// presolve off). NaN when GLPK finds no optimum.
inline double glpk_min_weight_value(const Eigen::Matrix<double, 6, Eigen::Dynamic>& W) {
  const frogger::testing::GlpkSolution solution = frogger::testing::glpk_min_weight(W);
  return solution.optimal ? solution.l : std::nan("");
}

// min t s.t. |(G f)_r| ≤ t, each contact force (frame C_i) in the 8-sided pyramid that
// circumscribes the cone of μ (faces cos θ_k f_x + sin θ_k f_y ≤ μ f_z), f_z ≥ 1. The refiner's
// pyramid is inscribed in that cone, so this is at most its ‖G f*‖∞.
inline double glpk_min_residual_outer_cone(const std::vector<Eigen::Matrix3d>& R_OC,
                                           const std::vector<Eigen::Vector3d>& p_OC, double mu) {
  const int nc = static_cast<int>(R_OC.size());
  constexpr int kSides = 8;
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  const int t_col = 3 * nc + 1;
  glp_add_cols(lp, 3 * nc + 1);
  for (int i = 0; i < nc; ++i) {
    glp_set_col_bnds(lp, 3 * i + 1, GLP_FR, 0.0, 0.0);
    glp_set_col_bnds(lp, 3 * i + 2, GLP_FR, 0.0, 0.0);
    glp_set_col_bnds(lp, 3 * i + 3, GLP_LO, 1.0, 0.0);
  }
  glp_set_col_bnds(lp, t_col, GLP_LO, 0.0, 0.0);
  glp_set_obj_coef(lp, t_col, 1.0);
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  const auto add = [&](int r, int c, double v) { ia.push_back(r), ja.push_back(c), ar.push_back(v); };
  int row = 0;
  // ±(G f)_r − t ≤ 0, G_i = [R_i; [p_i]× R_i].
  for (int r = 0; r < 6; ++r) {
    for (int sign : {1, -1}) {
      glp_add_rows(lp, 1);
      ++row;
      glp_set_row_bnds(lp, row, GLP_UP, 0.0, 0.0);
      for (int i = 0; i < nc; ++i) {
        Eigen::Matrix<double, 6, 3> G;
        G.topRows<3>() = R_OC[static_cast<size_t>(i)];
        for (int k = 0; k < 3; ++k) G.block<3, 1>(3, k) = p_OC[static_cast<size_t>(i)].cross(R_OC[static_cast<size_t>(i)].col(k));
        for (int k = 0; k < 3; ++k) add(row, 3 * i + k + 1, sign * G(r, k));
      }
      add(row, t_col, -1.0);
    }
  }
  for (int i = 0; i < nc; ++i) {
    for (int k = 0; k < kSides; ++k) {
      const double theta = 2.0 * M_PI * k / kSides;
      glp_add_rows(lp, 1);
      ++row;
      glp_set_row_bnds(lp, row, GLP_UP, 0.0, 0.0);
      add(row, 3 * i + 1, std::cos(theta));
      add(row, 3 * i + 2, std::sin(theta));
      add(row, 3 * i + 3, -mu);
    }
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  glp_simplex(lp, &parm);
  const double value = glp_get_status(lp) == GLP_OPT ? glp_get_obj_val(lp) : std::nan("");
  glp_delete_prob(lp);
  return value;
}

// ---------------------------------------------------------------------------------------------
// The robot as URDF tools see it.
struct IndependentRobot {
  urdf::ModelInterfaceSharedPtr urdf;
  KDL::Tree tree;
  std::vector<std::pair<unsigned, int>> kdl_to_q;  // KDL joint number -> our coordinate
  std::set<std::string> root_body_links;           // the root link and links fixed to it

  IndependentRobot(const RobotModel& model, const std::string& urdf_text) {
    urdf = urdf::parseURDF(urdf_text);
    if (!urdf || !kdl_parser::treeFromString(urdf_text, tree)) throw std::runtime_error("URDF oracle parse failed");
    for (const auto& [name, element] : tree.getSegments()) {
      const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
      if (joint.getType() == KDL::Joint::None) continue;
      kdl_to_q.emplace_back(GetTreeElementQNr(element), model.coordinate_index(joint.getName()));
    }
    std::vector<std::string> frontier{urdf->getRoot()->name};
    while (!frontier.empty()) {
      const std::string link = frontier.back();
      frontier.pop_back();
      root_body_links.insert(link);
      for (const auto& [name, joint] : urdf->joints_) {
        if (joint->parent_link_name == link && joint->type == urdf::Joint::FIXED) frontier.push_back(joint->child_link_name);
      }
    }
  }
};

inline Eigen::Matrix3d angle_axis_rotation(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  return theta == 0.0 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(theta, omega / theta).toRotationMatrix();
}

// The point torques are taken about, computed here (see the header comment).
inline Eigen::Vector3d oracle_torque_reference(const RefineScene& scene) {
  const ObjectModel& object = scene.object();
  if (scene.options().torque_reference == TorqueReference::kObjectOrigin) return Eigen::Vector3d::Zero();
  if (object.primitive() != nullptr) return Eigen::Vector3d::Zero();
  if (!object.report().watertight) return scene.p_OR();
  // Centroid of the solid: Σ V_t (a + b + c) / 4 / Σ V_t over the tetrahedra (O, a, b, c).
  const TriangleMesh& mesh = object.mesh();
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& t : mesh.faces) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  return moment / volume;
}

// What failed, space separated; empty when the grasp passes.
// `truth` (optional) is the object the grasp is judged against when the scene's object is a
// defective copy of it (a raw scan with a hole): the refiner saw the copy, the verdict is on the
// true solid. Without it the scene's own object is the truth.
inline std::string independent_check(const RefineScene& scene, const RefineResult& result,
                                     const IndependentRobot& oracle, const ObjectModel* truth = nullptr) {
  const RobotModel& robot = scene.robot();
  const RefineOptions& options = scene.options();
  const RefineTolerances& tol = options.tolerances;
  const ObjectModel& object = truth != nullptr ? *truth : scene.object();
  const Primitive* primitive = object.primitive();
  const Eigen::VectorXd& q = result.q;
  std::string failures;

  // Joint limits and couplings from the URDF.
  for (const auto& [name, joint] : oracle.urdf->joints_) {
    if (joint->type == urdf::Joint::FIXED) continue;
    const int j = robot.coordinate_index(name);
    if (joint->limits && joint->type != urdf::Joint::CONTINUOUS &&
        (q[j] < joint->limits->lower - tol.joint_limits || q[j] > joint->limits->upper + tol.joint_limits)) {
      failures += " joint " + name;
    }
    if (joint->mimic) {
      const double expected = joint->mimic->multiplier * q[robot.coordinate_index(joint->mimic->joint_name)] + joint->mimic->offset;
      if (std::abs(q[j] - expected) > tol.coupling) failures += " coupling " + name;
    }
  }

  // Link poses from KDL; the base from q and R_ref.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  if (robot.has_floating_base()) {
    X_WB.translation() = q.head<3>();
    X_WB.linear() = angle_axis_rotation(q.segment<3>(3)) * result.R_ref;
  }
  KDL::TreeFkSolverPos_recursive solver(oracle.tree);
  KDL::JntArray q_kdl(oracle.tree.getNrOfJoints());
  for (const auto& [kdl_index, q_index] : oracle.kdl_to_q) q_kdl(kdl_index) = q[q_index];
  std::vector<Eigen::Isometry3d> X_WL(robot.links().size());
  KinematicsData kin(robot);  // the engine's FK, only to compare with
  kin.R_ref = result.R_ref;
  forward_kinematics(robot, kin, q);
  for (size_t l = 0; l < X_WL.size(); ++l) {
    KDL::Frame X_BL;
    if (solver.JntToCart(q_kdl, X_BL, robot.links()[l].name) < 0) return " kdl " + robot.links()[l].name;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      pose.translation()[r] = X_BL.p(r);
      for (int c = 0; c < 3; ++c) pose.linear()(r, c) = X_BL.M(r, c);
    }
    X_WL[l] = X_WB * pose;
    if ((X_WL[l].matrix() - kin.X_WL(static_cast<int>(l)).matrix()).cwiseAbs().maxCoeff() > 1e-9) {
      failures += " fk " + robot.links()[l].name;
    }
  }

  // Contacts: distance to the surface, normals, then the grasp metric.
  const Eigen::Isometry3d X_OW = scene.X_WO().inverse();
  const int nc = scene.num_contacts();
  std::vector<Eigen::Vector3d> p_OC(static_cast<size_t>(nc)), n_OC(static_cast<size_t>(nc));
  for (int i = 0; i < nc; ++i) {
    const Fingertip& tip = robot.fingertips()[static_cast<size_t>(i)];
    const Eigen::Vector3d p = X_OW * (X_WL[static_cast<size_t>(tip.link)] * tip.p_LC);
    p_OC[static_cast<size_t>(i)] = p;
    double distance;
    if (primitive != nullptr) {
      distance = hand_sdf(*primitive, p);
      n_OC[static_cast<size_t>(i)] = -hand_sdf_gradient(*primitive, p).normalized();
    } else {
      distance = mesh_signed_distance(object.mesh(), p);
      // On a mesh the normal is the validator's smooth field, which blends the faces' normals
      // near edges and vertices: the outward normal must face out of every triangle within
      // 1 mm of the contact (positive dot product) and lie within 50 degrees of one of them.
      const Eigen::Vector3d n = result.evaluation.contact_normals_O.col(i);
      double lowest = 1.0, highest = -1.0;
      const TriangleMesh& mesh = object.mesh();
      for (const Eigen::Vector3i& t : mesh.faces) {
        const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        if ((oracle_closest_point_on_triangle(p, a, b, c) - p).norm() > 1e-3) continue;
        const double cosine = (-n).dot((b - a).cross(c - a).normalized());
        lowest = std::min(lowest, cosine);
        highest = std::max(highest, cosine);
      }
      if (!(std::abs(n.norm() - 1.0) < 1e-9 && lowest > 0.0 && highest > std::cos(50.0 * M_PI / 180.0))) {
        failures += " normal " + std::to_string(i) + " (cosines " + std::to_string(lowest) + " to " + std::to_string(highest) + ")";
      }
      n_OC[static_cast<size_t>(i)] = n;
    }
    if (!(std::abs(distance) <= tol.surface)) failures += " surface " + std::to_string(i);
  }
  std::vector<Eigen::Matrix3d> R_OC;
  for (int i = 0; i < nc; ++i) R_OC.push_back(method_contact_frame(n_OC[static_cast<size_t>(i)]));
  // Torques about the reference point R: positions relative to it.
  const Eigen::Vector3d p_OR = oracle_torque_reference(scene);
  if (!((p_OR - scene.p_OR()).norm() <= 1e-9)) failures += " torque_reference";
  std::vector<Eigen::Vector3d> p_RC(p_OC);
  for (Eigen::Vector3d& p : p_RC) p -= p_OR;
  if (options.method == RefineMethod::kFrogger) {
    const int ns = scene.pyramid().num_sides();
    const double mu = scene.pyramid().mu();
    Eigen::Matrix<double, 6, Eigen::Dynamic> W(6, nc * ns);
    for (int i = 0; i < nc; ++i) {
      for (int k = 0; k < ns; ++k) {
        const double angle = 2.0 * M_PI * k / ns;
        const Eigen::Vector3d f_C = Eigen::Vector3d(mu * std::cos(angle), mu * std::sin(angle), 1.0) / std::sqrt(1.0 + mu * mu);
        const Eigen::Vector3d f_O = R_OC[static_cast<size_t>(i)] * f_C;
        W.col(i * ns + k) << f_O, p_RC[static_cast<size_t>(i)].cross(f_O);
      }
    }
    const double l = glpk_min_weight_value(W);
    if (!(nc * ns * l >= options.min_normalized_min_weight - tol.min_weight - 1e-7)) failures += " min_weight";
  } else {
    const double residual = glpk_min_residual_outer_cone(R_OC, p_RC, scene.pyramid().mu());
    if (!(residual <= std::sqrt(tol.force_closure) + 1e-7)) failures += " force_closure";
  }

  // Collisions on the exact geometry.
  std::shared_ptr<fcl::CollisionGeometryd> object_shape;
  if (primitive != nullptr) {
    switch (primitive->shape) {
      case PrimitiveShape::kSphere: object_shape = std::make_shared<fcl::Sphered>(primitive->radius); break;
      case PrimitiveShape::kBox: object_shape = std::make_shared<fcl::Boxd>(primitive->size); break;
      case PrimitiveShape::kCylinder: object_shape = std::make_shared<fcl::Cylinderd>(primitive->radius, primitive->length); break;
      default: return failures + " unsupported-primitive";
    }
  } else {
    auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    bvh->beginModel();
    for (const Eigen::Vector3i& t : object.mesh().faces) {
      bvh->addTriangle(object.mesh().vertices[t[0]], object.mesh().vertices[t[1]], object.mesh().vertices[t[2]]);
    }
    bvh->endModel();
    object_shape = bvh;
  }
  const auto object_sdf = [&](const Eigen::Vector3d& p_O) {
    return primitive != nullptr ? hand_sdf(*primitive, p_O) : mesh_signed_distance(object.mesh(), p_O);
  };
  std::vector<bool> is_fingertip(robot.links().size(), false);
  for (const Fingertip& tip : robot.fingertips()) is_fingertip[static_cast<size_t>(tip.link)] = true;
  const fcl::Transform3d X_WO = scene.X_WO();
  const fcl::CollisionObjectd object_fcl(object_shape, X_WO);
  // Only shapes near the object need the (costly) mesh checks.
  const AxisAlignedBox& box = object.bounding_box();
  const auto near_object = [&](const Eigen::Vector3d& p_W, double margin) {
    const Eigen::Vector3d p_O = X_OW * p_W;
    return ((p_O.array() >= box.lower.array() - margin) && (p_O.array() <= box.upper.array() + margin)).all();
  };
  for (size_t link = 0; link < robot.links().size(); ++link) {
    for (const CollisionShape& shape : robot.links()[link].collision_shapes) {
      const Eigen::Isometry3d X_WG = X_WL[link] * shape.X_LG;
      if (options.table && oracle.root_body_links.count(robot.links()[link].name) == 0 &&
          lowest_z(shape, X_WG) < options.min_distance - tol.collision) {
        failures += " table " + robot.links()[link].name;
      }
      if (!near_object(X_WG.translation(), 0.15)) continue;
      if (is_fingertip[link]) {
        double deepest = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& p_G : shape_surface_points(shape)) {
          const Eigen::Vector3d p_W = X_WG * p_G;
          if (near_object(p_W, 0.002)) deepest = std::min(deepest, object_sdf(X_OW * p_W));
        }
        if (deepest < -options.fingertip_penetration.value() - tol.collision) {
          failures += " fingertip-object " + robot.links()[link].name + " (" + std::to_string(deepest) + ")";
        }
        continue;
      }
      const fcl::CollisionObjectd link_fcl(shape.geometry, X_WG);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd collision;
      if (fcl::collide(&link_fcl, &object_fcl, request, collision) > 0) {
        failures += " link-object " + robot.links()[link].name;
        continue;
      }
      fcl::DistanceRequestd distance_request;
      fcl::DistanceResultd distance;
      fcl::distance(&link_fcl, &object_fcl, distance_request, distance);
      // FCL's GJK answers to ~1e-6.
      if (distance.min_distance < options.min_distance - tol.collision - 1e-6) {
        failures += " link-object-distance " + robot.links()[link].name;
      }
      // A link entirely inside a mesh touches no triangle: its centre must be outside.
      if (primitive == nullptr && object_sdf(X_OW * X_WG.translation()) < 0.0) failures += " link-inside " + robot.links()[link].name;
    }
  }
  for (const auto& [link_a, link_b] : robot.collision_pairs()) {
    for (const CollisionShape& shape_a : robot.link(link_a).collision_shapes) {
      for (const CollisionShape& shape_b : robot.link(link_b).collision_shapes) {
        const fcl::CollisionObjectd a(shape_a.geometry, X_WL[static_cast<size_t>(link_a)] * shape_a.X_LG);
        const fcl::CollisionObjectd b(shape_b.geometry, X_WL[static_cast<size_t>(link_b)] * shape_b.X_LG);
        fcl::DistanceRequestd request;
        fcl::DistanceResultd distance;
        fcl::distance(&a, &b, request, distance);
        if (distance.min_distance < options.min_distance - tol.collision - 1e-6) {
          failures += " self " + robot.link(link_a).name + "/" + robot.link(link_b).name;
        }
      }
    }
  }
  return failures;
}

}  // namespace frogger::test
