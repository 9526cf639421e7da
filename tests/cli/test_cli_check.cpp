#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct Result {
  int exit_code;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `saltation ARGS`, capturing stdout and stderr.
Result saltation(const std::string& args) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(std::hash<std::string>{}(args));
  const std::string out = (dir / ("saltation_check_" + tag + ".out")).string();
  const std::string err = (dir / ("saltation_check_" + tag + ".err")).string();
  const std::string cmd = std::string("'") + SALTATION_CLI + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

Result check(const std::string& args) { return saltation("check " + args); }

const std::string experiments = std::string(SALTATION_SOURCE_DIR) + "/experiments/";

}  // namespace

TEST_CASE("saltation check accepts every experiments/*.toml", "[cli][check]") {
  for (const auto& entry : std::filesystem::directory_iterator(experiments)) {
    if (entry.path().extension() != ".toml") continue;
    const Result r = check("'" + entry.path().string() + "'");
    INFO(entry.path() << "\n" << r.err);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("valid"));
    CHECK_THAT(r.out, Catch::Contains("Force terms"));
    CHECK(r.err.empty());
  }
}

TEST_CASE("saltation check --json prints one object", "[cli][check]") {
  const Result r = check("'" + experiments + "default.toml' --json --set flow.depth=0.08");
  REQUIRE(r.exit_code == 0);
  const auto first = r.out.find_first_not_of(" \n");
  const auto last = r.out.find_last_not_of(" \n");
  REQUIRE(first != std::string::npos);
  CHECK(r.out[first] == '{');
  CHECK(r.out[last] == '}');
  for (const char* f :
       {"\"valid\": true", "\"transport_stage\": 2.5", "\"settling_velocity_m_s\"", "\"regime\"", "\"force_terms\""})
    CHECK_THAT(r.out, Catch::Contains(f));
}

TEST_CASE("saltation check exits 2 with a one-line error naming the key", "[cli][check]") {
  const std::string scene = "'" + experiments + "default.toml'";
  const std::pair<std::string, std::string> cases[] = {
      {scene + " --set sediment.diameter=-1", "sediment.diameter must be in [1e-06, 10], got -1"},
      {scene + " --set flow.bogus=1", "unknown key flow.bogus"},
      {scene + " --set forces.drag=fast", "forces.drag must be one of standard, camenen, stokes, none"},
      {scene + " --set nodot", "--set nodot"},
      {"/nonexistent/scene.toml", "/nonexistent/scene.toml"},
  };
  for (const auto& [args, fragment] : cases) {
    const Result r = check(args);
    INFO(args << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(fragment));
    CHECK(r.err.find('\n') == r.err.size() - 1);  // exactly one line
    CHECK(r.out.empty());
  }
}

TEST_CASE("saltation check reports malformed TOML with its line and exits 2", "[cli][check]") {
  const auto path = std::filesystem::temp_directory_path() / "saltation_check_malformed.toml";
  std::ofstream(path) << "[flow]\ntransport_stage = 2.5\ndepth = [0.1\n";
  const Result r = check("'" + path.string() + "'");
  std::filesystem::remove(path);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("saltation_check_malformed.toml:3"));
}

TEST_CASE("saltation check lists every key with the value in use and marks the defaults", "[cli][check]") {
  const Result r = check("'" + experiments + "default.toml' --set flow.karman=0.4");
  REQUIRE(r.exit_code == 0);
  for (const char* line : {"  sediment.diameter                    0.0005\n",
                           "  flow.karman                          0.4\n",  // --set: given
                           "  fluid.gravity                        9.81  (default)\n",
                           "  flow.velocity                        (not used)\n",
                           "  flow.roughness_height                0.0005  (default)\n",
                           "  integrator.max_hop_time_D_ustar      1000.0  (default)\n",
                           "  histograms.velocity.bins             120  (default)\n"})
    CHECK_THAT(r.out, Catch::Contains(line));
  const Result json = check("'" + experiments + "default.toml' --json");
  REQUIRE(json.exit_code == 0);
  for (const char* f : {"\"keys\": {", "\"flow.transport_stage\": {\n      \"value\": 2.5,\n      \"default\": false",
                        "\"fluid.gravity\": {\n      \"value\": 9.81,\n      \"default\": true",
                        "\"flow.velocity\": {\n      \"value\": null"})
    CHECK_THAT(json.out, Catch::Contains(f));
}

TEST_CASE("saltation schema prints the key table and the reference scene", "[cli][check]") {
  const Result md = saltation("schema --markdown");
  CHECK(md.exit_code == 0);
  CHECK(md.out.rfind("| key | meaning | unit | default | allowed |\n", 0) == 0);
  CHECK_THAT(md.out, Catch::Contains("| `bed.restitution` |"));
  const Result toml = saltation("schema --toml");
  CHECK(toml.exit_code == 0);
  CHECK(toml.out == slurp(experiments + "reference.toml"));
  CHECK(saltation("schema").exit_code == 2);
  CHECK(saltation("schema --toml --markdown").exit_code == 2);
}

TEST_CASE("collide and bed say in --help that their defaults are the paper's", "[cli][check]") {
  for (const char* command : {"collide --help", "bed --help"}) {
    const Result r = saltation(command);
    INFO(command << r.out);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("defaults are the paper's (Czernuszenko 2009 figures)"));
  }
}
