#pragma once
/// \file locomotion.hpp
/// The locomotion skill: moves the planar base to a goal pose, or to within reach of a point, at
/// bounded speed, around the obstacles standing on the floor. The base is treated as a disc that
/// holds the whole robot in its current posture (it turns in place, so a disc is the honest shape);
/// obstacles are the floor footprints of world objects, inflated by that disc. Paths come from A*
/// on a grid, shortened by line of sight; a pure-pursuit controller turns them into base velocity
/// commands that the kinematic simulator (or a real walking controller) follows.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <vector>

namespace taskmatrix {

/// An obstacle's footprint on the floor: an oriented rectangle.
struct FloorObstacle {
  std::string name;                                        ///< the world object it comes from
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();        ///< m
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();  ///< m, along its own axes
  double yaw = 0;                                          ///< rad

  /// Distance from `p` to the rectangle (0 inside).
  double distance(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = Eigen::Rotation2Dd(-yaw) * (p - centre);
    const Eigen::Vector2d outside = (d.cwiseAbs() - half_extents).cwiseMax(0.0);
    return outside.norm();
  }
};

/// Radius of the disc around the base axis that holds every collision primitive of the robot at
/// joint positions `q` (a bounding-sphere bound per primitive).
template <class R>
double footprint_radius(const RobotModel<R>& model, const JointVector<R>& q) {
  using Kinematics = robot_kinematics<R>;
  robot_kinematics_data<R> data(model);
  Kinematics::forward(model, data, q, BasePose{});
  double radius = 0;
  for (std::size_t l = 0; l < model.description.links.size(); ++l) {
    for (const auto& geometry : model.description.links[l].collision) {
      const Eigen::Vector3d centre =
          Kinematics::frame(data, static_cast<int>(l)).template cast<double>() * geometry.origin.translation();
      double bound = 0;
      switch (geometry.shape.kind) {
        case Shape::Kind::box:
          bound = 0.5 * geometry.shape.size.norm();
          break;
        case Shape::Kind::sphere:
          bound = geometry.shape.radius;
          break;
        case Shape::Kind::cylinder:
          bound = std::hypot(geometry.shape.radius, 0.5 * geometry.shape.length);
          break;
        case Shape::Kind::mesh:
          bound = 0;
          break;
      }
      radius = std::max(radius, centre.head<2>().norm() + bound);
    }
  }
  return radius;
}

/// The floor footprints of the world's objects that stand lower than `height` (objects held by a
/// hand move with the robot and are skipped). Vertical boxes and cylinders get their exact
/// outline (a cylinder its bounding square); anything tilted its axis-aligned bound.
inline std::vector<FloorObstacle> floor_obstacles(const WorldState& world, double height) {
  std::vector<FloorObstacle> out;
  for (const auto& object : world.objects) {
    if (object.held_by) continue;
    const Eigen::Matrix3d& r = object.pose.linear();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    switch (object.shape.kind) {
      case Shape::Kind::box:
        half = 0.5 * object.shape.size;
        break;
      case Shape::Kind::sphere:
        half.setConstant(object.shape.radius);
        break;
      case Shape::Kind::cylinder:
        half = Eigen::Vector3d(object.shape.radius, object.shape.radius, 0.5 * object.shape.length);
        break;
      case Shape::Kind::mesh:
        continue;
    }
    // World-frame half extents of the bounding box, and its bottom.
    const Eigen::Vector3d world_half = r.cwiseAbs() * half;
    if (object.pose.translation().z() - world_half.z() > height) continue;  // overhead: the robot passes under
    FloorObstacle obstacle;
    obstacle.name = object.name;
    obstacle.centre = object.pose.translation().head<2>();
    if (std::abs(r(2, 2)) > 1 - 1e-9) {  // upright: keep its orientation
      obstacle.yaw = std::atan2(r(1, 0), r(0, 0));
      obstacle.half_extents = half.head<2>();
    } else {
      obstacle.half_extents = world_half.head<2>();
    }
    out.push_back(obstacle);
  }
  return out;
}

/// A base path: the positions to pass through and the heading to end with.
struct BasePath {
  bool success = false;                    ///< a path was found
  std::string reason;                      ///< why not, when it was not
  std::vector<Eigen::Vector2d> waypoints;  ///< from the start position to the goal position
  double goal_yaw = 0;                     ///< heading at the end
  /// Length of the path, m.
  double length() const {
    double total = 0;
    for (std::size_t i = 1; i < waypoints.size(); ++i) total += (waypoints[i] - waypoints[i - 1]).norm();
    return total;
  }
};

/// Settings of the base path planner.
struct BasePathOptions {
  double resolution = 0.05;  ///< grid cell, m
  double clearance = 0.05;   ///< kept between the footprint disc and any obstacle, m
  double border = 2.0;       ///< how far around start, goal and obstacles the grid reaches, m
};

/// Plans a path for a disc of `radius` from `start` to `goal` around `obstacles`.
inline BasePath plan_base_path(const BasePose& start, const BasePose& goal, const std::vector<FloorObstacle>& obstacles,
                               double radius, const BasePathOptions& options = {}) {
  BasePath path;
  path.goal_yaw = goal.yaw;
  const double keep = radius + options.clearance;
  auto free = [&](const Eigen::Vector2d& p, std::string* blocker = nullptr) {
    for (const auto& obstacle : obstacles)
      if (obstacle.distance(p) < keep) {
        if (blocker) *blocker = obstacle.name;
        return false;
      }
    return true;
  };
  auto line_free = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * options.resolution))));
    for (int k = 0; k <= steps; ++k)
      if (!free(a + (b - a) * (static_cast<double>(k) / steps))) return false;
    return true;
  };
  const Eigen::Vector2d from(start.x, start.y), to(goal.x, goal.y);
  std::string blocker;
  if (!free(from, &blocker)) {
    path.reason = "the base starts too close to '" + blocker + "'";
    return path;
  }
  if (!free(to, &blocker)) {
    path.reason = "the goal is too close to '" + blocker + "' for a robot of radius " + std::to_string(radius) + " m";
    return path;
  }
  if (line_free(from, to)) {
    path.success = true;
    path.waypoints = {from, to};
    return path;
  }
  // A* over a grid spanning start, goal and the obstacles.
  Eigen::Vector2d low = from.cwiseMin(to), high = from.cwiseMax(to);
  for (const auto& obstacle : obstacles) {
    const double reach = obstacle.half_extents.norm();
    low = low.cwiseMin(obstacle.centre - Eigen::Vector2d::Constant(reach));
    high = high.cwiseMax(obstacle.centre + Eigen::Vector2d::Constant(reach));
  }
  low -= Eigen::Vector2d::Constant(options.border + keep);
  high += Eigen::Vector2d::Constant(options.border + keep);
  const int nx = static_cast<int>(std::ceil((high.x() - low.x()) / options.resolution)) + 1;
  const int ny = static_cast<int>(std::ceil((high.y() - low.y()) / options.resolution)) + 1;
  auto cell_of = [&](const Eigen::Vector2d& p) {
    const int i = std::clamp(static_cast<int>(std::lround((p.x() - low.x()) / options.resolution)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::lround((p.y() - low.y()) / options.resolution)), 0, ny - 1);
    return j * nx + i;
  };
  auto centre_of = [&](int c) {
    return Eigen::Vector2d(low.x() + (c % nx) * options.resolution, low.y() + (c / nx) * options.resolution);
  };
  const int source = cell_of(from), target = cell_of(to);
  std::vector<double> cost(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny),
                           std::numeric_limits<double>::infinity());
  std::vector<int> parent(cost.size(), -1);
  std::vector<signed char> blocked(cost.size(), -1);  // -1 unknown, 0 free, 1 blocked
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[static_cast<std::size_t>(source)] = 0;
  open.push({(to - centre_of(source)).norm(), source});
  bool found = false;
  while (!open.empty()) {
    const auto [estimate, c] = open.top();
    open.pop();
    if (c == target) {
      found = true;
      break;
    }
    if (estimate - (to - centre_of(c)).norm() > cost[static_cast<std::size_t>(c)] + 1e-12) continue;  // stale
    const int ci = c % nx, cj = c / nx;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        if (!di && !dj) continue;
        const int i = ci + di, j = cj + dj;
        if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
        const int n = j * nx + i;
        auto& state = blocked[static_cast<std::size_t>(n)];
        if (state < 0) state = free(centre_of(n)) ? 0 : 1;
        if (state == 1 && n != target) continue;
        const double next = cost[static_cast<std::size_t>(c)] + options.resolution * std::hypot(di, dj);
        if (next < cost[static_cast<std::size_t>(n)]) {
          cost[static_cast<std::size_t>(n)] = next;
          parent[static_cast<std::size_t>(n)] = c;
          open.push({next + (to - centre_of(n)).norm(), n});
        }
      }
  }
  if (!found) {
    path.reason = "no way around the obstacles for a robot of radius " + std::to_string(radius) + " m";
    return path;
  }
  std::vector<Eigen::Vector2d> cells;
  for (int c = target; c >= 0; c = parent[static_cast<std::size_t>(c)]) cells.push_back(centre_of(c));
  std::reverse(cells.begin(), cells.end());
  cells.front() = from;
  cells.back() = to;
  // Shorten by line of sight: from each kept point, jump to the farthest visible one.
  path.waypoints.push_back(from);
  std::size_t at = 0;
  while (at + 1 < cells.size()) {
    std::size_t next = at + 1;
    for (std::size_t k = cells.size() - 1; k > at + 1; --k)
      if (line_free(cells[at], cells[k])) {
        next = k;
        break;
      }
    path.waypoints.push_back(cells[next]);
    at = next;
  }
  path.success = true;
  return path;
}

/// A pose at `distance` from `point` on the line from `current` towards it, facing it: where to
/// stand to reach or face something.
inline BasePose approach_pose(const BasePose& current, const Eigen::Vector2d& point, double distance) {
  const Eigen::Vector2d here(current.x, current.y);
  Eigen::Vector2d away = here - point;
  if (away.norm() < 1e-9) away = Eigen::Vector2d(-std::cos(current.yaw), -std::sin(current.yaw));
  const Eigen::Vector2d stand = point + away.normalized() * distance;
  return BasePose{stand.x(), stand.y(), std::atan2(point.y() - stand.y(), point.x() - stand.x())};
}

/// Heading error (rad, in [-pi, pi]) from the base to facing `point`.
inline double facing_error(const BasePose& base, const Eigen::Vector2d& point) {
  return std::remainder(std::atan2(point.y() - base.y, point.x() - base.x) - base.yaw, 2 * M_PI);
}

/// Follows a BasePath with base velocity commands: turn towards the next way-point, walk to it,
/// and at the end turn to the goal heading. Speeds are bounded by the model's base limits.
class BaseController {
public:
  /// Settings.
  struct Options {
    double position_tolerance = 0.01;  ///< m
    double yaw_tolerance = 0.01;       ///< rad
    double turn_before_walking = 0.3;  ///< rad of heading error above which it turns in place
    double gain = 2.0;                 ///< 1/s: speed per metre (or rad) of remaining error
  };

  /// A controller for `path`, within `max_linear` m/s and `max_angular` rad/s.
  BaseController(BasePath path, double max_linear, double max_angular, Options options)
      : path_(std::move(path)), max_linear_(max_linear), max_angular_(max_angular), options_(options) {}
  /// A controller with default options.
  BaseController(BasePath path, double max_linear, double max_angular)
      : BaseController(std::move(path), max_linear, max_angular, Options{}) {}

  /// The command for the base at `base`; `done` becomes true at the goal pose.
  BaseVelocity command(const BasePose& base) {
    BaseVelocity out;
    if (done_ || !path_.success) return out;
    const Eigen::Vector2d here(base.x, base.y);
    while (next_ + 1 < path_.waypoints.size() && (path_.waypoints[next_] - here).norm() < options_.position_tolerance)
      ++next_;
    const Eigen::Vector2d target = path_.waypoints[next_];
    const double distance = (target - here).norm();
    const bool last = next_ + 1 == path_.waypoints.size();
    if (last && distance < options_.position_tolerance) {
      const double yaw_error = std::remainder(path_.goal_yaw - base.yaw, 2 * M_PI);
      if (std::abs(yaw_error) < options_.yaw_tolerance) {
        done_ = true;
        return out;
      }
      out.turn = std::clamp(options_.gain * yaw_error, -max_angular_, max_angular_);
      return out;
    }
    const double heading = facing_error(base, target);
    out.turn = std::clamp(options_.gain * heading, -max_angular_, max_angular_);
    if (std::abs(heading) < options_.turn_before_walking)
      out.forward = std::clamp(options_.gain * distance, 0.0, max_linear_) * std::cos(heading);
    return out;
  }

  /// True once the goal pose is reached.
  bool done() const noexcept { return done_; }
  /// The path being followed.
  const BasePath& path() const noexcept { return path_; }

private:
  BasePath path_;
  double max_linear_, max_angular_;
  Options options_;
  std::size_t next_ = 1;
  bool done_ = false;
};

}  // namespace taskmatrix
