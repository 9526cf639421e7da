#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "saltation/io/h5file.hpp"
#include "../test_support.hpp"

namespace fs = std::filesystem;
using saltation::H5Reader;
using saltation::testing::slurp;
using saltation::testing::TempDir;

namespace {

struct Result {
  int exit_code;
  std::string out;
  std::string err;
};

// A scratch directory that runs the CLI inside it.
struct WorkDir : TempDir {
  explicit WorkDir(const std::string& name) : TempDir("cli-" + name) {}

  // Runs a shell line in this directory with $CLI and $SCENE set; captures stdout and stderr.
  Result sh(const std::string& line) const {
    const fs::path out = path.parent_path() / (path.filename().string() + ".out");
    const fs::path err = path.parent_path() / (path.filename().string() + ".err");
    const std::string cmd = "cd '" + path.string() + "' && CLI='" + SALTATION_CLI + "' SCENE='" + SALTATION_SOURCE_DIR +
                            "/experiments/default.toml' sh -c '" + line + "' >'" + out.string() + "' 2>'" +
                            err.string() + "'";
    const int status = std::system(cmd.c_str());
    Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
    fs::remove(out);
    fs::remove(err);
    return r;
  }
};

const std::string kSmall = " --grains 20 --hops 10 --set ensemble.burn_in=2 ";

// Starts `command` in the background of an empty directory, waits (at most 2 min) until it has opened its
// temporary output, then sends SIG`signal` and prints "exit=N". Only then is its InterruptGuard installed:
// sh starts a background job with SIGINT ignored, so an earlier SIGINT would be lost (under ASan, reaching
// the guard takes about 1 s).
std::string interrupt_once_started(const std::string& command, const std::string& signal) {
  return command + " & pid=$!; for _ in $(seq 1200); do [ -n \"$(ls -A)\" ] && break; sleep 0.1; done; kill -" +
         signal + " $pid; wait $pid; echo exit=$?";
}

}  // namespace

TEST_CASE("saltation run: 1 and 2 threads write identical statistics, --json summary", "[cli][run]") {
  WorkDir dir("run");
  const Result one = dir.sh("$CLI run $SCENE" + kSmall + "--seed 9 --threads 1 -o one.h5 --json");
  const Result two = dir.sh("$CLI run $SCENE" + kSmall + "--seed 9 --threads 2 -o two.h5 --json");
  INFO(one.err << two.err);
  REQUIRE(one.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  CHECK(one.err.empty());  // stderr is not a terminal here: no progress line
  CHECK(dir.entries() == 2);
  for (const char* key : {"\"hops_per_second\"", "\"wall_time_s\"", "\"stderr\"", "\"outcomes\"", "\"rebound\"",
                          "\"grain_collisions_skipped_dilute\": false", "\"output\": \"two.h5\""})
    CHECK_THAT(two.out, Catch::Contains(key));
  CHECK_THAT(two.out, Catch::Contains("\"threads\": 2"));
  CHECK_THAT(two.out, Catch::Contains("\"seed\": 9"));

  const H5Reader a((dir.path / "one.h5").string()), b((dir.path / "two.h5").string());
  CHECK(a.uint64_attribute("/", "grains") == 20);
  CHECK(a.uint64_attribute("/", "hops_per_grain") == 10);
  CHECK(a.uint64_attribute("/", "seed") == 9);
  for (const char* q : {"length", "height", "duration", "takeoff_angle", "incidence_angle", "collision_angle",
                        "velocity"}) {
    const std::string g = std::string("/hops/") + q;
    CHECK(a.read_uint64(g + "/counts") == b.read_uint64(g + "/counts"));
    CHECK(a.read_doubles(g + "/mean") == b.read_doubles(g + "/mean"));
    CHECK(a.read_doubles(g + "/stderr") == b.read_doubles(g + "/stderr"));
  }
  // Everything else too (std, under/overflow, outcomes): the files are byte-identical.
  CHECK(slurp(dir.path / "one.h5") == slurp(dir.path / "two.h5"));
}

TEST_CASE("saltation run: default output name, text report, dilute collisions reported as skipped", "[cli][run]") {
  WorkDir dir("run-default");
  const Result r = dir.sh("$CLI run $SCENE" + kSmall);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(dir.path / "default.h5"));
  CHECK_THAT(r.out, Catch::Contains("length [D]"));
  CHECK_THAT(r.out, Catch::Contains("hops/s"));
  const Result dilute =
      dir.sh("$CLI run $SCENE" + kSmall + "-o d.h5 --json --set grain_collisions.mode=mean-force "
             "--set grain_collisions.concentration=1e-4");
  INFO(dilute.err);
  CHECK(dilute.exit_code == 0);
  CHECK_THAT(dilute.out, Catch::Contains("\"grain_collisions_skipped_dilute\": true"));
  CHECK_THAT(dir.sh("$CLI run $SCENE" + kSmall + "-o d.h5 --set grain_collisions.mode=mean-force "
                    "--set grain_collisions.concentration=1e-4").out,
             Catch::Contains("skipped: dilute"));
}

TEST_CASE("saltation run: bad input exits 2 naming the argument, and writes nothing", "[cli][run]") {
  WorkDir dir("run-bad");
  const Result grains = dir.sh("$CLI run $SCENE --grains 0 -o x.h5");
  CHECK(grains.exit_code == 2);
  CHECK_THAT(grains.err, Catch::Contains("ensemble.grains"));
  const Result threads = dir.sh("$CLI run $SCENE --threads 0 -o x.h5");
  CHECK(threads.exit_code == 2);
  CHECK_THAT(threads.err, Catch::Contains("--threads"));
  const Result key = dir.sh("$CLI run $SCENE --set ensemble.grainz=3 -o x.h5");
  CHECK(key.exit_code == 2);
  CHECK_THAT(key.err, Catch::Contains("ensemble.grainz"));
  const Result seed = dir.sh("$CLI run $SCENE --seed 99999999999999999999 -o x.h5");  // no silent saturation
  CHECK(seed.exit_code == 2);
  CHECK_THAT(seed.err, Catch::Contains("--seed (ensemble.seed) must be an integer in [0, 9223372036854775807]"));
  const Result txt = dir.sh("$CLI run $SCENE" + kSmall + "-o x.txt");
  CHECK(txt.exit_code == 2);
  CHECK_THAT(txt.err, Catch::Contains("-o must name a file ending in .h5"));
  const Result takeoff = dir.sh("$CLI trajectory $SCENE --takeoff-ustar nan,2");
  CHECK(takeoff.exit_code == 2);
  CHECK_THAT(takeoff.err, Catch::Contains("--takeoff-ustar"));
  const Result traj_ext = dir.sh("$CLI trajectory $SCENE --takeoff-ustar 2,2 -o v.txt");
  CHECK(traj_ext.exit_code == 2);
  const Result unwritable = dir.sh("$CLI run $SCENE" + kSmall + "-o no/such/dir/x.h5");
  CHECK(unwritable.exit_code == 1);
  CHECK_THAT(unwritable.err, Catch::Contains("no/such/dir/x.h5"));
  CHECK(dir.entries() == 0);
}

TEST_CASE("saltation run: SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGUSR1, SIGALRM stop the run, exit 128 + N, no file left",
          "[cli][run][interrupt]") {
  WorkDir dir("run-interrupt");
  const std::pair<const char*, int> signals[] = {{"INT", 2}, {"TERM", 15}, {"HUP", 1}, {"PIPE", 13}, {"USR1", 10}, {"ALRM", 14}};
  for (const auto& [signal, number] : signals) {
    // Long enough (~minutes) that it is surely still running when the signal arrives.
    const Result r = dir.sh(interrupt_once_started("$CLI run $SCENE --grains 10000000 --threads 2 -o big.h5", signal));
    INFO(signal << ": " << r.out << r.err);
    // The header, printed before the run, then the exit code as a shell reports a process killed by the signal.
    CHECK(r.out == "10000000 grains x 50 hops (+5 burn-in) -> big.h5\nexit=" + std::to_string(128 + number) + "\n");
    CHECK(r.err == (number == 13 ? std::string() : "saltation: interrupted by SIG" + std::string(signal) + "\n"));
    CHECK(dir.entries() == 0);
  }
}

TEST_CASE("saltation trajectory: JSON hops, CSV with step and dense rows, bad takeoff rejected", "[cli][trajectory]") {
  WorkDir dir("trajectory");
  const Result json = dir.sh("$CLI trajectory $SCENE --takeoff-ustar 2,2 --hops 3 --json");
  INFO(json.err);
  REQUIRE(json.exit_code == 0);
  for (const char* key : {"\"length_D\"", "\"height_D\"", "\"duration_s\"", "\"takeoff_deg\"", "\"incidence_deg\""})
    CHECK_THAT(json.out, Catch::Contains(key));
  CHECK(dir.entries() == 0);  // --json without -o writes no trajectory

  // On the regular bed: the first takeoff from the contact plane, y = D/2.
  const Result csv = dir.sh("$CLI trajectory $SCENE --takeoff-ustar 2,2 --hops 2 --set bed.geometry=regular -o t.csv");
  REQUIRE(csv.exit_code == 0);
  const std::string text = slurp(dir.path / "t.csv");
  CHECK(text.rfind("t,x,y,u,v,hop,kind\n", 0) == 0);
  CHECK_THAT(text, Catch::Contains(",0,step\n"));
  CHECK_THAT(text, Catch::Contains(",1,dense\n"));
  // Deterministic: the same command gives the same file.
  REQUIRE(dir.sh("$CLI trajectory $SCENE --takeoff-ustar 2,2 --hops 2 --set bed.geometry=regular -o u.csv").exit_code ==
          0);
  CHECK(slurp(dir.path / "u.csv") == text);

  CHECK(dir.sh("$CLI trajectory $SCENE --takeoff-ustar 2 -o v.csv").exit_code == 2);
  // --takeoff (m/s, where the scene takes u*) is an error naming --takeoff-ustar.
  const Result old = dir.sh("$CLI trajectory $SCENE --takeoff 0.05,0.05 -o v.csv");
  CHECK(old.exit_code == 2);
  CHECK_THAT(old.err, Catch::Contains("--takeoff-ustar"));
  // --takeoff-ustar is in u*: the first row's velocity is (2, 2) u* with u* = 0.0249785 m/s (default scene).
  CHECK_THAT(text, Catch::StartsWith("t,x,y,u,v,hop,kind\n0,0,0.00025,0.04995691896,0.04995691896,0,step\n"));
  const Result ext = dir.sh("$CLI trajectory $SCENE --takeoff-ustar 2,2 -o v.txt");
  CHECK(ext.exit_code == 2);
  CHECK_THAT(ext.err, Catch::Contains(".csv or .h5"));
  CHECK(!fs::exists(dir.path / "v.csv"));
  CHECK(!fs::exists(dir.path / "v.txt"));
}

TEST_CASE("saltation run: no recorded hop below the threshold of motion names the grains that stayed at rest",
          "[cli][run][warnings]") {
  WorkDir dir("run-no-hops-at-rest");
  const Result r = dir.sh("$CLI run $SCENE --grains 8 --hops 5 --set flow.transport_stage=0.3 -o x.h5");
  INFO(r.err);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.err, Catch::Contains("8 of the 8 grains stayed at rest for bed.max_rest_time_D_ustar"));
  CHECK_THAT(r.err, Catch::Contains("deposition=8"));
  CHECK(dir.entries() == 0);
}

namespace {
// The root attribute `warnings` of an ensemble file, one line each, read with h5py.
std::string file_warnings(const WorkDir& dir, const std::string& file) {
  return dir.sh(R"py(/usr/bin/python3 -c "import h5py, sys
for w in h5py.File(sys.argv[1]).attrs[\"warnings\"]: print(w if isinstance(w, str) else w.decode())" )py" + file).out;
}
}  // namespace

TEST_CASE("saltation run: no recorded hop exits 3 with the outcome counts, and writes no file", "[cli][run][warnings]") {
  WorkDir dir("run-no-hops");
  const Result r = dir.sh("$CLI run $SCENE --grains 20 --hops 5 --set flow.depth=0.0011 --set flow.transport_stage=20 -o x.h5");
  INFO(r.err);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.err, Catch::Contains("saltation: error: no hop was recorded"));
  CHECK_THAT(r.err, Catch::Contains("the grains left the water"));
  CHECK_THAT(r.err, Catch::Contains("above_surface=20"));
  CHECK_THAT(r.err, Catch::Contains("saltation: warning: flow.depth"));  // the scene warning came first
  CHECK(r.out == "20 grains x 5 hops (+5 burn-in) -> x.h5\n");  // the header alone: no report
  CHECK(dir.entries() == 0);
}

TEST_CASE("saltation run: warnings on stderr and in the file, none on the default scene, --quiet keeps the summary",
          "[cli][run][warnings]") {
  WorkDir dir("run-warnings");
  const Result plain = dir.sh("$CLI run $SCENE" + kSmall + "-o plain.h5 --quiet");
  INFO(plain.err);
  REQUIRE(plain.exit_code == 0);
  CHECK(plain.err.empty());
  CHECK_THAT(plain.out, Catch::Contains("length [D]"));  // --quiet silences progress only
  CHECK(file_warnings(dir, "plain.h5").empty());
  const Result json = dir.sh("$CLI run $SCENE" + kSmall + "-o j.h5 --quiet --json");
  CHECK(json.out.front() == '{');
  CHECK_THAT(json.out, !Catch::Contains("length [D]"));
  CHECK_THAT(json.out, Catch::Contains("\"warnings\": []"));

  const Result narrow = dir.sh("$CLI run $SCENE" + kSmall + "-o narrow.h5 --set histograms.length.max=5 "
                               "--set sediment.diameter=0.35 --set flow.depth=5");
  INFO(narrow.err);
  REQUIRE(narrow.exit_code == 0);
  CHECK_THAT(narrow.err, Catch::Contains("saltation: warning: sediment.diameter = 0.35 m is above 0.3 m"));
  CHECK_THAT(narrow.err, Catch::Contains("saltation: warning: histograms.length = [-2, 5) D holds"));
  CHECK_THAT(narrow.err, Catch::Contains(" histograms.length.max >= "));  // after "set" or "... and"
  std::string expected;
  for (std::size_t start = 0; start < narrow.err.size();) {
    const std::size_t end = narrow.err.find('\n', start);
    expected += narrow.err.substr(start + std::string("saltation: warning: ").size(), end - start - 20 + 1);
    start = end + 1;
  }
  CHECK(file_warnings(dir, "narrow.h5") == expected);  // the same lines, without the prefix
}

TEST_CASE("saltation check prints the magnitude warnings, --json lists them", "[cli][check][warnings]") {
  WorkDir dir("check-warnings");
  const Result text = dir.sh("$CLI check $SCENE --set flow.transport_stage=0.5");
  CHECK(text.exit_code == 0);
  CHECK_THAT(text.err, Catch::Contains("saltation: warning: the transport stage tau*/tau*c = 0.5 is below 1"));
  const Result json = dir.sh("$CLI check $SCENE --json --set flow.depth=0.001");
  CHECK_THAT(json.out, Catch::Contains("\"warnings\": [\n    \"flow.depth = 0.001 m is below 3 D"));
  CHECK(dir.sh("$CLI check $SCENE").err.empty());
  CHECK_THAT(dir.sh("$CLI check $SCENE --json").out, Catch::Contains("\"warnings\": []"));
}

TEST_CASE("saltation run: histograms.Q.max = auto gives the same edges twice, stored in the file, check says auto",
          "[cli][run][pilot]") {
  WorkDir dir("run-auto");
  const std::string line = "$CLI run $SCENE" + kSmall + "--set histograms.length.max=auto --quiet -o ";
  REQUIRE(dir.sh(line + "a.h5").exit_code == 0);
  REQUIRE(dir.sh(line + "b.h5").exit_code == 0);
  const H5Reader a((dir.path / "a.h5").string()), b((dir.path / "b.h5").string());
  const std::vector<double> edges = a.read_doubles("/hops/length/edges");
  CHECK(edges == b.read_doubles("/hops/length/edges"));
  CHECK(edges.back() != 60.0);  // not the default range
  CHECK(edges.size() == 125);   // the bins stay
  CHECK_THAT(a.string_attribute("/", "scene_resolved"), Catch::Contains("max = \"auto\""));
  // Line by line: std::regex recurses once a character, and [\s\S]* over the whole listing overflows the stack
  // under AddressSanitizer.
  const std::string listing = dir.sh("$CLI check $SCENE --set histograms.length.max=auto").out;
  std::istringstream lines(listing);
  int auto_lines = 0;
  for (std::string l; std::getline(lines, l);)
    auto_lines += std::regex_search(l, std::regex(R"(histograms\.length\.max +"auto")"));
  CHECK(auto_lines == 1);
  const Result bad = dir.sh("$CLI check $SCENE --set histograms.length.min=auto");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("histograms.length.min must be a number"));
}

TEST_CASE("saltation help, did you mean, --version", "[cli]") {
  WorkDir dir("help");
  CHECK(dir.sh("$CLI help run").out == dir.sh("$CLI run --help").out);
  CHECK(dir.sh("$CLI help").out == dir.sh("$CLI --help").out);
  CHECK_THAT(dir.sh("$CLI help trajectory").out, Catch::Contains("--grain"));
  const Result typo = dir.sh("$CLI rnu $SCENE");
  CHECK(typo.exit_code == 2);
  CHECK(typo.err == "saltation: error: unknown command 'rnu'; did you mean 'run'?\n");
  const Result help_typo = dir.sh("$CLI help chekc");
  CHECK(help_typo.exit_code == 2);
  CHECK_THAT(help_typo.err, Catch::Contains("did you mean 'check'?"));
  const Result far = dir.sh("$CLI frobnicate");
  CHECK(far.exit_code == 2);
  CHECK_THAT(far.err, Catch::Contains("unknown command 'frobnicate'; the commands are collide, bed, check, run"));
  CHECK_THAT(dir.sh("$CLI --version").out, Catch::Matches(R"(saltation \S+ \(git ([0-9a-f]{12}|unknown), \S+\)\n)"));
}

TEST_CASE("a misspelt option is an error suggesting the nearest option of its command", "[cli]") {
  WorkDir dir("option-typo");
  const Result grain = dir.sh("$CLI run $SCENE --grain 10");
  CHECK(grain.exit_code == 2);
  CHECK(grain.err == "saltation: error: unknown option '--grain'; did you mean '--grains'?\n");
  const Result restitution = dir.sh("$CLI collide --v1 1,0 --v2 0,0 --restitutoin=0.5");
  CHECK(restitution.exit_code == 2);
  CHECK_THAT(restitution.err, Catch::Contains("unknown option '--restitutoin'; did you mean '--restitution'?"));
  CHECK_THAT(dir.sh("$CLI --verison").err, Catch::Contains("unknown option '--verison'; did you mean '--version'?"));
  // Nothing within two edits: the command's options are listed; hidden options (--e, --f) are never offered.
  const Result far = dir.sh("$CLI bed --incidence 30 --frobnicate 1");
  CHECK(far.exit_code == 2);
  CHECK_THAT(far.err, Catch::Contains("unknown option '--frobnicate' of saltation bed; its options are "));
  CHECK_THAT(far.err, Catch::Contains("--restitution"));
  CHECK(far.err.find("--e,") == std::string::npos);
  const Result key = dir.sh("$CLI sweep $SCENE --vary bed.restitutoin=0.5 -o s");
  CHECK(key.exit_code == 2);
  CHECK_THAT(key.err, Catch::Contains("did you mean bed.restitution?"));
}

TEST_CASE("help text: no type names, every default shown, the schema help readable", "[cli]") {
  WorkDir dir("help-format");
  // An option line: its names, an optional placeholder (GRAINS, SET ...), then its description.
  const std::regex option_line(R"(^  (-[-\w]+(?:,-[-\w]+)*)( [A-Z_]+(?: \.\.\.)?)?(?:\s+(.*))?$)");
  for (const std::string command : {"collide", "bed", "check", "run", "trajectory", "schema", "sweep", "splash", "help"}) {
    const std::string help = dir.sh("$CLI " + command + " --help").out;
    INFO(command << ":\n" << help);
    CHECK_FALSE(std::regex_search(help, std::regex(R"(\b(TEXT|INT|UINT|FLOAT|ENUM|BOOLEAN)\b|Excludes|\[Exactly|\[[-\d.]+ - [-\d.]+\])")));
    std::istringstream lines(help);
    std::string line, description;
    int values = 0;
    while (std::getline(lines, line)) {
      std::smatch m;
      if (!std::regex_match(line, m, option_line) || !m[2].matched) continue;
      description = m[3].matched && !m[3].str().empty() ? m[3].str() : (std::getline(lines, description), description);
      INFO(line << " / " << description);
      CHECK((description.find("default") != std::string::npos || description.find("(required)") != std::string::npos));
      ++values;
    }
    if (command != "schema" && command != "help") CHECK(values > 0);
  }
  const std::string run = dir.sh("$CLI run --help").out;
  CHECK_THAT(run, Catch::Contains("--grains GRAINS"));
  CHECK_THAT(run, Catch::Contains("--samples SAMPLES"));
  CHECK_THAT(run, Catch::Contains("(default: 0)"));
  const std::string schema = dir.sh("$CLI schema --help").out;
  CHECK(schema.rfind("Print the scene schema: the key table (--markdown, as in docs/scene_keys.md) or the reference "
                     "scene (--toml); give one of the two\nUsage: ", 0) == 0);
  CHECK(std::regex_search(schema, std::regex(R"(\n  --markdown +every key as a markdown table \(or --toml\)\n)")));
}

TEST_CASE("saltation run prints its header before the run, not after", "[cli][run]") {
  WorkDir dir("header");
  // The run is stopped once it has opened its temporary output: its stdout then holds the header alone.
  const Result r = dir.sh("mkdir o; $CLI run $SCENE --grains 1000000 -o o/big.h5 >out.txt 2>/dev/null & pid=$!; "
                          "for _ in $(seq 1200); do [ -n \"$(ls -A o)\" ] && break; sleep 0.1; done; "
                          "cat out.txt; kill -TERM $pid; wait $pid");
  CHECK(r.out == "1000000 grains x 50 hops (+5 burn-in) -> o/big.h5\n");
  const Result json = dir.sh("$CLI run $SCENE" + kSmall + "-o small.h5 --json");
  CHECK(json.out.rfind("{", 0) == 0);  // --json: the JSON object alone on stdout
}

TEST_CASE("saltation trajectory --grain I and --seed S: the streams of run", "[cli][trajectory]") {
  WorkDir dir("trajectory-grain");
  const auto hops = [&](const std::string& args) {
    const Result r = dir.sh("$CLI trajectory $SCENE --hops 3 --json " + args);
    INFO(args << ": " << r.err);
    CHECK(r.exit_code == 0);
    return r.out;
  };
  const std::string grain0 = hops(""), grain7 = hops("--grain 7");
  CHECK(hops("--grain 0") == grain0);
  CHECK(hops("--takeoff-ustar 2,2") == grain0);  // the default scene's takeoff velocity
  CHECK(grain7 != grain0);
  CHECK(hops("--grain 7 --seed 3") == hops("--grain 7 --set ensemble.seed=3"));
  CHECK(hops("--grain 7 --seed 3") != grain7);
  const Result bad = dir.sh("$CLI trajectory $SCENE --grain -1");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--grain (grain index) must be an integer in [0, "));
}

TEST_CASE("saltation trajectory integrates at rtol 1e-8 unless the scene or --set gives the tolerance",
          "[cli][trajectory]") {
  WorkDir dir("trajectory-tolerance");
  const auto json = [&](const std::string& args) { return dir.sh("$CLI trajectory $SCENE --hops 2 --json " + args).out; };
  const std::string tight = json("");
  REQUIRE_THAT(tight, Catch::Contains("\"hops\""));
  CHECK(tight == json("--set integrator.rtol=1e-8 --set integrator.atol=1e-11"));
  CHECK(tight != json("--set integrator.rtol=1e-6"));  // a given tolerance is used as given
}

TEST_CASE("a directory as the scene, or as an output file, exits 2 naming the path before any work", "[cli]") {
  WorkDir dir("directories");
  fs::create_directories(dir.path / "scene.toml");
  for (const char* command : {"check", "run", "trajectory"}) {
    const Result r = dir.sh(std::string("$CLI ") + command + " scene.toml");
    INFO(command << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err == "saltation: error: scene file 'scene.toml' is a directory\n");  // not an empty scene
  }
  const Result sweep = dir.sh("$CLI sweep scene.toml --vary flow.transport_stage=2,3 -o points");
  CHECK(sweep.exit_code == 2);
  CHECK_THAT(sweep.err, Catch::Contains("scene file 'scene.toml' is a directory"));
  fs::remove(dir.path / "scene.toml");

  for (const char* name : {"d.h5", "d.csv"}) fs::create_directories(dir.path / name);
  const std::string commands[] = {"run $SCENE" + kSmall + "-o d.h5", "run $SCENE" + kSmall + "--json -o d.h5",
                                  "trajectory $SCENE --hops 3 -o d.h5", "trajectory $SCENE --hops 3 -o d.csv",
                                  "collide --v1 0.89,0.45 --v2 0,-1 -o d.csv", "bed --incidence 45 -o d.h5",
                                  "splash --incidence 30 --samples 10 -o d.csv"};
  for (const std::string& command : commands) {
    const Result r = dir.sh(std::string("$CLI ") + command);
    INFO(command << ": " << r.err);
    CHECK(r.exit_code == 2);  // an IoError (exit 1) after the work before
    CHECK_THAT(r.err, Catch::Matches("saltation: error: -o must name a file, got the directory 'd\\.(h5|csv)'\n"));
    CHECK(r.out.empty());  // no report of a finished run
  }
  CHECK(dir.entries() == 2);  // the two directories, empty: no temporary left
  CHECK(fs::is_empty(dir.path / "d.h5"));
  // The sweep's -o is a directory; an existing file there is the error.
  { std::ofstream(dir.path / "points") << "x"; }
  const Result file = dir.sh("$CLI sweep $SCENE --vary flow.transport_stage=2,3 -o points");
  CHECK(file.exit_code == 2);
  CHECK(file.err == "saltation: error: -o must name a directory, got the file 'points'\n");
  CHECK(slurp(dir.path / "points") == "x");
}

TEST_CASE("an empty option value exits 2 naming the option, and writes nothing", "[cli]") {
  WorkDir dir("empty-values");
  const std::pair<std::string, std::string> cases[] = {
      {"collide --v1 0.89,0.45 --v2 0,-1 --e \"\"", "--e"},  // --e, hidden from the help
      {"collide --v1 0.89,0.45 --v2 0,-1 --restitution \"\"", "--restitution"},
      {"bed --incidence 45 --friction \"\"", "--friction"},
      {"run $SCENE" + kSmall + "-o \"\"", "-o"},  // not a run into the default file
      {"run $SCENE" + kSmall + "--set \"\"", "--set"},
      {"trajectory $SCENE --hops 3 -o \"\"", "-o"},
      {"check \"\"", "scene"},
      {"sweep $SCENE --vary flow.transport_stage=2,3 -o \"\"", "-o"},
      // Options with a range check: the empty value is named before CLI11's "Value  not in range".
      {"run $SCENE" + kSmall + "--threads \"\"", "--threads"},
      {"trajectory $SCENE --hops \"\"", "--hops"},
      {"trajectory $SCENE --dense \"\"", "--dense"},
      {"run $SCENE" + kSmall + "--samples \"\"", "--samples"},
      {"splash --incidence 30 --samples \"\"", "--samples"}};
  for (const auto& [command, option] : cases) {
    const Result r = dir.sh(std::string("$CLI ") + command);
    INFO(command << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err == "saltation: error: " + option + ": the value is empty\n");
    CHECK(r.out.empty());
  }
  CHECK(dir.entries() == 0);
}

TEST_CASE("saltation run: histograms above 1 GiB exit 2 naming the bins key, and write nothing", "[cli][run]") {
  WorkDir dir("histogram-memory");
  const Result r = dir.sh("$CLI run $SCENE" + kSmall + "--set histograms.length.bins=1000000 -o big.h5");
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::StartsWith("saltation: error: histograms.length.bins = 1000000: the histograms of "));
  CHECK(dir.entries() == 0);
  // More threads than batches: the summary reports the threads that ran (20 grains, 20 batches).
  const Result capped = dir.sh("$CLI run $SCENE" + kSmall + "--threads 64 -o capped.h5 --json");
  CHECK(capped.exit_code == 0);
  CHECK_THAT(capped.out, Catch::Contains("\"threads\": 20"));
}

TEST_CASE("error messages escape the control characters of the arguments, on one line", "[cli]") {
  WorkDir dir("control-characters");
  const Result set = dir.sh("$CLI check $SCENE --set \"$(printf \"bed.friction_law=\\\"a\\\\nb\\\\007\\\"\")\"");
  const Result vary = dir.sh("$CLI sweep $SCENE --vary \"$(printf \"flow.a\\\\tb\")\" -o out");
  for (const Result& r : {set, vary}) {
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(std::none_of(r.err.begin(), r.err.end() - 1, [](char c) { return static_cast<unsigned char>(c) < 0x20; }));
  }
  CHECK_THAT(set.err, Catch::Contains("--set bed.friction_law=\"a\\nb\\x07\": the value is not a TOML value"));
  CHECK_THAT(vary.err, Catch::Contains("flow.a\\tb"));
}

TEST_CASE("a full disk during the write exits 1 with one line, no crash at exit and no file left", "[cli][io]") {
  WorkDir dir("full-disk");
  // RLIMIT_FSIZE of 16 blocks (8 KiB) with SIGXFSZ ignored: every write past it fails as on a full disk.
  // The file HDF5 could not flush stays open at exit (it cannot be closed); the sanitizer build is told so.
  const std::string limit = std::string("ulimit -f 16; trap \"\" XFSZ; LSAN_OPTIONS=suppressions=") +
                            SALTATION_SOURCE_DIR + "/tests/cli/abandoned_hdf5.supp:print_suppressions=0 exec $CLI ";
  const std::string commands[] = {"run $SCENE" + kSmall + "-q -o r.h5", "trajectory $SCENE --hops 200 --dense 20 -o t.h5",
                                  "trajectory $SCENE --hops 200 --dense 20 -o t.csv"};
  for (const std::string& command : commands) {
    const Result r = dir.sh(limit + command);
    INFO(command << ": exit " << r.exit_code << ": " << r.err);
    CHECK(r.exit_code == 1);  // an IoError, not a segfault (139) in HDF5's exit handler
    CHECK_THAT(r.err, Catch::StartsWith("saltation: failed: "));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(dir.entries() == 0);  // neither the file nor its .tmp-PID
  }
  // The same command with room to write succeeds: the limit, not the command, made it fail.
  CHECK(dir.sh("$CLI trajectory $SCENE --hops 200 --dense 20 -o t.h5").exit_code == 0);
}

TEST_CASE("SIGTERM stops a long trajectory: exit 143 'interrupted', and neither the file nor its temporary is left",
          "[cli][interrupt]") {
  WorkDir dir("trajectory-interrupt");
  for (const char* output : {"t.h5", "t.csv"}) {
    // A million hops with Basset on run for minutes (writing ~10 MB/s), the fixed restart keeping the grain on
    // the move; SIGTERM is handled as SIGINT.
    const Result r = dir.sh(interrupt_once_started(std::string("$CLI trajectory $SCENE --hops 1000000 --set "
                                                               "forces.basset=on --set bed.entrainment=fixed -o ") +
                                                       output,
                                                   "TERM"));
    INFO(output << ": " << r.out << r.err);
    CHECK(r.out == "exit=143\n");
    CHECK(r.err == "saltation: interrupted by SIGTERM\n");
    CHECK(dir.entries() == 0);
  }
}

TEST_CASE("every command that prints checks stdout: a full one exits 1 with one line", "[cli][io]") {
  WorkDir dir("stdout-full");
  const std::string commands[] = {"check $SCENE", "check $SCENE --json", "schema --toml", "schema --markdown",
                                  "collide --v1 1,0 --v2 0,0", "collide --v1 1,0 --v2 0,0 --json", "bed --incidence 30",
                                  "bed --incidence 30 --json", "splash --incidence 30", "splash --incidence 30 --json",
                                  "trajectory $SCENE --hops 20", "trajectory $SCENE --hops 2 --json",
                                  "run $SCENE" + kSmall + "-o r.h5", "run $SCENE" + kSmall + "-o r.h5 --json", "help"};
  for (const std::string& command : commands) {
    const Result r = dir.sh("$CLI " + command + " >/dev/full");
    INFO(command << ": exit " << r.exit_code << ": " << r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err == "saltation: failed: cannot write to standard output: No space left on device\n");
  }
  // A reader that stops early (head) ends the writer as SIGPIPE would: quietly, 141.
  const Result head = dir.sh("($CLI trajectory $SCENE --hops 2000; echo $? >code) | head -c 10 >/dev/null; cat code");
  CHECK(head.out == "141\n");
  CHECK(head.err.empty());
}

TEST_CASE("temporaries of processes that are gone are removed by the next write of the same output", "[cli][io]") {
  WorkDir dir("stale-temporaries");
  // $gone: the pid of a process that has exited; $$ (this shell) is alive while the CLI runs.
  const Result r = dir.sh("sh -c true & gone=$!; wait $gone; touch r.h5.tmp-$gone r.h5.tmp-$$ other.h5.tmp-$gone; "
                          "$CLI run $SCENE" + kSmall + "-q -o r.h5 >/dev/null && ls");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 3);  // r.h5, the live shell's temporary, other.h5's
  CHECK_THAT(r.out, Catch::Contains("r.h5\n"));
  CHECK_THAT(r.out, Catch::Contains("other.h5.tmp-"));
}

TEST_CASE("long output names, symbolic links, option-looking values, unwritable paths", "[cli][io]") {
  WorkDir dir("output-names");
  const std::string name(252, 'a');  // + ".h5": 255 bytes, a legal name whose NAME.tmp-PID would not be
  const Result longest = dir.sh("$CLI run $SCENE" + kSmall + "-q -o " + name + ".h5 >/dev/null");
  INFO(longest.err);
  CHECK(longest.exit_code == 0);
  CHECK(fs::is_regular_file(dir.path / (name + ".h5")));
  CHECK(dir.entries() == 1);
  fs::remove(dir.path / (name + ".h5"));
  // -o LINK writes the file the link names, and keeps the link.
  fs::create_symlink("real.csv", dir.path / "link.csv");
  REQUIRE(dir.sh("$CLI collide --v1 1,0 --v2 0,0 -o link.csv").exit_code == 0);
  CHECK(fs::is_symlink(dir.path / "link.csv"));
  CHECK_THAT(slurp(dir.path / "real.csv"), Catch::StartsWith("alpha_deg,"));
  fs::remove(dir.path / "link.csv");
  fs::remove(dir.path / "real.csv");
  // A forgotten value: "-o --json" is not a file or directory named --json.
  for (const char* command : {"run $SCENE -o --json", "sweep $SCENE --vary flow.transport_stage=2,3 -o --json",
                              "trajectory $SCENE -o -q"}) {
    const Result r = dir.sh(std::string("$CLI ") + command);
    INFO(command << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::StartsWith("saltation: error: -o: expected a value, got the option '-"));
  }
  CHECK(dir.entries() == 0);
  // The system's reason, not a guess.
  const Result missing = dir.sh("$CLI run $SCENE" + kSmall + "-o no/such/x.h5");
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.err, Catch::Contains("no/such/x.h5") && Catch::EndsWith(": No such file or directory\n"));
  // sweep -o FILE/: a path through a file is bad input.
  { std::ofstream(dir.path / "plain") << "x"; }
  const Result through = dir.sh("$CLI sweep $SCENE --vary flow.transport_stage=2,3 -o plain/");
  CHECK(through.exit_code == 2);
  CHECK_THAT(through.err, Catch::Contains("-o must name a directory"));
}
