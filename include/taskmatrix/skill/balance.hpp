#pragma once
/// \file balance.hpp
/// Static balance, where the paper stopped ("induced inertial effects", VII): the robot's centre
/// of mass (from the link masses of its description, the same numbers its Simbody model is built
/// from; tests/simbody/balance_test.cpp checks the two agree) projected on the floor must lie
/// inside the support polygon of the feet in contact, by a margin. The feet are the tip links of
/// the robot's leg chains (`rightleg`, `leftleg`) unless named. The first foot is taken to stand
/// flat on the floor: the floor is its sole's plane, gravity along its -z, so that the answer is
/// the same on a model whose pelvis is fixed in space (the kinematic simulator) as on the floor.
/// The corners of the feet's collision boxes within `contact_height` of the lowest one, in that
/// frame, are in contact; the polygon is their convex hull. `balance_condition` makes it a condition, usable as a precondition and as an incondition
/// (evaluated in the tick: allocation-free after its first evaluation on each thread).
///
/// It is static balance: velocities and accelerations are not in it (no zero-moment point), and
/// a foot whose collision geometry is a mesh counts by its link origin only.

#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace taskmatrix {

/// What counts as balanced.
struct BalanceOptions {
  double margin = 0.01;           ///< m the centre of mass must stay inside the polygon's edges
  double contact_height = 0.01;   ///< m above the lowest foot point that still counts as touching
  std::vector<std::string> feet;  ///< the foot links; empty: the tip links of `rightleg` and `leftleg`
};

/// The centre of mass of the robot whose link poses `data` holds (after forward_kinematics).
template <class R>
Eigen::Vector3d centre_of_mass(const RobotModel<R>& model, const KinematicsData<R>& data) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  const auto& links = model.description.links;
  for (std::size_t l = 0; l < links.size(); ++l) {
    const double m = links[l].inertial.mass;
    if (m <= 0) continue;
    sum += m * (data.link_pose[l].template cast<double>() * links[l].inertial.com);
    mass += m;
  }
  return mass > 0 ? Eigen::Vector3d(sum / mass) : sum;
}

namespace detail {

/// The convex hull of `points` (the first `n`), counter-clockwise, into `hull`; returns its size.
/// Andrew's monotone chain; sorts `points` in place; no allocation.
template <std::size_t N>
int convex_hull_2d(std::array<Eigen::Vector2d, N>& points, int n, std::array<Eigen::Vector2d, 2 * N>& hull) {
  std::sort(points.begin(), points.begin() + n, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  return n > 1 ? k - 1 : n;
}

/// Signed distance from `p` to the counter-clockwise polygon `hull` (its first `n` corners):
/// positive inside. A polygon of fewer than three corners has no inside.
template <std::size_t M>
double inside_distance(const std::array<Eigen::Vector2d, M>& hull, int n, const Eigen::Vector2d& p) {
  if (n < 3) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) nearest = std::min(nearest, (hull[i] - p).norm());
    return -nearest;
  }
  double inside = std::numeric_limits<double>::infinity();
  bool out = false;
  double outside = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % n], edge = b - a;
    const double length = edge.norm();
    if (length <= 0) continue;
    const double side = (edge.x() * (p - a).y() - edge.y() * (p - a).x()) / length;  // > 0: left, inside
    inside = std::min(inside, side);
    if (side < 0) out = true;
    const double t = std::clamp((p - a).dot(edge) / (length * length), 0.0, 1.0);
    outside = std::min(outside, (a + t * edge - p).norm());
  }
  return out ? -outside : inside;
}

template <class R>
struct BalanceCondition final : ConditionBase<R> {
  BalanceCondition(std::string n, const RobotModel<R>& model, BalanceOptions o)
      : ConditionBase<R>(std::move(n)), options(std::move(o)) {
    if (options.feet.empty())
      for (const char* leg : {"rightleg", "leftleg"})
        if (const auto chain = model.chains.find(leg); chain && !model.chains[*chain].tip_link.empty())
          options.feet.push_back(model.chains[*chain].tip_link);
    for (const auto& name : options.feet) {
      const auto link = model.description.find_link(name);
      if (!link) throw ModelError("balance condition '" + this->name + "': the robot has no foot link '" + name + "'");
      feet.push_back(*link);
    }
    if (feet.empty())
      throw ModelError(
          "balance condition '" + this->name + "': robot '" + model.name +
          "' has no feet (no rightleg or leftleg chain with a tip link): name them in BalanceOptions::feet");
  }

  bool evaluate(const ConditionContext<R>& context, std::string* why) const override {
    const RobotModel<R>& model = context.model;
    thread_local std::unique_ptr<KinematicsData<R>> data;  // made once per thread (and robot)
    thread_local const RobotModel<R>* made_for = nullptr;
    if (!data || made_for != &model) {
      data = std::make_unique<KinematicsData<R>>(model);
      made_for = &model;
    }
    forward_kinematics(model, *data, context.robot.position, context.robot.base);
    // The floor is the sole of the first foot, flat on it: everything in that foot's frame, so
    // that a bow on a fixed-base model (the pelvis still, the legs swinging forward) leans the
    // body over the feet as it does on the floor.
    const Eigen::Isometry3d floor =
        data->link_pose[static_cast<std::size_t>(feet.front())].template cast<double>().inverse();
    const Eigen::Vector3d com = floor * centre_of_mass(model, *data);
    std::array<Eigen::Vector3d, max_points> corners;
    int n = 0;
    for (int foot : feet) {
      const Eigen::Isometry3d pose = floor * data->link_pose[static_cast<std::size_t>(foot)].template cast<double>();
      bool any = false;
      for (const auto& geometry : model.description.links[static_cast<std::size_t>(foot)].collision) {
        if (geometry.shape.kind == Shape::Kind::mesh) continue;
        const Eigen::Vector3d half =
            geometry.shape.kind == Shape::Kind::box ? Eigen::Vector3d(geometry.shape.size / 2)
            : geometry.shape.kind == Shape::Kind::sphere
                ? Eigen::Vector3d::Constant(geometry.shape.radius)
                : Eigen::Vector3d(geometry.shape.radius, geometry.shape.radius, geometry.shape.length / 2);
        for (int c = 0; c < 8 && n < max_points; ++c) {
          const Eigen::Vector3d local((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                      (c & 4 ? 1 : -1) * half.z());
          corners[static_cast<std::size_t>(n++)] = pose * (geometry.origin * local);
          any = true;
        }
      }
      if (!any && n < max_points) corners[static_cast<std::size_t>(n++)] = pose.translation();
    }
    double lowest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) lowest = std::min(lowest, corners[static_cast<std::size_t>(i)].z());
    std::array<Eigen::Vector2d, max_points> touching;
    int m = 0;
    for (int i = 0; i < n; ++i)
      if (corners[static_cast<std::size_t>(i)].z() <= lowest + options.contact_height)
        touching[static_cast<std::size_t>(m++)] = corners[static_cast<std::size_t>(i)].template head<2>();
    std::array<Eigen::Vector2d, 2 * max_points> hull;
    const int corners_of_hull = convex_hull_2d(touching, m, hull);
    const double inside = inside_distance(hull, corners_of_hull, com.template head<2>());
    if (inside >= options.margin) return true;
    if (why) {
      char buffer[256];
      if (inside >= 0)
        std::snprintf(buffer, sizeof buffer,
                      "the centre of mass is %.1f cm inside the support polygon of the feet, less than the margin "
                      "of %.1f cm",
                      100 * inside, 100 * options.margin);
      else
        std::snprintf(buffer, sizeof buffer,
                      "the centre of mass is %.1f cm outside the support polygon of the feet (margin %.1f cm): "
                      "the robot would tip over",
                      -100 * inside, 100 * options.margin);
      *why = "'" + this->name + "': " + buffer;
    }
    return false;
  }

  static constexpr int max_points = 64;
  BalanceOptions options;
  std::vector<int> feet;
};

}  // namespace detail

/// True when the robot's centre of mass is over its feet, `options.margin` inside the support
/// polygon; explains how far off it is. Throws ModelError for a robot without feet.
template <class R>
Condition<R> balance_condition(std::string name, const RobotModel<R>& model, BalanceOptions options = {}) {
  return Condition<R>(std::make_shared<const detail::BalanceCondition<R>>(std::move(name), model, std::move(options)));
}

}  // namespace taskmatrix
