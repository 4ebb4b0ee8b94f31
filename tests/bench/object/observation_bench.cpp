// How much grasp quality an observation costs (issue 16), a benchmark tool, not a test:
// for each object and noise level, a full uniform cloud is sampled from the TRUE mesh (area-
// weighted, Gaussian noise per axis), reconstructed with ObjectModel::from_point_cloud (no
// normals, no viewpoints: PCA normals signed by propagation), grasps are refined on the
// reconstruction, and each refined q is judged on the TRUE object by the independent check
// (feasible on the truth: surface and collision tolerances; m·l* on the truth). Baseline: the
// same trials refined on the true object. Floating Allegro hand, object at the origin.
// Depth renderings and the pick simulation are not covered here.
//
// Usage: observation_bench [points=30000] [trials=8] [objects=box,cylinder,...] [threads=1]
//                          [project_to_local_planes=1]
// Prints a Markdown table.

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "object/builtin_objects.hpp"
#include "object/object_model.hpp"
#include "refine/grasp_validation.hpp"
#include "refine/refine_scene.hpp"
#include "refine/trial_loop.hpp"
#include "robot/builtin_robots.hpp"

namespace {

using Eigen::Vector3d;

std::vector<Vector3d> sample_surface(const frogger::TriangleMesh& mesh, std::size_t n, double noise,
                                     std::mt19937_64& rng) {
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    total += 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
    cumulative.push_back(total);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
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
    if (noise > 0.0) p += Vector3d(gauss(rng), gauss(rng), gauss(rng));
    points.push_back(p);
  }
  return points;
}

struct Judged {
  int trials = 0;
  int feasible_on_model = 0;
  int feasible_on_truth = 0;
  std::vector<double> min_weight_on_truth;  // of grasps feasible on the truth
};

Judged judge(const frogger::RefineScenePtr& model_scene, const frogger::RefineScenePtr& truth_scene, int trials,
             int threads) {
  const frogger::HeuristicSampler sampler = frogger::make_sampler(*model_scene);
  const std::vector<frogger::TrialResult> results = frogger::generate_trials(model_scene, sampler, trials, threads);
  frogger::GraspValidator validator(truth_scene);
  Judged out;
  for (const frogger::TrialResult& trial : results) {
    ++out.trials;
    out.feasible_on_model += trial.feasible ? 1 : 0;
    if (!trial.feasible) continue;
    const frogger::GraspEvaluation truth = validator.evaluate(trial.result.q, trial.result.R_ref);
    if (truth.feasible) {
      ++out.feasible_on_truth;
      out.min_weight_on_truth.push_back(truth.normalized_min_weight);
    }
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t points = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 30000;
  const int trials = argc > 2 ? std::atoi(argv[2]) : 8;
  std::vector<std::string> objects = {"box", "cylinder", "ellipsoid", "cone", "cup"};
  if (argc > 3) {
    objects.clear();
    std::stringstream list(argv[3]);
    for (std::string name; std::getline(list, name, ',');) objects.push_back(name);
  }
  const int threads = argc > 4 ? std::atoi(argv[4]) : 1;
  frogger::PointCloudOptions cloud_options;
  cloud_options.project_to_local_planes = argc > 5 ? std::atoi(argv[5]) != 0 : true;
  const frogger::RobotModelPtr robot = frogger::load_builtin_robot("allegro_rh");
  frogger::RefineOptions options;
  options.seed = 1;
  std::printf("| object | observation | noise (mm) | recon (s) | dist p95 (mm) | feasible on model | "
              "feasible on truth | median m·l* on truth |\n|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : objects) {
    const auto truth = frogger::load_builtin_object(name);
    const auto truth_scene = frogger::RefineScene::create(robot, truth, Eigen::Isometry3d::Identity(), options);
    const Judged baseline = judge(truth_scene, truth_scene, trials, threads);
    std::printf("| %s | true mesh | - | - | - | %d/%d | %d/%d | %.4f |\n", name.c_str(), baseline.feasible_on_model,
                baseline.trials, baseline.feasible_on_truth, baseline.trials, median(baseline.min_weight_on_truth));
    for (const double noise_mm : {0.0, 1.0, 2.0}) {
      std::mt19937_64 rng(7);
      frogger::PointCloud cloud;
      cloud.points = sample_surface(truth->mesh(), points, noise_mm * 1e-3, rng);
      const auto start = std::chrono::steady_clock::now();
      const auto model = frogger::ObjectModel::from_point_cloud(cloud, cloud_options);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const auto model_scene = frogger::RefineScene::create(robot, model, Eigen::Isometry3d::Identity(), options);
      const Judged judged = judge(model_scene, truth_scene, trials, threads);
      std::printf("| %s | full cloud %zu | %.0f | %.2f | %.2f | %d/%d | %d/%d | %.4f |\n", name.c_str(), points,
                  noise_mm, seconds, model->point_cloud_report()->distance_p95 * 1e3, judged.feasible_on_model,
                  judged.trials, judged.feasible_on_truth, judged.trials, median(judged.min_weight_on_truth));
      std::fflush(stdout);
    }
  }
  return 0;
}
