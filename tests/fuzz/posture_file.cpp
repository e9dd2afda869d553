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
  try {
    const Posture<fuzz::Robot> posture = io::read_posture(model, path);
    // What the reader promises.
    std::size_t expected = 0;
    posture.chains.for_each([&](ChainId id) { expected += model.chains[id].joints.size(); });
    if (posture.joints.size() != expected) fuzz::finding(target, "a posture that does not set exactly its chains' joints");
    for (int joint : posture.joints)
      if (!(posture.position(joint) >= model.lower(joint) && posture.position(joint) <= model.upper(joint)))
        fuzz::finding(target, "a posture outside the joint limits");
    fuzz::accepted(target, posture.name);
  } catch (const LoadError& error) {
    fuzz::check_message(target, error);
  } catch (const std::exception& error) {
    fuzz::finding(target, std::string("an exception other than LoadError escaped read_posture: ") + error.what());
  } catch (...) {
    fuzz::finding(target, "a non-std::exception escaped read_posture");
  }
  return 0;
}
