// Conditions: postural, chains-free, composition and user-defined, each with its "why false".
#include "../test_robots.hpp"

#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/composite.hpp>
#include <taskmatrix/condition/postural.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;

TEMPLATE_TEST_CASE("the postural condition holds at the posture, at rest, and says which joint is off", "[condition]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto wave = test::posture<TestType>("wave-posture.xml");
  const auto ready = postural_condition<TestType>("ready-to-wave", wave);
  RobotState<TestType> state(m);
  const WorldState world;
  const ConditionContext<TestType> context{m, state, world};

  wave.apply_to(state.position);
  CHECK(ready.holds(context));
  CHECK(ready.explain(context).reason.empty());

  SECTION("a joint off by more than the tolerance") {
    const int joint = wave.joints[1];
    state.position(joint) += 0.2;
    const auto report = ready.explain(context);
    CHECK_FALSE(report.holds);
    CHECK_FALSE(ready.holds(context));
    CHECK_THAT(report.reason, Catch::Contains("'ready-to-wave'") &&
                                  Catch::Contains("joint '" + m.joint_names[static_cast<std::size_t>(joint)] + "'") &&
                                  Catch::Contains("off by 0.2000"));
  }
  SECTION("within tolerance still holds") {
    state.position(wave.joints[0]) += 0.005;
    CHECK(ready.holds(context));
  }
  SECTION("at the posture but moving") {
    state.velocity(wave.joints[2]) = 0.5;
    const auto report = ready.explain(context);
    CHECK_FALSE(report.holds);
    CHECK_THAT(report.reason, Catch::Contains("not at rest") && Catch::Contains("velocity 0.5000"));
  }
  SECTION("at the posture but accelerating") {
    state.acceleration(wave.joints[2]) = -1.0;
    CHECK_THAT(ready.explain(context).reason, Catch::Contains("acceleration -1.0000"));
  }
  SECTION("joints outside the posture do not matter") {
    const int other = m.chains[m.chains.at("leftarm")].joints[0];
    state.position(other) = m.upper(other);
    state.velocity(other) = 1.0;
    CHECK(ready.holds(context));
  }
}

TEMPLATE_TEST_CASE("chains-free holds when the request can be granted, and names the holder when not", "[condition]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  RobotState<TestType> state(m);
  const WorldState world;
  const auto free = chains_free(m, "singlearm base");
  const ChainId base = m.chains.at("base");
  std::array<const char*, max_chains> owners{};
  owners[base] = "task 'walk-to-table'";

  CHECK(free.holds({m, state, world, ChainSet{}, owners.data()}));
  CHECK(free.holds({m, state, world, ChainSet::of(m.chains.at("rightarm")), owners.data()}));
  const ConditionContext<TestType> busy{m, state, world, ChainSet::of(base), owners.data()};
  CHECK_FALSE(free.holds(busy));
  CHECK_THAT(free.explain(busy).reason, Catch::Contains("in use by task 'walk-to-table'"));
  CHECK_THROWS_AS(chains_free(m, "wings"), ModelError);
}

TEMPLATE_TEST_CASE("and, or and not compose and explain", "[condition]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  RobotState<TestType> state(m);
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(2, 0, 1.7)});
  const ConditionContext<TestType> context{m, state, world};

  const auto yes = make_condition<TestType>(
      "person-present", [](const ConditionContext<TestType>& c) { return !c.world.people.empty(); });
  const auto no =
      make_condition<TestType>("holding-something", [](const ConditionContext<TestType>& c, std::string* why) {
        for (const auto& object : c.world.objects)
          if (object.held_by) return true;
        if (why) *why = "no object is held";
        return false;
      });

  CHECK(yes.holds(context));
  CHECK_FALSE(no.holds(context));
  CHECK((yes || no).holds(context));
  CHECK_FALSE((yes && no).holds(context));
  CHECK((yes && !no).holds(context));
  CHECK_FALSE((!yes).holds(context));

  CHECK((yes && no).explain(context).reason == "no object is held");
  CHECK_THAT((!yes).explain(context).reason, Catch::Contains("'person-present' holds"));
  const auto neither = any_of<TestType>({no, !yes});
  CHECK_THAT(neither.explain(context).reason, Catch::Contains("none holds") && Catch::Contains("no object is held") &&
                                                  Catch::Contains("'person-present' holds"));
  CHECK((yes && no).name() == "(person-present and holding-something)");

  world.objects.push_back({"cup", Eigen::Isometry3d::Identity(), Shape::sphere(0.04), m.chains.at("righthand")});
  CHECK((yes && no).holds(context));
  CHECK(world.held_by(m.chains.at("righthand"))->name == "cup");
}
