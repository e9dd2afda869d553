// Chain resolution: specific, abstract, all-or-nothing, same side, conflicts and absent chains.
#include "../test_robots.hpp"

#include <catch2/catch.hpp>

using namespace taskmatrix;
using test::DualArm;
using test::Humanoid26;

TEMPLATE_TEST_CASE("abstract chains resolve to a free specific chain", "[chain]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto& chains = m.chains;
  const ChainId right = chains.at("rightarm");
  const ChainId left = chains.at("leftarm");
  const ChainId base = chains.at("base");

  SECTION("nothing in use: the first candidate, on the same side for every abstract term") {
    const auto r = chains.resolve("singlearm singlehand base", ChainSet{});
    REQUIRE(r);
    CHECK(r.granted == (ChainSet::of(right) | ChainSet::of(chains.at("righthand")) | ChainSet::of(base)));
  }
  SECTION("the right arm in use: the left arm, and the left hand with it") {
    const auto r = chains.resolve("singlearm singlehand", ChainSet::of(right));
    REQUIRE(r);
    CHECK(r.granted == (ChainSet::of(left) | ChainSet::of(chains.at("lefthand"))));
  }
  SECTION("right hand in use: the whole request moves to the left side") {
    const auto r = chains.resolve("singlearm singlehand", ChainSet::of(chains.at("righthand")));
    REQUIRE(r);
    CHECK(r.granted == (ChainSet::of(left) | ChainSet::of(chains.at("lefthand"))));
  }
  SECTION("no side has both free: arm and hand on different sides rather than fail") {
    const auto r = chains.resolve("singlearm singlehand", ChainSet::of(chains.at("righthand")) | ChainSet::of(left));
    REQUIRE(r);
    CHECK(r.granted == (ChainSet::of(right) | ChainSet::of(chains.at("lefthand"))));
  }
  SECTION("two abstract arms take both arms") {
    const auto r = chains.resolve("singlearm singlearm", ChainSet{});
    REQUIRE(r);
    CHECK(r.granted == (ChainSet::of(left) | ChainSet::of(right)));
  }
  SECTION("all or nothing: a busy base refuses the whole request and names the holder") {
    const ChainRequest request = chains.parse("singlearm base");
    const auto r = chains.resolve(request, ChainSet::of(base));
    REQUIRE_FALSE(r);
    CHECK(r.granted.empty());
    CHECK(r.failure == ChainFailure::in_use);
    CHECK(r.blocking_chain == base);
    const std::string why = chains.describe(
        request, r, [&](ChainId id) { return id == base ? std::string("task 'walk'") : std::string(); });
    CHECK(why.find("'" + chains[base].name + "' is in use by task 'walk'") != std::string::npos);
  }
  SECTION("both arms in use: no free arm, and the reason says so") {
    const ChainRequest request = chains.parse("singlearm");
    const auto r = chains.resolve(request, ChainSet::of(left) | ChainSet::of(right));
    REQUIRE_FALSE(r);
    CHECK(r.failure == ChainFailure::no_free_chain);
    CHECK(chains.describe(request, r).find("no free chain for 'singlearm'") != std::string::npos);
  }
  SECTION("a specific chain named twice conflicts with itself") {
    CHECK_FALSE(chains.resolve("rightarm rightarm", ChainSet{}));
  }
  SECTION("unknown names fail at parse time, listing what exists") {
    CHECK_THROWS_WITH(chains.parse("tentacle"),
                      Catch::Contains("unknown chain 'tentacle'") && Catch::Contains(chains[right].name));
  }
}

TEST_CASE("the second robot's own chain names and the standard roles both work", "[chain]") {
  const auto& chains = test::model<DualArm>().chains;
  CHECK(chains.at("arm_r") == chains.at("rightarm"));
  CHECK(chains.at("gripper_l") == chains.at("lefthand"));
  CHECK(chains.at("neck") == chains.at("head"));
  CHECK(chains.at("mobile_base") == chains.at("base"));
  const auto absent = chains.absent_standard_chains();
  CHECK(absent == std::vector<std::string>{"leftleg", "rightleg", "singleleg"});
  CHECK_THROWS_WITH(chains.parse("singleleg"), Catch::Contains("absent on this robot"));
}

TEST_CASE("the humanoid has every standard chain but the torso", "[chain]") {
  const auto& m = test::model<Humanoid26>();
  CHECK(m.chains.absent_standard_chains() == std::vector<std::string>{"torso"});
  CHECK(m.chains[m.chains.at("rightleg")].joints.size() == 6);
  CHECK(m.chains[m.chains.at("head")].joints.size() == 2);
}

TEST_CASE("chains that share a joint conflict", "[chain]") {
  ChainTable table;
  const ChainId arm = table.add({"arm", "", Side::none, {0, 1, 2}, false, "", {}});
  const ChainId wrist = table.add({"wrist", "", Side::none, {2}, false, "", {}});
  table.add({"head", "", Side::none, {3}, false, "", {}});
  CHECK(table[arm].conflicts == (ChainSet::of(arm) | ChainSet::of(wrist)));
  CHECK_FALSE(table.resolve("wrist", ChainSet::of(arm)));
  CHECK(table.resolve("head", ChainSet::of(arm)));
  CHECK_THROWS_AS(table.add({"arm", "", Side::none, {4}, false, "", {}}), ModelError);
}

TEST_CASE("ChainSet is a cheap value", "[chain]") {
  static_assert(sizeof(ChainSet) == 8);
  static_assert(std::is_trivially_copyable_v<ChainSet>);
  constexpr ChainSet a = ChainSet::of(3) | ChainSet::of(5);
  static_assert(a.contains(ChainId{3}) && !a.contains(ChainId{4}) && a.size() == 2);
  static_assert((a - ChainSet::of(3)) == ChainSet::of(5));
  int visited = 0;
  a.for_each([&](ChainId id) { visited += id; });
  CHECK(visited == 8);
}

TEST_CASE("an optional term (base?) is the chain where the robot has it and left out where it has none",
          "[chain][optional]") {
  // An arm bolted to a table: an arm and a hand, no base; `singleleg` has no candidate.
  ChainTable bolted;
  bolted.add({"arm", "rightarm", Side::right, {0, 1, 2}, false, "palm", {}});
  bolted.add({"gripper", "righthand", Side::right, {3}, false, "finger", {}});
  bolted.add_abstract("singlearm", {"arm"});
  bolted.add_abstract("singleleg", {"leftleg", "rightleg"});
  CHECK_FALSE(bolted.has_base());
  // A mobile robot: the same, with a base.
  ChainTable mobile = bolted;
  const ChainId base = mobile.add({"base", "", Side::none, {}, true, "", {}});
  CHECK(mobile.has_base());

  SECTION("absent: left out and counted, the required terms kept in their places") {
    const ChainRequest request = bolted.parse("singlearm base? singleleg?");
    CHECK(request.size == 1);
    CHECK(request.left_out == 2);
    const auto r = bolted.resolve(request, ChainSet{});
    REQUIRE(r);
    CHECK(r.granted == ChainSet::of(bolted.at("arm")));
    CHECK(r.chosen[0] == bolted.at("arm"));
    // A required base is still refused, naming the part this robot lacks.
    CHECK_THROWS_WITH(bolted.parse("singlearm base"), Catch::Contains("chain 'base' is absent on this robot"));
  }
  SECTION("present: a term like any other, granted when free and refused, all or nothing, when not") {
    const ChainRequest request = mobile.parse("singlearm base?");
    CHECK(request.size == 2);
    CHECK(request.left_out == 0);
    const auto free = mobile.resolve(request, ChainSet{});
    REQUIRE(free);
    CHECK(free.granted == (ChainSet::of(mobile.at("arm")) | ChainSet::of(base)));
    CHECK(free.chosen[1] == base);
    const auto busy = mobile.resolve(request, ChainSet::of(base));
    REQUIRE_FALSE(busy);
    CHECK(busy.failure == ChainFailure::in_use);
    CHECK(busy.granted.empty());
  }
  SECTION("a typo is refused, optional or not; optional terms come last") {
    CHECK_THROWS_WITH(bolted.parse("singlearm bsae?"), Catch::Contains("unknown chain 'bsae'"));
    CHECK_THROWS_WITH(bolted.parse("singlearm ?"), Catch::Contains("'?' follows no chain name"));
    CHECK_THROWS_WITH(mobile.parse("base? singlearm"),
                      Catch::Contains("required chain 'singlearm' after an optional one"));
    // Only optional terms, all absent: an empty request that grants nothing, not an error.
    const ChainRequest none = bolted.parse("base?");
    CHECK(none.size == 0);
    CHECK(none.left_out == 1);
    CHECK(bolted.resolve(none, ChainSet{}).granted.empty());
  }
  SECTION("merging the chains of several tasks keeps one word per chain, required over optional, optional last") {
    std::vector<std::string> words;
    for (const char* word : {"singlearm", "base?", "singlehand", "base"}) ChainTable::merge_word(words, word);
    CHECK(words == std::vector<std::string>{"singlearm", "singlehand", "base"});
    words.clear();
    for (const char* word : {"base?", "singlearm", "base?"}) ChainTable::merge_word(words, word);
    CHECK(words == std::vector<std::string>{"singlearm", "base?"});
  }
}
