#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <hdf5.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <utility>
#include <string>

#include "saltation/config/quantities.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/core/build_info.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/io/ensemble_file.hpp"
#include "saltation/io/h5file.hpp"
#include "saltation/io/report.hpp"
#include "saltation/io/table.hpp"
#include "saltation/io/trajectory_file.hpp"
#include "saltation/config/scene.hpp"
#include "../test_support.hpp"

using namespace saltation;
namespace fs = std::filesystem;

using saltation::testing::TempDir;

namespace {
// The default scene on the regular bed with turbulent entrainment (the rest records).
Scene small_scene() {
  return load_scene(std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml",
                    {"ensemble.grains=16", "ensemble.hops=10", "ensemble.burn_in=2", "ensemble.seed=42",
                     "bed.geometry=regular", "bed.entrainment=turbulent"});
}

// A statistic of version 3: a scalar dataset.
double real(const H5Reader& in, const std::string& dataset) {
  const std::vector<double> v = in.read_doubles(dataset);
  REQUIRE(v.size() == 1);
  return v[0];
}
std::uint64_t count(const H5Reader& in, const std::string& dataset) {
  const std::vector<std::uint64_t> v = in.read_uint64(dataset);
  REQUIRE(v.size() == 1);
  return v[0];
}
}  // namespace

TEST_CASE("ensemble file: root attributes, histograms and moments as in docs/file_format.md", "[hdf5_io]") {
  TempDir dir("hdf5-ensemble");
  const Scene scene = small_scene();
  const EnsembleResult r = run_ensemble(scene);
  const std::string path = (dir.path / "run.h5").string();
  {
    H5Writer file(path);
    write_ensemble(file, r, scene);
    file.commit();
  }
  REQUIRE(dir.entries() == 1);  // the temporary file was renamed, not copied
  const H5Reader in(path);
  CHECK(in.string_attribute("/", "filetype") == "saltation-ensemble");
  CHECK(in.int_array_attribute("/", "version") == std::vector<std::int64_t>{3, 1});
  CHECK(in.uint64_attribute("/", "seed") == 42);
  CHECK(in.uint64_attribute("/", "grains") == 16);
  CHECK(in.uint64_attribute("/", "hops_per_grain") == 10);
  CHECK(in.uint64_attribute("/", "burn_in") == 2);
  CHECK(in.string_attribute("/", "scene") == scene.source_text);
  CHECK(in.string_attribute("/", "scene").find("# --set ensemble.seed=42") != std::string::npos);
  CHECK(in.string_attribute("/", "program_version") == SALTATION_VERSION);
  CHECK(in.uint64_attribute("/", "hops_flown") == r.hops_flown);

  // /hops: every recorded hop; /hops_rebound (2.2): those that started with a rebound, in the same layout.
  for (const auto& [root, stats] : {std::pair{"/hops/", &r.quantities}, std::pair{"/hops_rebound/", &r.quantities_rebound}})
  for (const QuantityStats& s : *stats) {
    const std::string g = root + std::string(to_string(s.quantity));
    const HistogramSpec spec = histogram_spec(scene, s.quantity);
    const auto counts = in.read_uint64(g + "/counts");
    const auto edges = in.read_doubles(g + "/edges");
    REQUIRE(counts.size() == spec.bins);
    REQUIRE(edges.size() == spec.bins + 1);
    CHECK(edges.front() == spec.min);
    CHECK(edges.back() == Approx(spec.max));
    const std::uint64_t n = count(in, g + "/n");
    CHECK(n == s.moments.n);
    CHECK(n > 0);
    CHECK(std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}) + count(in, g + "/underflow") +
              count(in, g + "/overflow") ==
          n);
    CHECK(real(in, g + "/mean") == s.moments.mean);
    CHECK(real(in, g + "/std") == s.moments.std());
    CHECK(real(in, g + "/stderr") == s.stderr_of_mean);
    CHECK_THROWS_AS(in.string_attribute(g, "units"), IoError);  // units once, on the variables
    CHECK(in.string_attribute(g + "/mean", "units") == in.string_attribute(g + "/centres", "units"));
  }
  // /outcomes: one dataset along the labels.
  const auto outcomes = in.read_uint64("/outcomes/hops");
  const auto labels = in.read_strings("/outcomes/outcome");
  REQUIRE(outcomes.size() == kOutcomeCount);
  REQUIRE(labels.size() == kOutcomeCount);
  for (int k = 0; k < kOutcomeCount; ++k) {
    CHECK(outcomes[k] == r.outcomes[k]);
    CHECK(labels[k] == to_string(static_cast<Outcome>(k)));
  }
  CHECK(in.is_attached("/outcomes/hops", "/outcomes/outcome", 0));
  CHECK(std::accumulate(outcomes.begin(), outcomes.end(), std::uint64_t{0}) == r.hops_flown);
  CHECK(count(in, "/outcomes/reentrainment") == r.reentrainments);
  CHECK(r.quantities_rebound[0].moments.n < r.quantities[0].moments.n);
  CHECK(count(in, "/rest/n") == r.rest.moments.n);
  CHECK(count(in, "/rest/n") == r.reentrainments);
  CHECK(real(in, "/rest/mean") == r.rest.moments.mean);
  CHECK(in.double_attribute("/rest/mean", "units_si_factor") == scene.sediment.diameter / scene.flow.shear_velocity);
  CHECK(count(in, "/rest/stayed_at_rest") == r.rest.stayed_at_rest);
}

TEST_CASE("ensemble file 2.0: each histogram has centres and bounds as dimension scales, with units", "[hdf5_io]") {
  TempDir dir("hdf5-scales");
  const Scene scene = small_scene();
  const std::string path = (dir.path / "run.h5").string();
  {
    H5Writer file(path);
    write_ensemble(file, run_ensemble(scene), scene);
    file.commit();
  }
  const H5Reader in(path);
  for (int q = 0; q < kQuantityCount; ++q) {
    const std::string g = std::string("/hops/") + to_string(static_cast<Quantity>(q));
    INFO(g);
    const auto edges = in.read_doubles(g + "/edges");
    const auto centres = in.read_doubles(g + "/centres");
    const auto bounds = in.read_doubles(g + "/bounds");
    REQUIRE(centres.size() + 1 == edges.size());
    REQUIRE(in.shape(g + "/bounds") == std::vector<std::size_t>{centres.size(), 2});
    for (std::size_t k = 0; k < centres.size(); ++k) {
      CHECK(centres[k] == 0.5 * (edges[k] + edges[k + 1]));
      CHECK(bounds[2 * k] == edges[k]);
      CHECK(bounds[2 * k + 1] == edges[k + 1]);
    }
    CHECK(in.is_attached(g + "/counts", g + "/centres", 0));
    CHECK(in.is_attached(g + "/bounds", g + "/centres", 0));
    CHECK(in.is_attached(g + "/bounds", g + "/nv", 1));
    CHECK_FALSE(in.is_attached(g + "/counts", g + "/edges", 0));
    CHECK(in.string_attribute(g + "/centres", "bounds") == "bounds");
    // The dimension-scale bookkeeping of libhdf5's H5DS: fixed-length ASCII by its specification.
    CHECK(in.string_attribute(g + "/centres", "CLASS") == "DIMENSION_SCALE");
    CHECK(in.string_attribute(g + "/centres", "NAME") == "centres");
    CHECK_FALSE(in.is_variable_utf8_string(g + "/centres", "NAME"));
    CHECK(in.string_attribute(g + "/nv", "NAME") == "This is a netCDF dimension but not a netCDF variable.         2");
    CHECK(in.string_attribute(g + "/counts", "units") == "1");
    CHECK(in.string_attribute(g + "/counts", "long_name").find("number of hops per bin of ") == 0);
    for (const char* coordinate : {"/centres", "/edges", "/bounds"})
      CHECK(in.string_attribute(g + coordinate, "units") == in.string_attribute(g + "/centres", "units"));
  }
  // Lengths in D and velocities in u*: a scaled SI unit and its factor.
  CHECK(in.string_attribute("/hops/length/centres", "units") == "0.0005 m");  // default.toml: D = 0.5 mm
  CHECK(in.double_attribute("/hops/height/edges", "units_si_factor") == scene.sediment.diameter);
  CHECK(in.string_attribute("/hops/velocity/bounds", "units") == fmt::format("{} m/s", scene.flow.shear_velocity));
  CHECK(in.double_attribute("/hops/velocity/centres", "units_si_factor") == scene.flow.shear_velocity);
  CHECK(in.string_attribute("/hops/duration/centres", "units") == "s");
  CHECK(in.string_attribute("/hops/takeoff_angle/centres", "units") == "degree");
  CHECK_THROWS_AS(in.double_attribute("/hops/duration/centres", "units_si_factor"), IoError);  // SI already
}

namespace {
// The string attributes of every object in `path`, split into variable-length UTF-8 ones and the others.
// CLASS and NAME are left out: the HDF5 dimension-scale specification makes them fixed-length ASCII.
struct StringAttributes {
  std::vector<std::string> utf8, other;
  std::string object;  // the object being visited
};

herr_t sort_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  auto& found = *static_cast<StringAttributes*>(data);
  if (std::string(name) == "CLASS" || std::string(name) == "NAME") return 0;
  const hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  if (H5Tget_class(type) == H5T_STRING) {
    const bool utf8 = H5Tis_variable_str(type) > 0 && H5Tget_cset(type) == H5T_CSET_UTF8;
    (utf8 ? found.utf8 : found.other).push_back(found.object + "@" + name);
  }
  H5Tclose(type);
  H5Aclose(attr);
  return 0;
}

herr_t visit_object(hid_t file, const char* name, const H5O_info_t*, void* data) {
  static_cast<StringAttributes*>(data)->object = std::string(name) == "." ? "/" : "/" + std::string(name);
  const hid_t object = H5Oopen(file, name, H5P_DEFAULT);
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, nullptr, sort_attribute, data);
  H5Oclose(object);
  return 0;
}

StringAttributes string_attributes(const std::string& path) {
  StringAttributes found;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, visit_object, &found, H5O_INFO_BASIC);
  H5Fclose(file);
  return found;
}
}  // namespace

TEST_CASE("every string attribute of ensemble, trajectory and table files is variable-length UTF-8", "[hdf5_io]") {
  TempDir dir("hdf5-strings");
  const Scene scene = small_scene();
  const std::string run = (dir.path / "run.h5").string(), traj = (dir.path / "t.h5").string(),
                    table = (dir.path / "table.h5").string();
  {
    H5Writer file(run);
    write_ensemble(file, run_ensemble(scene), scene);
    file.commit();
  }
  save_trajectory(traj, trace_grain(scene, initial_takeoff_velocity(scene), 2, 0), scene);
  Table t({"a", "b"});
  t.add_row({1.0, 2.0});
  write_table_file(t, {"saltation-test-table", {{"x", 1.0}}, {{"law", "coulomb"}}}, table, "-o");
  for (const std::string& path : {run, traj, table}) {
    INFO(path);
    const StringAttributes found = string_attributes(path);
    CHECK(found.other.empty());
    CHECK(std::count(found.utf8.begin(), found.utf8.end(), "/@filetype") == 1);
  }
  const auto in_run = string_attributes(run).utf8;
  for (const char* name : {"/@scene", "/@scene_resolved", "/@git_commit", "/@build_type", "/@program_version",
                           "/hops/length/centres@units", "/hops/length/counts@long_name",
                           "/derived/shields@units", "/derived@regime", "/@Conventions", "/@title",
                           "/@source", "/@history"})
    CHECK(std::count(in_run.begin(), in_run.end(), name) == 1);
  // They read back as text, with non-ASCII characters intact.
  const H5Reader in(table);
  CHECK(in.string_attribute("/", "law") == "coulomb");
  CHECK(in.string_array_attribute("/", "columns") == std::vector<std::string>{"a", "b"});
  CHECK(in.int_array_attribute("/", "version") == std::vector<std::int64_t>{2, 1});
  const H5Reader tr(traj);
  CHECK(tr.read_strings("/hops/outcome").size() == 2);
  const std::string utf8_path = (dir.path / "utf8.h5").string();
  {
    H5Writer file(utf8_path);
    file.attribute("/", "note", std::string("\xce\xbc" "m, 20 \xc2\xb0" "C"));  // "µm, 20 °C"
    file.attribute("/", "empty", std::string());
    file.commit();
  }
  const H5Reader u(utf8_path);
  CHECK(u.string_attribute("/", "note") == "\xce\xbc" "m, 20 \xc2\xb0" "C");
  CHECK(u.string_attribute("/", "empty").empty());
  CHECK(u.is_variable_utf8_string("/", "note"));
}

TEST_CASE("an error before commit leaves no file, temporary or final", "[hdf5_io]") {
  TempDir dir("hdf5-error");
  const Scene scene = small_scene();
  const EnsembleResult r = run_ensemble(scene);
  const std::string path = (dir.path / "run.h5").string();
  const auto fail_midway = [&] {
    H5Writer file(path);
    write_ensemble(file, r, scene);
    throw IoError("disk full (simulated)");
  };
  CHECK_THROWS_AS(fail_midway(), IoError);
  CHECK(dir.entries() == 0);
  // A cancelled run throws before anything is written.
  std::atomic<bool> cancel{true};
  RunOptions options;
  options.cancel = &cancel;
  const auto interrupted = [&] {
    H5Writer file(path);
    write_ensemble(file, run_ensemble(scene, options), scene);
    file.commit();
  };
  CHECK_THROWS_AS(interrupted(), Interrupted);
  CHECK(dir.entries() == 0);
}

TEST_CASE("trajectory files: HDF5 arrays, CSV rows with step/dense marks, other extensions rejected", "[hdf5_io]") {
  TempDir dir("hdf5-trajectory");
  const Scene scene = small_scene();
  const Trajectory tr = trace_grain(scene, initial_takeoff_velocity(scene), 3, 2);
  const std::string h5 = (dir.path / "t.h5").string(), csv = (dir.path / "t.csv").string();
  save_trajectory(h5, tr, scene);
  save_trajectory(csv, tr, scene);
  CHECK_THROWS_AS(save_trajectory((dir.path / "t.txt").string(), tr, scene), InputError);
  CHECK(dir.entries() == 2);

  const H5Reader in(h5);
  CHECK(in.string_attribute("/", "filetype") == "saltation-trajectory");
  const auto t = in.read_doubles("/trajectory/t");
  const auto step_end = in.read_uint64("/trajectory/step_end");
  REQUIRE(t.size() == tr.points.size());
  REQUIRE(step_end.size() == t.size());
  CHECK(in.read_doubles("/trajectory/x").back() == tr.points.back().sample.position.x());
  const auto steps = std::count(step_end.begin(), step_end.end(), 1u);
  CHECK(steps > 0);
  CHECK(steps < static_cast<long>(t.size()));  // dense samples too
  CHECK(in.read_doubles("/hops/length_D").size() == 3);
  for (const char* column : {"/trajectory/x", "/trajectory/v", "/trajectory/step_end"})
    CHECK(in.is_attached(column, "/trajectory/t", 0));  // netCDF readers see one dimension `t`
  CHECK(in.string_attribute("/trajectory/t", "units") == "s");
  CHECK(in.string_attribute("/trajectory/u", "units") == "m/s");
  CHECK(in.string_attribute("/hops/length_D", "units") == "0.0005 m");
  CHECK(in.string_attribute("/hops/takeoff_deg", "units") == "degree");
  CHECK(in.read_strings("/hops/outcome").size() == 3);
  const auto starts = in.read_strings("/hops/start");
  REQUIRE(starts.size() == 3);
  CHECK(starts[0] == "entrainment");  // the first hop of a grain
  const auto centre = in.read_doubles("/hops/height_centre_D"), lowest = in.read_doubles("/hops/height_D");
  REQUIRE(centre.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) CHECK(centre[k] == Approx(lowest[k] + 0.5));
  CHECK(in.read_doubles("/hops/velocity_ustar").size() == 3);

  std::ifstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  CHECK(header == "t,x,y,u,v,hop,kind");
  std::size_t rows = 0, step_rows = 0;
  while (std::getline(lines, row)) {
    ++rows;
    step_rows += row.size() > 5 && row.compare(row.size() - 5, 5, ",step") == 0;
  }
  CHECK(rows == tr.points.size());
  CHECK(step_rows == static_cast<std::size_t>(steps));
}

namespace {
// `git rev-parse HEAD` of the source tree, or "" when that fails (no git, not a checkout).
std::string source_head() {
  const std::string cmd = std::string("git -C '") + SALTATION_SOURCE_DIR + "' rev-parse HEAD 2>/dev/null";
  std::string out;
  if (FILE* pipe = ::popen(cmd.c_str(), "r")) {
    char buf[128];
    while (std::fgets(buf, sizeof buf, pipe)) out += buf;
    if (::pclose(pipe) != 0) out.clear();
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// The provenance every output file carries: build info at the root, the derived quantities in /derived.
void check_provenance(const H5Reader& in, const Scene& scene) {
  CHECK(in.string_attribute("/", "program_version") == SALTATION_VERSION);
  CHECK(in.string_attribute("/", "build_type") == build_info().build_type);
  CHECK_FALSE(std::string(build_info().build_type).empty());
  const std::string commit = in.string_attribute("/", "git_commit");
  const std::string head = source_head();
  if (head.empty()) {
    CHECK(commit == "unknown");
  } else {
    CHECK(commit == head);  // regenerated at each build, so it follows HEAD
  }
  const double R = scene.sediment.density / scene.fluid.density - 1.0;
  const double g = scene.fluid.gravity, D = scene.sediment.diameter, u = scene.flow.shear_velocity;
  CHECK(real(in, "/derived/shear_velocity_m_s") == scene.flow.shear_velocity);
  CHECK(in.string_attribute("/derived/shear_velocity_m_s", "units") == "m/s");
  CHECK(real(in, "/derived/R") == Approx(R));
  CHECK(real(in, "/derived/shields") == Approx(u * u / (R * g * D)));
  CHECK(in.string_attribute("/derived/shields", "units") == "1");
  CHECK(real(in, "/derived/shear_reynolds") == Approx(u * D / scene.fluid.kinematic_viscosity));
  CHECK(real(in, "/derived/time_scale_s") == Approx(D / u));
  CHECK(in.string_attribute("/derived/time_scale_s", "units") == "s");
  const double ws = real(in, "/derived/settling_velocity_m_s");
  CHECK(ws > 0.0);
  CHECK(ws < std::sqrt(4.0 / 3.0 * R * g * D / 0.4));  // below Newton-regime drag's (C_D >= 0.4) terminal speed
  CHECK(real(in, "/derived/response_time_s") > 0.0);
  CHECK(real(in, "/derived/critical_shields") > 0.0);
  CHECK(real(in, "/derived/transport_stage") ==
        Approx(real(in, "/derived/shields") / real(in, "/derived/critical_shields")));
  CHECK_FALSE(in.string_attribute("/derived", "regime").empty());
}
}  // namespace

TEST_CASE("ensemble and trajectory files carry the build and the derived quantities of check", "[hdf5_io]") {
  TempDir dir("hdf5-provenance");
  const Scene scene = small_scene();
  const std::string run = (dir.path / "run.h5").string(), traj = (dir.path / "t.h5").string();
  {
    H5Writer file(run);
    write_ensemble(file, run_ensemble(scene), scene);
    file.commit();
  }
  save_trajectory(traj, trace_grain(scene, initial_takeoff_velocity(scene), 2, 0), scene);
  for (const std::string& path : {run, traj}) {
    INFO(path);
    check_provenance(H5Reader(path), scene);
  }
}

TEST_CASE("a trajectory of 5000 hops writes: per-hop outcomes and starts are datasets, not 64 KiB attributes",
          "[hdf5_io]") {
  TempDir dir("hdf5-traj-long");
  const Scene scene = small_scene();
  const Trajectory tr = trace_grain(scene, initial_takeoff_velocity(scene), 5000, 0);
  REQUIRE(tr.hops.size() == 5000);
  const std::string h5 = (dir.path / "t.h5").string();
  save_trajectory(h5, tr, scene);  // as attributes, the outcomes failed above about 4090 hops
  const H5Reader in(h5);
  const auto outcomes = in.read_strings("/hops/outcome"), starts = in.read_strings("/hops/start");
  REQUIRE(outcomes.size() == 5000);
  REQUIRE(starts.size() == 5000);
  for (std::size_t k = 0; k < tr.hops.size(); k += 997) {
    CHECK(outcomes[k] == to_string(tr.hops[k].outcome));
    CHECK(starts[k] == to_string(tr.hops[k].start));
  }
  CHECK(in.read_doubles("/hops/length_D").size() == 5000);
}

TEST_CASE("a failed trajectory write leaves neither the file nor its temporary", "[hdf5_io]") {
  TempDir dir("hdf5-traj-fail");
  const Scene scene = small_scene();
  const Trajectory tr = trace_grain(scene, initial_takeoff_velocity(scene), 2, 0);
  fs::create_directories(dir.path / "t.csv" / "occupied");  // rename onto a non-empty directory fails
  CHECK_THROWS_AS(save_trajectory((dir.path / "t.csv").string(), tr, scene), IoError);
  fs::remove_all(dir.path / "t.csv");
  CHECK(dir.entries() == 0);
  CHECK_THROWS_AS(save_trajectory((dir.path / "no" / "t.csv").string(), tr, scene), IoError);
  CHECK(dir.entries() == 0);
}

TEST_CASE("run_header and run_report: a long output path is printed whole, every quantity is reported", "[hdf5_io]") {
  const Scene scene = small_scene();
  const EnsembleResult r = run_ensemble(scene);
  const std::string path = "/tmp/" + std::string(300, 'p') + ".h5";
  CHECK(run_header(scene, path) == "16 grains x 10 hops (+2 burn-in) -> " + path + "\n");
  const std::string report = run_report(r);
  for (const QuantityStats& s : r.quantities) CHECK_THAT(report, Catch::Contains(to_string(s.quantity)));
}

TEST_CASE("JSON summaries: insertion order, non-finite numbers as null, shortest round-trip numbers", "[hdf5_io]") {
  const Scene scene = small_scene();
  const EnsembleResult r = run_ensemble(scene);
  const Json summary = ensemble_summary(r);
  std::vector<std::string> keys;
  for (const auto& item : summary.items()) keys.push_back(item.key());
  CHECK(keys.front() == "grains");
  CHECK(keys.back() == "hops_per_second");
  CHECK(keys[4] == "quantities");
  const std::string text = summary.dump();
  CHECK_THAT(text, Catch::Contains("\"grains\":16,\"hops_per_grain\":10,\"burn_in\":2,\"seed\":42"));
  const Json special = {{"nan", std::nan("")}, {"inf", HUGE_VAL}, {"tenth", 0.1}, {"third", 1.0 / 3.0}};
  CHECK(special.dump() == "{\"nan\":null,\"inf\":null,\"tenth\":0.1,\"third\":0.3333333333333333}");
  CHECK(Json::parse(special.dump())["third"].get<double>() == 1.0 / 3.0);
}

TEST_CASE("ensemble file 2.1: nonfinite, /velocity_flux, /joint histograms and /samples, identical for 1 and 2 threads",
          "[hdf5_io]") {
  TempDir dir("hdf5-joint");
  const Scene scene = small_scene();
  std::string bytes[2];
  EnsembleResult results[2];
  for (int t = 0; t < 2; ++t) {
    RunOptions options;
    options.threads = t + 1;
    options.samples = 25;
    results[t] = run_ensemble(scene, options);
    const std::string path = (dir.path / fmt::format("run{}.h5", t)).string();
    H5Writer file(path);
    write_ensemble(file, results[t], scene);
    file.commit();
    bytes[t] = saltation::testing::slurp(path);
  }
  CHECK(bytes[0] == bytes[1]);
  const EnsembleResult& r = results[0];
  const H5Reader in((dir.path / "run0.h5").string());
  CHECK(count(in, "/hops/height_centre/nonfinite") == 0);
  CHECK(real(in, "/velocity_flux/value") == r.velocity_flux.value);
  CHECK(real(in, "/velocity_flux/stderr") == r.velocity_flux.stderr_of_value);
  CHECK(in.string_attribute("/velocity_flux/value", "units") == fmt::format("{} m/s", scene.flow.shear_velocity));
  for (int j = 0; j < kJointCount; ++j) {
    const std::string group = std::string("/joint/") + joint_name(j);
    const JointHistogram& h = r.joint[j].histogram;
    CHECK(in.shape(group + "/counts") == std::vector<std::size_t>{h.x_spec.bins, h.y_spec.bins});
    CHECK(in.read_uint64(group + "/counts") == h.counts);
    CHECK(in.read_doubles(group + "/x_edges").size() == h.x_spec.bins + 1);
    CHECK(in.read_doubles(group + "/y_edges").back() == h.y_spec.max);
    CHECK(in.is_attached(group + "/counts", group + "/x", 0));
    CHECK(in.is_attached(group + "/counts", group + "/y", 1));
    CHECK(in.string_attribute(group, "x") == to_string(h.x));
    CHECK(in.string_attribute(group, "y") == to_string(h.y));
    CHECK(count(in, group + "/n") == r.joint[j].moments.n);
    CHECK(real(in, group + "/r") == r.joint[j].moments.correlation());
  }
  CHECK(in.string_attribute("/joint/incidence_takeoff", "x") == "incidence_angle");
  const std::vector<std::uint64_t> grain = in.read_uint64("/samples/grain");
  REQUIRE(grain.size() == 25);
  CHECK(std::is_sorted(grain.begin(), grain.end()));
  CHECK(in.read_uint64("/samples/hop")[0] == scene.ensemble.burn_in);
  CHECK(in.read_strings("/samples/start").size() == 25);
  CHECK(in.read_doubles("/samples/length")[3] == r.samples[3].values[0]);
  CHECK(in.is_attached("/samples/start", "/samples/sample", 0));
  CHECK(in.is_attached("/samples/length", "/samples/sample", 0));
  const Json summary = ensemble_summary(r);
  CHECK(summary.at("correlations").at("incidence_takeoff").get<double>() == r.joint[0].moments.correlation());
  CHECK(summary.at("correlations").at("length_height").get<double>() == r.joint[1].moments.correlation());
  CHECK(summary.at("velocity_flux").at("value").get<double>() == r.velocity_flux.value);
  CHECK(summary.at("quantities").at("length").at("nonfinite").get<std::uint64_t>() == 0);
  // Without --samples there is no /samples group.
  const std::string plain = (dir.path / "plain.h5").string();
  {
    H5Writer file(plain);
    write_ensemble(file, run_ensemble(scene), scene);
    file.commit();
  }
  CHECK(!H5Reader(plain).exists("/samples"));
}

TEST_CASE("a streamed trajectory holds at most one chunk of points and reads back as the one kept in memory",
          "[hdf5_io][trajectory]") {
  TempDir dir("hdf5-traj-stream");
  const Scene scene = small_scene();
  const Trajectory whole = trace_grain(scene, initial_takeoff_velocity(scene), 40, 3);
  const std::string kept = (dir.path / "kept.h5").string(), streamed = (dir.path / "streamed.h5").string();
  save_trajectory(kept, whole, scene);
  constexpr std::size_t kChunk = 100;
  std::vector<Hop> hops;
  std::uint64_t written = 0;
  std::size_t max_buffered = 0;
  {
    H5Writer file(streamed);
    TrajectoryFileWriter writer(file, scene, kChunk);
    hops = trace_grain(scene, initial_takeoff_velocity(scene), 40, 3, 0,
                       [&](const TrajectoryPoint& p) { writer.add(p); });
    writer.finish(hops);
    written = writer.written();
    max_buffered = writer.max_buffered();
    file.commit();
  }
  REQUIRE(whole.points.size() > 10 * kChunk);  // several chunks
  CHECK(written == whole.points.size());       // every point written...
  CHECK(max_buffered <= kChunk);               // ...never more than a chunk of them held
  CHECK(hops.size() == whole.hops.size());
  const H5Reader a(kept), b(streamed);
  for (const char* name : {"t", "x", "y", "u", "v"})
    CHECK(a.read_doubles(std::string("/trajectory/") + name) == b.read_doubles(std::string("/trajectory/") + name));
  for (const char* name : {"hop", "step_end"})
    CHECK(a.read_uint64(std::string("/trajectory/") + name) == b.read_uint64(std::string("/trajectory/") + name));
  CHECK(a.read_doubles("/hops/length_D") == b.read_doubles("/hops/length_D"));
  CHECK(b.is_attached("/trajectory/x", "/trajectory/t", 0));
  CHECK(b.string_attribute("/trajectory/y", "units") == "m");
  CHECK(a.read_doubles("/trajectory/t").size() == whole.points.size());
}

namespace {
// The datasets of `path` by whether they carry the Fletcher32 filter; scalars, empty netCDF dimensions and
// variable-length strings (which libhdf5 filters not) are left out.
struct Checksums {
  std::vector<std::string> with, without;
};

herr_t sort_dataset(hid_t file, const char* name, const H5O_info_t* info, void* data) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  const hid_t space = H5Dget_space(set), type = H5Dget_type(set), dcpl = H5Dget_create_plist(set);
  bool fletcher = false;
  for (int k = 0; k < H5Pget_nfilters(dcpl); ++k) {
    unsigned flags = 0;
    std::size_t elements = 0;
    fletcher = fletcher || H5Pget_filter2(dcpl, k, &flags, &elements, nullptr, 0, nullptr, nullptr) == H5Z_FILTER_FLETCHER32;
  }
  const bool skip = H5Sget_simple_extent_type(space) == H5S_SCALAR || H5Tis_variable_str(type) > 0 ||
                    H5Dget_storage_size(set) == 0;
  if (!skip) (fletcher ? static_cast<Checksums*>(data)->with : static_cast<Checksums*>(data)->without).push_back(name);
  H5Pclose(dcpl);
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(set);
  return 0;
}

Checksums checksums(const std::string& path) {
  Checksums found;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, sort_dataset, &found, H5O_INFO_BASIC);
  H5Fclose(file);
  return found;
}
}  // namespace

TEST_CASE("every numeric array of ensemble, trajectory and table files has a Fletcher32 checksum", "[hdf5_io]") {
  TempDir dir("hdf5-checksums");
  const Scene scene = small_scene();
  const std::string run = (dir.path / "run.h5").string(), traj = (dir.path / "t.h5").string(),
                    table = (dir.path / "table.h5").string();
  {
    RunOptions options;
    options.samples = 5;
    H5Writer file(run);
    write_ensemble(file, run_ensemble(scene, options), scene);
    file.commit();
  }
  save_trajectory(traj, trace_grain(scene, initial_takeoff_velocity(scene), 2, 0), scene);
  Table t({"a", "b"});
  t.add_row({1.0, 2.0});
  write_table_file(t, {"saltation-test-table", {{"x", 1.0}}, {{"law", "coulomb"}}}, table, "-o");
  for (const std::string& path : {run, traj, table}) {
    INFO(path);
    const Checksums found = checksums(path);
    CHECK(found.without.empty());
    CHECK(found.with.size() >= 2);
  }
  // A flipped byte in the data of a dataset is a read error, not a changed value.
  const std::vector<double> length = H5Reader(run).read_doubles("/samples/length");
  std::string bytes = saltation::testing::slurp(run);
  const std::string needle(reinterpret_cast<const char*>(length.data()), length.size() * sizeof(double));
  const std::size_t at = bytes.find(needle);
  REQUIRE(at != std::string::npos);
  bytes[at + 3] = static_cast<char>(bytes[at + 3] ^ 0x10);
  std::ofstream(run, std::ios::binary) << bytes;
  CHECK_THROWS_AS(H5Reader(run).read_doubles("/samples/length"), IoError);
}
