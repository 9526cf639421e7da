// `saltation splash` run as a user would: its alpha samples against the ray-casting Monte Carlo (KS),
// the --json summary, and bad input.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "saltation/physics/landing.hpp"
#include "../test_support.hpp"

namespace {
constexpr double deg = M_PI / 180.0;

struct Result {
  int code;
  std::string out;
};

// stdout of the CLI with stderr folded in, and its exit code.
Result cli(const std::string& args) {
  const std::string cmd = std::string(SALTATION_CLI) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The alpha column (radians) of a splash CSV; checks the header and the outcome words.
// The peak resident memory (KB) of `saltation splash ARGS` with its output discarded.
long peak_memory_kb(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {SALTATION_CLI, "splash"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  // Under AddressSanitizer freed blocks wait in a quarantine (256 MB by default), which grows the peak with every
  // short-lived allocation: without it the peak is the program's own.
  std::vector<std::string> env;
  std::string asan = "ASAN_OPTIONS=quarantine_size_mb=0";
  for (char** e = environ; *e; ++e) {
    const std::string var = *e;
    if (var.rfind("ASAN_OPTIONS=", 0) == 0) asan = var + ":quarantine_size_mb=0";
    else env.push_back(var);
  }
  env.push_back(asan);
  std::vector<char*> raw_env;
  for (std::string& e : env) raw_env.push_back(e.data());
  raw_env.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, raw[0], &actions, nullptr, raw.data(), raw_env.data()) == 0);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  struct rusage usage {};
  REQUIRE(::wait4(pid, &status, 0, &usage) == pid);
  REQUIRE((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  return usage.ru_maxrss;
}

std::vector<double> alpha_column(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "alpha_deg,v1_x,v1_y,takeoff_deg,outcome");
  std::vector<double> out;
  while (std::getline(in, line)) {
    const std::string outcome = line.substr(line.rfind(',') + 1);
    REQUIRE((outcome == "rebound" || outcome == "deposition"));
    out.push_back(std::stod(line.substr(0, line.find(','))) * deg);
  }
  return out;
}
}  // namespace

TEST_CASE("cli splash: landing-position agrees with ray casting (KS), uniform is rejected", "[cli][landing]") {
  saltation::testing::TempDir dir("cli-splash");
  const std::size_t n = 8000;
  for (double t : {10.0, 45.0}) {
    const std::vector<double> cast = saltation::ray_cast_alphas(t * deg, n, 21);
    for (const std::string law : {"landing-position", "uniform"}) {
      const std::string file = (dir.path / (law + ".csv")).string();
      const Result r = cli("splash --incidence " + std::to_string(t) + " --law " + law + " --samples " +
                           std::to_string(n) + " --seed 4 -o " + file);
      REQUIRE(r.code == 0);
      const std::vector<double> alpha = alpha_column(saltation::testing::slurp(file));
      REQUIRE(alpha.size() == n);
      const double p = saltation::ks_p_value(saltation::ks_statistic(alpha, cast), n, n);
      if (law == "uniform") CHECK(p < 1e-6);
      else CHECK(p > 1e-3);
    }
  }
}

TEST_CASE("cli splash: --json prints the alpha quantiles and the rebound fraction", "[cli][landing]") {
  const Result r = cli("splash --incidence 30 --samples 2000 --json");
  REQUIRE(r.code == 0);
  for (const char* key : {"\"q5\"", "\"q25\"", "\"q50\"", "\"q75\"", "\"q95\"", "\"rebound_fraction\""})
    CHECK(r.out.find(key) != std::string::npos);
  // Uniform on (60, 120) deg at 30 deg incidence: quantiles near 63, 75, 90, 105, 117 deg.
  const auto value = [&](const std::string& key) {
    const std::size_t at = r.out.find("\"" + key + "\": ");
    REQUIRE(at != std::string::npos);
    return std::stod(r.out.substr(at + key.size() + 4));
  };
  CHECK(value("q5") == Approx(63.0).margin(1.5));
  CHECK(value("q50") == Approx(90.0).margin(3.0));
  CHECK(value("q95") == Approx(117.0).margin(1.5));
  CHECK(value("rebound_fraction") > 0.5);
  CHECK(value("rebound_fraction") < 1.0);
}

TEST_CASE("cli splash: bad input exits 2 naming the option and its range", "[cli][landing]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"splash --incidence 0", "--incidence must be in (0, 90)"},
      {"splash --incidence 95", "--incidence must be in (0, 90)"},
      {"splash --incidence 30 --law ray", "--law must be one of uniform, landing-position"},
      {"splash --incidence 30 --samples 0", "--samples (number of splashes) must be an integer in [1, 1000000000], got '0'"},
      {"splash --incidence 30 --samples 1000000001 --json",
       "--samples (number of splashes) must be an integer in [1, 1000000000], got '1000000001'"},
      {"splash --incidence 30 --samples 2147483648", "--samples (number of splashes) must be an integer in [1, 1000000000]"},
      {"splash --incidence 30 --seed -1", "--seed"},
      {"splash --incidence 30 --restitution 2", "--restitution must be"},
      {"splash --incidence 30 --mass-ratio 0", "--mass-ratio must be in [1e-100, 1e100] (inf allowed), got 0"},
      {"splash --incidence 30 -o out.txt", "-o must name a file ending in .csv"},
      {"splash", "--incidence is required"}};
  for (const auto& [args, message] : cases) {
    const Result r = cli(args);
    INFO(args << " -> " << r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find(message) != std::string::npos);
  }
}

TEST_CASE("cli splash: memory does not grow with --samples", "[cli][landing]") {
  // 100 000 and 600 000 samples, with --json (the quantiles) and as CSV: the same peak memory within 8 MB
  // (keeping every sample took ~30 MB more).
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--json"}, std::vector<std::string>{}}) {
    std::vector<std::string> small = {"--incidence", "30", "--samples", "100000"}, large = small;
    large[3] = "600000";
    small.insert(small.end(), extra.begin(), extra.end());
    large.insert(large.end(), extra.begin(), extra.end());
    const long grown = peak_memory_kb(large) - peak_memory_kb(small);
    INFO("peak memory grew by " << grown << " KB" << (extra.empty() ? " (CSV)" : " (--json)"));
    CHECK(grown < 8 * 1024);
  }
}

TEST_CASE("cli splash: the --json quantiles are within 1e-4 deg of the samples' own", "[cli][landing]") {
  saltation::testing::TempDir dir("cli-splash-q");
  const std::string file = (dir.path / "s.csv").string();
  for (const std::string law : {"uniform", "landing-position"}) {
    const Result r = cli("splash --incidence 20 --law " + law + " --samples 20001 --seed 9 --json -o " + file);
    REQUIRE(r.code == 0);
    std::vector<double> alpha = alpha_column(saltation::testing::slurp(file));
    REQUIRE(alpha.size() == 20001);
    std::sort(alpha.begin(), alpha.end());
    for (int p : {5, 25, 50, 75, 95}) {
      // Linear interpolation between the order statistics, as numpy's default.
      const double pos = p / 100.0 * (alpha.size() - 1);
      const std::size_t i = static_cast<std::size_t>(pos);
      const double exact = (alpha[i] + (pos - i) * (alpha[i + 1] - alpha[i])) / deg;
      const std::string key = "\"q" + std::to_string(p) + "\": ";
      const std::size_t at = r.out.find(key);
      REQUIRE(at != std::string::npos);
      INFO(law << " q" << p);
      CHECK(std::abs(std::stod(r.out.substr(at + key.size())) - exact) <= 1e-4);
    }
  }
}
