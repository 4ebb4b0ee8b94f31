// Writes the seed corpus of the requests harness: one file per request, a selector byte (see
// fuzz_requests.cpp) followed by the serialized message. The checked-in files in
// tests/fuzz/corpus/requests/ come from this program:
//   build/fuzz/tests/fuzz/frogger_fuzz_make_request_seeds tests/fuzz/corpus/requests

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "frogger/v1/frogger.pb.h"

namespace {

namespace v1 = frogger::v1;

void write(const std::filesystem::path& directory, const std::string& name, std::uint8_t selector,
           const google::protobuf::Message& message) {
  std::string bytes(1, static_cast<char>(selector));
  bytes += message.SerializeAsString();
  std::ofstream out(directory / name, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", (directory / name).c_str());
    std::exit(1);
  }
}

void set_pose(v1::Pose* pose, double x, double y, double z, double w, double qx, double qy, double qz) {
  pose->mutable_position()->set_x(x);
  pose->mutable_position()->set_y(y);
  pose->mutable_position()->set_z(z);
  pose->mutable_orientation()->set_w(w);
  pose->mutable_orientation()->set_x(qx);
  pose->mutable_orientation()->set_y(qy);
  pose->mutable_orientation()->set_z(qz);
}

void set_all_options(v1::RefineOptions* o) {
  o->set_method(v1::METHOD_WU);
  o->set_friction_coefficient(0.5);
  o->set_pyramid_sides(6);
  o->set_min_normalized_min_weight(0.2);
  o->set_min_distance(0.002);
  o->set_fingertip_penetration(0.004);
  v1::Tolerances* t = o->mutable_tolerances();
  t->set_joint_limits(0.02);
  t->set_surface(1e-3);
  t->set_collision(2e-3);
  t->set_min_weight(1e-4);
  t->set_coupling(1e-5);
  t->set_force_closure(1e-4);
  t->set_edge_margin(2e-3);
  o->set_xtol_rel(1e-5);
  o->set_xtol_abs(1e-5);
  o->set_max_evaluations(500);
  o->set_solve_time_limit(2.0);
  o->set_trial_time_limit(10.0);
  o->set_seed(42);
  o->set_hessian_method(v1::HESSIAN_METHOD_PAPER);
  o->set_table(true);
  o->set_max_solves_per_trial(20);
  o->set_edge_margin(0.004);
}

// q of the right size for allegro_rh (6 base + 16 joints) or fr3_allegro_rh (7 + 16).
void set_q(v1::Candidate* candidate, int n, double base_rotation) {
  v1::JointVector* q = candidate->mutable_q();
  for (int i = 0; i < n; ++i) q->add_values(0.01 * i);
  if (n >= 6) q->set_values(3, base_rotation);
}

void set_named(v1::Candidate* candidate, bool with_base) {
  v1::NamedConfiguration* named = candidate->mutable_named();
  if (with_base) set_pose(named->mutable_base_pose(), 0.0, 0.0, 0.15, 0.0, 1.0, 0.0, 0.0);
  v1::JointPosition* joint = named->add_joints();
  joint->set_name("algr_rh_if_mcp");
  joint->set_position(0.3);
  joint = named->add_joints();
  joint->set_name("algr_rh_th_cmc");
  joint->set_position(0.9);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIRECTORY\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);

  {
    v1::RefineRequest r;
    r.set_robot_id("allegro_rh");
    r.set_object_id("box");
    set_q(r.add_candidates(), 22, 0.1);
    write(dir, "refine_minimal", 0, r);
    set_pose(r.mutable_object_pose(), 0.0, 0.0, 0.05, 1.0, 0.0, 0.0, 0.0);
    set_all_options(r.mutable_options());
    set_named(r.add_candidates(), true);
    set_q(r.add_candidates(), 22, -2.5);
    write(dir, "refine_all_options", 0, r);
  }
  {
    v1::RefineRequest r;
    r.set_robot_id("fr3_allegro_rh");
    r.set_object_id("cup");
    set_q(r.add_candidates(), 23, 0.0);
    set_named(r.add_candidates(), false);
    write(dir, "refine_fixed_base", 0, r);
  }
  {
    v1::RefineRequest r;
    r.set_robot_id("barrett_bh280");
    r.set_object_id("sphere");
    v1::NamedConfiguration* named = r.add_candidates()->mutable_named();
    set_pose(named->mutable_base_pose(), 0.0, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0);
    v1::JointPosition* joint = named->add_joints();
    joint->set_name("bh_j11_joint");
    joint->set_position(0.5);
    write(dir, "refine_mimic_named", 0, r);
  }
  {
    v1::RefineRequest r;  // the observation of issue 12: a huge but finite rotation
    r.set_robot_id("allegro_rh");
    r.set_object_id("box");
    set_q(r.add_candidates(), 22, 1e200);
    write(dir, "refine_huge_rotation", 0, r);
  }
  {
    v1::GenerateRequest g;
    g.set_robot_id("allegro_rh");
    g.set_object_id("box");
    g.set_num_grasps(4);
    g.set_time_limit(5.0);
    write(dir, "generate_minimal", 1, g);
    set_all_options(g.mutable_options());
    set_pose(g.mutable_object_pose(), 0.7, 0.0, 0.0, 0.7071067811865476, 0.0, 0.0, 0.7071067811865476);
    g.set_time_limit(1e10);
    write(dir, "generate_huge_time_limit", 1, g);
  }
  {
    v1::EvaluateRequest e;
    e.set_robot_id("allegro_rh");
    e.set_object_id("box");
    set_q(e.add_grasps(), 22, 0.0);
    set_named(e.add_grasps(), true);
    write(dir, "evaluate_grasps", 2, e);
    e.mutable_simulation()->set_seed(1);
    e.mutable_simulation()->set_squeeze_depth(0.004);
    write(dir, "evaluate_simulation", 2, e);
  }
  {
    v1::RefineStreamRequest s;
    v1::RefineSetup* setup = s.mutable_setup();
    setup->set_robot_id("allegro_rh");
    setup->set_object_id("box");
    set_all_options(setup->mutable_options());
    write(dir, "stream_setup", 3, s);
    v1::RefineStreamRequest c;
    set_q(c.mutable_candidate(), 22, 0.2);
    write(dir, "stream_candidate_q", 3, c);
    v1::RefineStreamRequest n;
    set_named(n.mutable_candidate(), true);
    write(dir, "stream_candidate_named", 3, n);
  }
  {
    v1::RegisterObjectRequest o;
    o.mutable_primitive()->mutable_sphere()->set_radius(0.04);
    write(dir, "object_sphere", 4, o);
    o.mutable_primitive()->mutable_box()->mutable_size()->set_x(0.05);
    o.mutable_primitive()->mutable_box()->mutable_size()->set_y(0.06);
    o.mutable_primitive()->mutable_box()->mutable_size()->set_z(0.07);
    write(dir, "object_box", 4, o);
    o.mutable_primitive()->mutable_cylinder()->set_radius(0.03);
    o.mutable_primitive()->mutable_cylinder()->set_length(0.1);
    write(dir, "object_cylinder", 4, o);
    o.mutable_primitive()->mutable_capsule()->set_radius(0.02);
    o.mutable_primitive()->mutable_capsule()->set_length(0.08);
    write(dir, "object_capsule", 4, o);
    v1::Vector3* axes = o.mutable_primitive()->mutable_ellipsoid()->mutable_semi_axes();
    axes->set_x(0.03);
    axes->set_y(0.04);
    axes->set_z(0.05);
    write(dir, "object_ellipsoid", 4, o);
  }
  {
    v1::RegisterObjectRequest o;
    v1::MeshSource* mesh = o.mutable_mesh();
    mesh->set_data("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                   "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
    mesh->set_format("stl");
    mesh->set_scale(0.001);
    v1::MeshSource* piece = o.add_convex_pieces();
    piece->set_data("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
    piece->set_format("obj");
    write(dir, "object_mesh_with_piece", 4, o);
  }
  {
    v1::RegisterRobotRequest r;
    r.set_urdf("<robot name=\"r\"><link name=\"a\"><collision><geometry><mesh filename=\"package://p/m.obj\"/>"
               "</geometry></collision></link></robot>");
    r.set_hand_spec("{\"name\": \"r\", \"base\": \"floating\"}");
    v1::MeshFile* mesh = r.add_meshes();
    mesh->set_filename("meshes/m.obj");
    mesh->set_data("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
    write(dir, "robot_with_mesh", 5, r);
  }
  return 0;
}
