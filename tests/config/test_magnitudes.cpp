// Physically meaningless magnitudes are refused at load: each key's range is declared once
// in the schema, and u*, D/u*, Re* and the settling velocity that follow from several keys are checked too.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "saltation/config/schema.hpp"
#include "saltation/config/scene.hpp"
#include "scene_errors.hpp"

using namespace saltation;
using testing::error_of;

namespace {
const std::string minimal = "[flow]\nshear_velocity = 0.03\n";
}  // namespace

TEST_CASE("extreme magnitudes that failed inside Boost (exit 1) are refused naming the key and its range",
          "[scene][magnitudes]") {
  const std::pair<std::string, std::string> cases[] = {
      {"fluid.kinematic_viscosity=1e-300", "fluid.kinematic_viscosity must be in [1e-08, 10], got 1e-300"},
      {"fluid.gravity=1e308", "fluid.gravity must be in [1e-04, 1000], got 1e+308"},
      {"fluid.density=1e-300", "fluid.density must be in [0.001, 20000], got 1e-300"},
      {"sediment.density=1e300", "sediment.density must be in (0, 30000], got 1e+300"},
      {"sediment.diameter=1e-300", "sediment.diameter must be in [1e-06, 10], got 1e-300"},
      {"flow.shear_velocity=1e300", "flow.shear_velocity must be in (0, 100], got 1e+300"},
      {"flow.depth=1e308", "flow.depth must be in (0, 1e+05], got 1e+308"},
      {"forces.lift_coefficient=1e308", "forces.lift_coefficient must be in [0, 10], got 1e+308"},
      {"bed.friction=1e308", "bed.friction must be in [0, 10], got 1e+308"},
      {"ensemble.takeoff_velocity_ustar=[1e100, 1e100]",
       "ensemble.takeoff_velocity_ustar[0] must be in [-1000, 1000], got 1e+100"},  // NaN along the path
      {"flow.karman=1e-300", "flow.karman must be in [0.2, 0.6], got 1e-300"},  // hung starting the turbulence
      {"grain_collisions.relative_speed=1e308", "grain_collisions.relative_speed must be in (0, 1000], got 1e+308"}};
  for (const auto& [set, message] : cases) {
    const std::string e = error_of(minimal, {set});
    INFO(set << ": " << e);
    CHECK_THAT(e, Catch::Contains(message));
  }
}

TEST_CASE("u*, D/u*, Re* and the settling velocity must be finite and > 0, naming the keys they come from",
          "[scene][magnitudes]") {
  // In range one by one, but u* = sqrt(stage tau*c R g D) underflows to 0: unchecked, `check` would pass it and
  // `run` fail on histograms.duration.max, a key the user never set.
  const std::string stage = "[flow]\ntransport_stage = 5e-324\n";
  const std::string e = error_of(stage);
  INFO(e);
  CHECK_THAT(e, Catch::Contains("flow.transport_stage"));
  CHECK_THAT(e, Catch::Contains("the shear velocity u* = 0 must be finite and > 0; it follows from "
                                "flow.transport_stage, flow.critical_shields, sediment.density"));
  CHECK_THAT(e, !Catch::Contains("histograms"));
  // u* itself positive, but D/u* overflows.
  const std::string time = error_of("[flow]\nshear_velocity = 1e-320\n");
  INFO(time);
  CHECK_THAT(time, Catch::Contains("flow.shear_velocity"));
  CHECK_THAT(time, Catch::Contains("the time scale D/u* = inf must be finite and > 0"));
  // The defaults and the committed scenes are far inside every bound.
  CHECK_NOTHROW(parse_scene("[flow]\ntransport_stage = 2.5\n", {}));
}

TEST_CASE("every bounded magnitude documents its bound in the schema", "[scene][magnitudes]") {
  for (const char* path : {"sediment.diameter", "sediment.density", "fluid.density", "fluid.kinematic_viscosity",
                           "fluid.gravity", "flow.depth", "flow.shear_velocity", "bed.friction"}) {
    const SceneKey* key = find_key(path);
    REQUIRE(key != nullptr);
    INFO(path << ": " << key->doc);
    CHECK(key->range.hi < 1e300);  // bounded above
    CHECK(key->doc.find(';') != std::string::npos);  // the doc says why, after its meaning
  }
}
