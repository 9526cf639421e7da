// `saltation sweep`, run as a user would: the point files and index, resume, failed points, exit codes.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "saltation/io/h5file.hpp"
#include "../test_support.hpp"

namespace fs = std::filesystem;
using saltation::H5Reader;
using saltation::testing::slurp;
using saltation::testing::TempDir;
using Strings = std::vector<std::string>;

namespace {

struct Outcome {
  int exit_code;
  std::string out, err;
};

// The default scene at a few grains and hops: each point takes milliseconds.
const std::string kTiny = " --set ensemble.grains=8 --set ensemble.hops=4 --set ensemble.burn_in=1 ";
const std::string kGrid = " --vary flow.transport_stage=2:3:1 --vary bed.restitution=0.6,0.8 ";

// Runs `saltation ARGS` inside a scratch directory, $SCENE being experiments/default.toml.
struct SweepDir : TempDir {
  explicit SweepDir(const std::string& name) : TempDir("sweep-" + name) {}
  Outcome cli(const std::string& args) const { return sh("'" + std::string(SALTATION_CLI) + "' " + args); }
  Outcome sh(const std::string& line) const {
    const std::string out = (path / "stdout.txt").string(), err = (path / "stderr.txt").string();
    const std::string cmd = "cd '" + path.string() + "' && { " + line + "; } >'" + out + "' 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    Outcome r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
    fs::remove(out);
    fs::remove(err);
    return r;
  }
  Outcome sweep(const std::string& args) const {
    return cli("sweep " + std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml -o out --json" + kTiny + args);
  }
  fs::path file(const std::string& name) const { return path / "out" / name; }
};

std::string counts(const Outcome& r) {
  const auto begin = r.out.find("\"counts\"");
  return r.out.substr(begin, r.out.find('}', begin) - begin + 1);
}

std::string expected_counts(int done, int skipped, int failed, int pending) {
  return "\"counts\": {\n    \"done\": " + std::to_string(done) + ",\n    \"skipped-valid\": " + std::to_string(skipped) +
         ",\n    \"failed\": " + std::to_string(failed) + ",\n    \"pending\": " + std::to_string(pending) + "\n  }";
}

}  // namespace

TEST_CASE("sweep: a 2x2 grid writes 4 point files and the index, each point is the run of its --set", "[cli][sweep]") {
  SweepDir dir("grid");
  const Outcome r = dir.sweep(kGrid);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(counts(r) == expected_counts(4, 0, 0, 0));
  const H5Reader index(dir.file("index.h5").string());
  CHECK(index.string_attribute("/", "filetype") == "saltation-sweep-index");
  CHECK(index.int_array_attribute("/", "version") == std::vector<std::int64_t>{2, 0});
  // A grid over the varied keys: one coordinate (dimension scale) per key, every variable along both.
  CHECK(index.read_doubles("/flow.transport_stage") == std::vector<double>{2, 3});
  CHECK(index.read_doubles("/bed.restitution") == std::vector<double>{0.6, 0.8});
  for (const char* variable : {"/status", "/file", "/error", "/warnings", "/mean_length", "/stderr_velocity_flux",
                               "/n_height", "/std_velocity", "/outcome_rebound"}) {
    INFO(variable);
    CHECK(index.shape(variable) == std::vector<std::size_t>{2, 2});
    CHECK(index.is_attached(variable, "/flow.transport_stage", 0));
    CHECK(index.is_attached(variable, "/bed.restitution", 1));
  }
  CHECK(index.read_strings("/file") == Strings{"point_0000.h5", "point_0001.h5", "point_0002.h5", "point_0003.h5"});
  CHECK(index.read_strings("/status") == Strings(4, "done"));
  CHECK(index.read_strings("/error") == Strings(4, ""));

  // Point 2 (stage 3, e = 0.6) is byte for byte the run of the same scene with the same --set, in order.
  const Outcome run = dir.cli("run " + std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml -o run.h5" + kTiny +
                              "--set flow.transport_stage=3 --set bed.restitution=0.6 --quiet");
  REQUIRE(run.exit_code == 0);
  CHECK(slurp(dir.file("point_0002.h5")) == slurp(dir.path / "run.h5"));
  const H5Reader ran((dir.path / "run.h5").string());
  for (const char* q : {"length", "height", "duration", "velocity"}) {
    CHECK(index.read_doubles(std::string("/mean_") + q)[2] == ran.read_doubles(std::string("/hops/") + q + "/mean").at(0));
    CHECK(index.read_doubles(std::string("/stderr_") + q)[2] == ran.read_doubles(std::string("/hops/") + q + "/stderr").at(0));
  }
  CHECK(index.read_doubles("/mean_length")[0] != index.read_doubles("/mean_length")[3]);
}

TEST_CASE("sweep: a rerun skips the valid points and runs the missing or changed ones", "[cli][sweep]") {
  SweepDir dir("resume");
  REQUIRE(dir.sweep(kGrid).exit_code == 0);
  const auto stamp = fs::last_write_time(dir.file("point_0000.h5"));

  const Outcome again = dir.sweep(kGrid);
  REQUIRE(again.exit_code == 0);
  CHECK(counts(again) == expected_counts(0, 4, 0, 0));
  CHECK(fs::last_write_time(dir.file("point_0000.h5")) == stamp);
  CHECK(H5Reader(dir.file("index.h5").string()).read_strings("/status") == Strings(4, "skipped-valid"));

  // Without --json: the counts on stdout; --quiet drops the line per point on stderr.
  const Outcome text = dir.cli("sweep " + std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml -o out" +
                               kTiny + kGrid + "--quiet");
  CHECK(text.exit_code == 0);
  CHECK(text.out == "4 points -> out/index.h5: 0 done, 4 skipped-valid, 0 failed, 0 pending\n");
  CHECK(text.err.empty());

  fs::remove(dir.file("point_0001.h5"));
  const Outcome one = dir.sweep(kGrid);
  REQUIRE(one.exit_code == 0);
  CHECK(counts(one) == expected_counts(1, 3, 0, 0));
  CHECK_THAT(one.err, Catch::Contains("point_0001 [2/4] (flow.transport_stage=2 bed.restitution=0.8): done"));
  CHECK(H5Reader(dir.file("index.h5").string()).read_strings("/status") ==
        Strings{"skipped-valid", "done", "skipped-valid", "skipped-valid"});

  // A damaged file, or a file of another kind, is not a finished point.
  { std::ofstream(dir.file("point_0002.h5")) << "not HDF5"; }
  fs::copy_file(dir.file("index.h5"), dir.file("point_0003.h5"), fs::copy_options::overwrite_existing);
  CHECK(counts(dir.sweep(kGrid)) == expected_counts(2, 2, 0, 0));

  // Another --set changes every point's resolved scene.
  const Outcome changed = dir.sweep(kGrid + "--set ensemble.seed=7");
  REQUIRE(changed.exit_code == 0);
  CHECK(counts(changed) == expected_counts(4, 0, 0, 0));
  CHECK(H5Reader(dir.file("point_0003.h5").string()).uint64_attribute("/", "seed") == 7);
}

TEST_CASE("sweep: a bad value fails its point only, leaves no file, and exits 1", "[cli][sweep]") {
  SweepDir dir("bad");
  const Outcome r = dir.sweep("--vary bed.restitution=0.5,1.5,0.7");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("saltation: point_0001 (bed.restitution=1.5) failed: --set bed.restitution=1.5"));
  CHECK_THAT(r.err, Catch::Contains("1 of 3 sweep points did not finish"));
  CHECK(counts(r) == expected_counts(2, 0, 1, 0));
  CHECK_FALSE(fs::exists(dir.file("point_0001.h5")));
  CHECK(fs::exists(dir.file("point_0002.h5")));
  for (const auto& entry : fs::directory_iterator(dir.path / "out"))
    CHECK(entry.path().string().find(".tmp") == std::string::npos);
  const H5Reader index(dir.file("index.h5").string());
  CHECK(index.read_strings("/status") == Strings{"done", "failed", "done"});
  const std::string error = index.read_strings("/error")[1];
  CHECK_THAT(error, Catch::Contains("bed.restitution"));
  CHECK_THAT(error, Catch::Contains("in [0, 1]"));
  CHECK(std::isnan(index.read_doubles("/mean_length")[1]));
  CHECK_FALSE(std::isnan(index.read_doubles("/mean_length")[2]));

  // Once the value is fixed, the point runs and its .error goes.
  const Outcome fixed = dir.sweep("--vary bed.restitution=0.5,0.9,0.7");
  CHECK(fixed.exit_code == 0);
  CHECK(counts(fixed) == expected_counts(1, 2, 0, 0));
  CHECK_FALSE(fs::exists(dir.file("point_0001.error")));
}

TEST_CASE("sweep: a point that records no hop fails, as `run` exits 3, and the others go on", "[cli][sweep]") {
  SweepDir dir("no-hops");
  const Outcome r = dir.sweep("--set flow.transport_stage=20 --vary flow.depth=0.0011,0.05");
  CHECK(r.exit_code == 1);
  CHECK(counts(r) == expected_counts(1, 0, 1, 0));
  CHECK_FALSE(fs::exists(dir.file("point_0000.h5")));
  const H5Reader index(dir.file("index.h5").string());
  CHECK(index.read_strings("/status") == Strings{"failed", "done"});
  CHECK_THAT(index.read_strings("/error")[0], Catch::Contains("no hop was recorded"));
  CHECK_THAT(index.read_strings("/error")[0], Catch::Contains("above_surface="));
}

TEST_CASE("sweep: --fail-fast stops at the first failed point and still writes the index", "[cli][sweep]") {
  SweepDir dir("fail-fast");
  const Outcome r = dir.sweep("--vary bed.restitution=1.5,0.5,0.6 --fail-fast");
  CHECK(r.exit_code == 1);
  CHECK(counts(r) == expected_counts(0, 0, 1, 2));
  CHECK(fs::exists(dir.file("point_0000.error")));
  CHECK_FALSE(fs::exists(dir.file("point_0001.h5")));
  CHECK(H5Reader(dir.file("index.h5").string()).read_strings("/status") == Strings{"failed", "pending", "pending"});
}

TEST_CASE("sweep: a bad grid is exit 2 before any point runs", "[cli][sweep]") {
  SweepDir dir("args");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--vary flow.stage=1,2", "flow.stage is not a scene key"},
      {"--vary flow.depth=0.1:0.2:0", "STEP must be > 0"},
      {"--vary flow.depth=0:1:0.01 --vary bed.restitution=0:1:0.01", "has 10201 points (101 x 101), more than the 10000"},
      {"--vary bed.restitution=0.5,0.6 --set bed.restitution=0.5", "bed.restitution is also a --vary key"},
      {"--vary bed.restitution=0.5 --vary bed.restitution=0.6", "given twice"},
      // The common --set is validated once, as run does: not one .error per point.
      {"--vary flow.transport_stage=2,3 --set bed.restitution=2", "--set bed.restitution=2: bed.restitution must be in [0, 1]"},
      {"--vary flow.transport_stage=2,3 --set bogus.key=1", "--set bogus.key=1: unknown section [bogus]"},
      {"--vary flow.transport_stage=2,3 --set abc", "--set abc: expected section.key=value"},
      {"--vary flow.transport_stage=2,3 --grains 0", "ensemble.grains"},
      {"--vary ensemble.seed=1,2 --seed 3", "ensemble.seed is also a --vary key"},
      {"--vary bed.restitution=0:1:1e-300", "1e+300 values, more than the 10000"}};
  for (const auto& [args, message] : cases) {
    INFO(args);
    const Outcome r = dir.sweep(args);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(message));
  }
  CHECK_FALSE(fs::exists(dir.path / "out"));
  CHECK(dir.cli("sweep nowhere.toml --vary flow.depth=1 -o out").exit_code == 2);
}

TEST_CASE("sweep: --grains, --hops, --seed as run, integer keys exact, warnings printed and in the index", "[cli][sweep]") {
  SweepDir dir("shortcuts");
  const Outcome r = dir.cli("sweep " + std::string(SALTATION_SOURCE_DIR) +
                            "/experiments/default.toml -o out --grains 8 --hops 4 --set ensemble.burn_in=1 "
                            "--set bed.entrainment=fixed "
                            "--vary flow.transport_stage=0.5,2 --vary ensemble.seed=1000000000000001:1000000000000002:1");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const H5Reader index(dir.file("index.h5").string());
  CHECK(index.read_uint64("/ensemble.seed") == std::vector<std::uint64_t>{1000000000000001, 1000000000000002});
  CHECK(index.read_doubles("/n_length") == std::vector<double>{32, 32, 32, 32});  // 8 grains x 4 hops
  CHECK(H5Reader(dir.file("point_0001.h5").string()).uint64_attribute("/", "seed") == 1000000000000002);
  // The stage-0.5 points warn, on stderr and in the index; the stage-2 points do not.
  const std::vector<std::string> warnings = index.read_strings("/warnings");
  REQUIRE(warnings.size() == 4);
  CHECK_THAT(warnings[0], Catch::Contains("below the threshold of motion"));
  CHECK(warnings[1] == warnings[0]);
  CHECK(warnings[2].empty());
  CHECK_THAT(r.err, Catch::Contains("saltation: warning: point_0000 (flow.transport_stage=0.5 ensemble.seed=1000000000000001): "
                                    "the transport stage"));
  CHECK_THAT(r.err, !Catch::Contains("warning: point_0002"));
}

TEST_CASE("sweep: the index is never stale, a shrunk grid leaves no old points, stale temporaries go", "[cli][sweep]") {
  SweepDir dir("stale");
  const std::string scene = std::string(SALTATION_SOURCE_DIR) + "/experiments/default.toml";
  REQUIRE(dir.sweep("--set bed.restitution=0.7 --vary flow.transport_stage=2:6:1").exit_code == 0);
  // The same directory, another --set, interrupted at point 2 (it runs for minutes): the index lists no point
  // of the earlier sweep as done.
  const Outcome r = dir.sh("(sh -c true & gone=$!; wait $gone; touch out/index.h5.tmp-$gone out/point_0004.h5.tmp-$gone; "
                            "'" + std::string(SALTATION_CLI) + "' sweep " + scene + " -o out -q --set bed.restitution=0.65 "
                            "--set ensemble.burn_in=1 --hops 4 --vary ensemble.grains=8,9,100000000,10,11 & pid=$!; "
                            "while [ ! -e out/point_0002.h5.tmp-$pid ]; do sleep 0.05; done; kill -INT $pid; wait $pid; echo exit=$?)");
  INFO(r.err);
  CHECK_THAT(r.out, Catch::Contains("exit=130"));
  const H5Reader index(dir.file("index.h5").string());
  CHECK(index.string_attribute("/", "set") == "bed.restitution=0.65\nensemble.burn_in=1\nensemble.hops=4\n");
  CHECK(index.read_uint64("/ensemble.grains") == std::vector<std::uint64_t>{8, 9, 100000000, 10, 11});
  const Strings status = index.read_strings("/status");
  CHECK(status[2] == "pending");
  CHECK(status[3] == "pending");
  CHECK(status[4] == "pending");
  for (std::size_t k = 0; k < 2; ++k) CHECK((status[k] == "done" || status[k] == "pending"));
  CHECK(fs::is_directory(dir.path / "out"));
  for (const auto& entry : fs::directory_iterator(dir.path / "out"))
    CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);
  // A 2-point grid in the same directory: points 2-4 of the 5-point grid are removed, and said so.
  const Outcome shrunk = dir.sweep("--vary flow.transport_stage=2,3");
  CHECK(shrunk.exit_code == 0);
  CHECK_THAT(shrunk.err, Catch::Contains("removed 3 point file(s) of an earlier, larger grid"));
  CHECK_FALSE(fs::exists(dir.file("point_0002.h5")));
  CHECK_FALSE(fs::exists(dir.file("point_0004.h5")));
}
