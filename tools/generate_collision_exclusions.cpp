// Writes robots/<robot>/<robot>.collision.xml for the project's robots: the link pairs the
// self-collision check skips, found by sampling random configurations (see
// taskmatrix::collision::compute_allowed_pairs). Rerun after changing a robot's URDF:
//   (in the build folder) make -j1 generate_collision_exclusions && tools/generate_collision_exclusions [samples] [seed]
#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

using namespace taskmatrix;

namespace {

template <class R>
void generate(int samples, std::uint64_t seed) {
  const auto model = io::load_robot_model<R>();
  auto allowed = collision::compute_allowed_pairs(model, samples, seed);
  const std::string path = collision::collision_exclusions_path(model);
  // Pairs excluded by hand (reason "user", with a note) survive regeneration.
  if (std::ifstream(path).good()) {
    const auto previous = collision::read_collision_exclusions(model, path);
    for (const auto& pair : previous.pairs()) {
      if (pair.reason != collision::AllowedReason::user) continue;
      allowed.allow(pair.a, pair.b, collision::AllowedReason::user);
      allowed.set_note(pair.a, pair.b, previous.note(pair.a, pair.b));
    }
  }
  collision::write_collision_exclusions(model, allowed, path, "tools/generate_collision_exclusions.cpp");
  std::cout << path << ": " << allowed.count(collision::AllowedReason::adjacent) << " adjacent, "
            << allowed.count(collision::AllowedReason::always) << " always, "
            << allowed.count(collision::AllowedReason::never) << " never, "
            << allowed.count(collision::AllowedReason::user) << " user (" << samples << " samples, seed " << seed
            << ")\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int samples = argc > 1 ? std::atoi(argv[1]) : 100000;
    const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
    generate<robots::Humanoid26>(samples, seed);
    generate<robots::DualArm>(samples, seed);
  } catch (const std::exception& error) {
    std::cerr << "generate_collision_exclusions: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
