#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "saltation/config/quantities.hpp"
#include "saltation/io/report.hpp"
#include "saltation/physics/drag.hpp"
#include "saltation/config/derived.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/core/format.hpp"
#include "saltation/flight/forces.hpp"
#include "saltation/config/scene.hpp"

#include "scene_errors.hpp"

using namespace saltation;

namespace {

const std::string minimal = "[flow]\nshear_velocity = 0.03\n";

using testing::error_of;

void check_error(const std::string& text, const std::vector<std::string>& overrides,
                 const std::vector<std::string>& fragments) {
  const std::string message = error_of(text, overrides);
  INFO(message);
  CHECK(message.find('\n') == std::string::npos);  // one line
  for (const auto& f : fragments) CHECK_THAT(message, Catch::Contains(f));
}

}  // namespace

TEST_CASE("a full scene parses with every value as written", "[scene]") {
  const std::string text = R"(
[sediment]
diameter = 2e-3
density = 2500
[fluid]
density = 1020.0
kinematic_viscosity = 1.3e-6
gravity = 9.8
[flow]
profile = "uniform"
velocity = 0.4
shear_velocity = 0.05
critical_shields = 0.045
roughness_height = 3e-3
zero_plane_depth = 1e-3
depth = 0.2
karman = 0.4
[forces]
drag = "stokes"
lift = "none"
lift_coefficient = 0.3
added_mass_coefficient = 0.0
basset = "auto"
[bed]
restitution = 0.6
friction = 0.4
friction_law = "paper"
mass_ratio = "inf"
entrainment_limit = 0.01
on_failure = "stop"
[grain_collisions]
mode = "stochastic"
concentration = 0.02
restitution = 0.8
friction = 0.2
friction_law = "paper"
relative_speed = 0.07
[ensemble]
grains = 12
hops = 7
burn_in = 0
seed = 99
takeoff_velocity_ustar = [3, 1.5]
[integrator]
stepper = "dormand-prince"
rtol = 1e-8
atol = 1e-10
max_steps = 500
max_hop_time_D_ustar = 50.0
[histograms.length]
min = -5
max = 25
bins = 30
[histograms.velocity]
bins = 7
)";
  const Scene s = parse_scene(text, {}, "full.toml");
  CHECK(s.sediment.diameter == 2e-3);
  CHECK(s.sediment.density == 2500.0);
  CHECK(s.fluid.density == 1020.0);
  CHECK(s.fluid.kinematic_viscosity == 1.3e-6);
  CHECK(s.fluid.gravity == 9.8);
  CHECK(s.flow.profile == Profile::Uniform);
  CHECK(s.flow.velocity == 0.4);
  CHECK(s.flow.shear_velocity == 0.05);
  CHECK_FALSE(s.flow.transport_stage.has_value());
  CHECK(s.flow.critical_shields == 0.045);
  CHECK_FALSE(s.flow.critical_shields_from_curve);
  CHECK(s.flow.roughness_height == 3e-3);
  CHECK(s.flow.zero_plane_depth == 1e-3);
  CHECK(s.flow.depth == 0.2);
  CHECK(s.flow.karman == 0.4);
  CHECK(s.forces.drag == DragLaw::Stokes);
  CHECK(s.forces.lift == LiftLaw::None);
  CHECK(s.forces.lift_coefficient == 0.3);
  CHECK(s.forces.added_mass_coefficient == 0.0);
  CHECK(s.forces.basset == BassetMode::Auto);
  CHECK(s.bed.law.contact.restitution == 0.6);
  CHECK(s.bed.law.contact.friction == 0.4);
  CHECK(s.bed.law.contact.law == FrictionLaw::Paper);
  CHECK(std::isinf(s.bed.law.mass_ratio));
  CHECK(s.bed.law.entrainment_limit == 0.01);
  CHECK(s.bed.on_failure == FailurePolicy::Stop);
  CHECK(s.grain_collisions.mode == GrainCollisionMode::Stochastic);
  CHECK(s.grain_collisions.concentration == 0.02);
  CHECK(s.grain_collisions.contact.restitution == 0.8);
  CHECK(s.grain_collisions.contact.friction == 0.2);
  CHECK(s.grain_collisions.contact.law == FrictionLaw::Paper);
  CHECK(s.grain_collisions.relative_speed == 0.07);
  CHECK(s.ensemble.grains == 12);
  CHECK(s.ensemble.hops == 7);
  CHECK(s.ensemble.burn_in == 0);
  CHECK(s.ensemble.seed == 99);
  CHECK(s.ensemble.takeoff_velocity[0] == 3.0);
  CHECK(s.ensemble.takeoff_velocity[1] == 1.5);
  CHECK(s.integrator.stepper == StepperKind::DormandPrince);
  CHECK(s.integrator.rtol == 1e-8);
  CHECK(s.integrator.atol == 1e-10);
  CHECK(s.integrator.max_steps == 500);
  CHECK(s.integrator.max_hop_time == 50.0);
  CHECK(s.histograms.at("length").min == -5.0);
  CHECK(s.histograms.at("length").max == 25.0);
  CHECK(s.histograms.at("length").bins == 30);
  CHECK(s.histograms.at("velocity").bins == 7);
  CHECK(s.histograms.at("velocity").max == 20.0);  // the unspecified keys keep their defaults
  CHECK(s.source_text == text);
}

TEST_CASE("defaults that follow from other keys", "[scene]") {
  const Scene s = parse_scene(minimal, {});
  const double D = 0.5e-3;
  CHECK(s.sediment.diameter == D);
  CHECK(s.flow.profile == Profile::LogLaw);
  CHECK(s.flow.roughness_height == D);                 // k_s = D
  CHECK(s.flow.zero_plane_depth == Approx(0.25 * D));  // 0.25 k_s
  CHECK(s.grain_collisions.relative_speed == 0.03);    // u*
  CHECK(s.flow.critical_shields_from_curve);
  // Soulsby-Whitehouse at D* = 12.648 (hand computation)
  CHECK(s.flow.critical_shields == Approx(0.030836731253409588).epsilon(1e-12));
  REQUIRE(s.histograms.size() == histogram_quantities().size());
  CHECK(s.histograms.at("length").max == 60.0);
  CHECK(s.histograms.at("height").max == 10.0);
  CHECK(s.histograms.at("takeoff_angle").max == 90.0);
  CHECK(s.histograms.at("incidence_angle").max == 180.0);
  CHECK(s.histograms.at("collision_angle").max == 270.0);
  CHECK(s.histograms.at("incidence_angle").min == -90.0);  // impacts from below on the random bed
  CHECK(s.histograms.at("height").min == -1.0);            // hops below the mean crest
  CHECK(s.histograms.at("velocity").max == 20.0);
  CHECK(s.histograms.at("duration").max == Approx(20.0 * D / 0.03));  // 20 D/u*, in s
  // A doubled grain diameter doubles the default roughness and zero plane with it.
  const Scene t = parse_scene(minimal, {"sediment.diameter=1e-3"});
  CHECK(t.flow.roughness_height == 1e-3);
  CHECK(t.flow.zero_plane_depth == Approx(0.25e-3));
}

TEST_CASE("transport stage gives u* through the Shields curve or a given tau*c", "[scene]") {
  // Hand computation: D* = 0.5e-3 (1.65 9.81 / 1e-12)^(1/3) = 12.6480, tau*c = 0.0308367,
  // u* = sqrt(2.5 tau*c R g D) = 0.0249785 m/s.
  const Scene s = parse_scene("[flow]\ntransport_stage = 2.5\n", {});
  REQUIRE(s.flow.transport_stage.has_value());
  CHECK(*s.flow.transport_stage == 2.5);
  CHECK(s.flow.shear_velocity == Approx(0.024978459480953643).epsilon(1e-12));
  const Scene t = parse_scene("[flow]\ntransport_stage = 2.0\ncritical_shields = 0.05\n", {});
  CHECK(t.flow.shear_velocity == Approx(std::sqrt(0.1 * 1.65 * 9.81 * 0.5e-3)).epsilon(1e-14));
}

TEST_CASE("unknown keys and sections are errors naming the key and the allowed keys", "[scene]") {
  check_error("[sediment]\ndiametr = 1e-3\n" + minimal, {},
              {"t.toml:2", "unknown key sediment.diametr", "allowed keys of [sediment]: diameter, density"});
  check_error("[sedimnt]\ndiameter = 1e-3\n" + minimal, {},
              {"unknown section [sedimnt]", "allowed sections: sediment, fluid, flow"});
  check_error(minimal + "[histograms.lenght]\nmax = 3\n", {},
              {"unknown key histograms.lenght", "length, height, duration, takeoff_angle"});
  check_error(minimal + "[histograms.length]\nmaxx = 3\n", {},
              {"unknown key histograms.length.maxx", "min, max, bins"});
  check_error("top = 1\n" + minimal, {}, {"unknown section [top]"});
}

TEST_CASE("a misspelt key or section suggests the nearest one within two edits", "[scene]") {
  check_error("[sediment]\ndiametr = 1e-3\n" + minimal, {},
              {"unknown key sediment.diametr; did you mean sediment.diameter?; allowed keys of [sediment]"});
  check_error("[sedimnt]\ndiameter = 1e-3\n" + minimal, {}, {"unknown section [sedimnt]; did you mean [sediment]?"});
  check_error(minimal, {"flow.shear_velocty=0.02"}, {"--set flow.shear_velocty=0.02", "did you mean flow.shear_velocity?"});
  check_error(minimal, {"histograms.length.maxx=3"}, {"did you mean histograms.length.max?"});
  // Nothing within two edits: no suggestion, only the allowed names.
  const std::string far = error_of(minimal, {"flow.zzzzzz=1"});
  CHECK_THAT(far, Catch::Contains("unknown key flow.zzzzzz; allowed keys of [flow]"));
  CHECK(far.find("did you mean") == std::string::npos);
}

TEST_CASE("wrong types name the key and the expected type", "[scene]") {
  check_error("[sediment]\ndiameter = \"big\"\n" + minimal, {},
              {"t.toml:2", "sediment.diameter must be a number, got string 'big'"});
  check_error("[sediment]\ndiameter = true\n" + minimal, {}, {"sediment.diameter must be a number, got boolean"});
  check_error(minimal + "[ensemble]\ngrains = 10.5\n", {}, {"ensemble.grains must be an integer, got float 10.5"});
  check_error("sediment = 3\n" + minimal, {}, {"sediment must be a table, got integer 3"});
  check_error(minimal + "[ensemble]\ntakeoff_velocity_ustar = 2\n", {},
              {"ensemble.takeoff_velocity_ustar must be an array of 2 numbers"});
  check_error(minimal + "[ensemble]\ntakeoff_velocity_ustar = [1, 2, 3]\n", {},
              {"ensemble.takeoff_velocity_ustar must be an array of 2 numbers"});
  check_error(minimal + "[ensemble]\ntakeoff_velocity_ustar = [1, \"x\"]\n", {},
              {"ensemble.takeoff_velocity_ustar[1] must be a number"});
  check_error(minimal + "[forces]\ndrag = 3\n", {},
              {"forces.drag must be one of standard, camenen, stokes, none; got integer 3"});
}

TEST_CASE("out-of-range and non-finite values name the key and the range", "[scene]") {
  CHECK(error_of("[sediment]\ndiameter = -1\n" + minimal) == "t.toml:2: sediment.diameter must be in [1e-06, 10], got -1");
  check_error("[sediment]\ndiameter = nan\n" + minimal, {}, {"sediment.diameter must be a finite number in [1e-06, 10], got nan"});
  check_error("[sediment]\ndiameter = inf\n" + minimal, {}, {"sediment.diameter must be a finite number in [1e-06, 10], got inf"});
  check_error("[sediment]\ndensity = 900\n" + minimal, {},
              {"sediment.density must be > fluid.density = 1000, got 900"});
  check_error(minimal + "depth = 0.4e-3\n", {}, {"flow.depth must be > sediment.diameter = 5e-04, got 4e-04"});
  check_error(minimal + "[integrator]\nrtol = 0.2\n", {}, {"integrator.rtol must be in (0, 0.1), got 0.2"});
  check_error(minimal + "[integrator]\nrtol = 0\n", {}, {"integrator.rtol must be in (0, 0.1), got 0"});
  check_error(minimal + "[integrator]\nmax_steps = 0\n", {}, {"integrator.max_steps must be >= 1, got 0"});
  check_error(minimal + "[bed]\nrestitution = 1.5\n", {}, {"bed.restitution must be in [0, 1], got 1.5"});
  check_error(minimal + "[bed]\nfriction = -0.1\n", {}, {"bed.friction must be in [0, 10], got -0.1"});
  check_error(minimal + "[bed]\nmass_ratio = \"infinite\"\n", {}, {"bed.mass_ratio must be a number > 0 or \"inf\""});
  check_error(minimal + "[bed]\nmass_ratio = 0\n", {}, {"bed.mass_ratio must be > 0, got 0"});
  check_error(minimal + "[bed]\nmass_ratio = -inf\n", {}, {"bed.mass_ratio must be a finite number > 0, got -inf"});
  check_error(minimal + "[grain_collisions]\nconcentration = 0.8\n", {},
              {"grain_collisions.concentration must be in [0, 0.74], got 0.8"});
  check_error(minimal + "[ensemble]\ngrains = 0\n", {}, {"ensemble.grains must be >= 1, got 0"});
  check_error(minimal + "[ensemble]\nburn_in = -1\n", {}, {"ensemble.burn_in must be >= 0, got -1"});
  check_error(minimal + "[ensemble]\ntakeoff_velocity_ustar = [1, 0]\n", {},
              {"ensemble.takeoff_velocity_ustar[1] must be in (0, 1000], got 0"});
  check_error(minimal + "[histograms.height]\nmin = 5\nmax = 5\n", {},
              {"histograms.height.max must be > histograms.height.min = 5, got 5"});
  check_error(minimal + "[histograms.height]\nbins = 0\n", {},
              {"histograms.height.bins must be in [1, 1000000], got 0"});
}

TEST_CASE("flow consistency: exactly one of u* and the stage, and the uniform velocity", "[scene]") {
  check_error("[flow]\ndepth = 0.1\n", {}, {"exactly one of flow.shear_velocity", "flow.transport_stage", "neither"});
  check_error("[flow]\nshear_velocity = 0.02\ntransport_stage = 2\n", {}, {"exactly one of", "both"});
  check_error(minimal + "profile = \"uniform\"\n", {}, {"flow.velocity (m/s) is required"});
  check_error(minimal + "velocity = 0.3\n", {}, {"flow.velocity applies only to flow.profile = \"uniform\""});
  check_error(minimal + "profile = \"log law\"\n", {},
              {"flow.profile must be one of log-law, uniform; got string 'log law'"});
}

TEST_CASE("enum keys list their allowed values", "[scene]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[forces]\ndrag = \"quadratic\"", "forces.drag must be one of standard, camenen, stokes, none"},
      {"[forces]\nlift = \"saffman\"", "forces.lift must be one of wiberg-smith, none"},
      {"[forces]\nbasset = \"yes\"", "forces.basset must be one of off, on, auto"},
      {"[bed]\nfriction_law = \"amontons\"", "bed.friction_law must be one of paper, coulomb"},
      {"[bed]\non_failure = \"retry\"", "bed.on_failure must be one of reentrain, stop"},
      {"[grain_collisions]\nmode = \"mean\"", "grain_collisions.mode must be one of none, mean-force, stochastic"},
      {"[integrator]\nstepper = \"rk4\"", "integrator.stepper must be one of dormand-prince"},
      {"[integrator]\nstepper = \"odeint-dopri5\"", "integrator.stepper must be one of dormand-prince"},
  };
  for (const auto& [text, fragment] : cases) check_error(minimal + text + "\n", {}, {fragment});
}

TEST_CASE("malformed TOML reports the line", "[scene]") {
  check_error("[flow]\nshear_velocity = 0.03\ndepth = = 3\n", {}, {"t.toml:3:", "invalid TOML"});
  check_error("[flow\n", {}, {"t.toml:1:"});
}

TEST_CASE("set overrides (--set) change any key before validation", "[scene]") {
  const std::string bad = "[sediment]\ndiameter = -1\n" + minimal;
  const Scene s = parse_scene(bad, {"sediment.diameter=1e-3",            // fixes the file's invalid value
                                    "flow.profile=uniform",              // bare enum word
                                    "flow.velocity=0.25",                // new key
                                    "forces.drag=\"stokes\"",            // quoted string
                                    "bed.mass_ratio=inf",                // TOML inf
                                    "ensemble.takeoff_velocity_ustar=[4, 1]",  // array
                                    "ensemble.grains = 17",              // spaces around '='
                                    "histograms.length.max=80",          // a new nested table
                                    "grain_collisions.mode=mean-force"});
  CHECK(s.sediment.diameter == 1e-3);
  CHECK(s.flow.profile == Profile::Uniform);
  CHECK(s.flow.velocity == 0.25);
  CHECK(s.forces.drag == DragLaw::Stokes);
  CHECK(std::isinf(s.bed.law.mass_ratio));
  CHECK(s.ensemble.takeoff_velocity[0] == 4.0);
  CHECK(s.ensemble.grains == 17);
  CHECK(s.histograms.at("length").max == 80.0);
  CHECK(s.grain_collisions.mode == GrainCollisionMode::MeanForce);
  // The recorded text is the file plus the overrides, in order.
  CHECK(s.source_text.rfind(bad, 0) == 0);
  CHECK_THAT(s.source_text, Catch::Contains("# --set sediment.diameter=1e-3\n# --set flow.profile=uniform\n"));
  // The flow is given one way: setting one of shear_velocity / transport_stage replaces the other.
  const std::string staged = "[flow]\ntransport_stage = 2.5\n";
  const Scene by_u = parse_scene(staged, {"flow.shear_velocity=0.03"});
  CHECK(by_u.flow.shear_velocity == 0.03);
  CHECK_FALSE(by_u.flow.transport_stage.has_value());
  CHECK(parse_scene(staged, {"flow.shear_velocity=0.03", "flow.transport_stage=3"}).flow.transport_stage == 3.0);
  // A later --set wins.
  CHECK(parse_scene(minimal, {"flow.shear_velocity=0.04", "flow.shear_velocity=0.05"}).flow.shear_velocity == 0.05);
}

TEST_CASE("bad --set syntax and unknown --set keys are errors naming the key", "[scene]") {
  check_error(minimal, {"sediment.diameter"}, {"--set sediment.diameter", "expected section.key=value"});
  check_error(minimal, {"diameter=1"}, {"--set diameter=1", "expected section.key=value"});
  check_error(minimal, {"sediment..diameter=1"}, {"--set sediment..diameter=1"});
  check_error(minimal, {"sediment.diameter="}, {"--set sediment.diameter=", "empty"});
  check_error(minimal, {"ensemble.takeoff_velocity_ustar=[1,"}, {"--set ensemble.takeoff_velocity_ustar=[1,", "not a TOML value"});
  check_error(minimal, {"flow.foo=1"}, {"--set flow.foo=1", "unknown key flow.foo", "allowed keys of [flow]"});
  check_error(minimal, {"flw.depth=1"}, {"--set flw.depth=1", "unknown section [flw]"});
  check_error(minimal, {"flow.shear_velocity.x=1"},
              {"--set flow.shear_velocity.x=1", "flow.shear_velocity is not a table"});
  check_error(minimal, {"sediment.diameter=0.5mm"},
              {"--set sediment.diameter=0.5mm", "sediment.diameter must be a number, got string '0.5mm'"});
  check_error(minimal, {"sediment.diameter=-2"}, {"--set sediment.diameter=-2: sediment.diameter must be in [1e-06, 10], got -2"});
}

TEST_CASE("every experiments/*.toml loads", "[scene]") {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(SALTATION_SOURCE_DIR) + "/experiments")) {
    if (entry.path().extension() != ".toml") continue;
    INFO(entry.path());
    const Scene s = load_scene(entry.path().string());
    CHECK(s.source_text.size() > 0);
    ++count;
  }
  CHECK(count >= 3);
}

TEST_CASE("a missing scene file is an InputError naming the path", "[scene]") {
  CHECK_THROWS_AS(load_scene("/nonexistent/scene.toml"), InputError);
  CHECK_THROWS_WITH(load_scene("/nonexistent/scene.toml"), Catch::Contains("/nonexistent/scene.toml"));
}

TEST_CASE("derived quantities of the default sand scene match hand computations", "[derived]") {
  const Scene s = load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml");
  const Derived d = derive(s);
  // Hand computations for D = 0.5 mm quartz in water, tau*/tau*c = 2.5.
  CHECK(d.R == Approx(1.65).epsilon(1e-14));
  CHECK(d.d_star == Approx(12.647974700106733).epsilon(1e-12));
  CHECK(d.critical_shields == Approx(0.030836731253409588).epsilon(1e-12));
  CHECK(d.critical_shields_from_curve);
  CHECK(d.shear_velocity == Approx(0.024978459480953643).epsilon(1e-12));
  CHECK(d.shields == Approx(2.5 * 0.030836731253409588).epsilon(1e-12));
  CHECK(d.transport_stage == Approx(2.5).epsilon(1e-12));
  CHECK(d.critical_shear_velocity == Approx(0.024978459480953643 / std::sqrt(2.5)).epsilon(1e-12));
  CHECK(d.shear_reynolds == Approx(12.489229740476823).epsilon(1e-12));
  CHECK(d.particle_reynolds == Approx(44.98124609212155).epsilon(1e-12));
  CHECK(d.particle_reynolds == Approx(std::pow(d.d_star, 1.5)).epsilon(1e-12));  // Re_p = D*^(3/2)
  // The Clift-Gauvin force balance solved independently (scipy brentq): w_s = 0.0784259 m/s.
  CHECK(d.settling_velocity == Approx(0.07842588889153589).epsilon(1e-9));
  CHECK(d.rouse_number == Approx(0.07842588889153589 / (0.41 * 0.024978459480953643)).epsilon(1e-9));
  CHECK(d.time_scale == Approx(0.5e-3 / 0.024978459480953643).epsilon(1e-12));
  CHECK(d.response_time == response_time(grain_in_fluid(s)));
  CHECK(std::isinf(d.mean_free_time));  // C = 0
  CHECK(d.regime == CollisionRegime::Dilute);
}

TEST_CASE("Stokes settling, response time, mean free time and regimes by hand", "[derived]") {
  // D = 0.1 mm, Stokes drag: w_s = R g D^2 / (18 nu) = 8.9925e-3 m/s,
  // t_r = (rho_s/rho + C_m) D^2 / (18 nu) = 3.15e-8 / 1.8e-5 = 1.75e-3 s.
  const std::string text =
      "[sediment]\ndiameter = 1e-4\n[flow]\nshear_velocity = 0.02\n[forces]\ndrag = \"stokes\"\n"
      "[grain_collisions]\nmode = \"stochastic\"\nconcentration = 0.01\n";
  const Derived d = derive(parse_scene(text, {}));
  CHECK(d.settling_velocity == Approx(8.9925e-3).epsilon(1e-12));
  CHECK(d.response_time == Approx(1.75e-3).epsilon(1e-12));
  // t_mft = D / (6 C |V|) with |V| = u* = 0.02: 1e-4 / (6 0.01 0.02) = 0.083333 s.
  CHECK(d.mean_free_time == Approx(1e-4 / 1.2e-3).epsilon(1e-12));
  CHECK(d.response_to_free_time == Approx(1.75e-3 / (1e-4 / 1.2e-3)).epsilon(1e-12));
  CHECK(d.regime == CollisionRegime::Intermediate);
  // Dense: C = 0.5 and |V| = 1 m/s give t_mft = 1e-4 / 3 = 3.3e-5 s < t_r.
  const Derived dense =
      derive(parse_scene(text, {"grain_collisions.concentration=0.5", "grain_collisions.relative_speed=1.0"}));
  CHECK(dense.mean_free_time == Approx(1e-4 / 3.0).epsilon(1e-12));
  CHECK(dense.regime == CollisionRegime::Dense);
  // Dilute below C = 1e-3, whatever the time ratio.
  CHECK(derive(parse_scene(text, {"grain_collisions.concentration=5e-4"})).regime == CollisionRegime::Dilute);
}

TEST_CASE("Soulsby-Whitehouse Shields curve limits", "[derived]") {
  // D* = 1: 0.30/2.2 + 0.055 (1 - e^-0.02); large D*: 0.055; the curve falls through the sand range.
  CHECK(critical_shields_soulsby_whitehouse(1.0) == Approx(0.30 / 2.2 + 0.055 * (1.0 - std::exp(-0.02))));
  CHECK(critical_shields_soulsby_whitehouse(1e6) == Approx(0.055).epsilon(1e-5));
  CHECK(critical_shields_soulsby_whitehouse(5.0) > critical_shields_soulsby_whitehouse(20.0));
  CHECK(shields_number(shear_velocity_from_shields(0.07, 1.65, 9.81, 1e-3), 1.65, 9.81, 1e-3) ==
        Approx(0.07).epsilon(1e-14));
}

TEST_CASE("check report lists the derived quantities and the force terms", "[derived]") {
  const Scene s = parse_scene(minimal + "[grain_collisions]\nmode = \"stochastic\"\n", {});
  const std::string report = check_report(s, "m.toml");
  for (const char* f : {"m.toml: valid", "D*", "tau*/tau*c", "Re_p", "w_s", "m/s", "t_mft", "regime      dilute",
                        "drag", "lift", "basset", "grain collisions"})
    CHECK_THAT(report, Catch::Contains(f));
  const std::string json = check_json(s, "m.toml").dump();
  for (const char* f : {"\"valid\":true", "\"d_star\":", "\"shear_velocity_m_s\":", "\"regime\":\"dilute\"",
                        "\"force_terms\":[", "\"mean_free_time_s\":null"})
    CHECK_THAT(json, Catch::Contains(f));
}

TEST_CASE("bed.restitution_model: constant by default, stokes carries St per m/s of normal speed", "[scene]") {
  const Scene c = parse_scene(minimal, {});
  CHECK(c.bed.law.restitution_model == RestitutionModel::Constant);
  const Scene s = parse_scene(minimal, {"bed.restitution_model=stokes", "sediment.diameter=1e-3"});
  CHECK(s.bed.law.restitution_model == RestitutionModel::Stokes);
  // (rho_s / rho) D / (9 nu): St of a 1 mm quartz grain hitting at 1 m/s in water, by hand.
  const double expected = s.sediment.density / s.fluid.density * 1e-3 / (9.0 * s.fluid.kinematic_viscosity);
  CHECK(s.bed.law.stokes_per_speed == Approx(expected).epsilon(1e-14));
  CHECK(resolved_scene_toml(s).find("restitution_model = \"stokes\"") != std::string::npos);
  try {
    parse_scene(minimal, {"bed.restitution_model=wet"});
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("bed.restitution_model") != std::string::npos);
  }
}

TEST_CASE("errors echo the user's strings with newlines and control characters escaped, on one line", "[scene]") {
  const std::string value = error_of(minimal + "[bed]\nfriction_law = \"pa\\nper\\u0007\"\n");
  CHECK_THAT(value, Catch::Contains("got string 'pa\\nper\\x07'"));
  const std::string key = error_of(minimal + "[bed]\n\"fric\\ttion\" = 1\n");
  CHECK_THAT(key, Catch::Contains("unknown key bed.fric\\ttion;"));
  const std::string set = error_of(minimal, {"bed.friction_law=\"a\\r\x1b[2J\""});  // a terminal escape sequence
  CHECK_THAT(set, Catch::Contains("\\x1b[2J"));
  for (const std::string& message : {value, key, set}) {
    INFO(message);
    CHECK(std::none_of(message.begin(), message.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }));
  }
  CHECK(printable("a\nb\x7f\xce\xbc") == "a\\nb\\x7f\xce\xbc");  // UTF-8 kept
  CHECK(printable(printable("a\n\x01")) == "a\\n\\x01");
}
