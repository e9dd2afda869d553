/// \file posture_file.cpp
/// libFuzzer target: io::read_posture of the humanoid26 from a file holding the input. Contract:
/// a Posture that sets exactly the joints of its chains within their limits, or a LoadError with a
/// message.

#include "fuzz_common.hpp"

#include <taskmatrix/io/posture_file.hpp>

#include <algorithm>

namespace {
constexpr const char* target = "posture_file";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taskmatrix;
  const auto& model = fuzz::model();
  const std::string path = fuzz::scratch_file(target, ".xml", fuzz::text_of(data, size));
  fuzz::loader_contract(target, "read_posture", [&] {
    const Posture<fuzz::Robot> posture = io::read_posture(model, path);
    // What the reader promises.
    std::size_t expected = 0;
    posture.chains.for_each([&](ChainId id) { expected += model.chains[id].joints.size(); });
    if (posture.joints.size() != expected)
      fuzz::finding(target, "a posture that does not set exactly its chains' joints");
    for (int joint : posture.joints)
      if (!(posture.position(joint) >= model.lower(joint) && posture.position(joint) <= model.upper(joint)))
        fuzz::finding(target, "a posture outside the joint limits");
    fuzz::accepted(target, posture.name);
  });
  return 0;
}
