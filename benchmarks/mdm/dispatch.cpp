// Message dispatch in a Message-Driven Machine: the time from "state S ended with message M" to
// "the machine knows which state to start next", in ns per message. TaskMatrix's MacroRun against
// Boost.MSM (functor front-end, back::state_machine), Boost.Statechart (state_machine,
// simple_state, transition / custom_reaction) and a hand-written switch as the floor. Same
// binary, same flags.
//
// What is compared, honestly: Boost.MSM and Boost.Statechart keep ONE active state per region;
// a TaskMatrix machine may run several states at once, so it tracks every state's activity and
// fires every transition from the sender that matches the message, in declared order, from a
// table of (sender, message kind) cells compiled when the machine is built (the concurrent
// semantics cost something even when only one state is active). Both machines here
// keep a single active path, so all four implementations see the same sequence of (sending state,
// message) pairs and make the same decisions:
//
// - small: the paper's pick-and-place. States release-first, reach, grasp, reach-place,
//   release; start -> release-first when holding > 0, start -> reach when holding == 0,
//   release-first task-complete -> reach, reach task-complete -> grasp, grasp task-complete ->
//   reach-place, grasp task-failed -> release-first, reach-place task-complete -> release. In the
//   paper release is final; so that the machine can cycle forever without being remade (making a
//   MacroRun compiles its guards: not something to time), release's task-complete here starts the
//   next pick instead — to reach (plain), or, in the guarded variant, to release-first when
//   holding > 0 and to reach when holding == 0: two muParser guards evaluated once per cycle.
//   TaskMatrix needs a final state, so ours has one more state, `done`, that nothing reaches. One
//   cycle is 7 messages: (reach, complete) (grasp, failed) (release-first, complete)
//   (reach, complete) (grasp, complete) (reach-place, complete) (release, complete).
// - large: 64 states in a ring with fan-out: from state i, task-complete -> i+1, task-failed ->
//   i+7, force-quit -> i+13 (mod 64): 192 transitions (193 with ours' start). The messages cycle
//   through complete, complete, failed, complete, force-quit (5 per iteration; 23 states on).
//
// For ours the harness plays the ExecutionManager's part for a single machine: it drives a
// MacroRun<R> directly — on_ended(sender, message, view), drains next_action(), and calls
// on_started(target) for each execute action, as service() would after admitting the state. The
// loop is allocation-free (MacroRun's queues and guard byte code are made with the run).
// Message kinds are runtime data (the manager delivers whatever a task said), so the peers get
// them from the same runtime array and switch them into their event types: the realistic adaptor.
// Guards in every peer compute `holding` the way ours does (objects held by the machine's chains).
//
// Boost.MSM runs with no_exception_thrown and no_message_queue (its fastest configuration; ours
// queues no messages either: the manager hands each one over as it is sent). Boost.Statechart allocates and frees a state object on
// every transition with its default std::allocator; that is part of its cost as usually used.
// The switch's step function is kept out of line ([[gnu::noinline]], a call per message) so that
// the compiler cannot thread the known cycle through it.
//
// Compile cost: this file takes about a minute and 2.7 GB with GCC 12 -O3, most of it the large
// Boost.MSM machine (one mpl::vector of 192 rows, built by push_back so that
// BOOST_MPL_LIMIT_VECTOR_SIZE does not apply; 64 template states).
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/mdm/macro_task.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <boost/mpl/fold.hpp>
#include <boost/mpl/list.hpp>
#include <boost/mpl/push_back.hpp>
#include <boost/mpl/range_c.hpp>
#include <boost/mpl/vector.hpp>
#include <boost/msm/back/state_machine.hpp>
#include <boost/msm/front/functor_row.hpp>
#include <boost/msm/front/state_machine_def.hpp>
#include <boost/statechart/custom_reaction.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/transition.hpp>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

using namespace taskmatrix;
using robots::Humanoid26;
using R = Humanoid26;

namespace {

const RobotModel<R>& model() { return bench::model<R>(); }

// ---------------------------------------------------------------------------------------------
// What every implementation shares: the message kinds sent, the world the guards read.

enum Kind : std::uint8_t { complete, failed, quit };

// One small cycle and one large iteration, as runtime data (see the notes above).
constexpr std::array<Kind, 7> small_cycle{complete, failed, complete, complete, complete, complete, complete};
constexpr std::array<Kind, 5> large_cycle{complete, complete, failed, complete, quit};
constexpr int large_states = 64;
constexpr int large_advance = 1 + 1 + 7 + 1 + 13;  // states moved on per large iteration

// The world guards look at: three objects, one held by the left hand, which the machine does not
// hold, so holding == 0 (the same answer in every implementation; each computes it every time).
struct GuardWorld {
  WorldState world;
  ChainSet granted;
  GuardWorld() {
    const auto& m = model();
    granted = ChainSet::of(m.chains.at("rightarm")) | ChainSet::of(m.chains.at("righthand"));
    for (const char* name : {"cup", "box", "ball"}) {
      WorldObject object;
      object.name = name;
      world.objects.push_back(object);
    }
    world.objects[1].held_by = m.chains.at("lefthand");
  }
};
const GuardWorld& guard_world() {
  static const GuardWorld w;
  return w;
}

// The peers' guard variable, computed as MacroRun computes `holding`.
inline int holding(const WorldState& world, ChainSet granted) noexcept {
  int n = 0;
  for (const auto& object : world.objects)
    if (object.held_by && granted.contains(*object.held_by)) ++n;
  return n;
}

// The runtime copy of a cycle, out of the optimiser's sight, so no peer can fold the sequence.
template <std::size_t N>
const Kind* runtime_kinds(const std::array<Kind, N>& cycle) {
  static std::array<Kind, N> copy;
  copy = cycle;
  const Kind* p = copy.data();
  benchmark::DoNotOptimize(p);
  benchmark::ClobberMemory();
  return p;
}

// One iteration is one cycle of `messages`. Reports messages/s (items_per_second) and the time
// per message (per_message, printed as e.g. 17.2ns), both from CPU time.
void report(benchmark::State& state, std::size_t messages) {
  state.SetItemsProcessed(state.iterations() * static_cast<long>(messages));
  state.counters["per_message"] = benchmark::Counter(
      static_cast<double>(messages), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// ---------------------------------------------------------------------------------------------
// Ours: a MacroTask over stand-in primitive tasks, driven as the manager would.

// A primitive task standing for a state's program. The harness tells the machine when states
// start and end, so no run of it is ever made.
class StandIn final : public Task<R> {
public:
  StandIn(std::string name, std::string chains)
      : Task<R>(std::move(name), TaskClass::procedural, std::move(chains), ParameterSchema{}) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters&) const override {
    throw std::logic_error("stand-in tasks are never run");
  }
};
std::shared_ptr<const Task<R>> stand_in(std::string name, std::string chains) {
  return std::make_shared<const StandIn>(std::move(name), std::move(chains));
}

std::shared_ptr<const MacroTask<R>> small_machine(bool guarded) {
  auto arm = stand_in("move-arm", "rightarm");
  auto hand = stand_in("move-hand", "righthand");
  MacroBuilder<R> b("pick-and-place");
  b.state("release-first", hand)
      .state("reach", arm)
      .state("grasp", hand)
      .state("reach-place", arm)
      .state("release", hand)
      .state("done", hand)
      .final()  // nothing reaches it: the machine cycles
      .on_start()
      .execute("release-first")
      .when("holding > 0")
      .on_start()
      .execute("reach")
      .when("holding == 0")
      .on("release-first", "task-complete")
      .execute("reach")
      .on("reach", "task-complete")
      .execute("grasp")
      .on("grasp", "task-complete")
      .execute("reach-place")
      .on("grasp", "task-failed")
      .execute("release-first")
      .on("reach-place", "task-complete")
      .execute("release");
  if (guarded)
    b.on("release", "task-complete")
        .execute("release-first")
        .when("holding > 0")
        .on("release", "task-complete")
        .execute("reach")
        .when("holding == 0");
  else
    b.on("release", "task-complete").execute("reach");
  return b.build();
}

std::shared_ptr<const MacroTask<R>> large_machine() {
  auto arm = stand_in("move-arm", "rightarm");
  MacroBuilder<R> b("ring");
  auto name = [](int i) { return "s" + std::to_string(i); };
  for (int i = 0; i < large_states; ++i) b.state(name(i), arm);
  b.state("done", arm).final();  // nothing reaches it
  b.on_start().execute(name(0));
  for (int i = 0; i < large_states; ++i) {
    b.on(name(i), "task-complete").execute(name((i + 1) % large_states));
    b.on(name(i), "task-failed").execute(name((i + 7) % large_states));
    b.on(name(i), "force-quit").execute(name((i + 13) % large_states));
  }
  return b.build();
}

// Plays the manager for one machine: delivers "state ended with message", starts what it asks.
class OursHarness {
public:
  explicit OursHarness(std::shared_ptr<const MacroTask<R>> task)
      : task_(std::move(task)),
        owner_(task_->instantiate(model(), Parameters{})),
        run_(dynamic_cast<MacroRun<R>*>(owner_.get())),
        view_{guard_world().world, guard_world().granted, 0.0, 0} {
    if (!run_) throw std::logic_error("a MacroTask's run is a MacroRun");
    messages_[complete].kind = MessageKind::task_complete;
    messages_[failed].kind = MessageKind::task_failed;
    messages_[quit].kind = MessageKind::force_quit;
    run_->begin(0.0, view_);
    drain();
  }
  // State `current_` ended with `kind`.
  void send(Kind kind) noexcept {
    run_->on_ended(current_, messages_[kind], view_);
    drain();
  }
  int current() const noexcept { return current_; }
  const MacroRun<R>& run() const noexcept { return *run_; }
  int index(const char* name) const { return task_->state_index(name); }

private:
  void drain() noexcept {
    MacroAction action;
    while (run_->next_action(action))
      if (action.execute) {
        run_->on_started(action.state);  // what service() does once it has admitted the state
        current_ = action.state;
      }
  }
  std::shared_ptr<const MacroTask<R>> task_;
  std::unique_ptr<TaskRun<R>> owner_;
  MacroRun<R>* run_;
  MacroView<R> view_;
  std::array<Message, 3> messages_{};
  int current_ = -1;
};

bool ours_ok(benchmark::State& state, const OursHarness& h, int expected) {
  if (h.run().outcome() != MacroOutcome::running || h.run().dropped_actions() != 0 || h.current() != expected) {
    bench::fail(state, "the machine did not follow the expected path");
    return false;
  }
  return true;
}

void BM_Small_TaskMatrix(benchmark::State& state) {
  const bool guarded = state.range(0) != 0;
  OursHarness h(small_machine(guarded));
  const Kind* kinds = runtime_kinds(small_cycle);
  for (auto _ : state)
    for (std::size_t k = 0; k < small_cycle.size(); ++k) h.send(kinds[k]);
  if (ours_ok(state, h, h.index("reach"))) report(state, small_cycle.size());
}

void BM_Large_TaskMatrix(benchmark::State& state) {
  OursHarness h(large_machine());
  const Kind* kinds = runtime_kinds(large_cycle);
  for (auto _ : state)
    for (std::size_t k = 0; k < large_cycle.size(); ++k) h.send(kinds[k]);
  const int expected = static_cast<int>((static_cast<long>(state.iterations()) * large_advance) % large_states);
  if (ours_ok(state, h, expected)) report(state, large_cycle.size());
}

// ---------------------------------------------------------------------------------------------
// Boost.MSM: functor front-end, basic back-end.

namespace msm_peer {
namespace msm = boost::msm;
namespace msmf = boost::msm::front;
namespace mpl = boost::mpl;
using msmf::none;
using msmf::Row;

struct Begin {};
struct Complete {};
struct Failed {};
struct Quit {};

struct Start : msmf::state<> {};
struct ReleaseFirst : msmf::state<> {};
struct Reach : msmf::state<> {};
struct Grasp : msmf::state<> {};
struct ReachPlace : msmf::state<> {};
struct Release : msmf::state<> {};

struct HoldingPositive {
  template <class E, class M, class S, class T>
  bool operator()(const E&, M& fsm, S&, T&) const noexcept {
    return holding(*fsm.world, fsm.granted) > 0;
  }
};
struct HoldingZero {
  template <class E, class M, class S, class T>
  bool operator()(const E&, M& fsm, S&, T&) const noexcept {
    return holding(*fsm.world, fsm.granted) == 0;
  }
};

template <bool Guarded>
struct Small_ : msmf::state_machine_def<Small_<Guarded>> {
  typedef int no_exception_thrown;
  typedef int no_message_queue;
  using initial_state = Start;
  using common = mpl::vector<
      //  source        event     target        action guard
      Row<Start, Begin, ReleaseFirst, none, HoldingPositive>, Row<Start, Begin, Reach, none, HoldingZero>,
      Row<ReleaseFirst, Complete, Reach, none, none>, Row<Reach, Complete, Grasp, none, none>,
      Row<Grasp, Complete, ReachPlace, none, none>, Row<Grasp, Failed, ReleaseFirst, none, none>,
      Row<ReachPlace, Complete, Release, none, none>>;
  using guarded_loop = mpl::vector<Row<Release, Complete, ReleaseFirst, none, HoldingPositive>,
                                   Row<Release, Complete, Reach, none, HoldingZero>>;
  using plain_loop = mpl::vector<Row<Release, Complete, Reach, none, none>>;
  using transition_table = typename mpl::fold<std::conditional_t<Guarded, guarded_loop, plain_loop>, common,
                                              mpl::push_back<mpl::_1, mpl::_2>>::type;

  template <class M, class E>
  void no_transition(const E&, M&, int) noexcept {
    ++unexpected;
  }
  const WorldState* world = nullptr;
  ChainSet granted;
  long unexpected = 0;
};
template <bool Guarded>
using Small = msm::back::state_machine<Small_<Guarded>>;

template <int I>
struct S : msmf::state<> {};
template <class Table, class I>
struct add_rows {
  static constexpr int i = I::value;
  using t1 = typename mpl::push_back<Table, Row<S<i>, Complete, S<(i + 1) % large_states>, none, none>>::type;
  using t2 = typename mpl::push_back<t1, Row<S<i>, Failed, S<(i + 7) % large_states>, none, none>>::type;
  using type = typename mpl::push_back<t2, Row<S<i>, Quit, S<(i + 13) % large_states>, none, none>>::type;
};
struct Large_ : msmf::state_machine_def<Large_> {
  typedef int no_exception_thrown;
  typedef int no_message_queue;
  using initial_state = S<0>;
  using transition_table =
      mpl::fold<mpl::range_c<int, 0, large_states>, mpl::vector0<>, add_rows<mpl::_1, mpl::_2>>::type;
  template <class M, class E>
  void no_transition(const E&, M&, int) noexcept {
    ++unexpected;
  }
  long unexpected = 0;
};
using Large = msm::back::state_machine<Large_>;

template <class M>
inline void send(M& m, Kind kind) {
  switch (kind) {
    case complete:
      m.process_event(Complete{});
      break;
    case failed:
      m.process_event(Failed{});
      break;
    case quit:
      m.process_event(Quit{});
      break;
  }
}

template <class M, class State>
int id_of() {
  return msm::back::get_state_id<typename M::stt, State>::value;
}
template <int... I>
std::array<int, sizeof...(I)> large_ids(std::integer_sequence<int, I...>) {
  return {id_of<Large, S<I>>()...};
}

void BM_Small_BoostMSM(benchmark::State& state) {
  const bool guarded = state.range(0) != 0;
  auto run = [&](auto& m) {
    m.world = &guard_world().world;
    m.granted = guard_world().granted;
    m.start();
    m.process_event(Begin{});
    const Kind* kinds = runtime_kinds(small_cycle);
    for (auto _ : state)
      for (std::size_t k = 0; k < small_cycle.size(); ++k) send(m, kinds[k]);
    using M = std::decay_t<decltype(m)>;
    if (m.unexpected != 0 || m.current_state()[0] != id_of<M, Reach>())
      bench::fail(state, "the machine did not follow the expected path");
    else
      report(state, small_cycle.size());
  };
  if (guarded) {
    Small<true> m;
    run(m);
  } else {
    Small<false> m;
    run(m);
  }
}

void BM_Large_BoostMSM(benchmark::State& state) {
  Large m;
  m.start();
  const Kind* kinds = runtime_kinds(large_cycle);
  for (auto _ : state)
    for (std::size_t k = 0; k < large_cycle.size(); ++k) send(m, kinds[k]);
  static const auto ids = large_ids(std::make_integer_sequence<int, large_states>{});
  const auto expected =
      static_cast<std::size_t>((static_cast<long>(state.iterations()) * large_advance) % large_states);
  if (m.unexpected != 0 || m.current_state()[0] != ids[expected])
    bench::fail(state, "the machine did not follow the expected path");
  else
    report(state, large_cycle.size());
}
}  // namespace msm_peer

// ---------------------------------------------------------------------------------------------
// Boost.Statechart: one simple_state per state, transition<> reactions, custom_reaction for guards.

namespace sc_peer {
namespace sc = boost::statechart;
namespace mpl = boost::mpl;

struct Begin : sc::event<Begin> {};
struct Complete : sc::event<Complete> {};
struct Failed : sc::event<Failed> {};
struct Quit : sc::event<Quit> {};

template <bool G>
struct Start;
template <bool G>
struct ReleaseFirst;
template <bool G>
struct Reach;
template <bool G>
struct Grasp;
template <bool G>
struct ReachPlace;
template <bool G>
struct Release;

template <bool G>
struct Small : sc::state_machine<Small<G>, Start<G>> {
  const WorldState* world = nullptr;
  ChainSet granted;
  int held() const noexcept { return holding(*world, granted); }
};

template <bool G>
struct Start : sc::simple_state<Start<G>, Small<G>> {
  using reactions = sc::custom_reaction<Begin>;
  sc::result react(const Begin&) {
    if (this->outermost_context().held() > 0) return this->template transit<ReleaseFirst<G>>();
    if (this->outermost_context().held() == 0) return this->template transit<Reach<G>>();
    return this->discard_event();
  }
};
template <bool G>
struct ReleaseFirst : sc::simple_state<ReleaseFirst<G>, Small<G>> {
  using reactions = sc::transition<Complete, Reach<G>>;
};
template <bool G>
struct Reach : sc::simple_state<Reach<G>, Small<G>> {
  using reactions = sc::transition<Complete, Grasp<G>>;
};
template <bool G>
struct Grasp : sc::simple_state<Grasp<G>, Small<G>> {
  using reactions = mpl::list<sc::transition<Complete, ReachPlace<G>>, sc::transition<Failed, ReleaseFirst<G>>>;
};
template <bool G>
struct ReachPlace : sc::simple_state<ReachPlace<G>, Small<G>> {
  using reactions = sc::transition<Complete, Release<G>>;
};
template <bool G>
struct Release : sc::simple_state<Release<G>, Small<G>> {
  using reactions = std::conditional_t<G, sc::custom_reaction<Complete>, sc::transition<Complete, Reach<G>>>;
  sc::result react(const Complete&) {  // the guarded variant only
    if (this->outermost_context().held() > 0) return this->template transit<ReleaseFirst<G>>();
    if (this->outermost_context().held() == 0) return this->template transit<Reach<G>>();
    return this->discard_event();
  }
};

template <int I>
struct S;
struct Large : sc::state_machine<Large, S<0>> {};
template <int I>
struct S : sc::simple_state<S<I>, Large> {
  using reactions =
      mpl::list<sc::transition<Complete, S<(I + 1) % large_states>>, sc::transition<Failed, S<(I + 7) % large_states>>,
                sc::transition<Quit, S<(I + 13) % large_states>>>;
};
template <int I = 0>
int large_state(const Large& m) {
  if constexpr (I == large_states)
    return -1;
  else
    return m.state_cast<const S<I>*>() ? I : large_state<I + 1>(m);
}

// Events are made once (Statechart events are intrusively counted; on the stack they are never
// copied by process_event).
struct Events {
  Complete c;
  Failed f;
  Quit q;
  template <class M>
  void send(M& m, Kind kind) {
    switch (kind) {
      case complete:
        m.process_event(c);
        break;
      case failed:
        m.process_event(f);
        break;
      case quit:
        m.process_event(q);
        break;
    }
  }
};

template <bool G>
void small_run(benchmark::State& state) {
  Small<G> m;
  m.world = &guard_world().world;
  m.granted = guard_world().granted;
  m.initiate();
  m.process_event(Begin{});
  Events events;
  const Kind* kinds = runtime_kinds(small_cycle);
  for (auto _ : state)
    for (std::size_t k = 0; k < small_cycle.size(); ++k) events.send(m, kinds[k]);
  if (!m.template state_cast<const Reach<G>*>())
    bench::fail(state, "the machine did not follow the expected path");
  else
    report(state, small_cycle.size());
}
void BM_Small_BoostStatechart(benchmark::State& state) {
  if (state.range(0) != 0)
    small_run<true>(state);
  else
    small_run<false>(state);
}

void BM_Large_BoostStatechart(benchmark::State& state) {
  Large m;
  m.initiate();
  Events events;
  const Kind* kinds = runtime_kinds(large_cycle);
  for (auto _ : state)
    for (std::size_t k = 0; k < large_cycle.size(); ++k) events.send(m, kinds[k]);
  const int expected = static_cast<int>((static_cast<long>(state.iterations()) * large_advance) % large_states);
  if (large_state(m) != expected)
    bench::fail(state, "the machine did not follow the expected path");
  else
    report(state, large_cycle.size());
}
}  // namespace sc_peer

// ---------------------------------------------------------------------------------------------
// The floor: a switch on an enum (small); a dense next-state table (large: what a 64-case switch
// compiles to).

namespace switch_peer {
enum class St : std::uint8_t { start, release_first, reach, grasp, reach_place, release };

template <bool G>
[[gnu::noinline]] St next(St s, Kind kind, const GuardWorld& g) noexcept {
  switch (s) {
    case St::start:
      return s;  // begin() is not timed
    case St::release_first:
      return kind == complete ? St::reach : s;
    case St::reach:
      return kind == complete ? St::grasp : s;
    case St::grasp:
      return kind == complete ? St::reach_place : kind == failed ? St::release_first : s;
    case St::reach_place:
      return kind == complete ? St::release : s;
    case St::release:
      if (kind != complete) return s;
      if constexpr (G) {
        if (holding(g.world, g.granted) > 0) return St::release_first;
        if (holding(g.world, g.granted) == 0) return St::reach;
        return s;
      } else {
        return St::reach;
      }
  }
  return s;
}

template <bool G>
void small_run(benchmark::State& state) {
  const GuardWorld& g = guard_world();
  St s = holding(g.world, g.granted) > 0 ? St::release_first : St::reach;
  const Kind* kinds = runtime_kinds(small_cycle);
  for (auto _ : state)
    for (std::size_t k = 0; k < small_cycle.size(); ++k) s = next<G>(s, kinds[k], g);
  if (s != St::reach)
    bench::fail(state, "the machine did not follow the expected path");
  else
    report(state, small_cycle.size());
}
void BM_Small_Switch(benchmark::State& state) {
  if (state.range(0) != 0)
    small_run<true>(state);
  else
    small_run<false>(state);
}

struct Table {
  std::array<std::array<std::uint8_t, 3>, large_states> next{};
  constexpr Table() {
    for (int i = 0; i < large_states; ++i) {
      next[static_cast<std::size_t>(i)][complete] = static_cast<std::uint8_t>((i + 1) % large_states);
      next[static_cast<std::size_t>(i)][failed] = static_cast<std::uint8_t>((i + 7) % large_states);
      next[static_cast<std::size_t>(i)][quit] = static_cast<std::uint8_t>((i + 13) % large_states);
    }
  }
};
constexpr Table large_table{};

[[gnu::noinline]] int next_large(int s, Kind kind) noexcept {
  return large_table.next[static_cast<std::size_t>(s)][kind];
}

void BM_Large_Switch(benchmark::State& state) {
  int s = 0;
  const Kind* kinds = runtime_kinds(large_cycle);
  for (auto _ : state)
    for (std::size_t k = 0; k < large_cycle.size(); ++k) s = next_large(s, kinds[k]);
  const int expected = static_cast<int>((static_cast<long>(state.iterations()) * large_advance) % large_states);
  if (s != expected)
    bench::fail(state, "the machine did not follow the expected path");
  else
    report(state, large_cycle.size());
}
}  // namespace switch_peer

BENCHMARK(BM_Small_TaskMatrix)->Arg(0)->Arg(1)->ArgName("guarded");
BENCHMARK(msm_peer::BM_Small_BoostMSM)->Arg(0)->Arg(1)->ArgName("guarded");
BENCHMARK(sc_peer::BM_Small_BoostStatechart)->Arg(0)->Arg(1)->ArgName("guarded");
BENCHMARK(switch_peer::BM_Small_Switch)->Arg(0)->Arg(1)->ArgName("guarded");
BENCHMARK(BM_Large_TaskMatrix);
BENCHMARK(msm_peer::BM_Large_BoostMSM);
BENCHMARK(sc_peer::BM_Large_BoostStatechart);
BENCHMARK(switch_peer::BM_Large_Switch);

}  // namespace

TASKMATRIX_BENCHMARK_MAIN()
