// Task programs, first slice: the task interface (parameters, chains, preconditions, guarded
// commands, messages) with canned periodic (wave), canned aperiodic (bow) and postural
// (get-ready-to-wave, planned) tasks, run to completion in the kinematic simulator on both robots.
#include "../test_robots.hpp"

#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/postural.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;

namespace {
template <class R>
std::shared_ptr<const TrajectorySet<R>> motion(const std::string& file) {
  return std::make_shared<const TrajectorySet<R>>(io::read_trajectory_set(
      test::model<R>(), io::robots_directory() + "/" + std::string(R::name) + "/motions/" + file));
}

Parameters with(std::initializer_list<std::pair<const char*, double>> values) {
  Parameters p;
  for (const auto& [name, value] : values) p.set(name, value);
  return p;
}

// Watches every step: limits, and joints outside the granted chains never moving.
template <class R>
struct Watch {
  const RobotModel<R>& model;
  JointVector<R> start;
  std::vector<char> granted;
  double worst_velocity = 0, worst_acceleration = 0, outside_motion = 0;
  Watch(const RobotModel<R>& m, const JointVector<R>& q, ChainSet chains)
      : model(m), start(q), granted(static_cast<std::size_t>(m.dof()), 0) {
    chains.for_each([&](ChainId id) {
      for (int joint : m.chains[id].joints) granted[static_cast<std::size_t>(joint)] = 1;
    });
  }
  void operator()(const RobotState<R>& s) {
    for (int i = 0; i < model.dof(); ++i) {
      worst_velocity = std::max(worst_velocity, std::abs(s.velocity(i)) / model.max_velocity(i));
      worst_acceleration = std::max(worst_acceleration, std::abs(s.acceleration(i)) / model.max_acceleration(i));
      if (!granted[static_cast<std::size_t>(i)])
        outside_motion = std::max(outside_motion, std::abs(s.position(i) - start(i)));
    }
  }
};
}  // namespace

TEMPLATE_TEST_CASE("get-ready-to-wave plans to the posture, then wave plays and ends at rest",
                   "[task][canned][postural]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto ready_posture = test::posture<TestType>("wave-posture.xml");
  const auto ready = postural_condition<TestType>("ready-to-wave", ready_posture);
  auto planner = std::make_shared<planning::PlanningSkill<TestType>>(m, taskmatrix::installed_robot(m.name));
  PosturalTask<TestType> get_ready("get-ready-to-wave", "singlearm", ready_posture, planner);
  CannedTask<TestType> wave("wave", motion<TestType>("wave.xml"), true, "rightarm");
  wave.require(ready);

  RobotState<TestType> initial(m);
  initial.position = test::posture_vector<TestType>("rest.xml");
  KinematicSimulator<TestType> sim(m, 0.002, initial);
  WorldState world;

  // Wave refuses to start without ready-to-wave, saying which joint is off.
  const auto refused = run_task(wave, sim, world, with({{"duration", 2.0}, {"period", 1.0}}), 10.0);
  CHECK_FALSE(refused.admitted);
  CHECK_THAT(refused.reason, Catch::Contains("precondition 'ready-to-wave'") && Catch::Contains("joint '"));

  Watch<TestType> watch_ready(m, sim.state().position, ChainSet::of(m.chains.at("rightarm")));
  const auto got_ready = run_task(get_ready, sim, world, Parameters{}, 20.0, ChainSet{},
                                  std::function<void(const RobotState<TestType>&)>(std::ref(watch_ready)));
  INFO(got_ready.reason);
  REQUIRE(got_ready.completed());
  CHECK(got_ready.granted == ChainSet::of(m.chains.at("rightarm")));
  CHECK(got_ready.sent(MessageKind::planning_started));
  CHECK(got_ready.messages.back().kind == MessageKind::task_complete);
  CHECK(ready.holds({m, sim.state(), world}));
  CHECK(watch_ready.worst_velocity <= 1.0 + 1e-9);
  CHECK(watch_ready.worst_acceleration <= 1.0 + 1e-6);
  CHECK(watch_ready.outside_motion == 0.0);

  Watch<TestType> watch_wave(m, sim.state().position, ChainSet::of(m.chains.at("rightarm")));
  const double before = sim.time();
  const auto waved = run_task(wave, sim, world, with({{"duration", 2.0}, {"period", 1.0}}), 30.0, ChainSet{},
                              std::function<void(const RobotState<TestType>&)>(std::ref(watch_wave)));
  INFO(waved.reason);
  REQUIRE(waved.completed());
  CHECK(sim.time() - before >= 2.0);  // at least the requested duration (longer only if retimed)
  CHECK(watch_wave.worst_velocity <= 1.0 + 1e-9);
  CHECK(watch_wave.worst_acceleration <= 1.0 + 1e-6);
  CHECK(watch_wave.outside_motion == 0.0);
  INFO(ready.explain({m, sim.state(), world}).reason);
  CHECK(ready.holds({m, sim.state(), world}));  // a whole number of periods ends where it began
}

TEMPLATE_TEST_CASE("with the right arm busy, get-ready-to-wave takes the left arm and mirrors the posture",
                   "[task][postural][mirror]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto ready_posture = test::posture<TestType>("wave-posture.xml");
  PosturalTask<TestType> get_ready(
      "get-ready-to-wave", "singlearm", ready_posture,
      std::make_shared<planning::PlanningSkill<TestType>>(m, taskmatrix::installed_robot(m.name)));
  RobotState<TestType> initial(m);
  initial.position = test::posture_vector<TestType>("rest.xml");
  KinematicSimulator<TestType> sim(m, 0.002, initial);
  WorldState world;
  const auto result = run_task(get_ready, sim, world, Parameters{}, 20.0, ChainSet::of(m.chains.at("rightarm")));
  INFO(result.reason);
  REQUIRE(result.completed());
  CHECK(result.granted == ChainSet::of(m.chains.at("leftarm")));
  CHECK(postural_condition<TestType>("left-ready", mirror_posture(m, ready_posture)).holds({m, sim.state(), world}));
  // Both arms busy: refused, naming the chains.
  const auto refused = run_task(get_ready, sim, world, Parameters{}, 20.0,
                                ChainSet::of(m.chains.at("rightarm")) | ChainSet::of(m.chains.at("leftarm")));
  CHECK_FALSE(refused.admitted);
  CHECK_THAT(refused.reason, Catch::Contains("no free chain for 'singlearm'"));
}

TEMPLATE_TEST_CASE("bow plays once over the requested duration on the chains its motion drives", "[task][canned]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  CannedTask<TestType> bow("bow", motion<TestType>("bow.xml"), false);
  RobotState<TestType> initial(m);
  initial.position = test::posture_vector<TestType>("rest.xml");
  KinematicSimulator<TestType> sim(m, 0.002, initial);
  WorldState world;
  const auto chains = bow.motion().chains();
  Watch<TestType> watch(m, sim.state().position, chains);
  const double before = sim.time();
  const auto result = run_task(bow, sim, world, with({{"duration", 4.0}}), 30.0, ChainSet{},
                               std::function<void(const RobotState<TestType>&)>(std::ref(watch)));
  INFO(result.reason);
  REQUIRE(result.completed());
  CHECK(result.granted == chains);
  CHECK(sim.time() - before >= 4.0);
  CHECK(watch.worst_velocity <= 1.0 + 1e-9);
  CHECK(watch.outside_motion == 0.0);
  CHECK((sim.state().position - initial.position).cwiseAbs().maxCoeff() < 1e-3);  // it came back to rest
}

TEST_CASE("parameters are checked by name, type and range", "[task][parameters]") {
  const auto schema = ParameterSchema::parse("duration=float period=float count=int who=person");
  CHECK(schema.specs().size() == 4);
  Parameters given;
  given.set("duration", 2L);  // an int where a float is wanted is widened
  given.set("period", 0.5);
  given.set("count", 3L);
  given.set("who", std::string("alice"));
  const auto bound = schema.bind("wave", given);
  CHECK(bound.number("duration") == 2.0);
  Parameters wrong = given;
  wrong.set("speed", 1.0);
  CHECK_THROWS_WITH(schema.bind("wave", wrong),
                    Catch::Contains("task 'wave' has no parameter 'speed'") && Catch::Contains("duration=float"));
  Parameters missing;
  CHECK_THROWS_WITH(schema.bind("wave", missing), Catch::Contains("needs parameter 'duration' (float)"));
  Parameters bad_type = given;
  bad_type.set("count", 1.5);
  CHECK_THROWS_WITH(schema.bind("wave", bad_type), Catch::Contains("'count' of task 'wave' must be int"));
  CHECK_THROWS_WITH(ParameterSchema::parse("duration"), Catch::Contains("name=type"));
  CHECK_THROWS_WITH(ParameterSchema::parse("duration=seconds"), Catch::Contains("unknown parameter type 'seconds'"));
}

namespace {
// A task that reaches outside its chains: it must be stopped, not obeyed.
template <class R>
class Trespasser final : public Task<R> {
public:
  Trespasser() : Task<R>("trespasser", TaskClass::procedural, "head", ParameterSchema{}) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters&) const override {
    struct Run final : TaskRun<R> {
      int elbow;
      explicit Run(int e) : elbow(e) {}
      StepResult step(TaskContext<R>&, GuardedCommand<R>& command, Outbox&) override {
        command.set(elbow, -1.0);
        return StepResult::running();
      }
    };
    return std::make_unique<Run>(model.chains[model.chains.at("rightarm")].joints[3]);
  }
};
}  // namespace

TEMPLATE_TEST_CASE("a task can never command a joint outside the chains it was granted", "[task][guard]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  KinematicSimulator<TestType> sim(m, 0.002);
  WorldState world;
  const auto before = sim.state().position;
  const auto result = run_task(Trespasser<TestType>(), sim, world, Parameters{}, 1.0);
  CHECK(result.admitted);
  CHECK(result.state == RunState::failed);
  CHECK_THAT(result.reason,
             Catch::Contains("outside its granted chains") &&
                 Catch::Contains(m.joint_names[static_cast<std::size_t>(m.chains[m.chains.at("rightarm")].joints[3])]));
  CHECK(result.messages.back().kind == MessageKind::task_failed);
  CHECK(sim.state().position == before);  // nothing moved: the command was refused before the step
}

TEMPLATE_TEST_CASE("two runs of one task at once, on different arms, each keep their own state and chains",
                   "[task][concurrent]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  // One shared, immutable description; declared on `singlearm`, so it plays on either arm.
  const CannedTask<TestType> wave("wave-any-arm", motion<TestType>("wave.xml"), true, "singlearm");
  const auto ready = test::posture<TestType>("wave-posture.xml");
  RobotState<TestType> initial(m);
  initial.position = test::posture_vector<TestType>("rest.xml");
  ready.apply_to(initial.position);
  const auto left_ready = mirror_posture(m, ready);
  left_ready.apply_to(initial.position);
  KinematicSimulator<TestType> sim(m, 0.002, initial);
  WorldState world;
  Parameters parameters;
  parameters.set("duration", 2.0);
  parameters.set("period", 1.0);
  const Parameters bound = wave.schema().bind(wave.name(), parameters);
  const ChainRequest request = wave.chain_request(m);

  struct Slot {
    std::unique_ptr<TaskRun<TestType>> run;
    ChainResolution chains;
    std::unique_ptr<GuardedCommand<TestType>> guard;
    std::unique_ptr<TaskContext<TestType>> context;
    RunState state = RunState::running;
  };
  std::vector<Slot> slots(2);
  ChainSet in_use;
  for (auto& slot : slots) {
    slot.chains = m.chains.resolve(request, in_use);
    REQUIRE(slot.chains);
    in_use |= slot.chains.granted;
    slot.run = wave.instantiate(m, bound);
    slot.guard = std::make_unique<GuardedCommand<TestType>>(m, slot.chains.granted);
    slot.context = std::make_unique<TaskContext<TestType>>(TaskContext<TestType>{
        m, sim.state(), world, sim.time(), sim.step_size(), slot.chains.granted, slot.chains.chosen});
    Outbox outbox;
    REQUIRE(slot.run->start(*slot.context, outbox).state == RunState::running);
  }
  CHECK(slots[0].chains.granted == ChainSet::of(m.chains.at("rightarm")));
  CHECK(slots[1].chains.granted == ChainSet::of(m.chains.at("leftarm")));
  auto command = sim.hold();
  double worst_mirror_error = 0;
  for (int step = 0; step < 3000 && (slots[0].state == RunState::running || slots[1].state == RunState::running);
       ++step) {
    for (auto& slot : slots) {
      if (slot.state != RunState::running) continue;
      Outbox outbox;
      slot.context->time = sim.time();
      slot.guard->bind(command);
      slot.state = slot.run->step(*slot.context, *slot.guard, outbox).state;
      REQUIRE(slot.guard->violations() == 0);
    }
    sim.step(command);
    // The left arm plays the mirror image of the right, at the same time.
    for (int joint : m.chains[m.chains.at("rightarm")].joints)
      worst_mirror_error = std::max(worst_mirror_error, std::abs(sim.state().position(m.mirror.partner(joint)) -
                                                                 m.mirror.sign(joint) * sim.state().position(joint)));
  }
  CHECK(slots[0].state == RunState::completed);
  CHECK(slots[1].state == RunState::completed);
  CHECK(worst_mirror_error < 1e-9);
}
