// The foundation demo: the humanoid in the kinematic simulator replays a posture change (rest to
// wave-ready on the right arm, then the mirrored posture on the left), printing the conditions
// it checks along the way, with the reason whenever one is false.
//
//   posture_replay [robot]     robot: humanoid26 (default) or dualarm
#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/composite.hpp>
#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <array>
#include <cstdio>
#include <string>

using namespace taskmatrix;

namespace {

template <class R>
void print(const char* label, const Condition<R>& condition, const ConditionContext<R>& context) {
  const auto report = condition.explain(context);
  std::printf("  %-15s %-5s %s\n", label, report.holds ? "true" : "false", report.reason.c_str());
}

template <class R>
int run() {
  const RobotModel<R> model = io::load_robot_model<R>();
  const std::string postures = io::robots_directory() + "/" + std::string(R::name) + "/postures/";
  const Posture<R> rest = io::read_posture(model, postures + "rest.xml");
  const Posture<R> wave = io::read_posture(model, postures + "wave-posture.xml");
  const Posture<R> wave_left = mirror_posture(model, wave);

  const auto ready_right = postural_condition<R>("ready-to-wave", wave);
  const auto ready_left = postural_condition<R>("ready-to-wave-left", wave_left);
  const auto at_rest = postural_condition<R>("at-rest", rest);
  const auto arm_and_base = chains_free(model, "singlearm base");
  const auto either_ready = ready_right || ready_left;

  std::printf("%s: %d joints, chains:", model.name.c_str(), model.dof());
  for (const auto& chain : model.chains.chains()) std::printf(" %s", chain.name.c_str());
  std::printf("\n");
  const auto absent = model.chains.absent_standard_chains();
  if (!absent.empty()) {
    std::printf("absent (not errors):");
    for (const auto& name : absent) std::printf(" %s", name.c_str());
    std::printf("\n");
  }

  RobotState<R> initial(model);
  rest.apply_to(initial.position);
  KinematicSimulator<R> sim(model, 0.001, initial);
  const WorldState world;
  robot_kinematics_data<R> kinematics(model);
  const int right_tip = *model.description.find_link(model.chains[model.chains.at("rightarm")].tip_link);

  // The right arm is "held" by this demo while it moves: the chain condition sees it.
  std::array<const char*, max_chains> owners{};
  const ChainId right_arm = model.chains.at("rightarm");
  const ChainId left_arm = model.chains.at("leftarm");
  owners[right_arm] = "the posture replay (holding wave-ready)";
  owners[left_arm] = "the posture replay (moving)";

  auto report = [&](const char* phase, ChainSet in_use) {
    const ConditionContext<R> context{model, sim.state(), world, in_use, owners.data()};
    robot_kinematics<R>::forward(model, kinematics, sim.state().position, sim.state().base);
    const auto hand = robot_kinematics<R>::frame(kinematics, right_tip).translation();
    std::printf("t=%5.2f s  %s  (right hand at %.3f %.3f %.3f)\n", sim.time(), phase, hand.x(), hand.y(), hand.z());
    print("at-rest", at_rest, context);
    print("ready-to-wave", ready_right, context);
    print("ready-left", ready_left, context);
    print("either-ready", either_ready, context);
    print("singlearm+base", arm_and_base, context);
  };

  auto drive = [&](const Posture<R>& target, ChainSet in_use, const Condition<R>& until, const char* phase) {
    auto command = sim.hold();
    target.apply_to(command.position);
    double next_report = sim.time();
    const ConditionContext<R> context{model, sim.state(), world, in_use, owners.data()};
    while (!until.holds(context) && sim.time() < 20.0) {
      if (sim.time() >= next_report) {
        report(phase, in_use);
        next_report += 0.5;
      }
      sim.step(command);
    }
    report(until.holds(context) ? "reached" : "TIMED OUT", in_use);
    return until.holds(context);
  };

  std::printf("\n-- rest to wave-ready on the right arm --\n");
  const bool right_ok = drive(wave, ChainSet::of(right_arm), ready_right, "moving right arm");
  std::printf("\n-- the same posture mirrored onto the left arm, the right arm still held --\n");
  const bool left_ok =
      drive(wave_left, ChainSet::of(right_arm) | ChainSet::of(left_arm), ready_left, "moving left arm");
  std::printf("\n%s\n", right_ok && left_ok
                            ? "both postures reached; every condition above was evaluated on the simulated state"
                            : "a posture was not reached");
  return right_ok && left_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string robot = argc > 1 ? argv[1] : "humanoid26";
  try {
    if (robot == "humanoid26") return run<robots::Humanoid26>();
    if (robot == "dualarm") return run<robots::DualArm>();
    std::fprintf(stderr, "unknown robot '%s': use humanoid26 or dualarm\n", robot.c_str());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  }
}
