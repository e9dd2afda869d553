// Robot models: loaded from URDF + chain map, joint order from the traits, limits, base, mirroring.
#include "../test_robots.hpp"

#include <taskmatrix/skill/kinematics.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace taskmatrix;
using test::DualArm;
using test::Humanoid26;

TEST_CASE("the humanoid has exactly 26 joints, ordered as its traits say", "[model]") {
  const auto& m = test::model<Humanoid26>();
  static_assert(RobotModel<Humanoid26>::Vector::RowsAtCompileTime == 26, "fixed-size vectors end to end");
  REQUIRE(m.dof() == 26);
  for (int i = 0; i < 26; ++i)
    CHECK(m.joint_names[static_cast<std::size_t>(i)] == Humanoid26::joint_names[static_cast<std::size_t>(i)]);
  // The URDF lists r_gripper right after r_wrist; the traits put the hands after both arms.
  CHECK(m.joint_index("r_gripper") == 12);
  const auto& joint = m.description.joints[static_cast<std::size_t>(m.joint_of_index[12])];
  CHECK(joint.name == "r_gripper");
  CHECK(joint.index == 12);
  CHECK(joint.type == JointType::prismatic);
  CHECK(m.base.root_link == "pelvis");
  CHECK(m.base.height == Approx(0.95));
  CHECK(m.description.total_mass() == Approx(55.6).margin(0.5));
}

TEMPLATE_TEST_CASE("limits come from the URDF and the chain map", "[model]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  for (int i = 0; i < m.dof(); ++i) {
    const auto& joint = m.description.joints[static_cast<std::size_t>(m.joint_of_index[static_cast<std::size_t>(i)])];
    CHECK(m.lower(i) == joint.lower);
    CHECK(m.upper(i) == joint.upper);
    CHECK(m.max_velocity(i) == joint.velocity);
    CHECK(m.max_effort(i) == joint.effort);
    CHECK(m.max_acceleration(i) > 0);
  }
  CHECK_NOTHROW(m.validate());
  CHECK_THROWS_WITH(m.joint_index("no_such_joint"), Catch::Contains("has no joint 'no_such_joint'"));
}

TEMPLATE_TEST_CASE("a mirrored arm configuration is the mirror image in space", "[model][mirror]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId right = m.chains.at("rightarm");
  const ChainId left = m.chains.at("leftarm");
  REQUIRE(m.mirror.mirror_chain(m.chains, right) == left);
  REQUIRE(m.mirror.mirror_chain(m.chains, left) == right);
  REQUIRE(m.mirror.mirror_chains(m.chains, ChainSet::of(m.chains.at("righthand"))) ==
          ChainSet::of(m.chains.at("lefthand")));

  const int right_tip = *m.description.find_link(m.chains[right].tip_link);
  const int left_tip = *m.description.find_link(m.chains[left].tip_link);
  std::mt19937 rng(7);
  KinematicsData<TestType> data(m);
  for (int trial = 0; trial < 50; ++trial) {
    JointVector<TestType> q = test::random_configuration(m, rng);
    m.mirror.apply(m.chains[right].joints, q, q);  // left arm := mirror of right arm
    forward_kinematics(m, data, q, BasePose{});
    const Eigen::Vector3d r = data.link_pose[static_cast<std::size_t>(right_tip)].translation();
    const Eigen::Vector3d l = data.link_pose[static_cast<std::size_t>(left_tip)].translation();
    CHECK(l.x() == Approx(r.x()).margin(1e-12));
    CHECK(l.y() == Approx(-r.y()).margin(1e-12));
    CHECK(l.z() == Approx(r.z()).margin(1e-12));
  }
}

TEMPLATE_TEST_CASE("postures load per robot and mirror to the other limb", "[model][posture]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  for (const char* file :
       {"rest.xml", "wave-posture.xml", "hand-pregrasp.xml", "grasp-posture.xml", "ungrasp-posture.xml", "bow.xml"})
    CHECK_NOTHROW(test::posture<TestType>(file));

  const auto rest = test::posture<TestType>("rest.xml");
  int covered = 0;
  rest.chains.for_each([&](ChainId id) { covered += static_cast<int>(m.chains[id].joints.size()); });
  CHECK(covered == m.dof());

  const auto wave = test::posture<TestType>("wave-posture.xml");
  REQUIRE(wave.name == "wave-ready");
  REQUIRE(wave.chains == ChainSet::of(m.chains.at("rightarm")));
  const auto mirrored = mirror_posture(m, wave);
  CHECK(mirrored.chains == ChainSet::of(m.chains.at("leftarm")));
  REQUIRE(mirrored.joints.size() == wave.joints.size());
  for (std::size_t k = 0; k < wave.joints.size(); ++k) {
    const int from = wave.joints[k];
    const int to = mirrored.joints[k];
    CHECK(to == m.mirror.partner(from));
    CHECK(mirrored.position(to) == m.mirror.sign(from) * wave.position(from));
    // The mirror of a posture within limits is within limits.
    CHECK(mirrored.position(to) >= m.lower(to));
    CHECK(mirrored.position(to) <= m.upper(to));
  }
}

TEST_CASE("a chain with no mirror image is refused by name", "[mirror]") {
  const auto& m = test::model<Humanoid26>();
  CHECK_THROWS_WITH(m.mirror.mirror_chains(m.chains, ChainSet::of(m.chains.at("head"))),
                    Catch::Contains("'head' has no mirror image"));
}
