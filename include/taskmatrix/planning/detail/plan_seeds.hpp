#pragma once
/// \file plan_seeds.hpp
/// Per-plan random seeds for OMPL. Every OMPL generator (`ompl::RNG`) takes its seed, when it is
/// made, from one process-wide seed generator; `ompl::RNG::setSeed` resets that generator for the
/// whole process. A plan that re-seeds it changes every other plan's numbers, and two plans on two
/// threads draw from it in whatever order the threads run. Here, instead, each generator a plan
/// makes is given its own seed, derived from the plan's seed and the generator's place in the plan
/// (a SplitMix64 stream each): the planner's, the path simplifier's and every state sampler's.
///
/// OMPL keeps a few generators where a subclass cannot reach them (KPIECE's discretisation, BIT*'s
/// implicit graph, the random projection SBL and KPIECE grid with). For the planners that have
/// them, plan() resets OMPL's seed generator to the plan's seed and makes the planner while it
/// holds construction_mutex(). Every plan makes its OMPL objects under that lock, so plans on other
/// threads cannot disturb it; OMPL code outside the library making generators at that very moment
/// still could. Only those planners touch OMPL's global seed.

#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>

namespace taskmatrix::planning::detail {

/// The seed of stream `n` of a plan whose seed is `seed`: SplitMix64 of the pair, never 0 (which
/// OMPL reads as "choose one for me").
inline std::uint_fast32_t stream_seed(std::uint32_t seed, std::uint32_t n) noexcept {
  std::uint64_t z = ((static_cast<std::uint64_t>(seed) << 32) | n) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const auto value = static_cast<std::uint32_t>(z ^ (z >> 32));
  return value == 0 ? 1u : value;
}

/// The streams of one plan.
enum PlanStream : std::uint32_t {
  planner_stream = 0,           ///< the planner's own generator
  simplifier_stream = 1,        ///< PathSimplifier's
  first_sampler_stream = 2,     ///< the first state sampler; the n-th made gets 2 + n
  global_stream = 0xffffffffu,  ///< what OMPL's seed generator is reset to, for the planners that need it
};

/// Held while a plan makes its OMPL objects (a recursive lock: making a planner makes samplers).
inline std::recursive_mutex& construction_mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

/// An OMPL class whose protected generator `rng_` is re-seeded when it is made.
template <class Base>
class Seeded final : public Base {
public:
  /// Makes a `Base` from `args` and seeds its generator with `seed`.
  template <class... Args>
  explicit Seeded(std::uint_fast32_t seed, Args&&... args) : Base(std::forward<Args>(args)...) {
    this->rng_.setLocalSeed(seed);
  }
};

/// Gives `space` a sampler allocator whose n-th sampler is seeded with the plan's stream 2 + n, and
/// is made under construction_mutex(). Sampler creation order is fixed for a single-threaded planner,
/// so the numbers each sampler draws are too.
inline void seed_samplers(ompl::base::StateSpace& space, std::uint32_t seed) {
  auto made = std::make_shared<std::atomic<std::uint32_t>>(0);
  space.setStateSamplerAllocator([seed, made](const ompl::base::StateSpace* of) -> ompl::base::StateSamplerPtr {
    const std::uint32_t n = made->fetch_add(1);
    const std::lock_guard<std::recursive_mutex> lock(construction_mutex());
    return std::make_shared<Seeded<ompl::base::RealVectorStateSampler>>(stream_seed(seed, first_sampler_stream + n),
                                                                        of);
  });
}

}  // namespace taskmatrix::planning::detail
