// Built with -DNDEBUG -O2 on purpose: Debian's Simbody was built without NDEBUG, and its cache
// entries (SimTK::CacheEntryInfo, behind every Measure) change layout with it. A program that
// includes <Simbody.h> under NDEBUG and reads a Measure after integrating segfaults inside Simbody
// (seen: exit 139 on Debian 12's Simbody 3.7). The adapter shields its include; this program does
// exactly that through the adapter and must run to the end.
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>

#include <humanoid26/humanoid26.hpp>

#include <cassert>
#include <cmath>
#include <cstdio>

#ifndef NDEBUG
#error "this test must be compiled with NDEBUG defined"
#endif

int main() {
  using taskmatrix::robots::Humanoid26;
  const auto model = taskmatrix::io::load_robot_model<Humanoid26>();
  taskmatrix::simbody::DynamicModel<Humanoid26> dynamics(model);
  taskmatrix::RobotState<Humanoid26> state(model);
  state.position(model.joint_index("r_shoulder_pitch")) = -1.0;
  // Measures live in the State's cache: the layout that NDEBUG changes.
  SimTK::Measure::Time time(dynamics.matter());
  SimTK::Measure::Integrate integral(dynamics.matter(), SimTK::Measure::Constant(dynamics.matter(), 2.0),
                                     SimTK::Measure::Zero(dynamics.matter()));
  dynamics.realize_topology();
  dynamics.set_state(state);
  SimTK::RungeKuttaMersonIntegrator integrator(dynamics.system());
  SimTK::TimeStepper stepper(dynamics.system(), integrator);
  stepper.initialize(dynamics.state());
  stepper.stepTo(0.2);
  const SimTK::State& end = integrator.getState();
  dynamics.system().realize(end, SimTK::Stage::Report);
  const double q = dynamics.joint_body(model.joint_index("r_shoulder_pitch")).getOneQ(end, 0);
  const double t = time.getValue(end), area = integral.getValue(end);
  // The NDEBUG the user asked for is still in force after the adapter's include.
  assert(false && "assert must be compiled out");
  std::printf("simulated %.3f s under NDEBUG (integral of 2 dt = %.3f); shoulder pitch went from -1.000 to %.3f\n", t,
              area, q);
  const bool ok =
      std::abs(t - 0.2) < 1e-9 && std::abs(area - 0.4) < 1e-6 && std::isfinite(q) && std::abs(q + 1.0) > 1e-3;
  return ok ? 0 : 1;
}
