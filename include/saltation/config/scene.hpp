#pragma once
// A validated scene: everything a run needs, in SI units unless a field says otherwise.
// load_scene() checks every key once against the schema (config/schema.hpp); the engine trusts a Scene
// afterwards. The initializers below are the keys' defaults (the schema reads them, docs/model.md cites them).
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "saltation/physics/basset.hpp"
#include "saltation/physics/bed.hpp"
#include "saltation/physics/pocket.hpp"
#include "saltation/physics/collision.hpp"
#include "saltation/physics/drag.hpp"
#include "saltation/numerics/histogram.hpp"

namespace saltation {

struct Sediment {
  double diameter = 0.5e-3;  // D, m
  double density = 2650.0;   // rho_s, kg/m^3
  GrainShape shape;          // Corey shape factor and Powers roundness (read by forces.drag = "camenen" only)
};

struct Fluid {
  double density = 1000.0;               // rho, kg/m^3
  double kinematic_viscosity = 1.0e-6;   // nu, m^2/s
  double gravity = 9.81;                 // g, m/s^2
};

enum class Profile { LogLaw, Uniform };
enum class Turbulence { None, NezuNakagawa };  // near-bed fluctuations (physics/turbulence.hpp)

struct Flow {
  Profile profile = Profile::LogLaw;
  double velocity = 0.0;          // uniform profile only, m/s
  double shear_velocity = 0.0;    // u*, m/s; given, or derived from the transport stage
  std::optional<double> transport_stage;  // tau*/tau*c when the flow was given that way
  double critical_shields = 0.0;  // tau*c: given, or from the Shields curve (docs/model.md)
  bool critical_shields_from_curve = false;
  double roughness_height = 0.0;  // k_s, m (default: D)
  double zero_plane_depth = 0.0;  // distance of the log law's zero plane below the bed crest, m (default 0.25 k_s)
  double depth = 0.1;             // water depth H above the bed crest, m
  double karman = 0.41;           // von Karman constant of the log law
  double bed_slope = 0.0;         // S = sin(beta), beta the bed's downstream slope; x runs along the bed
  Turbulence turbulence = Turbulence::None;
};

enum class LiftLaw { WibergSmith, None };
enum class BassetMode { Off, On, Auto };

struct Forces {
  DragLaw drag = DragLaw::Standard;
  LiftLaw lift = LiftLaw::WibergSmith;
  double lift_coefficient = 0.2;         // C_L
  double added_mass_coefficient = 0.5;   // C_m
  BassetMode basset = BassetMode::Off;
  HistoryKernel basset_kernel = HistoryKernel::MeiAdrian;  // the history kernel `basset` on/auto uses
};

// What happens to a grain whose rebound does not continue saltation.
enum class FailurePolicy {
  Reentrain,  // counted as a deposition; the grain restarts from the initial takeoff velocity
  Stop,       // the grain stops; its remaining hops are not simulated
};

// How a grain at rest after a deposition leaves the bed again (ensemble/entrainment.hpp).
enum class EntrainmentLaw {
  Fixed,      // at ensemble.takeoff_velocity_ustar, at once (van Rijn 1984)
  Turbulent,  // when the fluid seen at rest exceeds the threshold and lifts, with its velocity (docs/model.md)
  MomentBalance,  // rests in a pocket, rolls out by the moment balance about its pivot, rolls (ensemble/rolling.hpp)
};

// How a rest in a pocket (bed.entrainment = moment-balance) samples the fluid (docs/model.md, "Pockets and rolling").
// A lift-off flight that falls back into the pocket it left (moment-balance, random bed): part of the rest (the
// grain rocked in its pocket; Diplas et al. 2008), or a hop as any other flight.
enum class PocketReturn { Rest, Hop };

enum class RestSampling {
  QuasiStationary,  // explicitly until the fluid's state has forgotten the rest's start, then the first exit
  Explicit,         // every sample tested until the grain moves
};

struct BedCollision {
  // restitution, friction, friction law, mass ratio, entrainment limit (in m/s here). e = 0.75 and f = 0.1 with
  // the Coulomb law: natural sand and gravel in water (docs/model.md "Defaults and their sources"); the
  // paper's figure values e = 1, f = 0 are what `saltation bed` defaults to.
  // The random bed (bed.geometry) and moment-balance entrainment: grains rest, roll and lift off from pockets of a
  // bed of random elevations (docs/model.md "Bed geometry", "Pockets and rolling").
  BedLaw law{{0.75, 0.1, FrictionLaw::Coulomb}, 500.0, 0.0, CollisionAnglePdf::Uniform, {BedGeometryKind::Random}};
  FailurePolicy on_failure = FailurePolicy::Reentrain;
  EntrainmentLaw entrainment = EntrainmentLaw::MomentBalance;
  double max_rest_time = 1.0e4;  // D/u*: a grain at rest longer stays there (key: bed.max_rest_time_D_ustar)
  // bed.entrainment = moment-balance: the pockets' pivot angles (bed.pivot_angle_*_deg), the rolling resistance
  // and the fluctuation, in standard deviations, at which the median pocket balances at tau*c (docs/model.md).
  PocketLaw pocket{60.0, 10.0, 10.0, 85.0};
  double rolling_friction = 0.05;
  double threshold_sigmas = 3.0;
  RestSampling rest_sampling = RestSampling::QuasiStationary;
  PocketReturn pocket_return = PocketReturn::Rest;
};

enum class GrainCollisionMode { None, MeanForce, Stochastic };

struct GrainCollisions {
  GrainCollisionMode mode = GrainCollisionMode::None;
  double concentration = 0.0;      // volume concentration C near the bed
  ContactLaw contact{0.9, 0.1, FrictionLaw::Coulomb};
  double relative_speed = 0.0;     // mean relative speed |V| of eq 2, m/s (default: u*)
};

struct EnsembleSpec {
  std::uint64_t grains = 1000;
  std::uint64_t hops = 50;         // recorded hops per grain
  std::uint64_t burn_in = 5;       // hops discarded before recording
  std::uint64_t seed = 1;
  std::array<double, 2> takeoff_velocity{2.0, 2.0};  // first hop and re-entrainment, in u* (key: ..._ustar)
};

// The flight integrator's Runge-Kutta pair (docs/flight.md).
enum class StepperKind { DormandPrince, Tsitouras, Verner };
const char* to_string(StepperKind kind);

struct IntegratorSpec {
  StepperKind stepper = StepperKind::DormandPrince;
  double rtol = 3e-6;  // every mean of the default scene within 0.1 SE of rtol 1e-9 (docs/performance.md)
  double atol = 3e-9;  // on the state scaled by D and u* (docs/model.md); 1e-3 rtol, as the benchmark measured
  std::uint64_t max_steps = 100000;   // per hop
  double max_hop_time = 1000.0;  // per hop, in D/u* (key: integrator.max_hop_time_D_ustar)
  int lanes = 0;  // grains per SIMD vector in ensemble runs: 1, 2, 4 or 8; 0 = the widest the CPU has
};

struct Scene {
  Sediment sediment;
  Fluid fluid;
  Flow flow;
  Forces forces;
  BedCollision bed;
  GrainCollisions grain_collisions;
  EnsembleSpec ensemble;
  IntegratorSpec integrator;
  // Keyed by quantity: length, height, duration, takeoff_angle, incidence_angle, collision_angle, velocity.
  // load_scene() fills every quantity.
  std::map<std::string, HistogramSpec> histograms;
  // Quantities whose histograms.Q.max is "auto": the run sets their max from a pilot run (ensemble/pilot.hpp).
  std::set<std::string> histogram_auto_max;
  std::string source_text;  // the scene file as given, with --set overrides appended as comments
  std::set<std::string> given_keys;  // schema keys the file or a --set gave; the rest took their defaults
};

}  // namespace saltation

namespace saltation {

// Parses and validates a TOML scene; `overrides` are "section.key=value" strings applied first.
// Throws InputError naming the offending key and its allowed range. `origin` names the source in messages.
Scene parse_scene(const std::string& toml_text, const std::vector<std::string>& overrides,
                  const std::string& origin = "scene");
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// A TOML document with every schema key that applies and the value the scene uses (after --set); it loads
// again (for a scene parse_scene built) to a scene with the same resolved text (config/schema.hpp). Output
// files store it as the root attribute scene_resolved.
std::string resolved_scene_toml(const Scene& scene);

}  // namespace saltation
