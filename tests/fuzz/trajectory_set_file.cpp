/// \file trajectory_set_file.cpp
/// libFuzzer target: io::read_trajectory_set of the humanoid26 from a file holding the input.
/// Contract: a TrajectorySet whose samples over (and a little past) its duration are finite, or a
/// LoadError with a message.

#include "fuzz_common.hpp"

#include <taskmatrix/io/trajectory_set_file.hpp>

#include <cmath>

namespace {
constexpr const char* target = "trajectory_set_file";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taskmatrix;
  const auto& model = fuzz::model();
  const std::string path = fuzz::scratch_file(target, ".xml", fuzz::text_of(data, size));
  fuzz::loader_contract(target, "read_trajectory_set", [&] {
    const TrajectorySet<fuzz::Robot> set = io::read_trajectory_set(model, path);
    // What a canned task does with it: sample it over (and a little past) its duration.
    const double duration = set.duration();
    if (!(duration > 0) || !std::isfinite(duration))
      fuzz::finding(target, "a trajectory set with a duration that is not positive and finite");
    auto q = model.constant(0), qd = model.constant(0), qdd = model.constant(0);
    for (int i = -1; i <= 17; ++i) {
      set.evaluate(duration * i / 16.0, q, qd, qdd);
      if (!q.allFinite() || !qd.allFinite() || !qdd.allFinite())
        fuzz::finding(target,
                      "a loaded trajectory set samples to a non-finite position, velocity or acceleration at t = " +
                          std::to_string(duration * i / 16.0));
    }
    fuzz::accepted(target, set.name());
  });
  return 0;
}
