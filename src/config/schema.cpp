// The scene schema: the one table of scene keys (config/schema.hpp), and the cross-key validators.
#include "saltation/config/schema.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <fmt/format.h>

#include "saltation/config/derived.hpp"
#include "saltation/config/quantities.hpp"
#include "saltation/core/format.hpp"

namespace saltation {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Range positive() { return {0.0, inf, true, false}; }
Range non_negative() { return {0.0, inf, false, false}; }
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range open(double lo, double hi) { return {lo, hi, true, true}; }
Range positive_up_to(double hi) { return {0.0, hi, true, false}; }

// Builders: `field` is a generic lambda returning the Scene member the key is stored in.
template <class Field>
SceneKey number(std::string path, std::string unit, Range range, std::string doc, Field field) {
  SceneKey k;
  k.path = std::move(path), k.unit = std::move(unit), k.range = range, k.doc = std::move(doc);
  k.store = [field](Scene& s, const KeyValue& v) { field(s) = std::get<double>(v); };
  k.value = [field](const Scene& s) -> std::optional<KeyValue> { return KeyValue(field(s)); };
  return k;
}

template <class Field>
SceneKey integer(std::string path, std::int64_t lo, std::int64_t hi, std::string doc, Field field) {
  SceneKey k;
  k.path = std::move(path), k.type = KeyType::Integer, k.min_integer = lo, k.max_integer = hi, k.doc = std::move(doc);
  k.store = [field](Scene& s, const KeyValue& v) {
    field(s) = static_cast<std::decay_t<decltype(field(s))>>(std::get<std::int64_t>(v));
  };
  k.value = [field](const Scene& s) -> std::optional<KeyValue> {
    return KeyValue(static_cast<std::int64_t>(field(s)));
  };
  return k;
}

template <class E, class Field>
SceneKey choice(std::string path, std::vector<std::pair<std::string, E>> options, std::string doc, Field field) {
  SceneKey k;
  k.path = std::move(path), k.type = KeyType::Choice, k.doc = std::move(doc);
  for (const auto& o : options) k.choices.push_back(o.first);
  k.store = [options, field](Scene& s, const KeyValue& v) {
    for (const auto& o : options)
      if (o.first == std::get<std::string>(v)) field(s) = o.second;
  };
  k.value = [options, field](const Scene& s) -> std::optional<KeyValue> {
    for (const auto& o : options)
      if (o.second == field(s)) return KeyValue(o.first);
    return std::nullopt;
  };
  return k;
}

SceneKey derived(SceneKey k, std::string note, std::function<void(Scene&)> derive) {
  k.default_note = std::move(note);
  k.derive = std::move(derive);
  return k;
}

SceneKey no_default(SceneKey k, std::string note, KeyValue example) {
  k.has_default = false;
  k.default_note = std::move(note);
  k.example = std::move(example);
  return k;
}

SceneKey applies_when(SceneKey k, std::function<bool(const Scene&)> applies) {
  auto value = k.value;
  k.value = [value, applies](const Scene& s) { return applies(s) ? value(s) : std::nullopt; };
  return k;
}

const std::vector<std::pair<std::string, FrictionLaw>> friction_laws = {{"paper", FrictionLaw::Paper},
                                                                        {"coulomb", FrictionLaw::Coulomb}};

void grain_and_fluid_keys(std::vector<SceneKey>& keys) {
  keys.push_back(number("sediment.diameter", "m", closed(1e-6, 10.0),
                        "grain diameter D; below 1 um Brownian and colloidal forces (not modelled) rule, above 10 m no "
                        "flow moves a grain as bedload",
                        [](auto& s) -> auto& { return s.sediment.diameter; }));
  keys.push_back(number("sediment.density", "kg/m^3", positive_up_to(3e4),
                        "grain density rho_s (> fluid.density); quartz; the densest solid (osmium) is 22,590",
                        [](auto& s) -> auto& { return s.sediment.density; }));
  keys.push_back(number("sediment.shape_factor", "", closed(0.2, 1.0),
                        "Corey shape factor S_f = c / sqrt(a b) of the grain's axes a >= b >= c (read by forces.drag = "
                        "camenen); 0.7: natural sand (Camenen 2007); 1: a sphere; natural grains lie above about 0.2 "
                        "(Dietrich 1982)",
                        [](auto& s) -> auto& { return s.sediment.shape.corey; }));
  keys.push_back(number("sediment.roundness", "", closed(0.0, 6.0),
                        "Powers roundness P of the grain (read by forces.drag = camenen): 6 perfectly rounded, lower "
                        "more angular; 3.5: natural sand (Camenen 2007)",
                        [](auto& s) -> auto& { return s.sediment.shape.powers; }));
  keys.push_back(number("fluid.density", "kg/m^3", closed(1e-3, 2e4),
                        "fluid density rho; water; from a thin gas (Mars' air 0.02) to liquid metals (mercury 13,534)",
                        [](auto& s) -> auto& { return s.fluid.density; }));
  keys.push_back(number("fluid.kinematic_viscosity", "m^2/s", closed(1e-8, 10.0),
                        "kinematic viscosity nu; water at 20 C; liquid metals are ~1e-7, above 10 (pitch, lava) "
                        "nothing saltates",
                        [](auto& s) -> auto& { return s.fluid.kinematic_viscosity; }));
  keys.push_back(number("fluid.gravity", "m/s^2", closed(1e-4, 1e3),
                        "gravitational acceleration g; from a comet's (~1e-4) to 100 g of a centrifuge",
                        [](auto& s) -> auto& { return s.fluid.gravity; }));
}

double reduced_gravity(const Scene& s) {
  return submerged_specific_gravity(s.sediment.density, s.fluid.density) * s.fluid.gravity;
}

void flow_keys(std::vector<SceneKey>& keys) {
  keys.push_back(choice<Profile>("flow.profile", {{"log-law", Profile::LogLaw}, {"uniform", Profile::Uniform}},
                                 "velocity profile: rough-bed log law, or uniform = flow.velocity (for verification)",
                                 [](auto& s) -> auto& { return s.flow.profile; }));
  keys.push_back(no_default(
      applies_when(number("flow.velocity", "m/s", closed(0.0, 1e3), "fluid velocity of the uniform profile; at most 1000 m/s "
                          "(about the speed of sound in air: no river or wind is faster)",
                          [](auto& s) -> auto& { return s.flow.velocity; }),
                   [](const Scene& s) { return s.flow.profile == Profile::Uniform; }),
      "required with profile = \"uniform\", not allowed with \"log-law\"", 0.3));
  // Before the shear velocity and the transport stage: u* from the stage needs tau*c.
  SceneKey tau_c = derived(
      number("flow.critical_shields", "", open(0.0, 1.0), "critical Shields number tau*c",
             [](auto& s) -> auto& { return s.flow.critical_shields; }),
      "Soulsby & Whitehouse (1997) curve of D*", [](Scene& s) {
        const double R = submerged_specific_gravity(s.sediment.density, s.fluid.density);
        s.flow.critical_shields = critical_shields_soulsby_whitehouse(
            dimensionless_diameter(s.sediment.diameter, R, s.fluid.gravity, s.fluid.kinematic_viscosity));
        s.flow.critical_shields_from_curve = true;
      });
  auto store_tau_c = tau_c.store;
  tau_c.store = [store_tau_c](Scene& s, const KeyValue& v) {
    store_tau_c(s, v);
    s.flow.critical_shields_from_curve = false;
  };
  keys.push_back(tau_c);
  SceneKey u_star = no_default(number("flow.shear_velocity", "m/s", positive_up_to(100.0),
                                      "shear velocity u*; a hurricane's is a few m/s",
                                      [](auto& s) -> auto& { return s.flow.shear_velocity; }),
                               "exactly one of this and flow.transport_stage", 0.025);
  u_star.derive = [](Scene& s) {
    if (s.flow.transport_stage)
      s.flow.shear_velocity = std::sqrt(*s.flow.transport_stage * s.flow.critical_shields * reduced_gravity(s) *
                                        s.sediment.diameter);
  };
  u_star.resolved = [](const Scene& s) { return !s.flow.transport_stage.has_value(); };
  keys.push_back(u_star);
  SceneKey stage;
  stage.path = "flow.transport_stage";
  stage.range = positive_up_to(1e4);  // far above, every grain is in suspension
  stage.doc = "transport stage tau*/tau*c; sets u* = sqrt(stage tau*c R g D)";
  stage.store = [](Scene& s, const KeyValue& v) { s.flow.transport_stage = std::get<double>(v); };
  stage.value = [](const Scene& s) -> std::optional<KeyValue> {
    if (!s.flow.transport_stage) return std::nullopt;
    return KeyValue(*s.flow.transport_stage);
  };
  stage = no_default(stage, "exactly one of this and flow.shear_velocity", 2.5);
  stage.example_in_reference = true;
  keys.push_back(stage);
  keys.push_back(derived(number("flow.roughness_height", "m", positive_up_to(100.0),
                                "Nikuradse roughness k_s (z0 = k_s / 30); at most 100 m, larger than any bedform",
                                [](auto& s) -> auto& { return s.flow.roughness_height; }),
                         "D", [](Scene& s) { s.flow.roughness_height = s.sediment.diameter; }));
  keys.push_back(derived(number("flow.zero_plane_depth", "m", non_negative(),
                                "depth of the log law's zero plane below the bed crest (< flow.depth)",
                                [](auto& s) -> auto& { return s.flow.zero_plane_depth; }),
                         "0.25 k_s", [](Scene& s) { s.flow.zero_plane_depth = 0.25 * s.flow.roughness_height; }));
  keys.push_back(number("flow.depth", "m", positive_up_to(1e5),
                        "water depth H above the bed crest (> D); at most 100 km (the deepest ocean is 11 km; a "
                        "planetary boundary layer ~10 km)",
                        [](auto& s) -> auto& { return s.flow.depth; }));
  keys.push_back(number("flow.karman", "", closed(0.2, 0.6),
                        "von Karman constant kappa of the log law; measured 0.37-0.42 (kappa -> 0 makes the "
                        "turbulence's time scales vanish)",
                        [](auto& s) -> auto& { return s.flow.karman; }));
  keys.push_back(number("flow.bed_slope", "", closed(0.0, 0.5),
                        "bed slope S = sin(beta) (x along the bed, y normal to it): the full weight's streamwise "
                        "part rho_s V g S and the submerged weight's normal part times cos(beta); at most 0.5 (30 "
                        "degrees, about the angle of repose; steep gravel flumes run at a few per cent)",
                        [](auto& s) -> auto& { return s.flow.bed_slope; }));
  keys.push_back(choice<Turbulence>(
      "flow.turbulence", {{"none", Turbulence::None}, {"nezu-nakagawa", Turbulence::NezuNakagawa}},
      "near-bed velocity fluctuations seen by the grain (log law only): none, or Nezu & Nakagawa (1993) "
      "intensities with Thomson's (1987) well-mixed Langevin model",
      [](auto& s) -> auto& { return s.flow.turbulence; }));
}

void force_keys(std::vector<SceneKey>& keys) {
  keys.push_back(choice<DragLaw>(
      "forces.drag",
      {{"standard", DragLaw::Standard}, {"camenen", DragLaw::Camenen}, {"stokes", DragLaw::Stokes}, {"none", DragLaw::None}},
      "drag law: standard = Clift & Gauvin (1971) C_D(Re) of a sphere, smooth for the error control; camenen = "
      "Camenen (2007) C_D(Re) of a natural grain of sediment.shape_factor and sediment.roundness; stokes = 24/Re",
      [](auto& s) -> auto& { return s.forces.drag; }));
  keys.push_back(choice<LiftLaw>("forces.lift", {{"wiberg-smith", LiftLaw::WibergSmith}, {"none", LiftLaw::None}},
                                 "lift law: Wiberg & Smith (1985), from the velocity difference across the grain",
                                 [](auto& s) -> auto& { return s.forces.lift; }));
  keys.push_back(number("forces.lift_coefficient", "", closed(0.0, 10.0),
                        "lift coefficient C_L, at most 10 (measured values are 0.1-0.5); 0.2: Wiberg & Smith (1985), from their "
                        "reanalysis of Chepil's data",
                        [](auto& s) -> auto& { return s.forces.lift_coefficient; }));
  keys.push_back(number("forces.added_mass_coefficient", "", closed(0.0, 10.0),
                        "added-mass coefficient C_m, at most 10 (a sphere touching a wall has ~1); 0.5: a sphere "
                        "in potential flow",
                        [](auto& s) -> auto& { return s.forces.added_mass_coefficient; }));
  keys.push_back(choice<BassetMode>(
      "forces.basset", {{"off", BassetMode::Off}, {"on", BassetMode::On}, {"auto", BassetMode::Auto}},
      "Basset history force (auto: on when |F_B|/|F_D| >= 0.01 with the kernel of forces.basset_kernel, by "
      "default the finite-Re one of Mei & Adrian 1992)",
      [](auto& s) -> auto& { return s.forces.basset; }));
  keys.push_back(choice<HistoryKernel>(
      "forces.basset_kernel", {{"mei-adrian", HistoryKernel::MeiAdrian}, {"creeping", HistoryKernel::Creeping}},
      "history kernel: mei-adrian = Mei & Adrian (1992) finite-Re kernel at the settling Reynolds number "
      "(decays as t^-2); creeping = Basset's 1/sqrt(t)",
      [](auto& s) -> auto& { return s.forces.basset_kernel; }));
}

// The impact Stokes number per m/s of normal impact speed, (rho_s / rho) D / (9 nu), from the sediment and fluid
// keys (declared, so stored, before this one); only the stokes model reads it.
void set_stokes_per_speed(Scene& s) {
  s.bed.law.stokes_per_speed =
      s.sediment.density / s.fluid.density * s.sediment.diameter / (9.0 * s.fluid.kinematic_viscosity);
}

SceneKey restitution_model_key() {
  SceneKey k = choice<RestitutionModel>(
      "bed.restitution_model", {{"constant", RestitutionModel::Constant}, {"stokes", RestitutionModel::Stokes}},
      "constant: e = bed.restitution; stokes: e = bed.restitution exp(-35/St), St = (rho_s/rho) |v_n| D / (9 nu) "
      "of the normal impact speed (Legendre et al. 2006 fit to Joseph et al. 2001, Gondret et al. 2002)",
      [](auto& s) -> auto& { return s.bed.law.restitution_model; });
  const auto store = k.store;
  k.store = [store](Scene& s, const KeyValue& v) {
    store(s, v);
    set_stokes_per_speed(s);
  };
  return k;
}

// Whether the scene's flow has turbulent fluctuations. Looked up by name (the flow keys are declared apart).
bool turbulence_on(const Scene& s) {
  const SceneKey* key = find_key("flow.turbulence");
  const std::optional<KeyValue> v = key ? key->value(s) : std::nullopt;
  return v && std::get<std::string>(*v) != "none";
}

// The keys of bed.entrainment = moment-balance.
void pocket_keys(std::vector<SceneKey>& keys) {
  const std::string pivot = "pivot angle of a bed pocket (bed.entrainment = moment-balance): ";
  keys.push_back(number("bed.pivot_angle_mean_deg", "deg", closed(0.0, 90.0),
                        pivot + "mean of the normal it is drawn from per pocket; friction angles of grains of the "
                                "bed's size: Kirchner et al. 1990, Buffington et al. 1992 (docs/model.md)",
                        [](auto& s) -> auto& { return s.bed.pocket.mean_deg; }));
  keys.push_back(number("bed.pivot_angle_sd_deg", "deg", closed(0.0, 45.0), pivot + "standard deviation of that normal",
                        [](auto& s) -> auto& { return s.bed.pocket.sd_deg; }));
  keys.push_back(number("bed.pivot_angle_min_deg", "deg", open(0.0, 90.0), pivot + "lower truncation",
                        [](auto& s) -> auto& { return s.bed.pocket.min_deg; }));
  keys.push_back(number("bed.pivot_angle_max_deg", "deg", open(0.0, 90.0), pivot + "upper truncation",
                        [](auto& s) -> auto& { return s.bed.pocket.max_deg; }));
  keys.push_back(number("bed.rolling_friction", "", closed(0.0, 1.0),
                        "rolling resistance mu_r of a grain rolling over bed grains, a force mu_r N against the "
                        "motion (N the normal reaction; Ancey et al. 2008 model the bed's resistance to a moving "
                        "grain by such a Coulomb-like friction)",
                        [](auto& s) -> auto& { return s.bed.rolling_friction; }));
  keys.push_back(number("bed.threshold_sigmas", "", closed(0.0, 6.0),
                        "the streamwise fluctuation, in standard deviations above the mean, at which the moment "
                        "balance of the median pocket is neutral at tau*c (0: under the mean flow, Wiberg & Smith "
                        "1987; > 0: the overlap of fluid and grain distributions, Grass 1970)",
                        [](auto& s) -> auto& { return s.bed.threshold_sigmas; }));
  keys.push_back(choice<RestSampling>(
      "bed.rest_sampling", {{"quasi-stationary", RestSampling::QuasiStationary}, {"explicit", RestSampling::Explicit}},
      "how a rest in a pocket samples the fluid (every T_L/2): explicit = each sample tested until the grain moves; "
      "quasi-stationary = explicitly until 24 samples in a row lie below the tangent of the region where the grain "
      "moves, then the first sample over it drawn from the quasi-stationary exit of the AR(1) process (the same "
      "rests within statistical error, docs/model.md)",
      [](auto& s) -> auto& { return s.bed.rest_sampling; }));
  keys.push_back(choice<PocketReturn>(
      "bed.pocket_return", {{"rest", PocketReturn::Rest}, {"hop", PocketReturn::Hop}},
      "a lift-off whose flight falls back into the pocket it left (bed.entrainment = moment-balance, random bed): "
      "rest = the grain rocked in its pocket, no hop: its flight time joins the rest and /rolling/rocks counts it "
      "(a grain is entrained once it leaves its pocket, Diplas et al. 2008); hop = recorded as a hop",
      [](auto& s) -> auto& { return s.bed.pocket_return; }));
}

void entrainment_keys(std::vector<SceneKey>& keys) {
  keys.push_back(
      choice<EntrainmentLaw>(
          "bed.entrainment",
          {{"fixed", EntrainmentLaw::Fixed},
           {"turbulent", EntrainmentLaw::Turbulent},
           {"moment-balance", EntrainmentLaw::MomentBalance}},
          "restart after a deposition: fixed = at once at ensemble.takeoff_velocity_ustar (van Rijn 1984); "
          "turbulent = at the first fluid sample at rest with u > U(u*c) (Grass 1970) and v' > 0 (Nelson et al. "
          "1995), taking off with the fluid velocity; moment-balance = the grain rests in a pocket and rolls out "
          "when the fluid forces' moment about its pivot beats the submerged weight's (Wiberg & Smith 1987, Diplas "
          "et al. 2008), rolls from pocket to pocket and lifts off or stops; a rebound that cannot clear the next "
          "pocket's rim rolls or deposits (docs/model.md)",
          [](auto& s) -> auto& { return s.bed.entrainment; }));
  keys.push_back(number("bed.max_rest_time_D_ustar", "D/u*", positive(),
                        "longest rest of a deposited grain (bed.entrainment = turbulent); a grain still at rest then "
                        "stays there (counted as stayed_at_rest)",
                        [](auto& s) -> auto& { return s.bed.max_rest_time; }));
  pocket_keys(keys);
}

void bed_geometry_keys(std::vector<SceneKey>& keys) {
  SceneKey geometry = choice<BedGeometryKind>(
      "bed.geometry", {{"regular", BedGeometryKind::Regular}, {"random", BedGeometryKind::Random}},
      "the bed row: random = spheres at random elevations (bed.elevation_sd_D) and spacings (bed.spacing_jitter_D), "
      "the flight ending at its first contact with one; regular = touching spheres at one level (the paper's, "
      "section 4.1), the flight ending at the contact plane (docs/model.md \"Bed geometry\")",
      [](auto& s) -> auto& { return s.bed.law.geometry.kind; });
  keys.push_back(geometry);
  keys.push_back(number("bed.elevation_sd_D", "D", closed(0.0, 0.5),
                        "standard deviation sigma_b of the bed spheres' elevations (normal, truncated at 3 sigma_b; "
                        "bed.geometry = random); 0.2: the bed-elevation deviation of planar beds of uniform grains "
                        "as a roughness height (Coleman, Nikora & Aberle 2011), a modelling choice",
                        [](auto& s) -> auto& { return s.bed.law.geometry.elevation_sd; }));
  keys.push_back(number("bed.spacing_jitter_D", "D", closed(0.0, 0.45),
                        "half-width j of the uniform jitter of the bed spheres' streamwise positions about a spacing "
                        "of D (bed.geometry = random); 0.1, a modelling choice",
                        [](auto& s) -> auto& { return s.bed.law.geometry.spacing_jitter; }));
}

void bed_keys(std::vector<SceneKey>& keys) {
  keys.push_back(number("bed.restitution", "", closed(0.0, 1.0),
                        "restitution e of grain-bed impacts; 0.75: wet e rises from ~0 at impact Stokes number 10 to "
                        "~0.9 above 1000 (Joseph et al. 2001, Gondret et al. 2002), saltation impacts are at 1e2-1e4",
                        [](auto& s) -> auto& { return s.bed.law.contact.restitution; }));
  keys.push_back(restitution_model_key());
  keys.push_back(number("bed.friction", "", closed(0.0, kMaxFriction),
                        "friction f of grain-bed impacts, at most 10 (measured values are below 1.5); 0.1: sliding friction of "
                        "glass spheres 0.1-0.15 "
                        "(Foerster et al. 1994, Joseph & Hunt 2004)",
                        [](auto& s) -> auto& { return s.bed.law.contact.friction; }));
  keys.push_back(choice<FrictionLaw>("bed.friction_law", friction_laws,
                                     "coulomb: opposes sliding, capped, never gains energy; paper: J_t = f J_n (eqs 8, "
                                     "11), can gain energy",
                                     [](auto& s) -> auto& { return s.bed.law.contact.law; }));
  keys.push_back(choice<CollisionAnglePdf>(
      "bed.collision_angle_pdf",
      {{"uniform", CollisionAnglePdf::Uniform}, {"landing-position", CollisionAnglePdf::LandingPosition}},
      "p(alpha | Theta_in) at an impact: uniform on the admissible range (the paper's, section 4.1) or "
      "landing-position (landing point uniform over a bed period: the flight ends at its path's first contact "
      "with a bed sphere and alpha is that contact's; docs/flight.md)",
      [](auto& s) -> auto& { return s.bed.law.angle_pdf; }));
  bed_geometry_keys(keys);
  SceneKey mass = number("bed.mass_ratio", "", positive(),
                         "bed sphere mass / grain mass, inf for an immovable bed; 500: the paper's (section 4.2)",
                         [](auto& s) -> auto& { return s.bed.law.mass_ratio; });
  mass.type = KeyType::NumberOrInf;
  keys.push_back(mass);
  keys.push_back(number("bed.entrainment_limit", "m/s", non_negative(),
                        "rebound speed needed to continue saltating; 0: the paper's (section 4.3)",
                        [](auto& s) -> auto& { return s.bed.law.entrainment_limit; }));
  keys.push_back(choice<FailurePolicy>(
      "bed.on_failure", {{"reentrain", FailurePolicy::Reentrain}, {"stop", FailurePolicy::Stop}},
      "a grain that does not rebound: reentrain (counted, restarts by bed.entrainment) or stop",
      [](auto& s) -> auto& { return s.bed.on_failure; }));
  entrainment_keys(keys);
}

void grain_collision_keys(std::vector<SceneKey>& keys) {
  keys.push_back(choice<GrainCollisionMode>("grain_collisions.mode",
                                            {{"none", GrainCollisionMode::None},
                                             {"mean-force", GrainCollisionMode::MeanForce},
                                             {"stochastic", GrainCollisionMode::Stochastic}},
                                            "grain-grain collisions: none, mean-force (eq 16) or stochastic (Poisson "
                                            "collisions with the mean free time of eq 2)",
                                            [](auto& s) -> auto& { return s.grain_collisions.mode; }));
  // 0.74: the volume fraction of the densest packing of equal spheres.
  keys.push_back(number("grain_collisions.concentration", "", closed(0.0, 0.74),
                        "near-bed volume concentration C; below 1e-3 collisions are skipped (dilute)",
                        [](auto& s) -> auto& { return s.grain_collisions.concentration; }));
  keys.push_back(number("grain_collisions.restitution", "", closed(0.0, 1.0),
                        "restitution e of grain-grain collisions",
                        [](auto& s) -> auto& { return s.grain_collisions.contact.restitution; }));
  keys.push_back(number("grain_collisions.friction", "", closed(0.0, kMaxFriction),
                        "friction f of grain-grain collisions, at most 10 (as bed.friction)",
                        [](auto& s) -> auto& { return s.grain_collisions.contact.friction; }));
  keys.push_back(choice<FrictionLaw>("grain_collisions.friction_law", friction_laws,
                                     "tangential impulse law of grain-grain collisions (as bed.friction_law)",
                                     [](auto& s) -> auto& { return s.grain_collisions.contact.law; }));
  keys.push_back(derived(number("grain_collisions.relative_speed", "m/s", positive_up_to(1e3),
                                "mean relative speed |V| of eq 2 (mean free time), at most 1000 m/s (as flow.velocity)",
                                [](auto& s) -> auto& { return s.grain_collisions.relative_speed; }),
                         "u*", [](Scene& s) { s.grain_collisions.relative_speed = s.flow.shear_velocity; }));
}

void run_keys(std::vector<SceneKey>& keys) {
  const std::int64_t max = std::numeric_limits<std::int64_t>::max();
  keys.push_back(integer("ensemble.grains", 1, max, "number of grains", [](auto& s) -> auto& { return s.ensemble.grains; }));
  keys.push_back(integer("ensemble.hops", 1, max, "recorded hops per grain",
                         [](auto& s) -> auto& { return s.ensemble.hops; }));
  keys.push_back(integer("ensemble.burn_in", 0, max, "hops per grain discarded before recording",
                         [](auto& s) -> auto& { return s.ensemble.burn_in; }));
  keys.push_back(integer("ensemble.seed", 0, max, "random seed; the same seed gives the same results for any threads",
                         [](auto& s) -> auto& { return s.ensemble.seed; }));
  SceneKey takeoff;
  takeoff.path = "ensemble.takeoff_velocity_ustar", takeoff.type = KeyType::Pair, takeoff.unit = "u*";
  takeoff.range = closed(-kMaxTakeoffUstar, kMaxTakeoffUstar);
  takeoff.second = positive_up_to(kMaxTakeoffUstar);
  takeoff.doc = "[u_x, u_y] of the first hop and of re-entrained grains, in u* (u_y > 0); at most 1000 u* "
                "(grains take off at a few u*)";
  takeoff.store = [](Scene& s, const KeyValue& v) { s.ensemble.takeoff_velocity = std::get<std::array<double, 2>>(v); };
  takeoff.value = [](const Scene& s) -> std::optional<KeyValue> { return KeyValue(s.ensemble.takeoff_velocity); };
  keys.push_back(takeoff);
  keys.push_back(choice<StepperKind>(
      "integrator.stepper",
      {{"dormand-prince", StepperKind::DormandPrince}, {"tsitouras", StepperKind::Tsitouras},
       {"verner", StepperKind::Verner}},
      "Runge-Kutta pair: Dormand-Prince 5(4), Tsitouras 5(4) or Verner 6(5) (docs/flight.md; bench/bench_precision)",
      [](auto& s) -> auto& { return s.integrator.stepper; }));
  keys.push_back(number("integrator.rtol", "", open(0.0, 0.1), "relative tolerance of the step control",
                        [](auto& s) -> auto& { return s.integrator.rtol; }));
  keys.push_back(number("integrator.atol", "", open(0.0, 1.0),
                        "absolute tolerance, dimensionless: on the state scaled by D and u*",
                        [](auto& s) -> auto& { return s.integrator.atol; }));
  keys.push_back(integer("integrator.max_steps", 1, max, "accepted steps per hop before it ends as a step failure",
                         [](auto& s) -> auto& { return s.integrator.max_steps; }));
  keys.push_back(number("integrator.max_hop_time_D_ustar", "D/u*", positive(),
                        "flight time per hop before it counts as suspended, in D/u*",
                        [](auto& s) -> auto& { return s.integrator.max_hop_time; }));
  SceneKey lanes = integer("integrator.lanes", 0, 8,
                           "grains flown at once in SIMD lanes by `run`: 1 (the scalar engine), 2, 4 or 8, the same "
                           "bits for each; 0 = the widest the CPU has (8 AVX-512, 4 AVX2, 2 SSE2)",
                           [](auto& s) -> auto& { return s.integrator.lanes; });
  lanes.retired = {{-1, "the scalar engine is integrator.lanes = 1 (every width gives the same results)"}};
  keys.push_back(lanes);
}

// histograms.Q.{min,max,bins} for every recorded quantity Q, in the unit of Q. A Scene built in code may
// leave a histogram out: its value is then the quantity's default (histogram_spec).
SceneKey histogram_key(const HistogramQuantity& q, const char* part, std::string doc) {
  const std::string name = q.name, which = part;
  SceneKey k;
  k.path = "histograms." + name + "." + which, k.unit = q.units;
  k.doc = which == "bins" ? std::move(doc) : std::move(doc) + ", in the unit of Q (" + q.units + ")";
  const Quantity quantity = static_cast<Quantity>(&q - histogram_quantities().data());
  k.value = [quantity, name, which](const Scene& s) -> std::optional<KeyValue> {
    const HistogramSpec h = histogram_spec(s, quantity);
    if (which == "bins") return KeyValue(static_cast<std::int64_t>(h.bins));
    if (which == "max" && s.histogram_auto_max.count(name)) return KeyValue(std::string("auto"));
    return KeyValue(which == "min" ? h.min : h.max);
  };
  k.store = [name, which](Scene& s, const KeyValue& v) {
    HistogramSpec& h = s.histograms.at(name);
    if (which == "bins") h.bins = static_cast<std::uint32_t>(std::get<std::int64_t>(v));
    else if (std::holds_alternative<std::string>(v)) s.histogram_auto_max.insert(name);  // "auto"
    else (which == "min" ? h.min : h.max) = std::get<double>(v);
  };
  if (which == "bins") k.type = KeyType::Integer, k.min_integer = 1, k.max_integer = 1000000, k.unit.clear();
  if (which == "max") k.type = KeyType::NumberOrAuto;
  return k;
}

void histogram_keys(std::vector<SceneKey>& keys) {
  for (const HistogramQuantity& q : histogram_quantities()) {
    const std::string name = q.name;
    keys.push_back(histogram_key(q, "min", "lower edge of the " + name + " histogram"));
    SceneKey max = histogram_key(q, "max", "upper edge of the " + name + " histogram (bins are [min, max))");
    max.doc += "; \"auto\": from a pilot run, min + 1.5 x (its 99.9 % quantile - min) rounded up (docs/running.md)";
    if (name == to_string(Quantity::Duration))
      max = derived(max, "20 D/u*, to fit sand and gravel alike", [name](Scene& s) {
        s.histograms.at(name).max = 20.0 * s.sediment.diameter / s.flow.shear_velocity;
      });
    keys.push_back(max);
    keys.push_back(histogram_key(q, "bins", "number of equal bins of the " + name + " histogram"));
  }
}

std::optional<Violation> violation(const std::string& key, const std::string& message) {
  return Violation{key, message};
}

bool given(const Scene& s, const char* key) { return s.given_keys.count(key) > 0; }

// Bins that Histogram can place values in: (max - min) x bins must not overflow (edge k is
// min + (max - min) k / bins, all finite), and each bin must be wider than 1e-12 of the edges' magnitude, so
// that its edges are distinct doubles far from rounding.
std::optional<Violation> histogram_bins_violation(const Scene& s) {
  constexpr double kLeastRelativeWidth = 1e-12;
  for (const HistogramQuantity& q : histogram_quantities()) {
    const HistogramSpec h = s.histograms.at(q.name);
    const std::string p = std::string("histograms.") + q.name;
    if (s.histogram_auto_max.count(q.name) || !(h.max > h.min)) continue;  // auto, or histogram_max_above_min's
    if (!std::isfinite((h.max - h.min) * h.bins))
      return violation(p + ".max", "(" + p + ".max - " + p + ".min) x " + p + ".bins must be at most " +
                                       format_number(std::numeric_limits<double>::max()) +
                                       " (every bin edge finite), got min = " + format_number(h.min) +
                                       ", max = " + format_number(h.max) + ", bins = " + std::to_string(h.bins));
    const double magnitude = std::max(std::abs(h.min), std::abs(h.max));
    const double least = h.bins * kLeastRelativeWidth * magnitude;
    if (!(h.max - h.min > least))
      return violation(p + ".max", fmt::format("{0}.max - {0}.min must be > {1:.3g} ({2} bins, each wider than "
                                               "1e-12 x {3:.3g}), got {4:.3g}",
                                               p, least, h.bins, magnitude, h.max - h.min));
  }
  return std::nullopt;
}

// u*, Re* = u* D / nu, the settling velocity w_s and the time scale D/u*, each finite and > 0: every key may be
// in range while their product under- or overflows (flow.transport_stage = 1e-320 gives u* = 0), which would
// fail inside the run naming a key the user never set. Reported at the first key they derive from.
std::optional<Violation> derived_violation(const Scene& s) {
  const bool from_stage = s.flow.transport_stage.has_value();
  const std::string u_keys = from_stage ? "flow.transport_stage, flow.critical_shields, sediment.density, "
                                          "fluid.density, fluid.gravity, sediment.diameter"
                                        : "flow.shear_velocity";
  const std::string u_key = from_stage ? "flow.transport_stage" : "flow.shear_velocity";
  const auto bad = [](double v) { return !(std::isfinite(v) && v > 0.0); };
  const auto say = [](const std::string& key, const std::string& what, double v, const std::string& keys) {
    return violation(key, what + " = " + format_number(v) + " must be finite and > 0; it follows from " + keys);
  };
  const double u = s.flow.shear_velocity, D = s.sediment.diameter;
  if (bad(u)) return say(u_key, "the shear velocity u*", u, u_keys);
  if (bad(D / u)) return say(u_key, "the time scale D/u*", D / u, u_keys + ", sediment.diameter");
  if (bad(u * D / s.fluid.kinematic_viscosity))
    return say(u_key, "the shear Reynolds number Re* = u* D / nu", u * D / s.fluid.kinematic_viscosity,
               u_keys + ", sediment.diameter, fluid.kinematic_viscosity");
  if (s.forces.drag == DragLaw::None) return std::nullopt;  // w_s = inf: no drag balances the weight
  const double w = std::abs(settling_velocity(grain_in_fluid(s)));
  if (bad(w))
    return say("sediment.diameter", "the settling velocity w_s", w,
               "sediment.diameter, sediment.density, fluid.density, fluid.gravity, fluid.kinematic_viscosity");
  return std::nullopt;
}

std::vector<SceneValidator> make_validators() {
  std::vector<SceneValidator> v = {
      {"sediment_denser_than_fluid", "sediment.density > fluid.density: the grain sinks",
       [](const Scene& s) -> std::optional<Violation> {
         if (s.sediment.density > s.fluid.density) return std::nullopt;
         return violation("sediment.density", "sediment.density must be > fluid.density = " +
                                                  format_number(s.fluid.density) + ", got " +
                                                  format_number(s.sediment.density));
       }},
      {"flow_given_once", "exactly one of flow.shear_velocity and flow.transport_stage",
       [](const Scene& s) -> std::optional<Violation> {
         const bool u = given(s, "flow.shear_velocity"), stage = given(s, "flow.transport_stage");
         if (u != stage) return std::nullopt;
         return violation(u ? "flow.transport_stage" : "flow.shear_velocity",
                          std::string("give exactly one of flow.shear_velocity (m/s) and flow.transport_stage "
                                      "(tau*/tau*c), got ") + (u ? "both" : "neither"));
       }},
      {"velocity_matches_profile", "flow.velocity is required by the uniform profile and not allowed by the log law",
       [](const Scene& s) -> std::optional<Violation> {
         const bool uniform = s.flow.profile == Profile::Uniform, velocity = given(s, "flow.velocity");
         if (uniform && !velocity)
           return violation("flow.velocity", "flow.velocity (m/s) is required when flow.profile = \"uniform\"");
         if (!uniform && velocity)
           return violation("flow.velocity",
                            "flow.velocity applies only to flow.profile = \"uniform\" (the log law follows from u*)");
         return std::nullopt;
       }},
      {"turbulence_needs_log_law", "flow.turbulence applies to flow.profile = \"log-law\" only",
       [](const Scene& s) -> std::optional<Violation> {
         if (s.flow.turbulence == Turbulence::None || s.flow.profile == Profile::LogLaw) return std::nullopt;
         return violation("flow.turbulence", "flow.turbulence = \"nezu-nakagawa\" needs flow.profile = \"log-law\" "
                                             "(its intensities scale with u*), got flow.profile = \"uniform\"");
       }},
      {"depth_above_grain", "flow.depth > sediment.diameter",
       [](const Scene& s) -> std::optional<Violation> {
         if (s.flow.depth > s.sediment.diameter) return std::nullopt;
         return violation("flow.depth", "flow.depth must be > sediment.diameter = " +
                                            format_number(s.sediment.diameter) + ", got " + format_number(s.flow.depth));
       }},
      {"zero_plane_below_surface", "flow.zero_plane_depth < flow.depth",
       [](const Scene& s) -> std::optional<Violation> {
         if (s.flow.zero_plane_depth < s.flow.depth) return std::nullopt;
         return violation("flow.zero_plane_depth", "flow.zero_plane_depth must be < flow.depth = " +
                                                       format_number(s.flow.depth) + ", got " +
                                                       format_number(s.flow.zero_plane_depth));
       }},
  };
  v.push_back({"entrainment_needs_turbulence", "bed.entrainment = \"turbulent\" needs flow.turbulence",
               [](const Scene& s) -> std::optional<Violation> {
                 if (s.bed.entrainment != EntrainmentLaw::Turbulent || turbulence_on(s)) return std::nullopt;
                 return violation("bed.entrainment", "bed.entrainment = \"turbulent\" needs turbulent fluctuations: "
                                                     "set flow.turbulence (got \"none\") or bed.entrainment = \"fixed\"");
               }});
  // min <= mean <= max, max - min >= 1 degree: the rejection draw (physics/pocket.hpp) accepts at least 1 %.
  v.push_back({"pivot_angles_ordered", "bed.pivot_angle_min_deg + 1 <= bed.pivot_angle_max_deg, the mean between",
               [](const Scene& s) -> std::optional<Violation> {
                 const PocketLaw& p = s.bed.pocket;
                 if (!(p.max_deg - p.min_deg >= 1.0))
                   return violation("bed.pivot_angle_max_deg",
                                    "bed.pivot_angle_max_deg = " + format_number(p.max_deg) +
                                        " must be at least 1 above bed.pivot_angle_min_deg = " + format_number(p.min_deg));
                 if (p.mean_deg >= p.min_deg && p.mean_deg <= p.max_deg) return std::nullopt;
                 return violation("bed.pivot_angle_mean_deg",
                                  "bed.pivot_angle_mean_deg = " + format_number(p.mean_deg) + " must lie in [" +
                                      format_number(p.min_deg) + ", " + format_number(p.max_deg) +
                                      "] (bed.pivot_angle_min_deg, bed.pivot_angle_max_deg)");
               }});
  v.push_back({"histogram_max_above_min", "histograms.Q.max > histograms.Q.min for every quantity Q",
               [](const Scene& s) -> std::optional<Violation> {
                 for (const HistogramQuantity& q : histogram_quantities()) {
                   const HistogramSpec h = s.histograms.at(q.name);
                   const std::string p = std::string("histograms.") + q.name;
                   if (!(h.max > h.min) && !s.histogram_auto_max.count(q.name))
                     return violation(p + ".max", p + ".max must be > " + p + ".min = " + format_number(h.min) +
                                                      ", got " + format_number(h.max));
                 }
                 return std::nullopt;
               }});
  // Before the histograms: histograms.duration.max derives from D/u*.
  v.push_back({"derived_finite", "u*, D/u*, Re* and the settling velocity finite and > 0",
               [](const Scene& s) { return derived_violation(s); }});
  v.push_back({"histogram_bins_resolvable",
               "(histograms.Q.max - histograms.Q.min) x histograms.Q.bins finite (every edge finite), and each bin wider "
               "than 1e-12 of the edges' magnitude",
               [](const Scene& s) { return histogram_bins_violation(s); }});
  // The hops flown, the progress and the files' hops_flown count in 64 bits (int64 in the sweep index).
  v.push_back({"hop_count_fits", "ensemble.grains x (ensemble.hops + ensemble.burn_in) <= 2^63 - 1",
               [](const Scene& s) -> std::optional<Violation> {
                 const EnsembleSpec& e = s.ensemble;
                 const auto max = static_cast<unsigned __int128>(std::numeric_limits<std::int64_t>::max());
                 if (static_cast<unsigned __int128>(e.grains) * (e.hops + static_cast<unsigned __int128>(e.burn_in)) <= max)
                   return std::nullopt;
                 return violation("ensemble.grains", fmt::format("ensemble.grains x (ensemble.hops + ensemble.burn_in) = "
                                                                 "{} x ({} + {}) must be at most {} (the hop counters are "
                                                                 "64-bit)", e.grains, e.hops, e.burn_in,
                                                                 std::numeric_limits<std::int64_t>::max()));
               }});
  return v;
}

}  // namespace

bool Range::contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }

bool Range::unbounded() const { return lo == -inf && hi == inf; }

std::string Range::text() const {
  if (unbounded()) return "any";
  if (hi == inf) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (lo == -inf) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

std::string SceneKey::table() const { return path.substr(0, path.rfind('.')); }
std::string SceneKey::name() const { return path.substr(path.rfind('.') + 1); }

bool SceneKey::in_resolved(const Scene& scene) const {
  return value(scene).has_value() && (!resolved || resolved(scene));
}

const std::vector<SceneKey>& scene_keys() {
  static const std::vector<SceneKey> keys = [] {
    std::vector<SceneKey> k;
    grain_and_fluid_keys(k);
    flow_keys(k);
    force_keys(k);
    bed_keys(k);
    grain_collision_keys(k);
    run_keys(k);
    histogram_keys(k);
    return k;
  }();
  return keys;
}

const SceneKey* find_key(const std::string& path) {
  for (const SceneKey& k : scene_keys())
    if (k.path == path) return &k;
  return nullptr;
}

const std::vector<std::pair<std::string, std::string>>& renamed_keys() {
  static const std::vector<std::pair<std::string, std::string>> renamed = {
      {"ensemble.takeoff_velocity", "ensemble.takeoff_velocity_ustar (in u*)"},
      {"integrator.max_hop_time", "integrator.max_hop_time_D_ustar (in D/u*)"},
  };
  return renamed;
}

const std::vector<SceneValidator>& scene_validators() {
  static const std::vector<SceneValidator> validators = make_validators();
  return validators;
}

Scene default_scene() {
  Scene s;
  for (const HistogramQuantity& q : histogram_quantities()) s.histograms[q.name] = q.defaults;
  return s;
}

}  // namespace saltation
