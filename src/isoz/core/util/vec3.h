// The point type of the decoder's plain arrays.
#pragma once

#include <array>

namespace isoz {

using Vec3 = std::array<double, 3>;

}  // namespace isoz
