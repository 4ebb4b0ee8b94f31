#include "collision/self_pair_reach.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "common/error.hpp"

namespace frogger {
namespace {

// Largest cell side of the ball cover of a non-sphere shape (m): ~4 mm of bulge on the Allegro
// links, 16 balls on its longest phalanx.
constexpr double kCellSize = 0.015;
constexpr int kMaxCellsPerAxis = 4;
// A box is proven when its bound reaches the cutoff by this much (m): far above the rounding of
// the carried balls (~1e-15 m per joint) and of the solver's distances (~1e-10 m), below any
// length that matters.
constexpr double kProofMargin = 1e-6;
// Rounding allowance added to every carried radius (m).
constexpr double kRadiusSlack = 1e-12;
constexpr double kPi = 3.14159265358979323846;

struct Ball {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

// Solid ball cover of one shape in its link frame L: fine balls appended to `balls`, and the
// returned coarse ball, which alone contains the whole shape too.
Ball add_shape_balls(const CollisionShape& shape, std::vector<Ball>& balls) {
  if (shape.type == ShapeType::kSphere) {
    balls.push_back({shape.X_LG.translation(), shape.radius * (1.0 + 1e-12) + kRadiusSlack});
    return balls.back();
  }
  // The shape's local box in G: it contains the solid shape.
  Eigen::Vector3d lower = Eigen::Vector3d::Zero(), upper = Eigen::Vector3d::Zero();
  switch (shape.type) {
    case ShapeType::kBox:
      upper = 0.5 * shape.box_size;
      lower = -upper;
      break;
    case ShapeType::kCylinder:
      upper = Eigen::Vector3d(shape.radius, shape.radius, 0.5 * shape.length);
      lower = -upper;
      break;
    case ShapeType::kCapsule:
      upper = Eigen::Vector3d(shape.radius, shape.radius, 0.5 * shape.length + shape.radius);
      lower = -upper;
      break;
    case ShapeType::kConvexMesh:
      if (shape.hull_vertices && !shape.hull_vertices->empty()) {
        lower = upper = shape.hull_vertices->front();
        for (const Eigen::Vector3d& v : *shape.hull_vertices) {
          lower = lower.cwiseMin(v);
          upper = upper.cwiseMax(v);
        }
      } else if (shape.geometry) {
        lower = shape.geometry->aabb_local.min_;
        upper = shape.geometry->aabb_local.max_;
      } else {
        // Nothing to bound: an infinite ball, which never proves anything.
        balls.push_back({shape.X_LG.translation(), std::numeric_limits<double>::infinity()});
        return balls.back();
      }
      break;
    case ShapeType::kSphere:
      break;
  }
  const Eigen::Vector3d extent = upper - lower;
  Eigen::Vector3i cells;
  for (int axis = 0; axis < 3; ++axis) {
    cells[axis] = std::clamp(static_cast<int>(std::ceil(extent[axis] / kCellSize)), 1, kMaxCellsPerAxis);
  }
  const Eigen::Vector3d cell = extent.cwiseQuotient(cells.cast<double>());
  const double radius = 0.5 * cell.norm() * (1.0 + 1e-12) + kRadiusSlack;
  for (int i = 0; i < cells.x(); ++i) {
    for (int j = 0; j < cells.y(); ++j) {
      for (int k = 0; k < cells.z(); ++k) {
        const Eigen::Vector3d center_G = lower + cell.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
        balls.push_back({shape.X_LG * center_G, radius});
      }
    }
  }
  return {shape.X_LG * (0.5 * (lower + upper)), 0.5 * extent.norm() * (1.0 + 1e-12) + kRadiusSlack};
}

// One joint over one interval [lo, hi], with the trigonometry done once for all balls.
struct Sweep {
  const Joint* joint = nullptr;
  bool full_turn = false;  // a span of π or more: the ball of the whole circle
  double mean_cos = 1.0, mean_sin = 0.0;  // (cos lo + cos hi) / 2, (sin lo + sin hi) / 2
  double half_chord = 0.0;                // sin((hi − lo) / 2): half the chord per unit radius
  double middle = 0.0, half_width = 0.0;  // prismatic
};

Sweep make_sweep(const Joint& joint, double lo, double hi) {
  Sweep sweep;
  sweep.joint = &joint;
  if (joint.is_rotational()) {
    const double span = hi - lo;
    sweep.full_turn = span >= kPi;
    sweep.mean_cos = 0.5 * (std::cos(lo) + std::cos(hi));
    sweep.mean_sin = 0.5 * (std::sin(lo) + std::sin(hi));
    sweep.half_chord = std::sin(0.5 * span);
  } else if (joint.type == JointType::kPrismatic) {
    sweep.middle = 0.5 * (lo + hi);
    sweep.half_width = 0.5 * (hi - lo);
  }
  return sweep;
}

// Carries a ball from a joint's child frame over the sweep's interval into its parent frame.
Ball carry(const Sweep& sweep, const Ball& ball) {
  const Joint& joint = *sweep.joint;
  Ball out = ball;
  if (joint.is_rotational()) {
    const Eigen::Vector3d& a = joint.axis;
    const Eigen::Vector3d along = a * a.dot(ball.center);
    const Eigen::Vector3d perp = ball.center - along;
    const double rho = perp.norm();
    if (rho > 0.0) {
      if (sweep.full_turn) {
        out.center = along;
        out.radius += rho;
      } else {
        // The chord's midpoint: the mean of R(lo) c and R(hi) c.
        out.center = along + sweep.mean_cos * perp + sweep.mean_sin * a.cross(perp);
        out.radius += rho * sweep.half_chord;
      }
    }
  } else if (joint.type == JointType::kPrismatic) {
    out.center += joint.axis * sweep.middle;
    out.radius += sweep.half_width;
  }
  out.center = joint.X_PJ * out.center;
  out.radius = out.radius * (1.0 + 1e-12) + kRadiusSlack;
  return out;
}

// One link of a pair: its balls and the joints from it up to the common ancestor, child first.
struct Side {
  std::vector<Ball> balls_L;   // fine balls, shape after shape
  std::vector<Ball> coarse_L;  // one per shape
  std::vector<int> begin;      // shape s owns balls_L[begin[s], begin[s + 1])
  std::vector<int> joints;     // indices into RobotModel::joints()
  // Scratch of the current box: the sweeps, the coarse balls in the ancestor's frame, and the
  // fine balls of the shapes that needed them (fine_done).
  std::vector<Sweep> sweeps;
  std::vector<Ball> coarse, carried;
  std::vector<char> fine_done;
};

// Which joint of the box each side's chain entry is: side a's joints come first.
struct PairProblem {
  const RobotModel* robot = nullptr;
  Side a, b;
  std::vector<double> lever;  // per box coordinate (m per unit of the coordinate)
  int num_a() const { return static_cast<int>(a.joints.size()); }
  int dims() const { return static_cast<int>(a.joints.size() + b.joints.size()); }
};

void start_side(const RobotModel& robot, Side& side, const double* lo, const double* hi) {
  side.sweeps.resize(side.joints.size());
  for (size_t j = 0; j < side.joints.size(); ++j) {
    side.sweeps[j] = make_sweep(robot.joints()[static_cast<size_t>(side.joints[j])], lo[j], hi[j]);
  }
  side.coarse = side.coarse_L;
  for (const Sweep& sweep : side.sweeps) {
    for (Ball& ball : side.coarse) ball = carry(sweep, ball);
  }
  side.carried.resize(side.balls_L.size());
  side.fine_done.assign(side.coarse_L.size(), 0);
}

void carry_fine(Side& side, size_t shape) {
  if (side.fine_done[shape] != 0) return;
  side.fine_done[shape] = 1;
  for (int i = side.begin[shape]; i < side.begin[shape + 1]; ++i) {
    Ball ball = side.balls_L[static_cast<size_t>(i)];
    for (const Sweep& sweep : side.sweeps) ball = carry(sweep, ball);
    side.carried[static_cast<size_t>(i)] = ball;
  }
}

bool apart(const Ball& x, const Ball& y, double target) {
  return (x.center - y.center).norm() - x.radius - y.radius >= target;
}

// True when every pair of the two links' carried balls is at least `target` apart over the box
// (shape pairs whose coarse balls are apart need no fine ball).
bool proves(PairProblem& p, const std::vector<double>& lo, const std::vector<double>& hi, double target) {
  start_side(*p.robot, p.a, lo.data(), hi.data());
  start_side(*p.robot, p.b, lo.data() + p.num_a(), hi.data() + p.num_a());
  for (size_t sa = 0; sa < p.a.coarse.size(); ++sa) {
    for (size_t sb = 0; sb < p.b.coarse.size(); ++sb) {
      if (apart(p.a.coarse[sa], p.b.coarse[sb], target)) continue;
      carry_fine(p.a, sa);
      carry_fine(p.b, sb);
      for (int i = p.a.begin[sa]; i < p.a.begin[sa + 1]; ++i) {
        for (int k = p.b.begin[sb]; k < p.b.begin[sb + 1]; ++k) {
          if (!apart(p.a.carried[static_cast<size_t>(i)], p.b.carried[static_cast<size_t>(k)], target)) return false;
        }
      }
    }
  }
  return true;
}

std::vector<int> ancestors(const RobotModel& robot, int link) {
  std::vector<int> out{link};
  while (robot.links()[static_cast<size_t>(out.back())].parent_joint >= 0) {
    const Joint& joint = robot.joints()[static_cast<size_t>(robot.links()[static_cast<size_t>(out.back())].parent_joint)];
    out.push_back(joint.parent_link);
  }
  return out;
}

// Joints from `link` up to (not past) `ancestor`, child first.
std::vector<int> chain(const RobotModel& robot, int link, int ancestor) {
  std::vector<int> out;
  for (int l = link; l != ancestor;) {
    const int j = robot.links()[static_cast<size_t>(l)].parent_joint;
    out.push_back(j);
    l = robot.joints()[static_cast<size_t>(j)].parent_link;
  }
  return out;
}

// Deterministic uniform draws in [0, 1).
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double unit_draw(std::uint64_t& state) {
  return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
}

void validate(const SelfPairReachSettings& s) {
  require(std::isfinite(s.cutoff) && s.cutoff >= 0.0,
          "self pair reach: cutoff must be finite and >= 0, got " + std::to_string(s.cutoff));
  require(s.max_boxes_per_pair > 0,
          "self pair reach: max_boxes_per_pair must be > 0, got " + std::to_string(s.max_boxes_per_pair));
  require(s.num_samples >= 0, "self pair reach: num_samples must be >= 0, got " + std::to_string(s.num_samples));
  require(s.max_subdivided_joints >= 0,
          "self pair reach: max_subdivided_joints must be >= 0, got " + std::to_string(s.max_subdivided_joints));
}

bool prove_far(const RobotModel& robot, int link_a, int link_b, const SelfPairReachSettings& settings) {
  const std::vector<Link>& links = robot.links();
  require(link_a >= 0 && link_b >= 0 && link_a < static_cast<int>(links.size()) &&
              link_b < static_cast<int>(links.size()) && link_a != link_b,
          "self pair reach: link indices " + std::to_string(link_a) + ", " + std::to_string(link_b) +
              " must be distinct links of '" + robot.name() + "'");
  PairProblem p;
  p.robot = &robot;
  for (const auto& [side, link] : {std::pair<Side*, int>{&p.a, link_a}, std::pair<Side*, int>{&p.b, link_b}}) {
    side->begin.push_back(0);
    for (const CollisionShape& shape : links[static_cast<size_t>(link)].collision_shapes) {
      side->coarse_L.push_back(add_shape_balls(shape, side->balls_L));
      side->begin.push_back(static_cast<int>(side->balls_L.size()));
    }
  }
  if (p.a.balls_L.empty() || p.b.balls_L.empty()) return true;  // no geometry: never in contact

  const std::vector<int> up_a = ancestors(robot, link_a);
  const std::vector<int> up_b = ancestors(robot, link_b);
  int common = -1;
  for (const int l : up_b) {
    if (std::find(up_a.begin(), up_a.end(), l) != up_a.end()) {
      common = l;
      break;
    }
  }
  p.a.joints = chain(robot, link_a, common);
  p.b.joints = chain(robot, link_b, common);
  const int dims = p.dims();
  std::vector<double> lo(static_cast<size_t>(dims)), hi(static_cast<size_t>(dims));
  for (int d = 0; d < dims; ++d) {
    const int j = d < p.num_a() ? p.a.joints[static_cast<size_t>(d)] : p.b.joints[static_cast<size_t>(d - p.num_a())];
    const Joint& joint = robot.joints()[static_cast<size_t>(j)];
    lo[static_cast<size_t>(d)] = joint.is_actuated_coordinate() ? joint.lower : 0.0;
    hi[static_cast<size_t>(d)] = joint.is_actuated_coordinate() ? joint.upper : 0.0;
  }
  const double target = settings.cutoff + kProofMargin;

  // Lever arm of each coordinate: how far its side's geometry, carried over the full ranges of
  // the joints below it, reaches from the joint (prismatic: 1, the width is a length already).
  p.lever.assign(static_cast<size_t>(dims), 1.0);
  for (Side* side : {&p.a, &p.b}) {
    const int offset = side == &p.a ? 0 : p.num_a();
    std::vector<Ball> balls = side->balls_L;
    for (size_t j = 0; j < side->joints.size(); ++j) {
      const Joint& joint = robot.joints()[static_cast<size_t>(side->joints[j])];
      const size_t d = static_cast<size_t>(offset) + j;
      if (joint.is_rotational()) {
        double reach = 0.0;
        for (const Ball& ball : balls) {
          const Eigen::Vector3d perp = ball.center - joint.axis * joint.axis.dot(ball.center);
          reach = std::max(reach, perp.norm() + ball.radius);
        }
        p.lever[d] = reach;
      }
      const Sweep sweep = make_sweep(joint, lo[d], hi[d]);
      for (Ball& ball : balls) ball = carry(sweep, ball);
    }
  }

  // Quick rejection at sampled configurations (zero-width boxes): the bound there is the
  // smallest any subdivision could reach.
  std::vector<double> point(static_cast<size_t>(dims));
  std::uint64_t state = 0x5EEDULL;
  for (int s = 0; s <= settings.num_samples; ++s) {
    for (int d = 0; d < dims; ++d) {
      const size_t u = static_cast<size_t>(d);
      const double t = s == 0 ? 0.5 : unit_draw(state);
      point[u] = lo[u] + t * (hi[u] - lo[u]);
    }
    if (!proves(p, point, point, target)) return false;
  }

  if (dims > settings.max_subdivided_joints) return proves(p, lo, hi, target);

  // Depth-first branch and bound.
  std::vector<std::vector<double>> stack_lo{lo}, stack_hi{hi};
  int examined = 0;
  while (!stack_lo.empty()) {
    std::vector<double> box_lo = std::move(stack_lo.back());
    std::vector<double> box_hi = std::move(stack_hi.back());
    stack_lo.pop_back();
    stack_hi.pop_back();
    if (++examined > settings.max_boxes_per_pair) return false;
    if (proves(p, box_lo, box_hi, target)) continue;
    int split = -1;
    double widest = 0.0;
    for (int d = 0; d < dims; ++d) {
      const size_t u = static_cast<size_t>(d);
      const double width = (box_hi[u] - box_lo[u]) * p.lever[u];
      if (width > widest) {
        widest = width;
        split = d;
      }
    }
    if (split < 0) return false;  // a point that is not proven
    const size_t u = static_cast<size_t>(split);
    const double middle = 0.5 * (box_lo[u] + box_hi[u]);
    std::vector<double> upper_lo = box_lo;  // [middle, hi] across the split coordinate
    upper_lo[u] = middle;
    std::vector<double> lower_hi = box_hi;  // [lo, middle]
    lower_hi[u] = middle;
    stack_lo.push_back(std::move(upper_lo));
    stack_hi.push_back(std::move(box_hi));
    stack_lo.push_back(std::move(box_lo));
    stack_hi.push_back(std::move(lower_hi));
  }
  return true;
}

}  // namespace

bool link_pair_never_within(const RobotModel& robot, int link_a, int link_b,
                            const SelfPairReachSettings& settings) {
  validate(settings);
  return prove_far(robot, link_a, link_b, settings);
}

std::vector<bool> self_pairs_never_within(const RobotModel& robot, const SelfPairReachSettings& settings) {
  validate(settings);
  std::vector<bool> out;
  out.reserve(robot.collision_pairs().size());
  for (const auto& [a, b] : robot.collision_pairs()) out.push_back(prove_far(robot, a, b, settings));
  return out;
}

}  // namespace frogger
