/// \file urdf.cpp
/// libFuzzer target: io::read_urdf of a file holding the input (urdfdom parses it; urdfdom itself
/// is not instrumented, the conversion to a RobotDescription is). Contract: a RobotDescription whose
/// links come parents first and whose joints name links it has, or a LoadError with a message.

#include "fuzz_common.hpp"

#include <taskmatrix/io/urdf.hpp>

#include <cmath>

namespace {
constexpr const char* target = "urdf";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taskmatrix;
  const std::string path = fuzz::scratch_file(target, ".urdf", fuzz::text_of(data, size));
  fuzz::loader_contract(target, "read_urdf", [&] {
    const RobotDescription description = io::read_urdf(path);
    const int links = static_cast<int>(description.links.size());
    if (links == 0) fuzz::finding(target, "a description without links");
    for (const auto& link : description.links)
      if (!link.inertial.com.allFinite() || !link.inertial.inertia.allFinite())
        fuzz::finding(target, "link '" + link.name + "' has a non-finite inertial");
    int actuated = 0;
    for (const auto& joint : description.joints) {
      if (joint.parent_link < 0 || joint.parent_link >= links || joint.child_link <= 0 || joint.child_link >= links)
        fuzz::finding(target, "joint '" + joint.name + "' names a link the description does not have");
      if (joint.parent_link >= joint.child_link)
        fuzz::finding(target, "joint '" + joint.name + "': links are not parents first");
      if (!joint.origin.matrix().allFinite() || !joint.axis.allFinite() || std::isnan(joint.lower) ||
          std::isnan(joint.upper) || !std::isfinite(joint.velocity) || std::isnan(joint.effort))
        fuzz::finding(target, "joint '" + joint.name + "' has a non-finite origin, axis or limit");
      if (joint.type != JointType::fixed && joint.index != actuated++)
        fuzz::finding(target, "joint '" + joint.name + "': actuated joints are not numbered in file order");
    }
    fuzz::accepted(target, description.name + ", " + std::to_string(links) + " links");
  });
  return 0;
}
