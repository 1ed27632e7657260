// One vector type for 2-D and 3-D. 2-D runs keep z = 0: adding +0.0 never
// changes a double, so every formula gives the same bits as a 2-D one, and
// one code path serves m = 2 and m = 3.
#pragma once

#include <Eigen/Core>

namespace flocktrack {

using Vec = Eigen::Vector3d;
using Mat = Eigen::Matrix3d;

}  // namespace flocktrack
