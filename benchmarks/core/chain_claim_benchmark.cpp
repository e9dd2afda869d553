// Claiming chains for a task, as the scheduler will every tick: TaskMatrix's bitset resolution
// against the string-keyed claiming of resource managers such as ros2_control's (a set of
// interface names checked one by one against the names in use). Same binary, same flags.
//
// The peer gets its best use: like a resource manager, it builds its interface names once (the
// candidate lists and the set of names in use, from the same chains as ours), so a claim only
// looks names up and answers with the pre-built list it grants; no string is made or copied per
// iteration. Before timing, both must grant the same joints, or the binary exits 1.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/io/robot_loader.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <functional>
#include <set>
#include <string>
#include <vector>

using namespace taskmatrix;
using robots::Humanoid26;

namespace {

const RobotModel<Humanoid26>& model() { return bench::model<Humanoid26>(); }

// The chains in use, for both sides: the head, and the right arm when `right_arm_busy`.
std::vector<std::string> chains_in_use(bool right_arm_busy) {
  if (right_arm_busy) return {"head", "rightarm"};
  return {"head"};
}

// The interface names of chain `name`: `<joint>/position` per joint, x, y and yaw for the base.
std::vector<std::string> interface_names(const std::string& name) {
  const auto& m = model();
  const ChainInfo& chain = m.chains[m.chains.at(name)];
  if (chain.base) return {"base/x", "base/y", "base/yaw"};
  std::vector<std::string> names;
  for (int joint : chain.joints) names.push_back(m.joint_names[static_cast<std::size_t>(joint)] + "/position");
  return names;
}

// The peer: every joint of every candidate chain is a string claimed in a std::set, all or nothing,
// with the abstract "singlearm" tried as rightarm then leftarm. Everything is built once, at
// configuration, as a resource manager builds its interface names: a claim looks up the pre-built
// names and grants the pre-built lists (by pointer, as ours grants chain ids), copying no string.
struct StringClaims {
  std::set<std::string, std::less<>> in_use;             // interface names claimed by running tasks
  std::vector<std::vector<std::string>> arm_candidates;  // joint names per candidate arm
  std::vector<std::string> base;

  struct Grant {
    const std::vector<std::string>* arm = nullptr;  // nullptr: nothing granted
    const std::vector<std::string>* base = nullptr;
  };

  bool free(const std::vector<std::string>& names) const {
    for (const auto& name : names)
      if (in_use.count(name)) return false;
    return true;
  }
  Grant claim_singlearm_base() const {
    if (!free(base)) return {};
    for (const auto& arm : arm_candidates)
      if (free(arm)) return {&arm, &base};
    return {};
  }
};

StringClaims string_claims(bool right_arm_busy) {
  StringClaims claims;
  for (const char* arm : {"rightarm", "leftarm"}) claims.arm_candidates.push_back(interface_names(arm));
  claims.base = interface_names("base");
  for (const auto& chain : chains_in_use(right_arm_busy))
    for (auto& name : interface_names(chain)) claims.in_use.insert(std::move(name));
  return claims;
}

ChainSet chain_set_in_use(bool right_arm_busy) {
  ChainSet in_use;
  for (const auto& chain : chains_in_use(right_arm_busy)) in_use.insert(model().chains.at(chain));
  return in_use;
}

// The interface names each side grants, sorted; empty when nothing is granted.
std::vector<std::string> granted_by_ours(const ChainResolution& resolution) {
  std::vector<std::string> names;
  if (!resolution) return names;
  resolution.granted.for_each([&](ChainId id) {
    for (auto& name : interface_names(model().chains[id].name)) names.push_back(std::move(name));
  });
  std::sort(names.begin(), names.end());
  return names;
}
std::vector<std::string> granted_by_peer(const StringClaims::Grant& grant) {
  std::vector<std::string> names;
  if (!grant.arm) return names;
  names = *grant.arm;
  names.insert(names.end(), grant.base->begin(), grant.base->end());
  std::sort(names.begin(), names.end());
  return names;
}

// Both sides grant the same interfaces, and something (the left arm when the right one is busy).
bool agree(benchmark::State& state, bool right_arm_busy) {
  const auto& m = model();
  const auto ours =
      granted_by_ours(m.chains.resolve(m.chains.parse("singlearm base"), chain_set_in_use(right_arm_busy)));
  const auto peer = granted_by_peer(string_claims(right_arm_busy).claim_singlearm_base());
  auto expected = interface_names(right_arm_busy ? "leftarm" : "rightarm");
  for (auto& name : interface_names("base")) expected.push_back(std::move(name));
  std::sort(expected.begin(), expected.end());
  if (ours != expected || peer != expected) {
    bench::fail(state, std::string("TaskMatrix and the string set disagree on `singlearm base`") +
                           (right_arm_busy ? " with the right arm busy" : ""));
    return false;
  }
  return true;
}

void BM_TaskMatrix_ResolveSingleArmBase(benchmark::State& state) {
  const auto& m = model();
  if (!agree(state, state.range(0) != 0)) return;
  const ChainRequest request = m.chains.parse("singlearm base");
  const ChainSet in_use = chain_set_in_use(state.range(0) != 0);
  for (auto _ : state) {
    ChainResolution resolution = m.chains.resolve(request, in_use);
    benchmark::DoNotOptimize(resolution);
  }
}
BENCHMARK(BM_TaskMatrix_ResolveSingleArmBase)->Arg(0)->Arg(1)->ArgName("right_arm_busy");

void BM_StringSet_ClaimSingleArmBase(benchmark::State& state) {
  if (!agree(state, state.range(0) != 0)) return;
  const StringClaims claims = string_claims(state.range(0) != 0);
  for (auto _ : state) {
    StringClaims::Grant grant = claims.claim_singlearm_base();
    benchmark::DoNotOptimize(grant);
  }
}
BENCHMARK(BM_StringSet_ClaimSingleArmBase)->Arg(0)->Arg(1)->ArgName("right_arm_busy");

}  // namespace

TASKMATRIX_BENCHMARK_MAIN()
