#include "saltation/ensemble/warnings.hpp"

#include <fmt/format.h>

#include <cmath>

#include "saltation/config/derived.hpp"
#include "saltation/config/quantities.hpp"
#include "saltation/core/format.hpp"

namespace saltation {

namespace {
std::string num(double v) { return format_number(v, 3); }
std::string edge(double v) { return format_number(v); }

// The bound to suggest for a histogram edge: beyond mean +- 6 std, and at least one range width beyond the edge.
double suggested_edge(const QuantityStats& s, double lo, double hi, bool upper) {
  const double width = hi - lo, spread = 6.0 * s.moments.std();
  const double beyond = std::isfinite(spread) ? spread : width;
  if (upper) return lo + nice_ceil(std::max(s.moments.mean + beyond, hi + width) - lo);
  return hi - nice_ceil(hi - std::min(s.moments.mean - beyond, lo - width));
}

std::string range_warning(const QuantityStats& s) {
  const Histogram& h = s.histogram;
  const std::uint64_t outside = h.underflow() + h.overflow(), total = h.total();
  if (total == 0 || 100 * outside <= total) return "";
  const std::vector<double> edges = h.edges();
  const double lo = edges.front(), hi = edges.back();
  const std::string key = std::string("histograms.") + to_string(s.quantity), unit = units_of(s.quantity);
  const double inside = static_cast<double>(total - outside) / static_cast<double>(total);
  std::string out = fmt::format("{} = [{}, {}) {} holds {} % of the {} recorded hops ({} below, {} above); set", key,
                                edge(lo), edge(hi), unit, num(100.0 * inside), total, h.underflow(), h.overflow());
  if (h.underflow() > 0) out += fmt::format(" {}.min <= {}", key, edge(suggested_edge(s, lo, hi, false)));
  if (h.underflow() > 0 && h.overflow() > 0) out += " and";
  if (h.overflow() > 0) out += fmt::format(" {}.max >= {}", key, edge(suggested_edge(s, lo, hi, true)));
  return out + fmt::format(" (mean {}, std {} {}), or {}.max = \"auto\"", num(s.moments.mean), num(s.moments.std()),
                           unit, key);
}

// The likely cause of a run without recorded hops: the outcome most flights ended with.
const char* cause(Outcome o) {
  switch (o) {
    case Outcome::AboveSurface: return "the grains left the water (reached flow.depth)";
    case Outcome::Suspended: return "the flights outlasted integrator.max_hop_time_D_ustar: the grains are suspended";
    case Outcome::StepFailure: return "the integrator failed (integrator.max_steps, integrator.rtol)";
    case Outcome::NoTakeoff: return "the takeoff velocity does not lift the grains off the bed";
    case Outcome::Deposition: return "the grains deposited before the burn-in ended (bed.on_failure = \"stop\")";
    case Outcome::Rebound: break;
  }
  return "every landed hop fell in the burn-in";
}
}  // namespace

double nice_ceil(double x) {
  if (!(x > 0.0) || !std::isfinite(x)) return x;
  const double decade = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * decade >= x * (1.0 - 1e-12)) return m * decade;
  return 10.0 * decade;
}

std::vector<std::string> scene_warnings(const Scene& scene) {
  std::vector<std::string> out;
  const double D = scene.sediment.diameter;
  if (D > 0.3)
    out.push_back(fmt::format("sediment.diameter = {} m is above 0.3 m: a boulder; is it in m (not mm)?", num(D)));
  if (D < 10e-6)
    out.push_back(fmt::format("sediment.diameter = {} m is below 10 um: silt and clay do not saltate; is it in m?", num(D)));
  if (scene.flow.depth < 3.0 * D)
    out.push_back(fmt::format("flow.depth = {} m is below 3 D = {} m: the grains are barely submerged; is it in m?",
                              num(scene.flow.depth), num(3.0 * D)));
  const Derived d = derive(scene);
  if (d.shear_velocity > 10.0 * d.settling_velocity)
    out.push_back(fmt::format("u* = {} m/s is above 10 times the settling velocity w_s = {} m/s: the grains go into "
                              "suspension; is flow.shear_velocity in m/s?", num(d.shear_velocity), num(d.settling_velocity)));
  if (d.transport_stage < 1.0 - 1e-9)  // a stage of exactly 1 comes back from u* within round-off
    out.push_back(fmt::format("the transport stage tau*/tau*c = {} is below 1: below the threshold of motion, the bed "
                              "would not move", num(d.transport_stage)));
  return out;
}

std::vector<std::string> histogram_warnings(const EnsembleResult& result) {
  std::vector<std::string> out;
  for (const QuantityStats& s : result.quantities) {
    if (std::string w = range_warning(s); !w.empty()) out.push_back(std::move(w));
    if (s.nonfinite > 0)
      out.push_back(fmt::format("{} of the recorded hops have a non-finite {} (NaN or inf): left out of its histogram "
                                "and moments, counted in the attribute `nonfinite`",
                                s.nonfinite, to_string(s.quantity)));
  }
  return out;
}

std::vector<std::string> run_warnings(const EnsembleResult& result, const Scene& scene) {
  std::vector<std::string> out = scene_warnings(scene);
  for (std::string& w : histogram_warnings(result)) out.push_back(std::move(w));
  return out;
}

void require_recorded_hops(const EnsembleResult& result) {
  if (result.quantities.empty() || result.stats(Quantity::Length).moments.n > 0) return;
  int most = static_cast<int>(Outcome::Deposition);
  std::string counts;
  for (int k = 0; k < kOutcomeCount; ++k) {
    counts += fmt::format("{}{}={}", k ? " " : "", to_string(static_cast<Outcome>(k)), result.outcomes[k]);
    if (k != static_cast<int>(Outcome::Rebound) && result.outcomes[k] > result.outcomes[most]) most = k;
  }
  const Outcome o = result.outcomes[most] > 0 ? static_cast<Outcome>(most) : Outcome::Rebound;
  // A deposited grain stops at once under bed.on_failure = stop; else it stops when it stays at rest.
  const std::string why = o == Outcome::Deposition && result.rest.stayed_at_rest > 0
                              ? fmt::format("{} of the {} grains stayed at rest for bed.max_rest_time_D_ustar before "
                                            "the burn-in ended (below the threshold of motion?)",
                                            result.rest.stayed_at_rest, result.grains)
                              : cause(o);
  throw NoHopsRecorded(fmt::format("no hop was recorded in {} hops of {} grains: {} (outcomes: {})", result.hops_flown,
                                   result.grains, why, counts));
}

}  // namespace saltation
