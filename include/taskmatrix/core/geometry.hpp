#pragma once
/// \file geometry.hpp
/// Shapes shared by link collision geometry and world objects.

#include <Eigen/Geometry>

#include <string>

namespace taskmatrix {

/// How a robot's collision meshes become collision geometry (the chain map's
/// `<collision meshes="convex|triangles"/>`).
enum class MeshCollision {
  convex,    ///< each mesh's convex hull (qhull): fast, conservative; the default
  triangles  ///< the triangles themselves in a bounding-volume tree: exact, slower
};

/// "convex" or "triangles".
inline const char* mesh_collision_name(MeshCollision kind) noexcept {
  return kind == MeshCollision::convex ? "convex" : "triangles";
}

/// A collision or object shape, in its own frame (box and cylinder centred, cylinder along z,
/// as in URDF).
struct Shape {
  /// The primitive kinds FCL and Simbody both understand, plus triangle meshes.
  enum class Kind { box, sphere, cylinder, mesh };
  Kind kind = Kind::box;                           ///< which primitive
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full extents along x, y, z
  double radius = 0;                               ///< sphere and cylinder
  double length = 0;                               ///< cylinder, along z
  std::string mesh_file;                           ///< mesh: the file it comes from, as the URDF names it
  std::string mesh_path;  ///< mesh: the absolute path `mesh_file` resolved to when loaded (io/urdf.hpp)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< mesh: scale per axis

  /// A box of full extents `x`, `y`, `z`.
  static Shape box(double x, double y, double z) {
    Shape s;
    s.kind = Kind::box;
    s.size = {x, y, z};
    return s;
  }
  /// A sphere of radius `r`.
  static Shape sphere(double r) {
    Shape s;
    s.kind = Kind::sphere;
    s.radius = r;
    return s;
  }
  /// A cylinder of radius `r` and length `l` along z.
  static Shape cylinder(double r, double l) {
    Shape s;
    s.kind = Kind::cylinder;
    s.radius = r;
    s.length = l;
    return s;
  }
};

/// One piece of a link's collision geometry: a shape placed in the link frame.
struct CollisionGeometry {
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame
  Shape shape;                                               ///< the shape
};

}  // namespace taskmatrix
