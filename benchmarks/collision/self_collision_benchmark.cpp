// Humanoid self-collision checks per second: TaskMatrix's CollisionModel (update + self_collision)
// against raw FCL on the same geometry, the same link poses and the same exclusions, on Humanoid26
// (primitives) and the Unitree G1 (38 STL meshes as convex hulls, read from ../shared as published;
// skipped, saying so, when it is absent). The peer is FCL as its users run self-collision (MoveIt's
// FCL environment among them): a DynamicAABBTreeCollisionManager broadphase, its tree refitted to
// the new poses, the exclusions in its callback, which culls pairs by bounding box in the tree as
// ours culls its pair list by box. The peer gets the very FCL geometry ours checks (the same
// fcl::Convex hulls of the meshes, shared), so the narrow phase is the same work. Same binary, same
// flags. BM_RawFcl_EveryPairNoBoxCull (every allowed pair through fcl::collide, no box test) is
// informational only: it lacks the box cull ours has, so it is no fair peer and
// scripts/benchmark_report.py reports no ratio against it. Before timing, all three must agree on
// every configuration, or the binary exits 1.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>

#include <taskmatrix/runtime_robot.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace taskmatrix;
using robots::Humanoid26;

namespace {

using bench::g1_urdf;
using bench::repository_root;

// A robot as this benchmark uses it: its model and its exclusions.
struct UseHumanoid26 {
  using R = Humanoid26;
  static const RobotModel<R>& model() { return bench::model<R>(); }
  static const collision::AllowedCollisions& exclusions() {
    static const auto allowed =
        collision::read_collision_exclusions(model(), taskmatrix::installed_robot(model().name));
    return allowed;
  }
};
struct UseUnitreeG1 {
  using R = RuntimeRobot;
  static const RobotModel<R>& model() { return bench::unitree_g1(); }
  static const collision::AllowedCollisions& exclusions() {
    static const auto allowed =
        collision::read_collision_exclusions(model(), repository_root() + "/tests/data/unitree_g1.exclusions.xml");
    return allowed;
  }
};

/// Link poses of seeded random configurations; `free_only` keeps those without self-collision.
template <class Use>
std::vector<KinematicsData<typename Use::R>> poses(bool free_only) {
  using R = typename Use::R;
  const auto& m = Use::model();
  collision::CollisionModel<R> check(m, Use::exclusions());
  std::mt19937_64 rng(42);
  std::vector<KinematicsData<R>> out;
  while (out.size() < 256) {
    JointVector<R> q = m.constant(0);
    for (int i = 0; i < m.dof(); ++i)
      q(i) = m.lower(i) + collision::detail::unit_interval(rng) * (m.upper(i) - m.lower(i));
    KinematicsData<R> data(m);
    forward_kinematics(m, data, q, BasePose{});
    check.update(data);
    if (free_only && check.self_collision()) continue;
    out.push_back(data);
  }
  return out;
}

/// Raw FCL: one object per collision geometry, the allowed pairs listed once.
template <class Use>
struct RawFcl {
  using R = typename Use::R;
  std::vector<int> link;
  std::vector<Eigen::Isometry3d> origin;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<std::pair<int, int>> pairs;
  fcl::DynamicAABBTreeCollisionManagerd manager;

  RawFcl() {
    const auto& m = Use::model();
    const auto& links = m.description.links;
    for (std::size_t l = 0; l < links.size(); ++l)
      for (const auto& g : links[l].collision) {
        link.push_back(static_cast<int>(l));
        origin.push_back(g.origin);
        objects.push_back(std::make_unique<fcl::CollisionObjectd>(
            collision::detail::make_geometry(g.shape, links[l].name, m.mesh_collision).fcl));
      }
    for (std::size_t i = 0; i < objects.size(); ++i) {
      objects[i]->setUserData(&link[i]);
      manager.registerObject(objects[i].get());
      for (std::size_t j = i + 1; j < objects.size(); ++j)
        if (!Use::exclusions().allowed(link[i], link[j]) && link[i] != link[j])
          pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
    manager.setup();
  }
  void place(const KinematicsData<R>& data) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      objects[i]->setTransform(data.link_pose[static_cast<std::size_t>(link[i])] * origin[i]);
      objects[i]->computeAABB();
    }
  }
  // Every allowed pair through the narrow phase, no box test first (informational, see above).
  bool every_pair() const {
    fcl::CollisionRequestd request;
    for (const auto& [i, j] : pairs) {
      fcl::CollisionResultd result;
      if (fcl::collide(objects[static_cast<std::size_t>(i)].get(), objects[static_cast<std::size_t>(j)].get(), request,
                       result))
        return true;
    }
    return false;
  }
  struct Query {
    bool hit = false;
  };
  static bool callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    auto& query = *static_cast<Query*>(data);
    const int la = *static_cast<int*>(a->getUserData()), lb = *static_cast<int*>(b->getUserData());
    if (la == lb || Use::exclusions().allowed(la, lb)) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(a, b, request, result)) query.hit = true;
    return query.hit;
  }
  bool broadphase() {
    manager.update();
    Query query;
    manager.collide(&query, &RawFcl::callback);
    return query.hit;
  }
};

template <class Use>
bool agree(const std::vector<KinematicsData<typename Use::R>>& set) {
  collision::CollisionModel<typename Use::R> ours(Use::model(), Use::exclusions());
  RawFcl<Use> raw;
  for (const auto& data : set) {
    ours.update(data);
    raw.place(data);
    const bool a = ours.self_collision(), b = raw.every_pair(), c = raw.broadphase();
    if (a != b || a != c) return false;
  }
  return true;
}

template <class Use>
void BM_TaskMatrix_SelfCollision(benchmark::State& state) {
  const auto set = poses<Use>(state.range(0) != 0);
  if (!agree<Use>(set)) return bench::fail(state, "TaskMatrix and raw FCL disagree");
  collision::CollisionModel<typename Use::R> ours(Use::model(), Use::exclusions());
  std::size_t i = 0;
  for (auto _ : state) {
    ours.update(set[i++ & 255]);
    bool hit = ours.self_collision();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["checks_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Informational: no box cull, unlike ours, so no fair peer (the report pairs ours with the tree).
template <class Use>
void BM_RawFcl_EveryPairNoBoxCull(benchmark::State& state) {
  const auto set = poses<Use>(state.range(0) != 0);
  if (!agree<Use>(set)) return bench::fail(state, "TaskMatrix and raw FCL disagree");
  RawFcl<Use> raw;
  std::size_t i = 0;
  for (auto _ : state) {
    raw.place(set[i++ & 255]);
    bool hit = raw.every_pair();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["checks_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The peer.
template <class Use>
void BM_RawFcl_DynamicAABBTree(benchmark::State& state) {
  const auto set = poses<Use>(state.range(0) != 0);
  if (!agree<Use>(set)) return bench::fail(state, "TaskMatrix and raw FCL disagree");
  RawFcl<Use> raw;
  std::size_t i = 0;
  for (auto _ : state) {
    raw.place(set[i++ & 255]);
    bool hit = raw.broadphase();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["checks_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Humanoid26 under the names the report has always used; the G1 with a suffix.
template <class Use>
void register_robot(const std::string& suffix) {
  benchmark::RegisterBenchmark(("BM_TaskMatrix_SelfCollision" + suffix).c_str(), BM_TaskMatrix_SelfCollision<Use>)
      ->Arg(0)
      ->Arg(1)
      ->ArgName("free_only");
  benchmark::RegisterBenchmark(("BM_RawFcl_EveryPairNoBoxCull" + suffix).c_str(), BM_RawFcl_EveryPairNoBoxCull<Use>)
      ->Arg(0)
      ->Arg(1)
      ->ArgName("free_only");
  benchmark::RegisterBenchmark(("BM_RawFcl_DynamicAABBTree" + suffix).c_str(), BM_RawFcl_DynamicAABBTree<Use>)
      ->Arg(0)
      ->Arg(1)
      ->ArgName("free_only");
}

}  // namespace

int main(int argc, char** argv) {
  register_robot<UseHumanoid26>("");
  if (std::ifstream(g1_urdf()).good())
    register_robot<UseUnitreeG1>("_G1");
  else
    std::fprintf(stderr, "bench_self_collision: the G1 rows skipped, %s not found (set TASKMATRIX_SHARED_ROBOTS_DIR)\n",
                 g1_urdf().c_str());
  return bench::run_main(argc, argv);
}
