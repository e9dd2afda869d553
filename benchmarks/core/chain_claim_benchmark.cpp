// Claiming chains for a task, as the scheduler will every tick: TaskMatrix's bitset resolution
// against the string-keyed claiming of resource managers such as ros2_control's (a set of
// interface names checked one by one against the names in use). Same binary, same flags.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/io/robot_loader.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <set>
#include <string>
#include <vector>

using namespace taskmatrix;
using robots::Humanoid26;

namespace {

const RobotModel<Humanoid26>& model() { return bench::model<Humanoid26>(); }

// The peer: every joint of every candidate chain is a string claimed in a std::set, all or nothing,
// with the abstract "singlearm" tried as rightarm then leftarm.
struct StringClaims {
  std::set<std::string> in_use;
  std::vector<std::vector<std::string>> arm_candidates;  // joint names per candidate arm
  std::vector<std::string> base{"base/x", "base/y", "base/yaw"};

  bool free(const std::vector<std::string>& names) const {
    for (const auto& name : names)
      if (in_use.count(name)) return false;
    return true;
  }
  bool claim_singlearm_base(std::vector<std::string>& granted) const {
    if (!free(base)) return false;
    for (const auto& arm : arm_candidates) {
      if (!free(arm)) continue;
      granted = arm;
      granted.insert(granted.end(), base.begin(), base.end());
      return true;
    }
    return false;
  }
};

StringClaims string_claims(bool right_arm_busy) {
  const auto& m = model();
  StringClaims claims;
  for (const char* arm : {"rightarm", "leftarm"}) {
    std::vector<std::string> names;
    for (int joint : m.chains[m.chains.at(arm)].joints)
      names.push_back(m.joint_names[static_cast<std::size_t>(joint)] + "/position");
    claims.arm_candidates.push_back(names);
  }
  if (right_arm_busy)
    for (const auto& name : claims.arm_candidates[0]) claims.in_use.insert(name);
  claims.in_use.insert("neck_pan/position");
  return claims;
}

void BM_TaskMatrix_ResolveSingleArmBase(benchmark::State& state) {
  const auto& m = model();
  const ChainRequest request = m.chains.parse("singlearm base");
  const ChainSet in_use = state.range(0) ? ChainSet::of(m.chains.at("rightarm")) | ChainSet::of(m.chains.at("head"))
                                         : ChainSet::of(m.chains.at("head"));
  for (auto _ : state) {
    ChainResolution resolution = m.chains.resolve(request, in_use);
    benchmark::DoNotOptimize(resolution);
  }
}
BENCHMARK(BM_TaskMatrix_ResolveSingleArmBase)->Arg(0)->Arg(1)->ArgName("right_arm_busy");

void BM_StringSet_ClaimSingleArmBase(benchmark::State& state) {
  const StringClaims claims = string_claims(state.range(0) != 0);
  std::vector<std::string> granted;
  for (auto _ : state) {
    granted.clear();
    bool ok = claims.claim_singlearm_base(granted);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(granted.data());
  }
}
BENCHMARK(BM_StringSet_ClaimSingleArmBase)->Arg(0)->Arg(1)->ArgName("right_arm_busy");

}  // namespace

TASKMATRIX_BENCHMARK_MAIN()
