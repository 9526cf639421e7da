// The lanes' fluctuation seen (flight/turbulent_flow.hpp on Lane<W>): vector code with the same bits at every
// width, and the scalar formula's values up to the last bits of fast_exp against std::exp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>

#include "saltation/flight/fluid_sample.hpp"
#include "saltation/flight/setup.hpp"
#include "saltation/flight/system.hpp"
#include "saltation/flight/turbulent_flow.hpp"
#include "../test_support.hpp"
#include "flight_support.hpp"

using namespace saltation;
using namespace saltation::flight;

namespace {
constexpr int kLanes = 8;

struct Fixture {
  Scene scene = testing::sand_log_law();
  FlightSetup m = make_flight_setup(scene);
  OpenChannelTurbulence turbulence = make_turbulence(scene, m.U);
  std::array<FluidPath, kLanes> paths{};
  // Heights over every branch of the profiles: below the zero plane's floor, the log layer, above xi_max, above
  // the surface; times inside each lane's interval.
  std::array<double, kLanes> y{}, v{}, t{};
  Fixture() {
    scene.flow.turbulence = Turbulence::NezuNakagawa;
    const double top = turbulence.top, d = turbulence.zero_plane;
    const std::array<double, kLanes> heights = {-d - 1.0, 0.5, 1.3, 4.0, 0.97 * (top + d) - d, 0.999 * (top + d) - d,
                                              top + 3.0, 2.2};
    Engine engine = make_stream(11, 0);
    for (int j = 0; j < kLanes; ++j) {
      paths[j] = start_fluid_path(turbulence, 0.5, engine);
      for (int k = 0; k < j; ++k) paths[j].next(turbulence, heights[j], engine);
      y[j] = heights[j];
      v[j] = 0.3 - 0.1 * j;
      t[j] = paths[j].t_from + (0.1 + 0.1 * j) * (paths[j].t_to - paths[j].t_from);
    }
  }
  // The fluctuation seen by lanes [first, first + W) in a width-W evaluation.
  template <int W>
  LaneFluctuation<W> seen(int first) const {
    LaneFluidPaths lanes;
    Lane<W> yl, vl, tl;
    for (int j = 0; j < W; ++j) {
      lanes.load(j, paths[first + j]);
      yl[j] = y[first + j], vl[j] = v[first + j], tl[j] = t[first + j];
    }
    TurbulentFlow flow{make_log_law(scene, m.U), turbulence, nullptr, &lanes};
    return fluctuation_seen(flow, yl, vl, tl);
  }
};

template <int W>
std::array<double, 4> field_bits(const LaneFluctuation<W>& f, int j) {
  return {f.u[j], f.v[j], f.du[j], f.dv[j]};
}
}  // namespace

TEST_CASE("lanes' fluctuation seen: widths 1, 2, 4 and 8 give the same bits lane by lane", "[flight][turbulence][lanes]") {
  const Fixture fx;
  const LaneFluctuation<8> wide = fx.seen<8>(0);
  for (int j = 0; j < kLanes; ++j) {
    const auto w8 = field_bits(wide, j);
    const auto w1 = field_bits(fx.seen<1>(j), 0);
    const auto w2 = field_bits(fx.seen<2>(j / 2 * 2), j % 2);
    const auto w4 = field_bits(fx.seen<4>(j / 4 * 4), j % 4);
    CHECK(std::memcmp(w8.data(), w1.data(), sizeof w1) == 0);
    CHECK(std::memcmp(w8.data(), w2.data(), sizeof w2) == 0);
    CHECK(std::memcmp(w8.data(), w4.data(), sizeof w4) == 0);
  }
}

TEST_CASE("lanes' fluctuation seen: the scalar formula (std::exp, the path's own interpolation) to 1e-13",
          "[flight][turbulence][lanes]") {
  Fixture fx;
  const LaneFluctuation<8> wide = fx.seen<8>(0);
  for (int j = 0; j < kLanes; ++j) {
    const TurbulentFlow flow{make_log_law(fx.scene, fx.m.U), fx.turbulence, &fx.paths[j]};
    const Fluctuation s = fluctuation_seen(flow, fx.y[j], fx.v[j], fx.t[j]);
    const auto lane = field_bits(wide, j);
    const std::array<double, 4> scalar = {s.u, s.v, s.du, s.dv};
    for (int i = 0; i < 4; ++i) CHECK(lane[i] == Approx(scalar[i]).epsilon(1e-13).margin(1e-15));
  }
}

TEST_CASE("turbulence profiles on lanes: local(Lane<W>) matches local(double) on every branch", "[physics][turbulence]") {
  const Fixture fx;
  const OpenChannelTurbulence& t = fx.turbulence;
  Lane<8> y;
  for (int j = 0; j < kLanes; ++j) y[j] = fx.y[j];
  const auto l = t.local(y);
  for (int j = 0; j < kLanes; ++j) {
    const OpenChannelTurbulence::Local s = t.local(fx.y[j]);
    CHECK(l.sigma_u[j] == Approx(s.sigma_u).epsilon(1e-14));
    CHECK(l.sigma_v[j] == Approx(s.sigma_v).epsilon(1e-14));
    CHECK(l.dsigma_u_dy[j] == Approx(s.dsigma_u_dy).epsilon(1e-14));
    CHECK(l.dsigma_v_dy[j] == Approx(s.dsigma_v_dy).epsilon(1e-14));
    CHECK(l.correlation[j] == Approx(s.correlation).epsilon(1e-14));
    CHECK(l.dcorrelation_dy[j] == Approx(s.dcorrelation_dy).epsilon(1e-14));
    CHECK(l.sigma_u[j] == Approx(t.sigma_u(fx.y[j])).epsilon(1e-14));
  }
  // The branches: no slope above the surface, no stress slope between xi_max and the surface, both below.
  CHECK(l.dsigma_u_dy[6] == 0.0);
  CHECK(l.dcorrelation_dy[6] == 0.0);
  CHECK(l.dcorrelation_dy[5] == Approx(2.0 * OpenChannelTurbulence::decay * l.correlation[5] / (t.top + t.zero_plane)));
  CHECK(l.dcorrelation_dy[4] == Approx(2.0 * OpenChannelTurbulence::decay * l.correlation[4] / (t.top + t.zero_plane)));
  CHECK(l.dcorrelation_dy[2] != Approx(2.0 * OpenChannelTurbulence::decay * l.correlation[2] / (t.top + t.zero_plane)));
}

TEST_CASE("lift on lanes: streamwise_pair(Lane<W>) (one division for the logs, sigma_u ratios) matches double",
          "[flight][turbulence][lanes]") {
  const Fixture fx;
  const TurbulentFlow flow{make_log_law(fx.scene, fx.m.U), fx.turbulence, nullptr, nullptr};
  Lane<8> y, u_prime, ua, ub;
  for (int j = 0; j < kLanes; ++j) y[j] = fx.y[j], u_prime[j] = (1.5 - 0.4 * j) * fx.turbulence.sigma_u(fx.y[j]);
  streamwise_pair(flow, y, u_prime, ua, ub);
  for (int j = 0; j < kLanes; ++j) {
    double sa, sb;
    const double ya = fx.y[j] + 0.5, uhat = 1.5 - 0.4 * j;
    streamwise_pair(flow, y[j], u_prime[j], sa, sb);
    CHECK(sa == Approx(flow.mean.velocity(ya) + fx.turbulence.sigma_u(ya) * uhat).epsilon(1e-15));
    CHECK(ua[j] == Approx(sa).epsilon(1e-14).margin(1e-15));
    CHECK(ub[j] == Approx(sb).epsilon(1e-14).margin(1e-15));
  }
}

TEST_CASE("lanes at a fluid sample: the patched first stage is a full evaluation on the new path to 1e-15",
          "[flight][turbulence][lanes]") {
  Fixture fx;
  using Turb = System<TurbulentFlow, SubmergedWeight, StandardDrag, WibergSmithLift, FluidAcceleration>;
  using Dry = System<TurbulentFlow, SubmergedWeight, StandardDrag, WibergSmithLift>;  // no added-mass term
  const FlightSetup mt = make_flight_setup(fx.scene);
  REQUIRE(mt.params.fluid_accel != 0.0);
  Engine engine = make_stream(12, 0);
  double worst = 0.0;
  for (int j = 0; j < kLanes; ++j) {
    FluidPath path = fx.paths[j];
    // Dyadic samples, so that the path's interpolation reaches `to` exactly at t_to: the fluctuation seen is then
    // continuous to the bit at the sample and the test sees the patch's rounding alone.
    path.from = {0.75 - 0.25 * j, 0.5};
    path.to = {-0.5, 0.25 * j - 1.0};
    const TurbulentFlow flow{make_log_law(fx.scene, fx.m.U), fx.turbulence, &path};
    const Turb sys = testing::make_system<Turb>(flow, mt.params);
    const Dry dry = testing::make_system<Dry>(flow, mt.params);
    const Turb::State x{3.0, fx.y[j], 4.0 - 0.5 * j, fx.v[j]};
    const double t = path.t_to;
    Turb::State before{}, full{}, patched{}, dry_before{}, dry_after{};
    sys(x, before, t);
    dry(x, dry_before, t);
    const FluidSample rate_before = path.rate();
    const OpenChannelTurbulence::Local l = path.next(fx.turbulence, x[1], engine);
    sys(x, full, t);
    dry(x, dry_after, t);
    patched = before;
    after_fluid_sample(sys, x, t, l, rate_before, path.rate(), patched);
    Dry::State dry_patched = dry_before;
    after_fluid_sample(dry, x, t, l, rate_before, path.rate(), dry_patched);
    CHECK(std::memcmp(patched.data(), before.data(), 2 * sizeof(double)) == 0);  // positions' rates unchanged
    CHECK(full[3] != before[3]);  // the sample does change the acceleration...
    for (int i = 0; i < 4; ++i) {
      worst = std::max(worst, std::abs(patched[i] - full[i]) / std::max(1.0, std::abs(full[i])));
      CHECK(dry_patched[i] == dry_before[i]);  // ... only through the added-mass term
      CHECK(dry_after[i] == Approx(dry_before[i]).epsilon(1e-15).margin(1e-15));
    }
  }
  INFO("worst relative difference " << worst);
  CHECK(worst <= 1e-15);
}

TEST_CASE("lanes at a fluid sample with Basset: the patched first stage is a full evaluation to 1e-14",
          "[flight][turbulence][lanes][basset]") {
  Fixture fx;
  fx.scene.forces.basset = BassetMode::On;
  using Sys = System<TurbulentFlow, SubmergedWeight, StandardDrag, WibergSmithLift, FluidAcceleration, BassetLanes<1>>;
  const FlightSetup mt = make_flight_setup(fx.scene);
  REQUIRE(mt.params.basset != 0.0);
  REQUIRE(mt.params.kernel.fast != 0.0);
  Engine engine = make_stream(13, 0);
  double worst = 0.0;
  for (int j = 0; j < kLanes; ++j) {
    FluidPath path = fx.paths[j];
    path.from = {0.75 - 0.25 * j, 0.5};  // dyadic, as above
    path.to = {-0.5, 0.25 * j - 1.0};
    LaneFluidPaths lane_paths;
    lane_paths.load(0, path);
    TurbulentFlow flow{make_log_law(fx.scene, fx.m.U), fx.turbulence, &path, &lane_paths};
    Sys sys = testing::make_system<Sys>(flow, mt.params);
    const double t = path.t_to;
    // A history with modes and rates of its own whose step starts at the sample (tau = 0 there).
    auto& basset = std::get<BassetLanes<1>>(sys.terms);
    basset.t_start = t;
    for (std::size_t k = 0; k < BassetKernel::modes; ++k) {
      basset.wz.x[k] = 0.01 * static_cast<double>(k) - 0.05;
      basset.wz.y[k] = 0.02 - 0.003 * static_cast<double>(k);
    }
    basset.asx = 1.5, basset.asy = -0.7, basset.adx = 3.0, basset.ady = 2.0, basset.ur0x = 0.4, basset.ur0y = -0.1;
    basset.quadratic.m[0] = -1;
    const Sys::State x{3.0, fx.y[j], 4.0 - 0.5 * j, fx.v[j]};
    auto evaluate = [&] {
      Sys::State out{};
      std::array<Lane<1>, 4> xl, dl;
      for (int i = 0; i < 4; ++i) xl[i] = x[i];
      sys(xl, dl, Lane<1>(t));
      for (int i = 0; i < 4; ++i) out[i] = dl[i][0];
      return out;
    };
    const Sys::State before = evaluate();
    const FluidSample rate_before = path.rate();
    const OpenChannelTurbulence::Local l = path.next(fx.turbulence, x[1], engine);
    lane_paths.load(0, path);
    const Sys::State full = evaluate();
    Sys::State patched = before;
    after_fluid_sample(sys, x, t, l, rate_before, path.rate(), patched);
    CHECK(full[2] != before[2]);  // the sample changes the acceleration, and the history's part is material:
    const FluidSample rate_after = path.rate();
    const auto jump = fluctuation_rate_jump(l, {rate_after.w - rate_before.w, rate_after.c - rate_before.c});
    CHECK(std::abs(basset.kappa * mt.params.kernel.fast * jump[0] / basset.mass) > 1e-6 * std::abs(full[2] - before[2]));
    // The history's du_r/dt at the step start moves with du_f/dt and dv/dt (the full evaluations'), its slope is
    // forgotten.
    restart_history_rates(sys, x, t, l, rate_before, rate_after, 0);
    CHECK(basset.asx[0] == Approx(1.5 + jump[0] - (full[2] - before[2])).epsilon(1e-13));
    CHECK(basset.asy[0] == Approx(-0.7 + jump[1] - (full[3] - before[3])).epsilon(1e-13));
    CHECK(basset.quadratic.m[0] == 0);
    for (int i = 0; i < 4; ++i)
      worst = std::max(worst, std::abs(patched[i] - full[i]) / std::max(1.0, std::abs(full[i])));
  }
  INFO("worst relative difference " << worst);
  CHECK(worst <= 1e-14);  // a few ulps: the full evaluation divides the sum of a dozen terms by the mass
}
