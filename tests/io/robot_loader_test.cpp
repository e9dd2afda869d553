// URDF and chain-map import: good files load; bad ones say which file, which line, what is wrong.
#include "../load_error.hpp"
#include "../temp_dir.hpp"
#include "../test_robots.hpp"

#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/skill/grasping.hpp>

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace taskmatrix;
using test::DualArm;
using test::Humanoid26;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A file in the build's temporary folder holding `text`, removed at scope exit.
struct TempFile {
  TempFile(const std::string& name, const std::string& text) : path(taskmatrix::test::tmp_dir() + "/" + name) {
    std::ofstream(path) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
  std::string path;
};

std::string robots_dir() { return io::robots_directory(); }
std::string humanoid_urdf() { return robots_dir() + "/humanoid26/humanoid26.urdf"; }
std::string humanoid_chains() { return robots_dir() + "/humanoid26/humanoid26.chains.xml"; }

/// humanoid26's chain map with the first `from` replaced by `to`.
std::string humanoid_chains_with(const std::string& from, const std::string& to) {
  std::string text = read_file(humanoid_chains());
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

using test::load_error;

}  // namespace

TEST_CASE("a missing URDF names the file", "[io][urdf]") {
  const auto error = load_error([] { io::read_urdf("/nonexistent/robot.urdf"); });
  CHECK(error.file() == "/nonexistent/robot.urdf");
  CHECK_THAT(error.what(), Catch::Contains("cannot open file"));
}

TEST_CASE("a truncated URDF names the file and the line where it breaks", "[io][urdf]") {
  const std::string text = read_file(humanoid_urdf());
  const TempFile truncated("truncated.urdf", text.substr(0, text.size() / 2));
  const auto error = load_error([&] { io::read_urdf(truncated.path); });
  CHECK(error.file() == truncated.path);
  CHECK(error.line() > 1);
  CHECK_THAT(error.what(), Catch::Contains("malformed XML"));
}

TEST_CASE("a well-formed but invalid URDF passes on urdfdom's reason", "[io][urdf]") {
  const TempFile bad("bad_joint.urdf", R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="sideways"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)");
  const auto error = load_error([&] { io::read_urdf(bad.path); });
  CHECK(error.file() == bad.path);
  CHECK_THAT(error.what(), Catch::Contains("urdfdom could not read the robot") && Catch::Contains("sideways"));
}

TEST_CASE("a floating root joint is the robot's base, said in the warnings", "[io][urdf]") {
  const TempFile floating("floating.urdf", R"(<robot name="r">
  <link name="world"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="float" type="floating"><parent link="world"/><child link="a"/></joint>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)");
  const RobotDescription d = io::read_urdf(floating.path);
  CHECK(d.base_joint == "float");
  REQUIRE(d.links.size() == 2);
  CHECK(d.links.front().name == "a");  // the world link is left out: the root is placed by the base pose
  CHECK(d.joints.size() == 1);
  CHECK(d.actuated_joint_count() == 1);
  REQUIRE(d.warnings.size() == 1);
  CHECK_THAT(d.warnings.front(), Catch::Contains("floating root joint 'float' is the robot's base") &&
                                     Catch::Contains(":4:") && Catch::Contains("link 'a' is the root"));

  // A planar root likewise.
  std::string planar_text = read_file(floating.path);
  planar_text.replace(planar_text.find("floating"), 8, "planar");
  const TempFile planar("planar.urdf", planar_text);
  const RobotDescription p = io::read_urdf(planar.path);
  CHECK(p.base_joint == "float");
  CHECK(p.links.front().name == "a");
  CHECK_THAT(p.warnings.front(), Catch::Contains("planar root joint"));
}

TEST_CASE("a floating joint that is not the root joint is refused with the line and what to do", "[io][urdf]") {
  const TempFile floating("floating_inner.urdf", R"(<robot name="r">
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"/>
  <link name="c"/>
  <joint name="fix" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="float" type="floating"><parent link="b"/><child link="c"/></joint>
</robot>)");
  const auto error = load_error([&] { io::read_urdf(floating.path); });
  CHECK(error.line() == 6);
  CHECK_THAT(error.what(), Catch::Contains("joint 'float' is floating or planar but is not the root joint") &&
                               Catch::Contains("make this joint fixed"));

  // A floating root joint whose parent link is more than a frame is refused at the joint too.
  const TempFile heavy("floating_heavy.urdf", R"(<robot name="r">
  <link name="world"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="a"/>
  <joint name="float" type="floating"><parent link="world"/><child link="a"/></joint>
</robot>)");
  const auto heavy_error = load_error([&] { io::read_urdf(heavy.path); });
  CHECK(heavy_error.line() == 4);
  CHECK_THAT(heavy_error.what(), Catch::Contains("root joint 'float' is floating or planar, but its parent link "
                                                 "'world' has mass or geometry"));
}

TEST_CASE("a mimic joint follows its leader, and the load says so, and where its limits stop it", "[io][urdf]") {
  const std::string text = R"(<robot name="gripper">
  <link name="palm"/>
  <link name="left"/>
  <link name="right"/>
  <joint name="finger" type="prismatic"><parent link="palm"/><child link="left"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/></joint>
  <joint name="finger_mirror" type="prismatic"><parent link="palm"/><child link="right"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/><mimic joint="finger" multiplier="1" offset="0"/></joint>
</robot>)";
  const TempFile gripper("mimic.urdf", text);
  const RobotDescription d = io::read_urdf(gripper.path);
  REQUIRE(d.joints.size() == 2);
  CHECK(d.actuated_joint_count() == 2);  // a follower keeps its place in the joint vector
  CHECK(d.follower_count() == 1);
  const auto& follower = d.joints[1];
  CHECK(follower.mimic_joint == 0);
  CHECK(follower.mimic_index == d.joints[0].index);
  CHECK(follower.driver() == d.joints[0].index);
  REQUIRE(d.warnings.size() == 1);
  CHECK_THAT(d.warnings.front(), Catch::Contains(":7: joint 'finger_mirror' follows 'finger'") &&
                                     Catch::Contains("set from its leader everywhere") &&
                                     !Catch::Contains("beyond its own limits"));

  // An offset that takes the follower past its upper limit at the leader's: said, with the range.
  std::string shifted = text;
  shifted.replace(shifted.find("offset=\"0\""), 10, "offset=\"0.01\"");
  const TempFile past("mimic_past.urdf", shifted);
  const RobotDescription p = io::read_urdf(past.path);
  REQUIRE(p.warnings.size() == 1);
  CHECK_THAT(p.warnings.front(), Catch::Contains("[0.010000, 0.050000], beyond its own limits, where it stops"));
}

TEST_CASE("a continuous joint without <limit> loads, its velocity and effort limits defaulted", "[io][urdf]") {
  const TempFile wheel("continuous.urdf", R"(<robot name="r">
  <link name="a"/>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="wheel" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/></joint>
</robot>)");
  io::UrdfOptions options;
  options.default_velocity = 4;
  const RobotDescription d = io::read_urdf(wheel.path, FileLimits{}, options);
  REQUIRE(d.joints.size() == 1);
  const auto& j = d.joints.front();
  CHECK(j.type == JointType::revolute);
  CHECK(j.lower == -std::numeric_limits<double>::infinity());
  CHECK(j.upper == std::numeric_limits<double>::infinity());
  CHECK(j.velocity == 4);
  CHECK(j.effort == io::UrdfOptions{}.default_effort);
  REQUIRE(d.warnings.size() == 1);
  CHECK_THAT(d.warnings.front(), Catch::Contains("joint 'wheel' has no <limit>") &&
                                     Catch::Contains("velocity limit defaulted to 4") && Catch::Contains(":4:"));
}

TEST_CASE("mesh file names resolve through the search path, or are refused naming where they were looked for",
          "[io][urdf][meshes]") {
  namespace fs = std::filesystem;
  const fs::path top = fs::path(taskmatrix::test::tmp_dir()) / "mesh_search";
  fs::remove_all(top);
  fs::create_directories(top / "my_robot" / "urdf");
  fs::create_directories(top / "my_robot" / "meshes");
  fs::create_directories(top / "elsewhere" / "other_pkg" / "meshes");
  std::ofstream(top / "my_robot" / "meshes" / "a.stl") << "solid a\nendsolid a\n";
  std::ofstream(top / "my_robot" / "urdf" / "b.stl") << "solid b\nendsolid b\n";
  std::ofstream(top / "elsewhere" / "other_pkg" / "meshes" / "c.stl") << "solid c\nendsolid c\n";
  const auto robot_with = [](const std::string& a, const std::string& b, const std::string& c) {
    const auto link = [](const std::string& name, const std::string& file) {
      return "<link name=\"" + name + "\"><collision><geometry><mesh filename=\"" + file +
             "\"/></geometry></collision></link>\n";
    };
    return "<robot name=\"r\">\n" + link("a", a) + link("b", b) + link("c", c) +
           "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
           "<joint name=\"ac\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>\n</robot>\n";
  };
  const std::string urdf = (top / "my_robot" / "urdf" / "r.urdf").string();
  std::ofstream(urdf) << robot_with("package://my_robot/meshes/a.stl", "b.stl", "package://other_pkg/meshes/c.stl");
  // other_pkg is found only through a folder the caller gives.
  io::UrdfOptions options;
  options.use_ros_package_path = false;
  options.mesh_folders = {(top / "elsewhere").string()};
  const RobotDescription d = io::read_urdf(urdf, FileLimits{}, options);
  CHECK(d.links[0].collision[0].shape.mesh_path == (top / "my_robot" / "meshes" / "a.stl").string());
  CHECK(d.links[0].collision[0].shape.mesh_file == "package://my_robot/meshes/a.stl");
  CHECK(d.links[1].collision[0].shape.mesh_path == (top / "my_robot" / "urdf" / "b.stl").string());
  CHECK(d.links[2].collision[0].shape.mesh_path == (top / "elsewhere" / "other_pkg" / "meshes" / "c.stl").string());

  // ... or through ROS_PACKAGE_PATH.
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (top / "elsewhere").string()).c_str(), 1);
  const RobotDescription ros = io::read_urdf(urdf);
  CHECK(ros.links[2].collision[0].shape.mesh_path == d.links[2].collision[0].shape.mesh_path);
  ::unsetenv("ROS_PACKAGE_PATH");

  // Without either, the mesh is refused at its <mesh>, naming the link, the file and where it was looked for.
  const auto error = load_error([&] { io::read_urdf(urdf); });
  CHECK(error.line() == 4);
  CHECK(error.element() == "mesh");
  CHECK_THAT(error.what(),
             Catch::Contains("link 'c': collision mesh 'package://other_pkg/meshes/c.stl' was not found") &&
                 Catch::Contains((top / "my_robot" / "urdf" / "other_pkg" / "meshes" / "c.stl").string()) &&
                 Catch::Contains("mesh_folders or ROS_PACKAGE_PATH"));
  // ... unless the caller asks for it to be left out: then it is, and the warnings list it.
  io::UrdfOptions lenient;
  lenient.use_ros_package_path = false;
  lenient.missing_meshes = io::UrdfOptions::MissingMesh::leave_out;
  const RobotDescription partial = io::read_urdf(urdf, FileLimits{}, lenient);
  CHECK(partial.links[0].collision.size() == 1);
  CHECK(partial.links[2].collision.empty());
  REQUIRE(partial.warnings.size() == 1);
  CHECK_THAT(partial.warnings.front(),
             Catch::Contains(":4: link 'c': collision mesh 'package://other_pkg/meshes/c.stl' "
                             "was not found") &&
                 Catch::Contains("left out of collision checks"));
  fs::remove_all(top);
}

TEST_CASE("a missing collision mesh can take its link's visual geometry instead, said in the warnings", "[io][urdf]") {
  const std::string text = R"(<robot name="r">
  <link name="a"/>
  <link name="c">
    <visual><origin xyz="0.1 0 0"/><geometry><box size="0.1 0.2 0.3"/></geometry></visual>
    <visual><geometry><mesh filename="no_such_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="no_such_collision.stl"/></geometry></collision>
    <collision><geometry><mesh filename="no_such_collision_either.stl"/></geometry></collision>
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>)";
  const TempFile urdf("visual_fallback.urdf", text);
  io::UrdfOptions options;
  options.use_ros_package_path = false;
  // By default the missing mesh is refused.
  CHECK_THAT(load_error([&] { io::read_urdf(urdf.path, FileLimits{}, options); }).what(),
             Catch::Contains("collision mesh 'no_such_collision.stl' was not found"));
  options.missing_meshes = io::UrdfOptions::MissingMesh::visual;
  const RobotDescription d = io::read_urdf(urdf.path, FileLimits{}, options);
  const auto& c = d.links[1].collision;
  // The box (the visual mesh cannot be found either, so it is not used), then the sphere kept.
  REQUIRE(c.size() == 2);
  CHECK(c[0].shape.kind == Shape::Kind::box);
  CHECK(c[0].origin.translation().isApprox(Eigen::Vector3d(0.1, 0, 0)));
  CHECK(c[1].shape.kind == Shape::Kind::sphere);
  REQUIRE(d.warnings.size() == 2);
  CHECK_THAT(d.warnings[0], Catch::Contains(":6: link 'c': collision mesh 'no_such_collision.stl' was not found") &&
                                Catch::Contains("taken from its 1 visual shape(s) instead"));
  CHECK_THAT(d.warnings[1], Catch::Contains("'no_such_collision_either.stl' was not found") &&
                                Catch::Contains("its visual geometry stands in for it"));

  // A link with no usable visual geometry is refused even so, saying why.
  std::string bare = text;
  bare.replace(bare.find("<box size=\"0.1 0.2 0.3\"/>"), 25, "<mesh filename=\"gone.stl\"/>");
  const TempFile no_visual("visual_fallback_bare.urdf", bare);
  const auto error = load_error([&] { io::read_urdf(no_visual.path, FileLimits{}, options); });
  CHECK(error.line() == 6);
  CHECK_THAT(error.what(), Catch::Contains("no visual geometry that can stand in for it either"));
}

TEST_CASE("the traits' joint count is checked against the file at load", "[io][urdf]") {
  // The dual-arm URDF has 19 joints; the humanoid's traits fix 26 with other names.
  const auto error = load_error([] {
    io::load_robot_model<Humanoid26>(robots_dir() + "/dualarm/dualarm.urdf",
                                     robots_dir() + "/dualarm/dualarm.chains.xml");
  });
  CHECK_THAT(error.what(), Catch::Contains("fix 26 joints but the file has 19") && Catch::Contains("neck_pan"));
}

TEST_CASE("a run-time robot takes its joint count and order from the file", "[io][urdf]") {
  const auto m = io::load_robot_model<RuntimeRobot>(robots_dir() + "/dualarm/dualarm.chains.xml");
  static_assert(RobotModel<RuntimeRobot>::Vector::RowsAtCompileTime == Eigen::Dynamic);
  CHECK(m.dof() == 19);
  CHECK(m.lower.size() == 19);
  for (int i = 0; i < 19; ++i)
    CHECK(m.joint_names[static_cast<std::size_t>(i)] == DualArm::joint_names[static_cast<std::size_t>(i)]);
}

TEST_CASE("chain-map errors name the file, the line and the element", "[io][chainmap]") {
  const auto with = humanoid_chains_with;
  auto line_of = [](const std::string& text, const std::string& needle) {
    const auto at = text.find(needle);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  };

  SECTION("unknown joint in a chain") {
    const std::string text = with("r_elbow r_wrist", "r_elbow r_wrist r_tail");
    const TempFile file("unknown_joint.chains.xml", text);
    const auto error = load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), file.path); });
    CHECK(error.file() == file.path);
    CHECK(error.line() == line_of(text, "r_tail"));
    CHECK(error.element() == "chain");
    CHECK_THAT(error.what(), Catch::Contains("unknown joint 'r_tail'"));
  }
  SECTION("unknown attribute") {
    const std::string text = with("<chain name=\"head\"", "<chain colour=\"red\" name=\"head\"");
    const TempFile file("unknown_attribute.chains.xml", text);
    const auto error = load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), file.path); });
    CHECK(error.line() == line_of(text, "colour"));
    CHECK_THAT(error.what(), Catch::Contains("unknown attribute 'colour'") && Catch::Contains("allowed: name"));
  }
  SECTION("unknown element") {
    const std::string text = with("<chain name=\"head\"", "<wing/>\n  <chain name=\"head\"");
    const TempFile file("unknown_element.chains.xml", text);
    const auto error = load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), file.path); });
    CHECK(error.element() == "wing");
    CHECK(error.line() == line_of(text, "<wing"));
  }
  SECTION("duplicate chain") {
    const std::string text = with("<chain name=\"head\"", "<chain name=\"rightarm\"");
    const TempFile file("duplicate.chains.xml", text);
    CHECK_THAT(load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), file.path); }).what(),
               Catch::Contains("duplicate chain 'rightarm'"));
  }
  SECTION("a joint mirrored twice") {
    const std::string text =
        with("</chain-map>", "  <mirror right=\"r_elbow\" left=\"l_wrist\" sign=\"1\"/>\n</chain-map>");
    const TempFile file("mirror_twice.chains.xml", text);
    CHECK_THAT(load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), file.path); }).what(),
               Catch::Contains("already has a mirror partner"));
  }
  SECTION("a non-numeric height") {
    const std::string text = with("height=\"0.95\"", "height=\"tall\"");
    const TempFile file("height.chains.xml", text);
    CHECK_THAT(load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), file.path); }).what(),
               Catch::Contains("'height' must be a finite number, not 'tall'"));
  }
  SECTION("base acceleration limits: read when given, refused when not positive") {
    const std::string text = with("max-angular-velocity=\"1.0\"",
                                  "max-angular-velocity=\"1.0\" max-linear-acceleration=\"0.5\" "
                                  "max-angular-acceleration=\"2\"");
    const TempFile file("base_acceleration.chains.xml", text);
    const auto m = io::load_robot_model<Humanoid26>(humanoid_urdf(), file.path);
    CHECK(m.base.max_linear_acceleration == 0.5);
    CHECK(m.base.max_angular_acceleration == 2);
    CHECK(std::isinf(io::load_robot_model<Humanoid26>().base.max_linear_acceleration));  // absent: unbounded
    const std::string zero =
        with("max-angular-velocity=\"1.0\"", "max-angular-velocity=\"1.0\" max-angular-acceleration=\"0\"");
    const TempFile bad("base_acceleration_zero.chains.xml", zero);
    const auto error = load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), bad.path); });
    CHECK(error.element() == "base");
    CHECK(error.line() == line_of(zero, "max-angular-acceleration"));
    CHECK_THAT(error.what(), Catch::Contains("base acceleration limits must be positive (leave them out for none)"));
  }
  SECTION("a base that is not the URDF root") {
    const std::string text = with("root-link=\"pelvis\"", "root-link=\"torso\"");
    const TempFile file("root.chains.xml", text);
    CHECK_THAT(load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), file.path); }).what(),
               Catch::Contains("is not the URDF's root link 'pelvis'"));
  }
}

TEST_CASE("a <hand> names a hand's palm and the line it closes along; a wrong one is refused where it is",
          "[io][chainmap][hand]") {
  const auto with = humanoid_chains_with;
  const std::string chain = "<abstract name=\"singlehand\"";
  auto hand = [&](const std::string& attributes) { return with(chain, "<hand " + attributes + "/>\n  " + chain); };
  const TempFile good("hand.chains.xml", hand("chain=\"righthand\" palm-link=\"r_hand\" open=\"0.04\" closed=\"0\""));
  const auto m = io::load_robot_model<Humanoid26>(humanoid_urdf(), good.path);
  const ChainId right = *m.chains.find("righthand");
  REQUIRE(m.hands.size() == 1);
  REQUIRE(m.hand_of(right));
  CHECK(m.hand_of(right)->open == std::vector<double>{0.04});
  CHECK(m.hand_of(right)->closed == std::vector<double>{0});
  CHECK(palm_link(m, right) == *m.description.find_link("r_hand"));
  CHECK_FALSE(m.hand_of(*m.chains.find("lefthand")));

  const std::pair<std::string, std::string> refused[] = {
      {"chain=\"singlehand\" palm-link=\"r_hand\" open=\"0\" closed=\"0\"", "is not a specific chain with joints"},
      {"chain=\"base\" palm-link=\"r_hand\" open=\"0\" closed=\"0\"", "is not a specific chain with joints"},
      {"chain=\"righthand\" palm-link=\"r_palm\" open=\"0\" closed=\"0\"", "unknown palm-link 'r_palm'"},
      {"chain=\"righthand\" palm-link=\"r_hand\" open=\"0 0\" closed=\"0\"",
       "open has 2 positions; chain 'righthand' has 1 joints: give one for each, in its order"},
      {"chain=\"righthand\" palm-link=\"r_hand\" open=\"0\" closed=\"0.5\"",
       "closed puts joint 'r_gripper' at 0.500000, outside its limits [0.000000, 0.040000]"},
      {"chain=\"righthand\" palm-link=\"r_hand\" open=\"wide\" closed=\"0\"",
       "attribute 'open' must be a finite number, not 'wide'"},
      {"chain=\"righthand\" palm-link=\"r_hand\" closed=\"0\"", "open"},
      {"chain=\"righthand\" palm-link=\"r_hand\" open=\"0\" closed=\"0\" squeeze=\"1\"", "squeeze"},
  };
  for (const auto& [attributes, why] : refused) {
    const std::string text = hand(attributes);
    const TempFile bad("hand_bad.chains.xml", text);
    const auto error = load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), bad.path); });
    INFO(attributes);
    CHECK(error.element() == "hand");
    CHECK(error.line() ==
          1 + static_cast<int>(
                  std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find("<hand ")), '\n')));
    CHECK_THAT(error.what(), Catch::Contains(why));
  }
  // One <hand> per chain.
  const TempFile twice("hand_twice.chains.xml",
                       hand("chain=\"righthand\" palm-link=\"r_hand\" open=\"0\" closed=\"0\"/>\n  <hand "
                            "chain=\"righthand\" palm-link=\"r_hand\" open=\"0\" closed=\"0\""));
  CHECK_THAT(load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), twice.path); }).what(),
             Catch::Contains("chain 'righthand' has a <hand> already"));
}

TEST_CASE("a mirror pair may carry an offset; <collision meshes> chooses hulls or triangles", "[io][chainmap]") {
  const auto with = humanoid_chains_with;
  // A left shoulder roll mounted 0.2 rad off the right one's mirror image: left = -right + 0.2.
  const TempFile offset("offset.chains.xml",
                        with("<mirror right=\"r_shoulder_roll\" left=\"l_shoulder_roll\" sign=\"-1\"/>",
                             "<mirror right=\"r_shoulder_roll\" left=\"l_shoulder_roll\" sign=\"-1\" offset=\"0.2\"/>\n"
                             "  <collision meshes=\"triangles\"/>"));
  const auto m = io::load_robot_model<Humanoid26>(humanoid_urdf(), offset.path);
  const int right = m.joint_index("r_shoulder_roll"), left = m.joint_index("l_shoulder_roll");
  CHECK(m.mirror.offset(right) == 0.2);
  CHECK(m.mirror.offset(left) == Approx(0.2));  // right = -left + 0.2 too
  CHECK(m.mirror.offset(m.joint_index("r_elbow")) == 0);
  CHECK(m.mesh_collision == MeshCollision::triangles);
  JointVector<Humanoid26> q = m.constant(0), image = m.constant(0), back = m.constant(0);
  q(right) = -0.5;
  m.mirror.apply({right}, q, image);
  CHECK(image(left) == Approx(0.7));
  m.mirror.apply({left}, image, back);
  CHECK(back(right) == Approx(-0.5));
  // A mirrored trajectory carries the offset in its positions.
  JointTrajectory<Humanoid26> path(ChainSet::of(m.chains.at("rightarm")), {right}, {0.0, 1.0},
                                   Eigen::MatrixXd{{-0.5, 0.1}});
  const auto mirrored = path.mirrored(m);
  CHECK(mirrored.joints() == std::vector<int>{left});
  CHECK(mirrored.positions()(0, 0) == Approx(0.7));
  CHECK(mirrored.positions()(0, 1) == Approx(0.1));
  CHECK(io::load_robot_model<Humanoid26>().mesh_collision == MeshCollision::convex);  // the default

  const TempFile bad("meshes.chains.xml",
                     with("<acceleration-limits", "<collision meshes=\"exact\"/>\n  <acceleration-limits"));
  const auto error = load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), bad.path); });
  CHECK(error.element() == "collision");
  CHECK_THAT(error.what(),
             Catch::Contains("meshes='exact': write meshes=\"convex\" (convex hulls) or meshes=\"triangles\""));
  const TempFile twice(
      "twice.chains.xml",
      with("<acceleration-limits",
           "<collision meshes=\"convex\"/>\n  <collision meshes=\"convex\"/>\n  <acceleration-limits"));
  CHECK_THAT(load_error([&] { io::load_robot_model<Humanoid26>(humanoid_urdf(), twice.path); }).what(),
             Catch::Contains("a chain map has one <collision>"));
}

TEST_CASE("posture-file errors name the joint and the line", "[io][posture]") {
  const auto& m = test::model<Humanoid26>();
  SECTION("outside the joint's limits") {
    const TempFile file("far.xml",
                        "<posture name=\"far\" chains=\"head\">\n"
                        "  <joint name=\"neck_pan\" position=\"0\"/>\n"
                        "  <joint name=\"neck_tilt\" position=\"99\"/>\n</posture>\n");
    const auto error = load_error([&] { io::read_posture(m, file.path); });
    CHECK(error.line() == 3);
    CHECK_THAT(error.what(), Catch::Contains("'neck_tilt' position 99") && Catch::Contains("outside its limits"));
  }
  SECTION("a joint of the chain left out") {
    const TempFile file("short.xml",
                        "<posture name=\"short\" chains=\"head\">\n"
                        "  <joint name=\"neck_pan\" position=\"0\"/>\n</posture>\n");
    CHECK_THAT(load_error([&] { io::read_posture(m, file.path); }).what(),
               Catch::Contains("'neck_tilt' but it is not set"));
  }
  SECTION("a joint outside the posture's chains") {
    const TempFile file("stray.xml",
                        "<posture name=\"stray\" chains=\"head\">\n"
                        "  <joint name=\"r_elbow\" position=\"0\"/>\n</posture>\n");
    CHECK_THAT(load_error([&] { io::read_posture(m, file.path); }).what(),
               Catch::Contains("not in the posture's chains"));
  }
  SECTION("a chain the robot lacks") {
    const TempFile file("torso.xml", "<posture name=\"t\" chains=\"torso\"/>\n");
    CHECK_THAT(load_error([&] { io::read_posture(m, file.path); }).what(),
               Catch::Contains("'torso' is absent on this robot"));
  }
  SECTION("stray text, and anything inside a joint, are refused, not skipped") {
    const TempFile text(
        "text.xml",
        "<posture name=\"p\" chains=\"head\">\n  neck_pan 0.5\n"
        "  <joint name=\"neck_pan\" position=\"0\"/>\n  <joint name=\"neck_tilt\" position=\"0\"/>\n</posture>\n");
    const auto error = load_error([&] { io::read_posture(m, text.path); });
    CHECK(error.line() == 2);
    CHECK_THAT(error.what(), Catch::Contains("unexpected text 'neck_pan 0.5'"));
    const TempFile inner("inner.xml",
                         "<posture name=\"p\" chains=\"head\">\n  <joint name=\"neck_pan\" position=\"0\">0.5</joint>\n"
                         "  <joint name=\"neck_tilt\" position=\"0\"/>\n</posture>\n");
    CHECK(load_error([&] { io::read_posture(m, inner.path); }).line() == 2);
    const TempFile comment(
        "comment.xml",
        "<posture name=\"p\" chains=\"head\">\n  <!-- a comment is fine -->\n"
        "  <joint name=\"neck_pan\" position=\"0\"/>\n  <joint name=\"neck_tilt\" position=\"0\"/>\n</posture>\n");
    CHECK_NOTHROW(io::read_posture(m, comment.path));
  }
}

TEST_CASE("trajectory-set files refuse stray text and anything inside a waypoint, with the line", "[io][trajectory]") {
  const auto& m = test::model<Humanoid26>();
  const std::string head = "<trajectory-set name=\"nod\">\n  <joint-trajectory chains=\"head\">\n";
  const std::string tail = "  </joint-trajectory>\n</trajectory-set>\n";
  const std::string a = "    <waypoint time=\"0\" positions=\"0 0\"/>\n",
                    b = "    <waypoint time=\"1\" positions=\"0.2 0\"/>\n";
  const TempFile good("good.xml", head + a + b + tail);
  CHECK_NOTHROW(io::read_trajectory_set(m, good.path));
  const TempFile text("text.xml", head + a + "    0.5 0.5\n" + b + tail);
  const auto error = load_error([&] { io::read_trajectory_set(m, text.path); });
  CHECK(error.line() == 4);
  CHECK_THAT(error.what(), Catch::Contains("unexpected text '0.5 0.5'"));
  const TempFile inner(
      "inner.xml",
      head + a + "    <waypoint time=\"1\" positions=\"0.2 0\"><waypoint time=\"2\" positions=\"0 0\"/></waypoint>\n" +
          tail);
  CHECK_THAT(load_error([&] { io::read_trajectory_set(m, inner.path); }).what(),
             Catch::Contains("which takes no children"));
}
