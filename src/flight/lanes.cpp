#include "saltation/flight/lanes.hpp"

namespace saltation::flight {

std::string lane_support(const FlightSetup& m) {
  const Scene& s = m.scene;
  if (s.integrator.stepper != StepperKind::DormandPrince) return std::string("stepper ") + to_string(s.integrator.stepper) + " not vectorised";
  if (m.stochastic) return "stochastic grain collisions not vectorised";
  if (m.bed_contact) return "landing-position not vectorised";
  return "";
}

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

std::unique_ptr<LaneRunner> make_lane_runner(const FlightSetup& m, int width, std::string& why) {
  why = lane_support(m);
  if (!why.empty()) return nullptr;
  std::unique_ptr<LaneRunner> runner;
  switch (width) {
    case 8: runner = make_lane_runner_8(m); break;
    case 4: runner = make_lane_runner_4(m); break;
    case 2: runner = make_lane_runner_2(m); break;
    default: runner = make_lane_runner_1(m); break;
  }
  if (!runner) why = "terms not vectorised";
  return runner;
}

}  // namespace saltation::flight
