/// \file mesh.cpp
/// libFuzzer target: collision::read_mesh of a file holding the input, then both kinds of FCL
/// geometry made from what it read (make_mesh_geometry: the qhull convex hull and the triangle
/// BVH). The first byte picks the format ('s' STL, 'd' Collada DAE, 'o' OBJ; any other byte by its
/// value modulo 3), the rest is the file. assimp, qhull and FCL are not instrumented; our reading
/// of assimp's scene and our hull and BVH building are. Contract: a mesh whose triangles index its
/// vertices and whose vertices and bounding box are finite, geometry whose box holds them, or a
/// ModelError with a message; nothing else escapes, nothing crashes.

#include "fuzz_common.hpp"

#include <taskmatrix/collision/mesh.hpp>

namespace {
constexpr const char* target = "mesh";

const char* format_of(std::uint8_t selector) {
  if (selector == 's') return ".stl";
  if (selector == 'd') return ".dae";
  if (selector == 'o') return ".obj";
  static const char* const formats[] = {".stl", ".dae", ".obj"};
  return formats[selector % 3];
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taskmatrix;
  if (size == 0) return 0;
  const std::string path = fuzz::scratch_file(target, format_of(data[0]), fuzz::text_of(data + 1, size - 1));
  collision::MeshLimits limits;
  limits.max_triangles = 100'000;  // a mesh this size is read in well under the time limit
  try {
    const collision::TriangleMesh mesh = collision::read_mesh(path, Eigen::Vector3d(1, 2, 0.5), "fuzz", limits);
    const int vertices = static_cast<int>(mesh.vertices.size());
    if (mesh.triangles.empty()) fuzz::finding(target, "a mesh without triangles was accepted");
    for (const auto& triangle : mesh.triangles)
      for (int index : triangle)
        if (index < 0 || index >= vertices) fuzz::finding(target, "a triangle indexes a vertex the mesh lacks");
    for (const auto& vertex : mesh.vertices)
      if (!vertex.allFinite()) fuzz::finding(target, "a non-finite vertex was accepted");
    if (!mesh.lower.allFinite() || !mesh.upper.allFinite() || (mesh.lower.array() > mesh.upper.array()).any())
      fuzz::finding(target, "the bounding box is not finite or not ordered");
    for (const MeshCollision kind : {MeshCollision::triangles, MeshCollision::convex}) {
      try {
        const collision::MeshGeometry geometry = collision::make_mesh_geometry(mesh, kind, "fuzz", limits);
        if (!geometry.geometry) fuzz::finding(target, "geometry was made without an FCL object");
        if (!geometry.center.allFinite() || !geometry.half.allFinite() || (geometry.half.array() < 0).any())
          fuzz::finding(target, "the geometry's bounding box is not finite");
      } catch (const ModelError& error) {  // a hull of points that span no volume, say
        fuzz::check_message(target, error);
      }
    }
    fuzz::accepted(target,
                   std::to_string(vertices) + " vertices, " + std::to_string(mesh.triangles.size()) + " triangles");
  } catch (const ModelError& error) {
    fuzz::check_message(target, error);
  } catch (const std::exception& error) {
    fuzz::finding(target, std::string("an exception other than ModelError escaped read_mesh: ") + error.what());
  } catch (...) {
    fuzz::finding(target, "a non-std::exception escaped read_mesh");
  }
  return 0;
}
