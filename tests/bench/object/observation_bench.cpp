// How much grasp quality an observation costs (issue 16), a benchmark tool, not a test.
//
// For each object (builtin names, or ycb:<name> for <ycb_dir>/<name>/<name>.obj) it makes
// observations from the TRUE mesh:
//   full   uniform area-weighted samples of the surface (no normals, no viewpoints: PCA normals
//          signed by propagation), Gaussian noise of sigma per axis;
//   view1  one depth image (320 x 240, fx = fy = 400 px) ray-cast from the true mesh by the
//          renderer below, the camera 0.4 m from the box centre looking at it, Gaussian noise of
//          sigma on each depth value, back-projected with back_project_depth (camera = viewpoint);
//   view2  that view and a second one from the opposite side.
// It reconstructs each with ObjectModel::from_point_cloud, refines grasps on the reconstruction
// (floating Allegro hand, object at the origin) and judges every grasp found feasible there on
// the TRUE object with the independent check (GraspValidator): feasible on the truth = surface
// and collision tolerances (|s| <= 0.5 mm at each contact, collisions within 1 mm; also with
// the surface tolerance relaxed to 1 mm), m·l* on the truth, and how many also keep m·l* >= l̄
// there (the normals of a reconstruction differ from the truth's); for grasps failed on the
// surface, the worst contact's s on the model -> s on the truth (mm). Beside it the same trials
// refined on the true mesh. Reconstruction error against the truth: |SDF of the model| at
// 20,000 clean samples of the true surface (median, 95th percentile) and its signed median
// (> 0: the model lies outside the truth). The pick simulation is not run here.
//
// Usage: observation_bench [trials=8] [objects=box,cylinder] [observations=full,view1,view2]
//                          [noise_mm=0,1,2] [points=100000] [edge_margin_mm=4] [threads=1]
//                          [ycb_dir=../shared/ycb] [grid_resolution=default]
//                          [model_surface_tolerance_mm=0.5]
// edge_margin_mm is RefineOptions::edge_margin for the refinement on the reconstruction and
// on the true mesh alike (0 = off): reconstructions round creases by about a grid cell, and
// the min-weight metric seeks edges. model_surface_tolerance_mm is the surface tolerance of the
// refinement on the reconstruction (the judgement on the truth keeps 0.5 mm): the refiner stops
// anywhere within it, and the reconstruction's own error comes on top. Prints a Markdown table.

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "object/builtin_objects.hpp"
#include "object/depth_image.hpp"
#include "object/object_model.hpp"
#include "refine/grasp_validation.hpp"
#include "refine/refine_scene.hpp"
#include "refine/trial_loop.hpp"
#include "robot/builtin_robots.hpp"

namespace {

using Eigen::Vector3d;

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) out.push_back(item);
  return out;
}

std::vector<Vector3d> sample_surface(const frogger::TriangleMesh& mesh, std::size_t n, double noise,
                                     std::mt19937_64& rng) {
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    total += 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
    cumulative.push_back(total);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Vector3d> points;
  for (std::size_t i = 0; i < n; ++i) {
    const auto at = std::lower_bound(cumulative.begin(), cumulative.end(), unit(rng) * total) - cumulative.begin();
    const Eigen::Vector3i& f = mesh.faces[static_cast<std::size_t>(std::min<std::ptrdiff_t>(at, mesh.faces.size() - 1))];
    double a = unit(rng), b = unit(rng);
    if (a + b > 1.0) {
      a = 1.0 - a;
      b = 1.0 - b;
    }
    Vector3d p = mesh.vertices[f[0]] + a * (mesh.vertices[f[1]] - mesh.vertices[f[0]]) +
                 b * (mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    if (noise > 0.0) p += noise * Vector3d(gauss(rng), gauss(rng), gauss(rng));
    points.push_back(p);
  }
  return points;
}

// A camera at `eye` looking at `target` (OpenCV frame: z forward, y down, x right).
Eigen::Isometry3d look_at(const Vector3d& eye, const Vector3d& target) {
  const Vector3d z = (target - eye).normalized();
  Vector3d x = z.cross(Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = z.unitOrthogonal();
  x.normalize();
  const Vector3d y = z.cross(x);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x, y, z;
  X_WC.translation() = eye;
  return X_WC;
}

// Z-depth image of `mesh` by exact ray casting: for each triangle, the pixels of its projected
// bounding box are intersected with it (Moller-Trumbore), nearest hit kept. Then Gaussian noise
// of `noise` [m] on each valid depth.
frogger::DepthView render_depth(const frogger::TriangleMesh& mesh, const Eigen::Isometry3d& X_WC, double noise,
                                std::mt19937_64& rng) {
  frogger::DepthView view;
  view.width = 320;
  view.height = 240;
  view.intrinsics = {400.0, 400.0, 159.5, 119.5};
  view.X_WC = X_WC;
  std::vector<double> depth(static_cast<std::size_t>(view.width * view.height), std::numeric_limits<double>::infinity());
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  std::vector<Vector3d> p_C;
  p_C.reserve(mesh.vertices.size());
  for (const Vector3d& v : mesh.vertices) p_C.push_back(X_CW * v);
  const auto& K = view.intrinsics;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Vector3d& a = p_C[f[0]];
    const Vector3d& b = p_C[f[1]];
    const Vector3d& c = p_C[f[2]];
    if (a.z() <= 1e-3 || b.z() <= 1e-3 || c.z() <= 1e-3) continue;
    double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30;
    for (const Vector3d* p : {&a, &b, &c}) {
      const double u = K.fx * p->x() / p->z() + K.cx;
      const double v = K.fy * p->y() / p->z() + K.cy;
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    const Vector3d e1 = b - a, e2 = c - a;
    for (int row = std::max(0, static_cast<int>(std::ceil(v0))); row <= std::min(view.height - 1, static_cast<int>(v1)); ++row) {
      for (int col = std::max(0, static_cast<int>(std::ceil(u0))); col <= std::min(view.width - 1, static_cast<int>(u1)); ++col) {
        const Vector3d ray((col - K.cx) / K.fx, (row - K.cy) / K.fy, 1.0);  // z = 1: t is the z-depth
        const Vector3d h = ray.cross(e2);
        const double det = e1.dot(h);
        if (std::abs(det) < 1e-18) continue;
        const double s = -a.dot(h) / det;  // origin at the camera: o - a = -a
        if (s < 0.0 || s > 1.0) continue;
        const Vector3d q = (-a).cross(e1);
        const double t2 = ray.dot(q) / det;
        if (t2 < 0.0 || s + t2 > 1.0) continue;
        const double t = e2.dot(q) / det;
        double& d = depth[static_cast<std::size_t>(row * view.width + col)];
        if (t > 0.0 && t < d) d = t;
      }
    }
  }
  std::normal_distribution<double> gauss(0.0, 1.0);
  view.depth.resize(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    view.depth[i] = std::isfinite(depth[i]) ? static_cast<float>(depth[i] + noise * gauss(rng)) : 0.0f;
  }
  return view;
}

struct Judged {
  int trials = 0;
  int feasible_on_model = 0;
  int feasible_on_truth = 0;
  int feasible_on_truth_1mm = 0;
  std::vector<double> min_weight_on_truth;  // of grasps feasible on the truth
  int meets_min_weight = 0;                 // of those, m·l* on the truth >= l̄
  std::map<std::string, int> failed;        // which group failed on the truth
  std::vector<double> worst_model_mm;       // s on the model at the contact worst on the truth
  std::vector<double> worst_truth_mm;       // s on the truth there (grasps failed on the surface)
};

// The "feasible on the truth": the contacts within the surface tolerance of the true
// surface and every collision pair within its tolerance (joint limits and couplings depend on
// q only). m·l* on the truth is reported beside it, and also whether it still meets l̄; the
// edge margin is a choice of the refinement, not part of the judgement.
bool feasible_on_truth(const frogger::GraspEvaluation& e, const frogger::RefineTolerances& t, double surface) {
  return e.violations.surface <= surface && e.violations.collision <= t.collision &&
         e.violations.joint_limits <= t.joint_limits && e.violations.coupling <= t.coupling;
}

Judged judge(const frogger::RefineScenePtr& model_scene, const frogger::RefineScenePtr& truth_scene, int trials,
             int threads, const frogger::RefineOptions& options) {
  const frogger::HeuristicSampler sampler = frogger::make_sampler(*model_scene);
  const std::vector<frogger::TrialResult> results = frogger::generate_trials(model_scene, sampler, trials, threads);
  frogger::GraspValidator validator(truth_scene);
  frogger::GraspValidator model_validator(model_scene);
  const frogger::RefineTolerances& t = options.tolerances;
  Judged out;
  for (const frogger::TrialResult& trial : results) {
    ++out.trials;
    out.feasible_on_model += trial.feasible ? 1 : 0;
    if (!trial.feasible) continue;
    const frogger::GraspEvaluation truth = validator.evaluate(trial.result.q, trial.result.R_ref);
    if (feasible_on_truth(truth, t, t.surface)) {
      ++out.feasible_on_truth;
      out.min_weight_on_truth.push_back(truth.normalized_min_weight);
      if (truth.normalized_min_weight >= options.min_normalized_min_weight - t.min_weight) ++out.meets_min_weight;
    } else {
      const frogger::ConstraintViolations& v = truth.violations;
      ++out.failed[v.surface > t.surface ? "surface" : v.collision > t.collision ? "collision" : "limits"];
      if (v.surface > t.surface) {
        const frogger::GraspEvaluation on_model = model_validator.evaluate(trial.result.q, trial.result.R_ref);
        Eigen::Index worst = 0;
        truth.surface_distances.cwiseAbs().maxCoeff(&worst);
        out.worst_model_mm.push_back(on_model.surface_distances[worst] * 1e3);
        out.worst_truth_mm.push_back(truth.surface_distances[worst] * 1e3);
      }
    }
    out.feasible_on_truth_1mm += feasible_on_truth(truth, t, 1e-3) ? 1 : 0;
  }
  return out;
}

// The failed groups, and for surface failures the worst contact's s on the model -> on the truth
// (mm; > 0 outside): whether the model's error or the refiner's slack on the model put it there.
std::string failures(const Judged& judged) {
  std::string out;
  for (const auto& [group, count] : judged.failed) out += (out.empty() ? "" : ", ") + group + " " + std::to_string(count);
  for (std::size_t i = 0; i < judged.worst_model_mm.size(); ++i) {
    char text[64];
    std::snprintf(text, sizeof(text), "%s%+.2f→%+.2f", i == 0 ? " (" : " ", judged.worst_model_mm[i], judged.worst_truth_mm[i]);
    out += text;
  }
  if (!judged.worst_model_mm.empty()) out += ")";
  return out.empty() ? "-" : out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double quantile(std::vector<double> v, double q) {
  const auto at = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + at, v.end());
  return v[static_cast<std::size_t>(at)];
}

}  // namespace

int main(int argc, char** argv) {
  const int trials = argc > 1 ? std::atoi(argv[1]) : 8;
  const std::vector<std::string> objects = split(argc > 2 ? argv[2] : "box,cylinder");
  const std::vector<std::string> observations = split(argc > 3 ? argv[3] : "full,view1,view2");
  std::vector<double> noises;
  for (const std::string& n : split(argc > 4 ? argv[4] : "0,1,2")) noises.push_back(std::atof(n.c_str()));
  const std::size_t points = argc > 5 ? std::strtoull(argv[5], nullptr, 10) : 100000;
  const double edge_margin = (argc > 6 ? std::atof(argv[6]) : 4.0) * 1e-3;
  const int threads = argc > 7 ? std::atoi(argv[7]) : 1;
  const std::string ycb_dir = argc > 8 ? argv[8] : "../shared/ycb";
  frogger::PointCloudOptions cloud_options;
  if (argc > 9) cloud_options.grid_resolution = std::atoi(argv[9]);

  const frogger::RobotModelPtr robot = frogger::load_builtin_robot("allegro_rh");
  frogger::RefineOptions options;
  options.seed = 1;
  options.edge_margin = edge_margin;
  frogger::RefineOptions truth_options = options;
  truth_options.edge_margin = 0.0;  // judged without it
  frogger::RefineOptions model_options = options;
  if (argc > 10) model_options.tolerances.surface = std::atof(argv[10]) * 1e-3;
  std::printf("edge margin %.1f mm, %d trials per row, %d thread(s), grid %d, surface tolerance on the model %.2f mm\n\n",
              edge_margin * 1e3, trials, threads, cloud_options.grid_resolution, model_options.tolerances.surface * 1e3);
  std::printf("| object | observation | noise (mm) | points | recon (s) | model MB | err median / p95 (mm) | signed "
              "median (mm) | feasible on model | feasible on truth | on truth, 1 mm surface tol. | failed on truth | "
              "also m·l* >= l̄ on truth | median m·l* on truth |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : objects) {
    std::shared_ptr<const frogger::ObjectModel> truth;
    if (name.rfind("ycb:", 0) == 0) {
      const std::string id = name.substr(4);
      try {
        truth = frogger::ObjectModel::from_file(ycb_dir + "/" + id + "/" + id + ".obj");
      } catch (const std::exception& error) {
        std::printf("| %s | skipped: %s |\n", name.c_str(), error.what());
        continue;
      }
    } else {
      truth = frogger::load_builtin_object(name);
    }
    const auto truth_scene = frogger::RefineScene::create(robot, truth, Eigen::Isometry3d::Identity(), truth_options);
    const auto truth_refine_scene = frogger::RefineScene::create(robot, truth, Eigen::Isometry3d::Identity(), options);
    const Judged baseline = judge(truth_refine_scene, truth_scene, trials, threads, truth_options);
    std::printf("| %s | true mesh | - | - | - | %.1f | - | - | %d/%d | %d/%d | %d/%d | %s | %d/%d | %.3f |\n", name.c_str(),
                static_cast<double>(truth->memory_bytes()) / 1e6, baseline.feasible_on_model, baseline.trials,
                baseline.feasible_on_truth, baseline.trials, baseline.feasible_on_truth_1mm, baseline.trials,
                failures(baseline).c_str(), baseline.meets_min_weight, baseline.trials, median(baseline.min_weight_on_truth));
    std::fflush(stdout);
    const frogger::AxisAlignedBox box = truth->bounding_box();
    const Vector3d centre = 0.5 * (box.lower + box.upper);
    std::mt19937_64 clean_rng(11);
    const std::vector<Vector3d> truth_samples = sample_surface(truth->mesh(), 20000, 0.0, clean_rng);
    for (const std::string& observation : observations) {
      for (const double noise_mm : noises) {
        std::mt19937_64 rng(7);
        frogger::PointCloud cloud;
        if (observation == "full") {
          cloud.points = sample_surface(truth->mesh(), points, noise_mm * 1e-3, rng);
        } else if (observation == "view1" || observation == "view2") {
          std::vector<frogger::DepthView> views;
          views.push_back(render_depth(truth->mesh(), look_at(centre + 0.4 * Vector3d(1.0, 0.5, 0.8).normalized(), centre),
                                       noise_mm * 1e-3, rng));
          if (observation == "view2") {
            views.push_back(render_depth(truth->mesh(),
                                         look_at(centre + 0.4 * Vector3d(-1.0, -0.6, 0.5).normalized(), centre),
                                         noise_mm * 1e-3, rng));
          }
          cloud = frogger::back_project_depth(views, std::nullopt);
        } else {
          std::fprintf(stderr, "unknown observation '%s' (full, view1, view2)\n", observation.c_str());
          return 2;
        }
        const auto start = std::chrono::steady_clock::now();
        std::shared_ptr<const frogger::ObjectModel> model;
        try {
          model = frogger::ObjectModel::from_point_cloud(cloud, cloud_options);
        } catch (const std::exception& error) {
          std::printf("| %s | %s | %.0f | %zu | failed: %s |\n", name.c_str(), observation.c_str(), noise_mm,
                      cloud.points.size(), error.what());
          continue;
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::vector<double> signed_error;
        std::vector<double> abs_error;
        for (const Vector3d& p : truth_samples) {
          signed_error.push_back(-model->signed_distance(p));  // > 0: the model lies outside the truth
          abs_error.push_back(std::abs(signed_error.back()));
        }
        const auto model_scene = frogger::RefineScene::create(robot, model, Eigen::Isometry3d::Identity(), model_options);
        const Judged judged = judge(model_scene, truth_scene, trials, threads, truth_options);
        std::printf("| %s | %s | %.0f | %zu | %.2f | %.1f | %.2f / %.2f | %+.3f | %d/%d | %d/%d | %d/%d | %s | %d/%d | %.3f |\n",
                    name.c_str(), observation.c_str(), noise_mm, cloud.points.size(), seconds,
                    static_cast<double>(model->memory_bytes()) / 1e6, median(abs_error) * 1e3,
                    quantile(abs_error, 0.95) * 1e3, median(signed_error) * 1e3, judged.feasible_on_model,
                    judged.trials, judged.feasible_on_truth, judged.trials, judged.feasible_on_truth_1mm, judged.trials,
                    failures(judged).c_str(), judged.meets_min_weight, judged.trials, median(judged.min_weight_on_truth));
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
