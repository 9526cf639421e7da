#pragma once
#include <type_traits>

#include "saltation/flight/terms/term.hpp"
#include "saltation/flight/turbulent_flow.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// Wiberg-Smith lift (3/4) C_L (u_r,top^2 - u_r,bottom^2) y, u_r taken at y +- D/2
// (with turbulence, the centre's fluctuation seen scaled by sigma_u there over sigma_u at the centre).
struct WibergSmithLift : Memoryless {
  static constexpr const char* name = "lift";
  static void select(const Scene& scene, ForceSelection& selection);
  static bool active(const FlightSetup& m) { return m.selection.lift; }
  template <class FlowT>
  static constexpr bool fits = !std::is_same_v<FlowT, UniformFlow>;  // zero in uniform flow

  double lift;
  explicit WibergSmithLift(const Params& p) : lift(p.lift) {}
  template <class P, class T>
  [[gnu::always_inline]] void add(const P& p, T&, T& ay) const {
    T top, bottom;
    streamwise_pair(p.flow, p.y, p.u_prime, top, bottom);
    top = top - p.u;
    bottom = bottom - p.u;
    ay += lift * (top * top - bottom * bottom);
  }
};

// Magnus: reported (always off), never part of the right-hand side.
struct Magnus {
  static constexpr const char* name = "magnus";
  static void select(const Scene& scene, ForceSelection& selection);
};

SALTATION_ISA_END
}  // namespace saltation::flight
