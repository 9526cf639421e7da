// OpenMC-style regression test: every regression scene (the shipped experiments/*.toml and one small scene
// per feature in tests/regression/scenes/) at a fixed seed must reproduce the means and counts stored in
// tests/regression/reference.json, so that any change in results is seen and has to be accepted on
// purpose (scripts/update_regression_reference.sh "why").
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "regression_scenes.hpp"
#include "saltation/config/scene.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/io/hdf5_io.hpp"

using namespace saltation;
using nlohmann::json;

namespace {

std::vector<std::string> missing_from(const std::set<std::string>& names, const std::set<std::string>& in) {
  std::vector<std::string> missing;
  for (const std::string& name : names)
    if (!in.count(name)) missing.push_back(name);
  return missing;
}

// The scene's `saltation run --json` summary (the JSON text, so a non-finite mean reads as null).
Json run_summary(const std::string& scene, const json& ref) {
  RunOptions options;
  options.threads = ref.at("threads").get<int>();
  const Scene s = load_scene(regression::kSourceDir + "/" + scene, regression::overrides(ref, scene));
  return Json::parse(ensemble_summary(run_ensemble(s, options)).dump());
}

double number_or_nan(const Json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

void check_means(const json& expected, const Json& summary, double tolerance) {
  for (const auto& [pointer, mean] : expected.items()) {
    const Json& actual = summary.at(json::json_pointer(pointer));
    if (mean.is_null()) {
      INFO("mean " << pointer);
      CHECK(actual.is_null());
      continue;
    }
    const double got = number_or_nan(actual), want = mean.get<double>();
    INFO("mean " << pointer << ", relative deviation " << (got - want) / want);
    CHECK(got == Approx(want).epsilon(tolerance));
  }
}

void check_counts(const json& expected, const Json& summary) {
  for (const auto& [pointer, count] : expected.items()) {
    INFO("count " << pointer);
    CHECK(summary.at(json::json_pointer(pointer)).get<std::uint64_t>() == count.get<std::uint64_t>());
  }
}

}  // namespace

TEST_CASE("regression: every scene has a reference entry and every entry a scene", "[regression]") {
  const json ref = regression::reference();
  const std::set<std::string> files = regression::scene_files();
  std::set<std::string> stored;
  for (const auto& [scene, _] : ref.at("scenes").items()) stored.insert(scene);
  INFO("run scripts/update_regression_reference.sh \"why\" after adding or removing a scene");
  CHECK(missing_from(files, stored) == std::vector<std::string>{});
  CHECK(missing_from(stored, files) == std::vector<std::string>{});
  CHECK(!ref.at("history").empty());
}

TEST_CASE("regression: every scene reproduces its reference means and counts", "[regression]") {
  const json ref = regression::reference();
  const double tolerance = ref.at("tolerance").at("mean_relative").get<double>();
  for (const auto& [scene, expected] : ref.at("scenes").items()) {
    DYNAMIC_SECTION("scene " << scene) {
      REQUIRE(!expected.at("means").empty());
      REQUIRE(!expected.at("counts").empty());
      const Json summary = run_summary(scene, ref);
      check_means(expected.at("means"), summary, tolerance);
      check_counts(expected.at("counts"), summary);
    }
  }
}
