/// \file bvh.cpp
/// libFuzzer target: io::parse_bvh of the input, then, for a clip that parses, retarget_bvh onto
/// the humanoid26 through its shipped wave mapping (robots/humanoid26/capture/wave.mapping.xml).
/// Contract: a BvhMotion whose counts agree, and a retargeted set whose samples are finite and
/// inside the joint limits; or a LoadError with a message.

#include "fuzz_common.hpp"

#include <taskmatrix/io/bvh_mapping_file.hpp>

#include <cmath>

namespace {
constexpr const char* target = "bvh";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taskmatrix;
  const auto& model = fuzz::model();
  static const BvhMapping<fuzz::Robot>* const mapping = new BvhMapping<fuzz::Robot>(
      io::read_bvh_mapping(model, io::robots_directory() + "/humanoid26/capture/wave.mapping.xml"));
  fuzz::loader_contract(target, "parse_bvh", [&] {
    const BvhMotion clip = io::parse_bvh("input.bvh", fuzz::text_of(data, size));
    if (clip.channel_count <= 0 || clip.values.size() != clip.frames() * static_cast<std::size_t>(clip.channel_count))
      fuzz::finding(target, "a parsed clip whose values are not whole frames of its channels");
    if (!(clip.frame_time > 0) || clip.joints.empty())
      fuzz::finding(target, "a parsed clip without joints or with a frame time that is not positive");
    const auto result = retarget_bvh(model, clip, *mapping, model.constant(0));
    auto q = model.constant(0), qd = q, qdd = q;
    const double duration = result.motion.duration();
    for (int i = 0; i <= 32; ++i) {
      result.motion.evaluate(duration * i / 32.0, q, qd, qdd);
      if (!q.allFinite() || !qd.allFinite() || !qdd.allFinite())
        fuzz::finding(target, "a retargeted motion samples to a value that is not finite");
      for (const auto& trajectory : result.motion.trajectories())
        for (int j : trajectory.joints())
          if (q(j) < model.lower(j) - 1e-9 || q(j) > model.upper(j) + 1e-9)
            fuzz::finding(target, "a retargeted motion leaves the limits of joint " + model.joint_names[j]);
    }
    fuzz::accepted(target, result.motion.name());
  });
  return 0;
}
