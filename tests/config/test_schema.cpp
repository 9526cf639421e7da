// The scene schema: the generated documents agree with it, every key round-trips, the renamed keys and
// each cross-key validator.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "../test_support.hpp"
#include "saltation/config/schema.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/io/h5file.hpp"
#include "saltation/io/hdf5_io.hpp"

#include "scene_errors.hpp"

using namespace saltation;
namespace fs = std::filesystem;

namespace {

const std::string source_dir = SALTATION_SOURCE_DIR;
const std::string minimal = "[flow]\nshear_velocity = 0.03\n";

using testing::error_of;

const SceneValidator& validator(const std::string& name) {
  for (const SceneValidator& v : scene_validators())
    if (name == v.name) return v;
  FAIL("no validator " << name);
  throw std::logic_error(name);
}

// The validator fires on `bad` (its --set overrides applied to `base`) with a message naming `fragment`,
// through the loader too, and is quiet on `base`.
void check_validator(const std::string& name, const std::string& base, const std::vector<std::string>& bad,
                     const std::string& fragment) {
  const SceneValidator& v = validator(name);
  CHECK_FALSE(v.check(parse_scene(base, {})).has_value());
  const std::string message = error_of(base, bad);
  INFO(message);
  CHECK_THAT(message, Catch::Contains(fragment));
  CHECK(message.find('\n') == std::string::npos);
}

std::vector<fs::path> experiment_scenes() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(source_dir + "/experiments"))
    if (e.path().extension() == ".toml") out.push_back(e.path());
  CHECK(out.size() >= 4);
  return out;
}

}  // namespace

TEST_CASE("the scene key table is the one the schema generates", "[schema]") {
  const std::string page = testing::slurp(source_dir + "/docs/scene_keys.md");
  const auto begin = page.find("<!-- begin:scene-keys");
  const auto end = page.find("<!-- end:scene-keys -->");
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  const auto first = page.find('\n', begin) + 1;
  INFO("run scripts/generate_scene_docs.sh after changing the schema");
  CHECK(page.substr(first, end - first) == schema_markdown());
}

TEST_CASE("experiments/reference.toml is the one the schema generates, and loads", "[schema]") {
  const std::string path = source_dir + "/experiments/reference.toml";
  INFO("run scripts/generate_scene_docs.sh after changing the schema");
  CHECK(testing::slurp(path) == reference_scene_toml());
  const Scene s = load_scene(path);
  // The reference scene gives every key with a fixed default at that default.
  const Scene defaults = default_scene();
  for (const SceneKey& k : scene_keys()) {
    if (!k.has_default || k.derive) continue;
    INFO(k.path);
    CHECK(s.given_keys.count(k.path) == 1);
    CHECK(k.value(s) == k.value(defaults));
  }
}

TEST_CASE("every key is declared once, documented, and a scene that leaves it out gets its default", "[schema]") {
  std::set<std::string> paths;
  const Scene loaded = parse_scene(minimal, {});
  const Scene defaults = default_scene();
  for (const SceneKey& k : scene_keys()) {
    INFO(k.path);
    CHECK(paths.insert(k.path).second);
    CHECK_FALSE(k.doc.empty());
    CHECK(k.doc.find('\n') == std::string::npos);
    CHECK((k.has_default || !k.default_note.empty()));
    if (k.has_default && !k.derive && loaded.given_keys.count(k.path) == 0) CHECK(k.value(loaded) == k.value(defaults));
  }
  CHECK(loaded.given_keys == std::set<std::string>{"flow.shear_velocity"});
  // The histogram keys come from the quantity list: three per quantity.
  for (const char* q : {"length", "height", "duration", "takeoff_angle", "incidence_angle", "collision_angle",
                        "velocity"})
    for (const char* part : {"min", "max", "bins"}) CHECK(find_key(std::string("histograms.") + q + "." + part));
}

TEST_CASE("setting any key to the value in use changes nothing but the given keys", "[schema]") {
  const Scene base = load_scene(source_dir + "/experiments/sand.toml");
  const std::string resolved = resolved_scene_toml(base);
  for (const SceneKey& k : scene_keys()) {
    if (!k.in_resolved(base)) continue;
    INFO(k.path);
    const Scene s = load_scene(source_dir + "/experiments/sand.toml", {k.path + "=" + toml_value(*k.value(base))});
    CHECK(resolved_scene_toml(s) == resolved);
    CHECK(s.given_keys.count(k.path) == 1);
  }
}

TEST_CASE("bed defaults are natural sand and gravel in water, forces defaults as documented", "[schema]") {
  const Scene s = parse_scene(minimal, {});
  CHECK(s.bed.law.contact.restitution == 0.75);
  CHECK(s.bed.law.contact.friction == 0.1);
  CHECK(s.bed.law.contact.law == FrictionLaw::Coulomb);
  CHECK(s.bed.law.mass_ratio == 500.0);
  CHECK(s.bed.law.entrainment_limit == 0.0);
  CHECK(s.forces.lift_coefficient == 0.2);
  CHECK(s.forces.added_mass_coefficient == 0.5);
  CHECK(s.forces.basset == BassetMode::Off);
  // Each of these defaults cites its source in its documentation line.
  for (const auto& [key, source] : std::vector<std::pair<std::string, std::string>>{
           {"bed.restitution", "Joseph et al. 2001"}, {"bed.friction", "Foerster et al. 1994"},
           {"forces.lift_coefficient", "Wiberg & Smith (1985)"}, {"forces.basset", "Mei & Adrian 1992"},
           {"bed.mass_ratio", "the paper's"}, {"bed.entrainment_limit", "the paper's"}})
    CHECK_THAT(find_key(key)->doc, Catch::Contains(source));
}

TEST_CASE("renamed keys are errors that name the new key", "[schema]") {
  CHECK(error_of(minimal + "[ensemble]\ntakeoff_velocity = [2, 2]\n") ==
        "t.toml:4: ensemble.takeoff_velocity was renamed ensemble.takeoff_velocity_ustar (in u*)");
  CHECK(error_of(minimal + "[integrator]\nmax_hop_time = 100.0\n") ==
        "t.toml:4: integrator.max_hop_time was renamed integrator.max_hop_time_D_ustar (in D/u*)");
  CHECK_THAT(error_of(minimal, {"ensemble.takeoff_velocity=[1, 1]"}),
             Catch::Contains("--set ensemble.takeoff_velocity=[1, 1]: ensemble.takeoff_velocity was renamed "
                             "ensemble.takeoff_velocity_ustar (in u*)"));
  CHECK(parse_scene(minimal, {"integrator.max_hop_time_D_ustar=50"}).integrator.max_hop_time == 50.0);
}

TEST_CASE("validator sediment_denser_than_fluid", "[schema][validator]") {
  check_validator("sediment_denser_than_fluid", minimal, {"sediment.density=1000"},
                  "sediment.density must be > fluid.density = 1000, got 1000");
}

TEST_CASE("validator flow_given_once", "[schema][validator]") {
  CHECK_FALSE(validator("flow_given_once").check(parse_scene(minimal, {})).has_value());
  CHECK_THAT(error_of("[flow]\nshear_velocity = 0.02\ntransport_stage = 2\n"),
             Catch::Contains("t.toml:3: give exactly one of flow.shear_velocity (m/s) and flow.transport_stage "
                             "(tau*/tau*c), got both"));
  CHECK_THAT(error_of("[flow]\ndepth = 0.2\n"), Catch::Contains("got neither"));
  CHECK_FALSE(validator("flow_given_once").check(parse_scene("[flow]\ntransport_stage = 2\n", {})).has_value());
}

TEST_CASE("validator velocity_matches_profile", "[schema][validator]") {
  check_validator("velocity_matches_profile", minimal, {"flow.profile=uniform"},
                  "flow.velocity (m/s) is required when flow.profile = \"uniform\"");
  check_validator("velocity_matches_profile", minimal, {"flow.velocity=0.3"},
                  "flow.velocity applies only to flow.profile = \"uniform\"");
  const Scene uniform = parse_scene(minimal, {"flow.profile=uniform", "flow.velocity=0.3"});
  CHECK_FALSE(validator("velocity_matches_profile").check(uniform).has_value());
}

TEST_CASE("the natural-grain and slope keys: stored, and out of range an error naming the key and its range",
          "[schema]") {
  const Scene natural = parse_scene(minimal, {"forces.drag=camenen", "sediment.shape_factor=0.5", "sediment.roundness=2",
                                              "flow.bed_slope=0.02"});
  CHECK(natural.forces.drag == DragLaw::Camenen);
  CHECK(natural.sediment.shape.corey == 0.5);
  CHECK(natural.sediment.shape.powers == 2.0);
  CHECK(natural.flow.bed_slope == 0.02);
  CHECK_THAT(error_of(minimal, {"sediment.shape_factor=0.1"}),
             Catch::Contains("sediment.shape_factor") && Catch::Contains("[0.2, 1]"));
  CHECK_THAT(error_of(minimal, {"sediment.roundness=7"}), Catch::Contains("sediment.roundness") && Catch::Contains("[0, 6]"));
  CHECK_THAT(error_of(minimal, {"flow.bed_slope=0.6"}), Catch::Contains("flow.bed_slope") && Catch::Contains("[0, 0.5]"));
}

TEST_CASE("validator turbulence_needs_log_law", "[schema][validator]") {
  check_validator("turbulence_needs_log_law", minimal,
                  {"flow.profile=uniform", "flow.velocity=0.3", "flow.turbulence=nezu-nakagawa"},
                  "flow.turbulence = \"nezu-nakagawa\" needs flow.profile = \"log-law\"");
  CHECK_THAT(error_of(minimal, {"flow.profile=uniform", "flow.velocity=0.3", "flow.turbulence=nezu-nakagawa"}),
             Catch::Contains("flow.profile = \"uniform\""));
  CHECK_FALSE(validator("turbulence_needs_log_law")
                  .check(parse_scene(minimal, {"flow.turbulence=nezu-nakagawa"}))
                  .has_value());
  CHECK_FALSE(validator("turbulence_needs_log_law")
                  .check(parse_scene(minimal, {"flow.profile=uniform", "flow.velocity=0.3"}))
                  .has_value());
}

TEST_CASE("validator depth_above_grain", "[schema][validator]") {
  check_validator("depth_above_grain", minimal, {"flow.depth=5e-4"},
                  "flow.depth must be > sediment.diameter = 5e-04, got 5e-04");
  CHECK_THAT(error_of(minimal, {"flow.depth=5e-4"}), Catch::StartsWith("--set flow.depth=5e-4: "));
}

TEST_CASE("validator zero_plane_below_surface", "[schema][validator]") {
  check_validator("zero_plane_below_surface", minimal, {"flow.zero_plane_depth=0.1"},
                  "flow.zero_plane_depth must be < flow.depth = 0.1, got 0.1");
}

TEST_CASE("validator histogram_max_above_min", "[schema][validator]") {
  check_validator("histogram_max_above_min", minimal, {"histograms.velocity.min=30"},
                  "histograms.velocity.max must be > histograms.velocity.min = 30, got 20");
  check_validator("histogram_max_above_min", minimal, {"histograms.duration.max=-1"},
                  "histograms.duration.max must be > histograms.duration.min = 0, got -1");
}

TEST_CASE("validator histogram_bins_resolvable", "[schema][validator]") {
  // max - min overflows: every value went to one bin or none.
  check_validator("histogram_bins_resolvable", minimal, {"histograms.length.min=-1e308", "histograms.length.max=1e308", "histograms.length.bins=120"},
                  "(histograms.length.max - histograms.length.min) x histograms.length.bins must be at most "
                  "1.7976931348623157e+308 (every bin edge finite), got min = -1e+308, max = 1e+308, bins = 120");
  // max - min finite, but min + (max - min) k / bins overflows at k = 2: edges [0, 1.8e307, inf, ...].
  check_validator("histogram_bins_resolvable", minimal,
                  {"histograms.velocity.min=0", "histograms.velocity.max=1.7976931348623157e308", "histograms.velocity.bins=10"},
                  "(histograms.velocity.max - histograms.velocity.min) x histograms.velocity.bins must be at most "
                  "1.7976931348623157e+308 (every bin edge finite), got min = 0, max = 1.7976931348623157e+308, bins = 10");
  // 120 bins of 1e-8 D at 1e6 D: edges a few ulp apart.
  check_validator("histogram_bins_resolvable", minimal, {"histograms.length.min=1e6", "histograms.length.max=1000000.000001", "histograms.length.bins=120"},
                  "histograms.length.max - histograms.length.min must be > 0.00012 (120 bins, each wider than 1e-12 x 1e+06), "
                  "got 1e-06");
  CHECK_THAT(error_of(minimal, {"histograms.height.bins=1000000", "histograms.height.min=1", "histograms.height.max=1.0000001"}),
             Catch::Contains("histograms.height.max - histograms.height.min must be > 1e-06 (1000000 bins, each wider "
                             "than 1e-12 x 1), got 1e-07"));
  const Scene wide = parse_scene(minimal, {"histograms.length.min=-1e305", "histograms.length.max=1e305"});
  CHECK_FALSE(validator("histogram_bins_resolvable").check(wide).has_value());
  const Scene fine = parse_scene(minimal, {"histograms.length.min=1", "histograms.length.max=1.000001"});
  CHECK_FALSE(validator("histogram_bins_resolvable").check(fine).has_value());
}

TEST_CASE("validator hop_count_fits", "[schema][validator]") {
  // grains x (hops + burn_in) beyond the 64-bit hop counters: 2^62 x 2, and hops + burn_in itself overflowing.
  check_validator("hop_count_fits", minimal, {"ensemble.grains=4611686018427387904", "ensemble.hops=1", "ensemble.burn_in=1"},
                  "ensemble.grains x (ensemble.hops + ensemble.burn_in) = 4611686018427387904 x (1 + 1) must be at most "
                  "9223372036854775807 (the hop counters are 64-bit)");
  CHECK_THAT(error_of(minimal, {"ensemble.hops=9223372036854775807", "ensemble.grains=1"}),
             Catch::Contains("= 1 x (9223372036854775807 + 5) must be at most 9223372036854775807"));
  CHECK_THAT(error_of(minimal, {"ensemble.grains=3037000500", "ensemble.hops=3037000500", "ensemble.burn_in=0"}),
             Catch::StartsWith("--set ensemble.grains=3037000500: "));
  // The largest products that fit load.
  const Scene edge = parse_scene(minimal, {"ensemble.grains=1", "ensemble.hops=9223372036854775806", "ensemble.burn_in=1"});
  CHECK_FALSE(validator("hop_count_fits").check(edge).has_value());
  const Scene square = parse_scene(minimal, {"ensemble.grains=3037000499", "ensemble.hops=3037000499", "ensemble.burn_in=0"});
  CHECK_FALSE(validator("hop_count_fits").check(square).has_value());
}

TEST_CASE("validator entrainment_needs_turbulence", "[schema][validator]") {
  check_validator("entrainment_needs_turbulence", minimal, {"bed.entrainment=turbulent"},
                  "bed.entrainment = \"turbulent\" needs turbulent fluctuations: set flow.turbulence");
  // moment-balance is the default, with or without turbulence.
  CHECK(parse_scene(minimal, {}).bed.entrainment == EntrainmentLaw::MomentBalance);
  CHECK(parse_scene(minimal, {"flow.turbulence=nezu-nakagawa"}).bed.entrainment == EntrainmentLaw::MomentBalance);
}

TEST_CASE("validator pivot_angles_ordered: min + 1 <= max, min <= mean <= max", "[schema][validator]") {
  check_validator("pivot_angles_ordered", minimal, {"bed.pivot_angle_min_deg=40", "bed.pivot_angle_max_deg=40.5"},
                  "bed.pivot_angle_max_deg = 40.5 must be at least 1 above bed.pivot_angle_min_deg = 40");
  check_validator("pivot_angles_ordered", minimal, {"bed.pivot_angle_mean_deg=88"},
                  "bed.pivot_angle_mean_deg = 88 must lie in [10, 85] (bed.pivot_angle_min_deg, bed.pivot_angle_max_deg)");
}

TEST_CASE("validator derived_finite: u*, D/u*, Re* and w_s finite and > 0", "[schema][validator]") {
  check_validator("derived_finite", minimal, {"flow.shear_velocity=1e-320"},
                  "the time scale D/u* = inf must be finite and > 0; it follows from flow.shear_velocity, "
                  "sediment.diameter");
}

TEST_CASE("every validator has its test case", "[schema][validator]") {
  std::vector<std::string> names;
  for (const SceneValidator& v : scene_validators()) names.emplace_back(v.name);
  CHECK(names == std::vector<std::string>{"sediment_denser_than_fluid", "flow_given_once", "velocity_matches_profile",
                                          "turbulence_needs_log_law", "depth_above_grain", "zero_plane_below_surface",
                                          "entrainment_needs_turbulence", "pivot_angles_ordered",
                                          "histogram_max_above_min", "derived_finite", "histogram_bins_resolvable",
                                          "hop_count_fits"});
}

TEST_CASE("the resolved scene loads again to the same resolved scene, for every experiments/*.toml", "[schema]") {
  for (const fs::path& path : experiment_scenes()) {
    INFO(path);
    const Scene s = load_scene(path.string(), {"ensemble.grains=7"});
    const std::string resolved = resolved_scene_toml(s);
    CHECK_THAT(resolved, Catch::Contains("grains = 7\n"));
    const Scene again = parse_scene(resolved, {}, "resolved");
    CHECK(resolved_scene_toml(again) == resolved);
    CHECK(again.flow.shear_velocity == s.flow.shear_velocity);
    CHECK(again.histograms.at("duration").max == s.histograms.at("duration").max);
  }
  // Keys that do not apply are left out: the log law has no velocity, and u* given leaves out the stage.
  const std::string by_u = resolved_scene_toml(parse_scene(minimal, {}));
  CHECK_THAT(by_u, Catch::Contains("shear_velocity = 0.03\n"));
  CHECK_THAT(by_u, !Catch::Contains("transport_stage") && !Catch::Contains("\nvelocity ="));
  const std::string uniform = resolved_scene_toml(parse_scene(minimal, {"flow.profile=uniform", "flow.velocity=0.3"}));
  CHECK_THAT(uniform, Catch::Contains("\nvelocity = 0.3\n"));
  CHECK_THAT(resolved_scene_toml(parse_scene(minimal, {"bed.mass_ratio=inf"})), Catch::Contains("mass_ratio = inf\n"));
}

TEST_CASE("Python's tomllib reads the resolved scene with the values used", "[schema]") {
  testing::TempDir dir("schema-tomllib");
  const Scene s = load_scene(source_dir + "/experiments/gravel.toml", {"bed.mass_ratio=inf"});
  const fs::path toml = dir.path / "resolved.toml", out = dir.path / "out.txt";
  std::ofstream(toml) << resolved_scene_toml(s);
  const std::string script =
      "import tomllib,sys; d=tomllib.load(open(sys.argv[1],'rb')); "
      "print(d['sediment']['diameter'], d['flow']['transport_stage'], d['bed']['mass_ratio'], "
      "d['ensemble']['takeoff_velocity_ustar'], d['histograms']['length']['bins'], len(d))";
  const std::string cmd = "/usr/bin/python3 -c \"" + script + "\" '" + toml.string() + "' > '" + out.string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(testing::slurp(out) == "0.015 2.0 inf [2.0, 1.5] 128 9\n");
}

TEST_CASE("output files store the resolved scene as the root attribute scene_resolved", "[schema][hdf5_io]") {
  testing::TempDir dir("schema-resolved");
  const Scene scene = load_scene(source_dir + "/experiments/default.toml", {"ensemble.seed=5"});
  const Trajectory tr = trace_grain(scene, initial_takeoff_velocity(scene), 1, 0);
  const std::string path = (dir.path / "t.h5").string();
  save_trajectory(path, tr, scene);
  const std::string stored = H5Reader(path).string_attribute("/", "scene_resolved");
  CHECK(stored == resolved_scene_toml(scene));
  CHECK_THAT(stored, Catch::Contains("seed = 5\n"));
}
