#pragma once
/// \file mesh.hpp
/// Mesh collision geometry: STL, Collada (DAE) and Wavefront OBJ files read with assimp, made into
/// FCL geometry either as their convex hull (qhull; fcl::Convex) or as the triangle mesh itself
/// (fcl::BVHModel<OBBRSS>). Each file is read once per scale and kind and shared by every
/// collision model that uses it (mesh_geometry()), while any of them holds it.
///
/// A mesh file is read as any other file the library loads (core/file_access.hpp: a regular file,
/// at most MeshLimits::max_bytes, opened without blocking) and handed to assimp from memory, so
/// assimp opens no file itself (a Collada or OBJ file naming other files gets none of them). Only
/// the three formats above are accepted.
///
/// This folder is the only place that includes FCL, assimp and qhull.

#include <taskmatrix/collision/qhull.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/file_access.hpp>
#include <taskmatrix/core/geometry.hpp>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/math/bv/OBBRSS.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <sys/stat.h>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace taskmatrix::collision {

/// How mesh files are read and simplified.
struct MeshLimits {
  /// A mesh file larger than this is refused before it is read (256 MiB).
  std::size_t max_bytes = std::size_t(256) << 20;
  /// A mesh with more triangles than this is refused after it is read.
  std::size_t max_triangles = 4'000'000;
  /// Convex hulls: faces whose centres lie within this distance (m) of a neighbour's plane are
  /// merged (qhull's `C-n` pre-merging), and the points that then lie on a face are dropped. The
  /// hull's vertices stay points of the mesh, so it lies inside the exact hull by about this much
  /// at most (and still encloses the mesh but for such slivers); over the G1's 49 mesh files it
  /// keeps 3,231 of 53,979 hull vertices (0.5 mm). 0: the exact hull.
  double hull_tolerance = 5e-4;
};

/// A triangle mesh in its own frame, scaled: what read_mesh() gives.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;            ///< vertex positions, m
  std::vector<std::array<int, 3>> triangles;        ///< indices into `vertices`
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();  ///< bounding box of the vertices
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();  ///< bounding box of the vertices
};

/// A convex polytope: what convex_hull() gives, in fcl::Convex's face format (for each face its
/// vertex count, then its vertex indices, counter-clockwise seen from outside).
struct ConvexPolytope {
  std::vector<Eigen::Vector3d> vertices;  ///< the hull's vertices (a subset of the input points)
  std::vector<int> faces;                 ///< fcl::Convex face list
  int face_count = 0;                     ///< number of faces
};

/// FCL geometry made from a mesh, with its local bounding box (its own frame).
struct MeshGeometry {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;  ///< fcl::Convexd or fcl::BVHModel<OBBRSSd>
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   ///< centre of the bounding box
  Eigen::Vector3d half = Eigen::Vector3d::Zero();     ///< half extents of the bounding box
  std::size_t vertices = 0;                           ///< vertices FCL holds
  std::size_t faces = 0;                              ///< faces (hull) or triangles (mesh) FCL holds
  std::size_t source_triangles = 0;                   ///< triangles in the file
};

namespace detail {

// "stl", "dae" or "obj" from the file's extension (lower case); empty for anything else.
inline std::string mesh_format(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == "stl" || extension == "dae" || extension == "obj") return extension;
  return {};
}

// Bakes every node's transform into the vertices it places (Collada files nest their meshes).
inline void collect_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, TriangleMesh& out,
                         const Eigen::Vector3d& scale, const MeshLimits& limits, const std::string& where,
                         int depth = 0) {
  if (depth > 256) throw ModelError(where + ": its nodes nest more than 256 deep; flatten the file's hierarchy");
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    if (node.mMeshes[m] >= scene.mNumMeshes) throw ModelError(where + ": names a mesh the file does not have");
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int first = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      std::array<int, 3> triangle{};
      bool valid = true;
      for (int k = 0; k < 3; ++k) {
        valid = valid && face.mIndices[k] < mesh.mNumVertices;
        triangle[static_cast<std::size_t>(k)] = first + static_cast<int>(face.mIndices[k]);
      }
      if (!valid) throw ModelError(where + ": a face names a vertex the mesh does not have");
      out.triangles.push_back(triangle);
      if (out.triangles.size() > limits.max_triangles)
        throw ModelError(where + ": more than " + std::to_string(limits.max_triangles) +
                         " triangles (MeshLimits::max_triangles); simplify the mesh or raise the limit");
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect_node(scene, *node.mChildren[c], transform, out, scale, limits, where, depth + 1);
}

}  // namespace detail

/// Reads the triangles of mesh file `path` (STL, DAE or OBJ), every vertex multiplied by `scale`
/// per axis. `owner` names who asked (for messages: "robot 'g1', link 'pelvis'"). Throws ModelError
/// naming the owner and the file, saying what is wrong and what to do: an unsupported format, a file
/// that cannot be read or parsed, a mesh without triangles, non-finite vertices, a zero scale.
inline TriangleMesh read_mesh(const std::string& path, const Eigen::Vector3d& scale, const std::string& owner,
                              const MeshLimits& limits = {}) {
  const std::string where = owner + ": collision mesh '" + path + "'";
  const std::string format = detail::mesh_format(path);
  if (format.empty()) throw ModelError(where + ": unsupported mesh format; convert it to STL, DAE (Collada) or OBJ");
  if (!scale.allFinite() || (scale.array() == 0).any())
    throw ModelError(where + ": the scale must be finite and non-zero on every axis");
  std::string bytes;
  try {
    bytes = read_regular_file(path, FileLimits{limits.max_bytes});
  } catch (const LoadError& error) {
    throw ModelError(where + ": " + error.what());
  }
  Assimp::Importer importer;
  // As ROS's geometric_shapes does: a Collada file's up axis is not applied (URDF meshes are in the link frame).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), aiProcess_Triangulate, format.c_str());
  if (!scene || !scene->mRootNode)
    throw ModelError(where + ": not a readable " + format + " file (" + importer.GetErrorString() +
                     "); export it again from the modelling tool");
  TriangleMesh out;
  detail::collect_node(*scene, *scene->mRootNode, aiMatrix4x4(), out, scale, limits, where);
  if (out.triangles.empty())
    throw ModelError(where + ": the file has no triangles; give the link a mesh with a surface, or primitives");
  out.lower = out.upper = out.vertices.front();
  for (const auto& v : out.vertices) {
    if (!v.allFinite()) throw ModelError(where + ": a vertex is not a finite number");
    out.lower = out.lower.cwiseMin(v);
    out.upper = out.upper.cwiseMax(v);
  }
  return out;
}

/// The convex hull of `points` (qhull, triangulated faces), simplified by `tolerance` (m; see
/// MeshLimits::hull_tolerance). `where` names the points for messages. Throws ModelError when
/// they span no volume (fewer than four points off one plane).
inline ConvexPolytope convex_hull(const std::vector<Eigen::Vector3d>& points, const std::string& where,
                                  double tolerance = MeshLimits{}.hull_tolerance) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw ModelError(where + ": the hull tolerance must be a finite distance, 0 or more");
  if (points.size() < 4)
    throw ModelError(where +
                     ": fewer than four points span no convex hull; a flat or degenerate mesh needs "
                     "primitives, or the triangle-mesh collision mode");
  std::vector<double> coordinates;
  coordinates.reserve(points.size() * 3);
  for (const auto& p : points) coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  char options[64];
  if (tolerance > 0)
    std::snprintf(options, sizeof options, "qhull Qt C-%.9g", tolerance);
  else
    std::snprintf(options, sizeof options, "qhull Qt");
  const detail::QhullRun qhull(3, coordinates, options);
  ConvexPolytope out;
  std::vector<int> index(points.size(), -1);  // input point -> hull vertex
  qhull.for_each_facet([&](const facetT& facet) {
    if (!facet.vertices) return;
    std::array<int, 3> corner{};
    int n = 0;
    for (int k = 0; k < facet.vertices->maxsize && facet.vertices->e[k].p && n < 3; ++k) {
      const int id = qh_pointid(qhull.get(), static_cast<vertexT*>(facet.vertices->e[k].p)->point);
      if (id < 0 || id >= static_cast<int>(points.size())) continue;
      if (index[static_cast<std::size_t>(id)] < 0) {
        index[static_cast<std::size_t>(id)] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(points[static_cast<std::size_t>(id)]);
      }
      corner[static_cast<std::size_t>(n++)] = index[static_cast<std::size_t>(id)];
    }
    if (n != 3) return;
    // Counter-clockwise seen from outside: along the facet's outward normal.
    const Eigen::Vector3d a = out.vertices[static_cast<std::size_t>(corner[0])];
    const Eigen::Vector3d normal = (out.vertices[static_cast<std::size_t>(corner[1])] - a)
                                       .cross(out.vertices[static_cast<std::size_t>(corner[2])] - a);
    const Eigen::Vector3d outward(facet.normal[0], facet.normal[1], facet.normal[2]);
    if (normal.dot(outward) < 0) std::swap(corner[1], corner[2]);
    out.faces.insert(out.faces.end(), {3, corner[0], corner[1], corner[2]});
    ++out.face_count;
  });
  if (!qhull.ok() || out.face_count < 4)
    throw ModelError(where + ": its points span no convex hull (qhull: " + qhull.first_error_line() +
                     "); a flat or degenerate mesh needs primitives, or the triangle-mesh collision mode");
  return out;
}

/// FCL geometry for `mesh` as `kind` (its convex hull, simplified by `limits.hull_tolerance`, or
/// the triangles themselves).
inline MeshGeometry make_mesh_geometry(const TriangleMesh& mesh, MeshCollision kind, const std::string& where,
                                       const MeshLimits& limits = {}) {
  MeshGeometry out;
  out.source_triangles = mesh.triangles.size();
  if (kind == MeshCollision::convex) {
    ConvexPolytope hull = convex_hull(mesh.vertices, where, limits.hull_tolerance);
    out.vertices = hull.vertices.size();
    out.faces = static_cast<std::size_t>(hull.face_count);
    Eigen::Vector3d lower = hull.vertices.front(), upper = lower;
    for (const auto& v : hull.vertices) {
      lower = lower.cwiseMin(v);
      upper = upper.cwiseMax(v);
    }
    out.center = (lower + upper) / 2;
    out.half = (upper - lower) / 2;
    auto vertices = std::make_shared<const std::vector<Eigen::Vector3d>>(std::move(hull.vertices));
    auto faces = std::make_shared<const std::vector<int>>(std::move(hull.faces));
    out.geometry = std::make_shared<fcl::Convexd>(vertices, hull.face_count, faces);
  } else {
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Triangle> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles)
      triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                             static_cast<std::size_t>(t[2]));
    if (model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size())) != fcl::BVH_OK ||
        model->addSubModel(mesh.vertices, triangles) != fcl::BVH_OK || model->endModel() != fcl::BVH_OK)
      throw ModelError(where + ": FCL could not build a bounding-volume tree of its triangles");
    out.vertices = mesh.vertices.size();
    out.faces = triangles.size();
    out.center = (mesh.lower + mesh.upper) / 2;
    out.half = (mesh.upper - mesh.lower) / 2;
    out.geometry = std::move(model);
  }
  out.geometry->computeLocalAABB();
  return out;
}

namespace detail {
// The meshes read so far, by file, its size and time, the scale and the kind; held weakly, so
// that a mesh goes when the last collision model using it does.
struct MeshCache {
  std::mutex mutex;
  std::map<std::string, std::weak_ptr<const MeshGeometry>> entries;
};
inline MeshCache& mesh_cache() {
  static MeshCache cache;
  return cache;
}
}  // namespace detail

/// FCL geometry for mesh `shape` (Shape::mesh_path, or Shape::mesh_file when no loader resolved
/// it) as `kind`, read once and shared: a second call for the same file, scale and kind, while the
/// first result is held, returns the same object. Thread-safe. Throws ModelError as read_mesh()
/// and convex_hull() do. `owner` names who asked, for messages.
inline std::shared_ptr<const MeshGeometry> mesh_geometry(const Shape& shape, MeshCollision kind,
                                                         const std::string& owner, const MeshLimits& limits = {}) {
  const std::string& path = shape.mesh_path.empty() ? shape.mesh_file : shape.mesh_path;
  std::string key = path;
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0)
    key += "|" + std::to_string(static_cast<long long>(info.st_size)) + "|" +
           std::to_string(static_cast<long long>(info.st_mtim.tv_sec)) + "." +
           std::to_string(static_cast<long long>(info.st_mtim.tv_nsec));
  char scale[128];
  std::snprintf(scale, sizeof scale, "|%.17g %.17g %.17g|%d|%.17g", shape.mesh_scale.x(), shape.mesh_scale.y(),
                shape.mesh_scale.z(), static_cast<int>(kind), limits.hull_tolerance);
  key += scale;
  auto& cache = detail::mesh_cache();
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    if (auto found = cache.entries[key].lock()) return found;
  }
  // Read outside the lock: another model may read another file meanwhile.
  const std::string where = owner + ": collision mesh '" + shape.mesh_file + "'";
  auto made = std::make_shared<const MeshGeometry>(
      make_mesh_geometry(read_mesh(path, shape.mesh_scale, owner, limits), kind, where, limits));
  std::lock_guard<std::mutex> lock(cache.mutex);
  for (auto it = cache.entries.begin(); it != cache.entries.end();)  // forget meshes nobody holds
    it = it->second.expired() && it->first != key ? cache.entries.erase(it) : std::next(it);
  auto& slot = cache.entries[key];
  if (auto other = slot.lock()) return other;  // read twice at once: keep the first
  slot = made;
  return made;
}

}  // namespace taskmatrix::collision
