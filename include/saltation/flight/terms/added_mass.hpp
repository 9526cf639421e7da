#pragma once
#include "saltation/flight/terms/term.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// Pressure gradient and added mass in the form of Auton, Hunt & Prud'homme (1988) (Maxey & Riley 1983 with
// Auton's added-mass correction): C_m on the left of eq 14 (in Params::inv_mass) and (1 + C_m) Du_f/Dt on the
// right, Du_f/Dt the fluid acceleration along the FLUID path. The steady, parallel mean flow has Du/Dt = 0, so the
// term exists only for a turbulent flow, where Du_f/Dt is the rate of the fluctuation seen (docs/model.md).
struct FluidAcceleration : Memoryless {
  static constexpr const char* name = "added mass";
  static void select(const Scene& scene, ForceSelection& selection);
  static bool active(const FlightSetup& m) { return m.params.fluid_accel != 0.0; }
  template <class FlowT>
  static constexpr bool fits = is_turbulent_v<FlowT>;  // zero in a steady mean flow

  static constexpr bool has_sample_jump = true;  // Du_f/Dt jumps with the path's rate at a fluid sample

  double coefficient;
  explicit FluidAcceleration(const Params& p) : coefficient(p.fluid_accel) {}
  bool sample_jumps() const { return true; }
  template <class P, class T>
  void sample_jump(const P& p, T& ax, T& ay) const {
    add(p, ax, ay);
  }
  template <class P, class T>
  [[gnu::always_inline]] void add(const P& p, T& ax, T& ay) const {
    ax += coefficient * p.afx;
    ay += coefficient * p.afy;
  }
};

SALTATION_ISA_END
}  // namespace saltation::flight
