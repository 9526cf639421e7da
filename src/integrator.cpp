#include "saltation/integrator.hpp"

namespace saltation {

const char* to_string(StepperKind kind) {
  return kind == StepperKind::DormandPrince ? "dormand-prince" : "odeint-dopri5";
}

}  // namespace saltation
