// collide / bed / trajectory near the largest doubles, and bed at grazing incidence.
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "saltation/io/sweep.hpp"
#include "saltation/physics/collision.hpp"
#include "saltation/core/errors.hpp"

using namespace saltation;

namespace {
struct Run {
  int exit_code;
  std::string out;
};
Run cli(const std::string& args) {
  const std::string cmd = std::string(SALTATION_CLI) + " " + args + " 2>&1";
  Run r{0, ""};
  FILE* pipe = ::popen(cmd.c_str(), "r");
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
}  // namespace

TEST_CASE("velocities and masses near 1e308 are refused at parse instead of printing NaN", "[cli][magnitudes]") {
  const std::pair<std::string, std::string> cases[] = {
      {"collide --v1 1e308,1e308 --v2 0,-1", "--v1 must be two numbers X,Y with |X|, |Y| <= 1e100"},
      {"collide --v1 1,0 --v2 0,-1 --m1 1e308 --m2 1e308", "--m1 must be in [1e-100, 1e100], got 1e+308"},
      {"collide --v1 1,0 --v2 0,-1 --m2 1e-300", "--m2 must be in [1e-100, 1e100] (inf allowed), got 1e-300"},
      {"bed --velocity 1e308,-1e308", "--velocity must be two numbers X,Y with |X|, |Y| <= 1e100"},
      {"bed --incidence 30 --mass-ratio 1e308", "--mass-ratio must be in [1e-100, 1e100] (inf allowed)"},
      {"trajectory " SALTATION_SOURCE_DIR "/experiments/default.toml --takeoff-ustar 1e308,1e308",
       "--takeoff-ustar must be two numbers X,Y with |X|, |Y| <= 1e100"},
      // Within 1e100 still NaN along the path (the drag overflows): the scene key's bound, 1000 u*.
      {"trajectory " SALTATION_SOURCE_DIR "/experiments/default.toml --takeoff-ustar 1e100,1e100",
       "--takeoff-ustar U,V must have |U|, |V| <= 1000 (u*), got '1e100,1e100'"}};
  for (const auto& [args, message] : cases) {
    const Run r = cli(args);
    INFO(args << ": " << r.out);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.out, Catch::Contains(message));
    CHECK_THAT(r.out, !Catch::Contains("nan"));
  }
  // At the bounds the answers are finite.
  const Run fast = cli("trajectory " SALTATION_SOURCE_DIR "/experiments/default.toml --takeoff-ustar 1000,1000 --hops 3");
  CHECK(fast.exit_code == 0);
  CHECK_THAT(fast.out, !Catch::Contains("nan"));
  const Run big = cli("collide --v1 1e100,1e100 --v2 0,-1e100 --m1 1e100 --m2 1e-100 --step 10");
  CHECK(big.exit_code == 0);
  CHECK_THAT(big.out, !Catch::Contains("nan"));
  CHECK_THAT(big.out, !Catch::Contains("inf"));
}

TEST_CASE("bed --incidence 1e-15: the admissible range is a number, not null", "[cli][magnitudes]") {
  for (const char* incidence : {"1e-15", "1e-9", "1e-5"}) {
    const Run r = cli(std::string("bed --incidence ") + incidence + " --json");
    INFO(incidence << ": " << r.out);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, !Catch::Contains("null"));
    // 90 deg - incidence, and alpha_max above it by about sqrt(2 incidence).
    CHECK_THAT(r.out, Catch::Contains("\"alpha_min_deg\": 89.99") || Catch::Contains("\"alpha_min_deg\": 90.0"));
    CHECK_THAT(r.out, Catch::Contains("\"alpha_max_deg\": 9"));
  }
}
