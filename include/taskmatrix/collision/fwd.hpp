#pragma once
/// \file fwd.hpp
/// Forward declarations of the FCL adapter, so robot traits can name its policies without
/// pulling in FCL.

namespace taskmatrix::collision {
template <class R>
class CollisionModel;
}  // namespace taskmatrix::collision
