#include "saltation/flow.hpp"

#include <algorithm>
#include <cmath>

namespace saltation {

double LogLawFlow::velocity(double y) const {
  const double z = std::min(y, top) + zero_plane;
  return z > 0.0 ? shear * inv_kappa * std::log1p(z / z0) : 0.0;
}

double LogLawFlow::gradient(double y) const {
  const double z = y + zero_plane;
  return (z > 0.0 && y < top) ? shear * inv_kappa / (z + z0) : 0.0;
}

LogLawFlow make_log_law(const Scene& s, double velocity_scale) {
  const double D = s.sediment.diameter;
  const double ks = s.flow.roughness_height > 0.0 ? s.flow.roughness_height : D;
  return LogLawFlow{s.flow.shear_velocity / velocity_scale, 1.0 / s.flow.karman, ks / 30.0 / D,
                    s.flow.zero_plane_depth / D, s.flow.depth / D};
}

}  // namespace saltation
