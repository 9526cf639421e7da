// The turbulence profiles' right-hand-side forms (physics/turbulence.hpp): local's one division and the lift's
// sigma_u ratios against the direct formulas, on every clamp of xi, the same bits at every lane width.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "saltation/physics/turbulence.hpp"

using namespace saltation;

namespace {
// An open channel 20 D deep in units of D and u*, D u* / nu = 12.5 (the default sand scene's).
OpenChannelTurbulence channel() { return OpenChannelTurbulence{1.0, 0.41, 0.25, 20.0, 0.08}; }

// Heights over every branch: below the zero plane's floor, across it (the lift's bottom clamped), the log layer,
// across xi_max, across the surface (the lift's top clamped), above it.
std::vector<double> heights(const OpenChannelTurbulence& t) {
  std::vector<double> y;
  const double d = t.zero_plane, top = t.top;
  for (double h = -d - 2.0; h < top + 3.0; h += 0.0137) y.push_back(h);
  for (double h : {0.5 - d, 0.5 - d + 1e-3, 0.5 - d + 2e-3, top - 0.5, top - 0.5 + 1e-12, top}) y.push_back(h);
  return y;
}

// xi, sigma_u, sigma_v, rho and their slopes as docs/model.md writes them, with std::exp and plain divisions.
OpenChannelTurbulence::Local direct(const OpenChannelTurbulence& t, double y) {
  const double span = t.top + t.zero_plane;
  const double x = std::min(std::max(y + t.zero_plane, 1e-3) / span, 1.0), e = std::exp(-x);
  const double su = 2.30 * t.shear * e, sv = 1.27 * t.shear * e, stress = 1.0 - std::min(x, t.xi_max);
  const double rho = -t.shear * t.shear * stress / (su * sv), dxi = x < 1.0 ? 1.0 / span : 0.0;
  const double dlog_stress = x < t.xi_max ? -1.0 / stress : 0.0;
  return {su, sv, -su * dxi, -sv * dxi, rho, rho * (dlog_stress + 2.0) * dxi, 1.0 / (1.0 - rho * rho)};
}

template <int W>
void ratios_at(const OpenChannelTurbulence& t, const double* y, double* ra, double* rb) {
  Lane<W> yl, a, b;
  for (int j = 0; j < W; ++j) yl[j] = y[j];
  t.sigma_u_ratios(yl, a, b);
  for (int j = 0; j < W; ++j) ra[j] = a[j], rb[j] = b[j];
}
}  // namespace

TEST_CASE("turbulence profiles: local's one-division form equals the direct formulas to 1e-14 (double, lanes)",
          "[physics][turbulence]") {
  const OpenChannelTurbulence t = channel();
  for (double y : heights(t)) {
    const auto s = t.local(y), e = direct(t, y);
    const auto l = t.local(Lane<8>(y));
    const double got[2][7] = {{s.sigma_u, s.sigma_v, s.dsigma_u_dy, s.dsigma_v_dy, s.correlation, s.dcorrelation_dy,
                               s.inv_q2},
                              {l.sigma_u[3], l.sigma_v[3], l.dsigma_u_dy[3], l.dsigma_v_dy[3], l.correlation[3],
                               l.dcorrelation_dy[3], l.inv_q2[3]}};
    const double want[7] = {e.sigma_u, e.sigma_v, e.dsigma_u_dy, e.dsigma_v_dy, e.correlation, e.dcorrelation_dy,
                            e.inv_q2};
    // drho/dy = rho (2 - 1/S) / (H + d) cancels near S = 1/2 in either form: its error is relative to the terms.
    const double stress = 1.0 - std::min(t.xi(y), t.xi_max);
    const double terms = std::abs(e.correlation) * (2.0 + 1.0 / stress) / (t.top + t.zero_plane);
    for (const auto& g : got) {
      for (int i = 0; i < 7; ++i) {
        if (i != 5) CHECK(g[i] == Approx(want[i]).epsilon(1e-14).margin(1e-300));
      }
      CHECK(std::abs(g[5] - want[5]) <= 1e-14 * terms);
    }
  }
}

TEST_CASE("turbulence profiles: the lift's sigma_u ratios within 1e-15 of sigma_u(y +- 1/2) / sigma_u(y), clamps included",
          "[physics][turbulence]") {
  const OpenChannelTurbulence t = channel();
  double worst = 0.0;
  int clamped = 0;
  for (double y : heights(t)) {
    double ra, rb;
    t.sigma_u_ratios(y, ra, rb);
    const double ea = t.sigma_u(y + 0.5) / t.sigma_u(y), eb = t.sigma_u(y - 0.5) / t.sigma_u(y);
    worst = std::max({worst, std::abs(ra / ea - 1.0), std::abs(rb / eb - 1.0)});
    if (ra != t.ratio_top || rb != t.ratio_bottom) ++clamped;
  }
  CHECK(worst < 1e-15);
  CHECK(clamped > 100);  // the fallback ran: below the floor and above the surface
  CHECK(t.ratio_top < 1.0);
  CHECK(t.ratio_top * t.ratio_bottom == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("turbulence profiles: sigma_u ratios give the same bits at widths 1, 2, 4 and 8 with clamped lanes mixed in",
          "[physics][turbulence][lanes]") {
  const OpenChannelTurbulence t = channel();
  const std::vector<double> all = heights(t);
  for (std::size_t first = 0; first + 8 <= all.size(); first += 5) {  // windows mixing clamped and free lanes
    const double* y = all.data() + first;
    double a8[8], b8[8], a[8], b[8];
    ratios_at<8>(t, y, a8, b8);
    for (int j = 0; j < 8; ++j) ratios_at<1>(t, y + j, a + j, b + j);
    CHECK(std::memcmp(a, a8, sizeof a) == 0);
    CHECK(std::memcmp(b, b8, sizeof b) == 0);
    for (int j = 0; j < 8; j += 2) ratios_at<2>(t, y + j, a + j, b + j);
    CHECK(std::memcmp(a, a8, sizeof a) == 0);
    CHECK(std::memcmp(b, b8, sizeof b) == 0);
    for (int j = 0; j < 8; j += 4) ratios_at<4>(t, y + j, a + j, b + j);
    CHECK(std::memcmp(a, a8, sizeof a) == 0);
    CHECK(std::memcmp(b, b8, sizeof b) == 0);
  }
}
