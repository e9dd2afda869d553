// Mesh collision geometry: STL, OBJ and Collada files read with assimp into FCL as convex hulls
// (qhull) or triangle trees; a link described by a mesh of its box collides exactly as the box
// does; bad mesh files are refused naming the link, the file and what to do; a file is read once.
#include "../temp_dir.hpp"
#include "../test_robots.hpp"

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/mesh.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace taskmatrix;

namespace {

std::string mesh_test_path(const std::string& name) { return taskmatrix::test::tmp_dir() + "/" + name; }

// The 8 corners of a box of full extents `size` centred at `centre`, and its 12 triangles (outward).
std::vector<Eigen::Vector3d> box_corners(const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(centre + Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                               (i & 4 ? 0.5 : -0.5) * size.z()));
  return corners;
}
const int box_triangles[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};

// An ASCII STL of that box.
std::string write_box_stl(const std::string& name, const Eigen::Vector3d& size,
                          const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  const auto c = box_corners(size, centre);
  const std::string path = mesh_test_path(name);
  std::ofstream out(path);
  out << "solid box\n";
  for (const auto& t : box_triangles) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) out << "   vertex " << c[k].x() << ' ' << c[k].y() << ' ' << c[k].z() << '\n';
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid box\n";
  return path;
}

// A Wavefront OBJ of that box.
std::string write_box_obj(const std::string& name, const Eigen::Vector3d& size) {
  const auto c = box_corners(size, Eigen::Vector3d::Zero());
  const std::string path = mesh_test_path(name);
  std::ofstream out(path);
  out << "mtllib elsewhere.mtl\n";  // names another file: assimp is given none
  for (const auto& v : c) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : box_triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return path;
}

// A Collada file of a unit cube placed by its node 1 m up z and scaled by 2 (a node transform).
std::string write_cube_dae(const std::string& name) {
  const auto c = box_corners(Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero());
  std::string positions, indices;
  for (const auto& v : c)
    positions += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + " ";
  for (const auto& t : box_triangles)
    indices += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " ";
  const std::string path = mesh_test_path(name);
  std::ofstream(path)
      << "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">"
         "<asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset>"
         "<library_geometries><geometry id=\"cube\"><mesh>"
         "<source id=\"p\"><float_array id=\"pa\" count=\"24\">"
      << positions
      << "</float_array><technique_common><accessor source=\"#pa\" count=\"8\" stride=\"3\">"
         "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>"
         "</accessor></technique_common></source>"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>"
         "<triangles count=\"12\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>"
      << indices
      << "</p></triangles></mesh></geometry></library_geometries>"
         "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\">"
         "<matrix>2 0 0 0 0 2 0 0 0 0 2 1 0 0 0 1</matrix>"
         "<instance_geometry url=\"#cube\"/></node></visual_scene></library_visual_scenes>"
         "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
  return path;
}

Shape mesh_shape(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones()) {
  Shape shape;
  shape.kind = Shape::Kind::mesh;
  shape.mesh_file = path;
  shape.mesh_path = path;
  shape.mesh_scale = scale;
  return shape;
}

}  // namespace

TEST_CASE("STL, OBJ and Collada meshes are read with their scale and node transforms", "[collision][meshes]") {
  const auto stl = collision::read_mesh(write_box_stl("box.stl", {0.2, 0.4, 0.6}, {0, 0, 0.1}), {1, 1, 1}, "test");
  CHECK(stl.triangles.size() == 12);
  // Meshes are single precision in assimp.
  CHECK(stl.lower.isApprox(Eigen::Vector3d(-0.1, -0.2, -0.2), 1e-6));
  CHECK(stl.upper.isApprox(Eigen::Vector3d(0.1, 0.2, 0.4), 1e-6));

  const auto obj = collision::read_mesh(write_box_obj("box.obj", {1, 2, 3}), {0.5, 0.5, 2}, "test");
  CHECK(obj.triangles.size() == 12);
  CHECK(obj.upper.isApprox(Eigen::Vector3d(0.25, 0.5, 3), 1e-6));

  const auto dae = collision::read_mesh(write_cube_dae("cube.dae"), {1, 1, 1}, "test");
  CHECK(dae.triangles.size() == 12);
  // The node's transform is baked in; the file's Z_UP is not turned into Y_UP.
  CHECK(dae.lower.isApprox(Eigen::Vector3d(-1, -1, 0), 1e-6));
  CHECK(dae.upper.isApprox(Eigen::Vector3d(1, 1, 2), 1e-6));

  // The hull of a box is its 8 corners and 12 triangles, wound outward.
  const auto hull = collision::convex_hull(stl.vertices, "box", 0);
  CHECK(hull.vertices.size() == 8);
  CHECK(hull.face_count == 12);
  fcl::Convexd convex(std::make_shared<const std::vector<Eigen::Vector3d>>(hull.vertices), hull.face_count,
                      std::make_shared<const std::vector<int>>(hull.faces), true);  // FCL validates it
  CHECK(convex.computeVolume() == Approx(0.2 * 0.4 * 0.6).epsilon(1e-6));
}

TEST_CASE("a bad mesh file is refused naming who uses it, the file and what to do", "[collision][meshes]") {
  const std::string owner = "robot 'r', link 'torso'";
  auto refusal = [&](const std::string& path) {
    try {
      collision::read_mesh(path, {1, 1, 1}, owner);
    } catch (const ModelError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  const std::string missing = mesh_test_path("no-such-mesh.stl");
  CHECK_THAT(refusal(missing), Catch::StartsWith(owner + ": collision mesh '" + missing + "'"));
  std::ofstream(mesh_test_path("mesh.ply")) << "ply\n";
  CHECK_THAT(refusal(mesh_test_path("mesh.ply")), Catch::Contains("unsupported mesh format; convert it to STL"));
  std::ofstream(mesh_test_path("empty.stl")) << "solid empty\nendsolid empty\n";
  CHECK_THAT(refusal(mesh_test_path("empty.stl")),
             Catch::Contains("empty.stl") && Catch::Contains("the file has no triangles"));
  // A file whose only faces are lines has no triangles.
  std::ofstream(mesh_test_path("lines.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n";
  CHECK_THAT(refusal(mesh_test_path("lines.obj")),
             Catch::Contains("lines.obj") && Catch::Contains("give the link a mesh with a surface, or primitives"));
  std::ofstream(mesh_test_path("garbage.dae")) << "<COLLADA><library_geometries><geometry>\x01\x02";
  CHECK_THAT(refusal(mesh_test_path("garbage.dae")), Catch::Contains("garbage.dae") && Catch::Contains("dae"));
  CHECK_THROWS_WITH(collision::read_mesh(write_box_stl("zero.stl", {1, 1, 1}), {1, 0, 1}, owner),
                    Catch::Contains("the scale must be finite and non-zero"));
  // A flat mesh (one triangle) spans no hull: refused, pointing at the triangle mode.
  std::ofstream(mesh_test_path("flat.stl"))
      << "solid f\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
         "endsolid f\n";
  const auto flat = collision::read_mesh(mesh_test_path("flat.stl"), {1, 1, 1}, owner);
  CHECK_THROWS_WITH(collision::convex_hull(flat.vertices, owner), Catch::Contains("span no convex hull"));
  Shape flat_shape = mesh_shape(mesh_test_path("flat.stl"));
  CHECK_THROWS_WITH(collision::mesh_geometry(flat_shape, MeshCollision::convex, owner),
                    Catch::Contains("triangle-mesh collision mode"));
  CHECK(collision::mesh_geometry(flat_shape, MeshCollision::triangles, owner)->faces == 1);
}

TEST_CASE("a mesh file is read once per scale and kind and shared while it is used", "[collision][meshes]") {
  const Shape shape = mesh_shape(write_box_stl("shared.stl", {0.1, 0.1, 0.1}));
  auto first = collision::mesh_geometry(shape, MeshCollision::convex, "a");
  auto again = collision::mesh_geometry(shape, MeshCollision::convex, "b");
  CHECK(first == again);
  CHECK(collision::mesh_geometry(shape, MeshCollision::triangles, "c") != first);
  Shape scaled = shape;
  scaled.mesh_scale = {2, 2, 2};
  auto big = collision::mesh_geometry(scaled, MeshCollision::convex, "d");
  CHECK(big != first);
  CHECK(big->half.isApprox(Eigen::Vector3d::Constant(0.1), 1e-6));
}

TEST_CASE("a link described by a mesh of its box collides as the box does, hull or triangles", "[collision][meshes]") {
  using R = test::Humanoid26;
  const auto& model = test::model<R>();
  const int torso = *model.description.find_link("torso");
  const auto& box = model.description.links[static_cast<std::size_t>(torso)].collision.at(0).shape;
  REQUIRE(box.kind == Shape::Kind::box);
  // The box as a mesh, 5 cm off its origin inside the file; the link's origin moved back by as much.
  const Eigen::Vector3d offset(0, 0, 0.05);
  const std::string stl = write_box_stl("torso.stl", box.size, offset);
  auto with_mesh = [&](MeshCollision kind) {
    RobotModel<R> m = model;
    auto& geometry = m.description.links[static_cast<std::size_t>(torso)].collision.at(0);
    geometry.shape = mesh_shape(stl);
    geometry.origin.translation() -= geometry.origin.linear() * offset;
    m.mesh_collision = kind;
    return m;
  };
  const RobotModel<R> hull_model = with_mesh(MeshCollision::convex);
  const RobotModel<R> triangle_model = with_mesh(MeshCollision::triangles);
  collision::CollisionModel<R> primitives(model), hull(hull_model), triangles(triangle_model);

  WorldState world;
  world.objects.push_back({"crate", Eigen::Isometry3d::Identity(), Shape::box(0.3, 0.3, 0.3), {}, {}});
  world.objects.back().pose.translation() = Eigen::Vector3d(0.45, 0, 1.1);
  primitives.set_world(world);
  hull.set_world(world);
  triangles.set_world(world);

  std::mt19937 rng(11);
  int self_contacts = 0, torso_contacts = 0, missed_inside = 0;
  std::vector<std::pair<int, int>> expected, got;
  for (int trial = 0; trial < 1500; ++trial) {
    const auto q = test::random_configuration(model, rng);
    primitives.update(q);
    hull.update(q);
    triangles.update(q);
    primitives.self_collision(&expected);
    hull.self_collision(&got);
    self_contacts += !expected.empty();
    for (const auto& pair : expected) torso_contacts += pair.first == torso || pair.second == torso;
    INFO("trial " << trial << ": box " << primitives.describe(expected) << "; hull " << hull.describe(got));
    CHECK(got == expected);
    // The triangles are a surface: a link wholly inside the torso box touches none of them. So
    // they report no contact the box does not, and miss only torso pairs.
    triangles.self_collision(&got);
    for (const auto& pair : got) CHECK(std::find(expected.begin(), expected.end(), pair) != expected.end());
    for (const auto& pair : expected)
      if (std::find(got.begin(), got.end(), pair) == got.end()) {
        REQUIRE((pair.first == torso || pair.second == torso));
        // Wholly inside the box: the other link's primitive has its centre inside it.
        const int other = pair.first == torso ? pair.second : pair.first;
        const auto& data = primitives.kinematics();
        const Eigen::Isometry3d box_pose =
            robot_kinematics<R>::frame(data, torso) *
            model.description.links[static_cast<std::size_t>(torso)].collision.at(0).origin;
        const Eigen::Isometry3d other_pose =
            robot_kinematics<R>::frame(data, other) *
            model.description.links[static_cast<std::size_t>(other)].collision.at(0).origin;
        const Eigen::Vector3d local = box_pose.inverse() * other_pose.translation();
        CHECK((local.cwiseAbs().array() <= (box.size / 2).array()).all());
        ++missed_inside;
      }
    CHECK(hull.world_collision() == primitives.world_collision());
    CHECK(hull.distance(torso, "crate") == Approx(primitives.distance(torso, "crate")).margin(1e-6));
    CHECK(triangles.distance(torso, "crate") == Approx(primitives.distance(torso, "crate")).margin(1e-6));
  }
  std::printf(
      "torso as a mesh: %d of 1500 configurations in self-collision, %d torso contacts; the triangle "
      "surface missed %d (links inside the torso)\n",
      self_contacts, torso_contacts, missed_inside);
  CHECK(torso_contacts > 20);  // the comparison saw the torso touch things
}
