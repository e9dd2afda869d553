#pragma once
/// \file grasp_quality.hpp
/// Grasp quality from contacts (the paper's "force-closure", VII): each contact a point on the
/// object with the surface normal into it and a Coulomb friction coefficient; its friction cone
/// linearised into `cone_edges` unit forces; each force with the torque it makes about the
/// object's centre, divided by `torque_scale` (the object's radius, so that forces and torques
/// weigh alike). The Ferrari–Canny epsilon is the radius of the largest ball about the origin
/// inside the convex hull of those wrenches (qhull, in six dimensions): the smallest wrench the
/// grasp cannot resist, per unit of summed contact force. The grasp is force-closure when
/// epsilon > 0: the contacts can then resist any wrench on the object.
///
/// When the wrenches span fewer than six dimensions (two point contacts on a sphere: nothing
/// resists a twist about the line through them) the hull has no interior, epsilon is 0 and the
/// reason says which dimensions are missing.

#include <taskmatrix/collision/qhull.hpp>
#include <taskmatrix/core/geometry.hpp>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace taskmatrix::collision {

/// One contact of a grasp.
struct GraspContact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< where it touches the object (world)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< the surface normal, pointing into the object
  double friction = 0.5;                              ///< Coulomb coefficient (rubber on plastic: about 0.5)
};

/// The quality of a grasp.
struct GraspQuality {
  bool force_closure = false;  ///< the contacts can resist any wrench on the object
  double epsilon = 0;          ///< Ferrari–Canny: the largest wrench ball inside the hull (0: none)
  int rank = 0;                ///< the dimensions the contact wrenches span (6 for force closure)
  int contacts = 0;            ///< contacts counted
  std::string reason;          ///< why it is not force-closure; empty when it is
};

/// The Ferrari–Canny quality of `contacts` on an object centred at `centre` (see the file
/// comment). `torque_scale` (m, > 0) is usually the object's largest radius.
inline GraspQuality grasp_quality(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre,
                                  double torque_scale, int cone_edges = 8) {
  GraspQuality out;
  out.contacts = static_cast<int>(contacts.size());
  if (contacts.empty()) {
    out.reason = "no contacts";
    return out;
  }
  if (!(torque_scale > 0) || cone_edges < 3) {
    out.reason = "the torque scale must be positive and the friction cone needs 3 edges or more";
    return out;
  }
  // The wrenches' Gram matrix (6 x 6, fixed size) gives their rank: its eigenvalues are the
  // squared singular values of the wrench matrix. Fixed-size Eigen types only: libompl
  // instantiates the dynamic-size SVD too, and the dynamic linker would hand it ours.
  std::vector<double> coordinates;
  coordinates.reserve(contacts.size() * static_cast<std::size_t>(cone_edges) * 6);
  Eigen::Matrix<double, 6, 6> gram = Eigen::Matrix<double, 6, 6>::Zero();
  for (const auto& contact : contacts) {
    const Eigen::Vector3d n = contact.normal.normalized();
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (int k = 0; k < cone_edges; ++k) {
      const double angle = 2 * M_PI * k / cone_edges;
      const Eigen::Vector3d force = (n + contact.friction * (std::cos(angle) * t1 + std::sin(angle) * t2)).normalized();
      Eigen::Matrix<double, 6, 1> wrench;
      wrench << force, (contact.point - centre).cross(force) / torque_scale;
      gram += wrench * wrench.transpose();
      coordinates.insert(coordinates.end(), wrench.data(), wrench.data() + 6);
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(gram, Eigen::EigenvaluesOnly);
  const Eigen::Matrix<double, 6, 1> singular = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const double floor = 1e-6 * std::max(1.0, singular.maxCoeff());  // eigenvalue noise is ~1e-16 of the largest
  out.rank = static_cast<int>((singular.array() > floor).count());
  if (out.rank < 6) {
    out.reason = "the contact wrenches span " + std::to_string(out.rank) +
                 " of 6 dimensions: some wrench on the object is resisted by no contact (two contacts "
                 "cannot resist a twist about the line through them; add contacts or contact area)";
    return out;
  }
  const detail::QhullRun hull(6, coordinates, "qhull Qt");
  if (!hull.ok()) {
    out.reason = "qhull could not build the wrench hull (" + hull.first_error_line() + ")";
    return out;
  }
  // Each facet is the hyperplane normal . x + offset = 0, normal outwards: the origin is inside
  // when every offset is negative, at distance -offset from each.
  double nearest = std::numeric_limits<double>::infinity();
  hull.for_each_facet([&](const facetT& facet) { nearest = std::min(nearest, -facet.offset); });
  if (!(nearest > 1e-12)) {
    out.reason =
        "the origin is outside the hull of the contact wrenches: some wrench on the object pulls it out of "
        "the grasp (epsilon 0); more friction, or contacts on the far side";
    return out;
  }
  out.epsilon = nearest;
  out.force_closure = true;
  return out;
}

/// The signed distance from the world point `p` to the surface of primitive `shape` at `pose`
/// (negative inside), with the nearest surface point and the outward normal there. NaN for a mesh.
inline double surface_distance(const Shape& shape, const Eigen::Isometry3d& pose, const Eigen::Vector3d& p,
                               Eigen::Vector3d& nearest, Eigen::Vector3d& outward) {
  const Eigen::Vector3d local = pose.inverse() * p;
  Eigen::Vector3d on = local, normal = Eigen::Vector3d::UnitZ();
  double distance = std::numeric_limits<double>::quiet_NaN();
  // A box of half extents `half` in `dims` coordinates (3: a box; 2: a cylinder's (radius, z)).
  auto boxed = [](const double* x, const double* half, int dims, double* at, double* n) {
    bool inside = true;
    for (int i = 0; i < dims; ++i) inside = inside && std::abs(x[i]) <= half[i];
    for (int i = 0; i < dims; ++i) n[i] = 0;
    if (inside) {
      int face = 0;
      for (int i = 1; i < dims; ++i)
        if (half[i] - std::abs(x[i]) < half[face] - std::abs(x[face])) face = i;
      for (int i = 0; i < dims; ++i) at[i] = x[i];
      at[face] = x[face] >= 0 ? half[face] : -half[face];
      n[face] = x[face] >= 0 ? 1 : -1;
      return -(half[face] - std::abs(x[face]));
    }
    double squared = 0;
    for (int i = 0; i < dims; ++i) {
      at[i] = std::clamp(x[i], -half[i], half[i]);
      squared += (x[i] - at[i]) * (x[i] - at[i]);
    }
    const double d = std::sqrt(squared);
    for (int i = 0; i < dims; ++i) n[i] = (x[i] - at[i]) / d;
    return d;
  };
  switch (shape.kind) {
    case Shape::Kind::sphere: {
      const double r = local.norm();
      normal = r > 0 ? Eigen::Vector3d(local / r) : Eigen::Vector3d::UnitZ();
      on = normal * shape.radius;
      distance = r - shape.radius;
      break;
    }
    case Shape::Kind::box: {
      const Eigen::Vector3d half = shape.size / 2;
      distance = boxed(local.data(), half.data(), 3, on.data(), normal.data());
      break;
    }
    case Shape::Kind::cylinder: {
      const double radial = std::hypot(local.x(), local.y());
      const Eigen::Vector2d away =
          radial > 0 ? Eigen::Vector2d(local.x() / radial, local.y() / radial) : Eigen::Vector2d::UnitX();
      const double x[2] = {radial, local.z()}, half[2] = {shape.radius, shape.length / 2};
      double at[2], n[2];
      distance = boxed(x, half, 2, at, n);
      on << away * at[0], at[1];
      normal << away * n[0], n[1];
      break;
    }
    case Shape::Kind::mesh:
      return distance;
  }
  nearest = pose * on;
  outward = pose.linear() * normal;
  return distance;
}

/// The contacts between a piece of a hand (a box of half extents `half` at `piece_pose`) and the
/// primitive `object` at `object_pose`: on each face of the piece, the points of a 3 x 3 grid and
/// the point nearest the object's centre that are within `reach` of the object's surface, each as
/// a contact on the object with its inward normal and `friction`. A flat pad on a flat side gives
/// a patch of contacts, on a cylinder's side a line of them, on a sphere one.
inline std::vector<GraspContact> touching(const Eigen::Vector3d& half, const Eigen::Isometry3d& piece_pose,
                                          const Shape& object, const Eigen::Isometry3d& object_pose, double reach,
                                          double friction) {
  std::vector<GraspContact> out;
  const Eigen::Vector3d centre = piece_pose.inverse() * object_pose.translation();
  auto consider = [&](const Eigen::Vector3d& local) {
    Eigen::Vector3d nearest, outward;
    const double d = surface_distance(object, object_pose, piece_pose * local, nearest, outward);
    if (!(std::abs(d) <= reach)) return;
    const bool seen = std::any_of(out.begin(), out.end(), [&](const GraspContact& c) {
      return (c.point - nearest).norm() < 1e-6;  // a corner or edge shared by two faces
    });
    if (!seen) out.push_back({nearest, -outward, friction});
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side : {-1, 1}) {
      Eigen::Vector3d local;
      local(axis) = side * half(axis);
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b) {
          local(u) = a * half(u);
          local(v) = b * half(v);
          consider(local);
        }
      local(u) = std::clamp(centre(u), -half(u), half(u));
      local(v) = std::clamp(centre(v), -half(v), half(v));
      consider(local);
    }
  }
  return out;
}

/// A length that makes torques about the centre of `object` weigh like forces: the radius of the
/// sphere around it.
inline double torque_scale_of(const Shape& object) {
  switch (object.kind) {
    case Shape::Kind::sphere:
      return object.radius;
    case Shape::Kind::cylinder:
      return std::hypot(object.radius, object.length / 2);
    case Shape::Kind::box:
      return object.size.norm() / 2;
    case Shape::Kind::mesh:
      break;
  }
  return 1;
}

}  // namespace taskmatrix::collision
