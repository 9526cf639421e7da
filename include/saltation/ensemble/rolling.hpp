#pragma once
// A grain on the bed under bed.entrainment = moment-balance (docs/model.md, "Pockets and rolling"): at rest in a
// pocket, rolling out of it about its pivot, from pocket to pocket, until it lifts off or stays at rest.
//
// The centre moves on the arc of radius D about the pivot grain's centre: beta, the angle of the centre from the
// vertical over the pivot, falls from the pocket's pivot angle phi to 0 at the top (1-DOF). Along the arc
//   (s + C_m + 2/5 s) dv/dt = F . t - mu_r N,   N = -(s + C_m) v^2 / D - F . n   (the normal reaction),
// t = (cos beta, sin beta), n = (-sin beta, cos beta), F the drag and Wiberg-Smith lift of the fluid seen at the
// centre (times the exposure), minus the submerged weight; 2/5 s is the rotation of a sphere rolling on an equal
// one. At rest, the grain moves when F . t > mu_r N: the moment balance about the pivot (Wiberg & Smith 1987)
// under the instantaneous fluid (Diplas et al. 2008: the fluid must push long enough to lift the centre over the
// pivot, which the integration of the arc decides). N < 0 while rising: the grain lifts off with its velocity. Past
// the top, the descent into the next pocket (phi' drawn) is an energy balance, and the grain meets the next
// pivot grain: the velocity along the new arc is kept, the normal part rebounds with bed.restitution and lifts
// the grain off if it clears the rim (v_y^2 >= 2 g' (1 - cos phi') D, g' with the added mass), else it is lost.
// Units: lengths D, velocities U = u* / turbulence.shear (u* without turbulence), times D / U.
#include <cstdint>
#include <optional>
#include <vector>

#include "saltation/config/scene.hpp"
#include "saltation/core/vec.hpp"
#include "saltation/numerics/random.hpp"
#include "saltation/physics/flow.hpp"
#include "saltation/physics/turbulence.hpp"

namespace saltation {

// The state on the arc, in the units above. On the random bed the pivot grain is bed sphere `sphere` of the bed
// `key` (bed_row.hpp) and its centre is `base` D above the regular row's (-1/2); on the regular bed base = 0.
struct ArcState {
  double pivot;        // phi of the pocket, radians
  double beta;         // in [0, phi]
  double speed = 0.0;  // along the arc, >= 0 downstream
  double base = 0.0;
  std::int64_t sphere = 0;
  std::uint64_t key = 0;
};

// Where the pocket a landing grain settles in lies: on the random bed, its pivot grain (sphere `sphere` of `key`).
struct PocketSite {
  std::uint64_t key = 0;
  std::int64_t sphere = 0;
};

// A continuous motion on the bed, between a rest or landing and a rest or lift-off.
struct RollingStep {
  double length = 0.0;    // D: the pockets crossed (the bed's spacing D)
  double duration = 0.0;  // s
};

// What a grain did on the bed, from a landing (or a rest) to its lift-off or its last rest.
struct BedPhase {
  bool lifted_off = false;  // false: still at rest after bed.max_rest_time_D_ustar (it stays there)
  Vec2 velocity{0, 0};      // m/s: at the lift-off
  double rest_time = 0.0;   // s at rest in pockets
  bool rested = false;      // came to rest at least once
  std::vector<RollingStep> steps;
  ArcState end{0.0, 0.0};   // the state on the arc at the lift-off or the last rest
};

class PocketBed {
 public:
  PocketBed(const Scene& scene, const OpenChannelTurbulence* turbulence);

  // A grain that landed with rebound velocity `rebound` (m/s, of the splash): draws the next pocket's pivot angle.
  // nullopt when the rebound continues (`continues`) and clears that pocket's rim (the grain saltates on); else
  // the grain's state in that pocket (pivot grain at `site` on the random bed), at the rebound velocity's
  // component along its arc.
  std::optional<ArcState> settles(const Vec2& rebound, bool continues, const PocketSite& site, Engine& engine) const;
  // The centre of a grain on the arc `s`, unit D, in the frame of bed_row.hpp's spheres (random bed) or of a pivot
  // at (0, -1/2): over the pivot, and out of the upstream grain's contact circle (a pocket deeper than the row's
  // own stands for the bed's grains beside the row, which the 2-D row does not hold).
  Vec2 centre(const ArcState& s) const;
  // The bed phase from `state`; times from 0 within `fluid`'s current interval (the landing), left re-based on
  // the lift-off.
  BedPhase run(ArcState state, FluidPath& fluid, Engine& engine) const;

  // The fluid force per unit rho V (drag, lift and (1 + C_m) Du_f/Dt times the exposure, minus the submerged
  // weight) on a grain with centre at height y (D above the crest) and velocity v, in the fluid state `sample` of a
  // path changing at `rate` (turbulent flows): the flight's force on the exposed grain.
  Vec2 force(double y, const Vec2& v, const FluidSample& sample, const FluidSample& rate) const;
  // Whether a vertical velocity v_y (m/s) lifts the centre over a rim `rim` D high against the weight.
  bool clears(double v_y, double rim) const { return v_y > 0.0 && v_y * v_y >= 2.0 * free_gravity_si_ * rim; }
  // Kinetic plus potential energy per unit rho V on the arc (units above), which the motion never gains in still
  // fluid.
  double energy(const ArcState& s) const;
  double exposure() const { return exposure_; }
  double velocity_scale() const { return velocity_scale_; }
  double time_scale() const { return time_scale_; }

 private:
  struct Motion;  // one bed phase's integration (rolling.cpp)
  // The mean flow at a centre height y: at the centre, the top and the bottom, and sigma_u there over at y.
  struct Profiles {
    double u, top, bottom, ratio_top = 0.0, ratio_bottom = 0.0;
  };
  Profiles profiles(double y) const;
  Vec2 force(const Profiles& p, const Vec2& v, const Vec2& u_prime, const Vec2& fluid_accel) const;
  double mean_velocity(double y) const;
  double calibrated_exposure(const Scene& scene) const;

  // The height of bed sphere `sphere`'s centre above the regular row's, D: 0 on the regular bed.
  double pivot_base(std::uint64_t key, std::int64_t sphere) const;

  std::optional<OpenChannelTurbulence> turbulence_;
  std::optional<LogLawFlow> log_law_;
  double uniform_velocity_ = 0.0;  // the uniform profile's (no log law)
  DragLaw drag_;
  double reynolds_, lift_, weight_, free_mass_, rolling_mass_, friction_, fluid_accel_ = 0.0, exposure_ = 1.0;
  BedLaw bed_law_;
  PocketLaw pocket_;
  BedGeometry geometry_;
  double max_rest_, velocity_scale_, time_scale_, free_gravity_si_;
  RestSampling rest_sampling_;
};

}  // namespace saltation
