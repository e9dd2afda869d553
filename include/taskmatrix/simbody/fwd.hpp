#pragma once
/// \file fwd.hpp
/// Forward declarations of the Simbody adapter, so robot traits can name its policies without
/// pulling in Simbody.

namespace taskmatrix::simbody {
template <class R>
class DynamicModel;
}  // namespace taskmatrix::simbody
