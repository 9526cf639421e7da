#pragma once
#include "saltation/flight/terms/term.hpp"

namespace saltation::flight {
SALTATION_ISA_BEGIN

// -(s - 1) G y: always on.
struct SubmergedWeight : Memoryless {
  static constexpr const char* name = "submerged weight";
  static void select(const Scene& scene, ForceSelection& selection);
  static bool active(const FlightSetup&) { return true; }

  double weight;
  explicit SubmergedWeight(const Params& p) : weight(p.weight) {}
  template <class P, class T>
  [[gnu::always_inline]] void add(const P&, T&, T& ay) const {
    ay -= weight;
  }
};

SALTATION_ISA_END
}  // namespace saltation::flight
