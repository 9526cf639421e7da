#include "saltation/flight/runner.hpp"

#include <fmt/format.h>

#include "saltation/core/errors.hpp"

namespace saltation::flight {

int widest_lanes() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) return 8;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return 4;
  return 2;
#else
  return 1;
#endif
}

const char* lane_isa(int width) {
  switch (width) {
    case 8: return "avx512";
    case 4: return "avx2";
    case 2: return "sse2";
    default: return "scalar";
  }
}

namespace {
using Make = std::unique_ptr<LaneRunner> (*)(const FlightSetup&);
struct WidthRunners {
  int width;
  Make dormand_prince, tsitouras, verner;
};
#define SALTATION_RUNNERS(W) {W, make_runner_dormand_prince_##W, make_runner_tsitouras_##W, make_runner_verner_##W}
constexpr WidthRunners kRunners[] = {SALTATION_RUNNERS(1), SALTATION_RUNNERS(2), SALTATION_RUNNERS(4),
                                     SALTATION_RUNNERS(8)};
#undef SALTATION_RUNNERS
}  // namespace

std::unique_ptr<LaneRunner> make_lane_runner(const FlightSetup& m, int width) {
  if (width > widest_lanes())
    throw InputError(fmt::format("integrator.lanes = {}: this CPU runs at most {} lanes ({})", width, widest_lanes(),
                                 lane_isa(widest_lanes())));
  for (const WidthRunners& r : kRunners)
    if (r.width == width) {
      switch (m.scene.integrator.stepper) {
        case StepperKind::Tsitouras: return r.tsitouras(m);
        case StepperKind::Verner: return r.verner(m);
        case StepperKind::DormandPrince: break;
      }
      return r.dormand_prince(m);
    }
  throw InputError(fmt::format("integrator.lanes = {}: the widths are 1, 2, 4 and 8 (0: the widest)", width));
}

}  // namespace saltation::flight
