#include "saltation/io/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "output_common.hpp"
#include "saltation/config/derived.hpp"
#include "saltation/config/schema.hpp"
#include "saltation/core/format.hpp"
#include "saltation/flight/forces.hpp"
#include "saltation/ensemble/ensemble.hpp"

namespace saltation {

std::vector<DerivedRow> derived_rows(const Derived& d) {
  return {
      {"R", "R", "submerged specific gravity rho_s/rho - 1", d.R, ""},
      {"d_star", "D*", "dimensionless diameter D (R g / nu^2)^(1/3)", d.d_star, ""},
      {"shear_velocity_m_s", "u*", "shear velocity", d.shear_velocity, "m/s"},
      {"critical_shear_velocity_m_s", "u*c", "critical shear velocity sqrt(tau*c R g D)", d.critical_shear_velocity,
       "m/s"},
      {"shields", "tau*", "Shields number u*^2 / (R g D)", d.shields, ""},
      {"critical_shields", "tau*c",
       d.critical_shields_from_curve ? "critical Shields number (Soulsby-Whitehouse 1997 curve)"
                                     : "critical Shields number (flow.critical_shields)",
       d.critical_shields, ""},
      {"transport_stage", "tau*/tau*c", "transport stage", d.transport_stage, ""},
      {"shear_reynolds", "Re*", "shear Reynolds number u* D / nu", d.shear_reynolds, ""},
      {"particle_reynolds", "Re_p", "particle Reynolds number sqrt(R g D) D / nu", d.particle_reynolds, ""},
      {"settling_velocity_m_s", "w_s", "settling velocity", d.settling_velocity, "m/s"},
      {"rouse_number", "w_s/(k u*)", "Rouse number", d.rouse_number, ""},
      {"response_time_s", "t_r", "particle response time", d.response_time, "s"},
      {"time_scale_s", "D/u*", "flow time scale", d.time_scale, "s"},
      {"mean_free_time_s", "t_mft", "mean free time (eq 2)", d.mean_free_time, "s"},
      {"response_to_free_time", "t_r/t_mft", "collision-domination ratio", d.response_to_free_time, ""},
  };
}

namespace {

// The value a key has in this scene, as TOML text, or why it has none.
std::string key_value_text(const SceneKey& k, const Scene& scene) {
  const std::optional<KeyValue> v = k.value(scene);
  return v ? toml_value(*v) : "(not used)";
}

nlohmann::ordered_json json_value(const KeyValue& v) {
  if (const auto* d = std::get_if<double>(&v))
    return std::isinf(*d) ? nlohmann::ordered_json("inf") : nlohmann::ordered_json(*d);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return std::get<std::array<double, 2>>(v);
}

bool is_default(const SceneKey& k, const Scene& scene) { return scene.given_keys.count(k.path) == 0; }

std::string key_listing(const Scene& scene) {
  std::string out = "Scene keys (value in use; \"(default)\": not given by the scene or --set)\n";
  for (const SceneKey& k : scene_keys()) {
    const bool used = k.value(scene).has_value();
    out += fmt::format("  {:<36} {}{}\n", k.path, key_value_text(k, scene),
                       used && is_default(k, scene) ? "  (default)" : "");
  }
  return out;
}

}  // namespace

std::string check_report(const Scene& scene, const std::string& origin) {
  const Derived d = derive(scene);
  std::string out = origin + ": valid\n\n" + key_listing(scene) + "\nDerived quantities\n";
  for (const DerivedRow& r : derived_rows(d)) out += fmt::format("  {:<11} {:<12.4g} {:<4}  {}\n", r.symbol, r.value, r.unit, r.meaning);
  out += std::string("  regime      ") + to_string(d.regime) +
         " (dilute: C < 1e-3; dense: t_r/t_mft > 1; else intermediate)\n\nForce terms (eq 14)\n";
  for (const ForceTerm& t : force_terms(scene))
    out += fmt::format("  {:<17} {:<4} {}\n", t.name, t.active ? "on" : "off", t.reason);
  out += "\nFlight engine of `run`\n  " + flight_engine(scene) + "\n";
  return out;
}

Json check_json(const Scene& scene, const std::string& origin) {
  const Derived d = derive(scene);
  nlohmann::ordered_json keys = nlohmann::ordered_json::object();
  for (const SceneKey& k : scene_keys()) {
    const std::optional<KeyValue> v = k.value(scene);
    keys[k.path] = {{"value", v ? json_value(*v) : nlohmann::ordered_json()}, {"default", is_default(k, scene)}};
  }
  nlohmann::ordered_json derived = nlohmann::ordered_json::object();
  for (const DerivedRow& r : derived_rows(d)) derived[r.key] = r.value;
  derived["critical_shields_from_curve"] = d.critical_shields_from_curve;
  derived["regime"] = to_string(d.regime);
  nlohmann::ordered_json terms = nlohmann::ordered_json::array();
  for (const ForceTerm& t : force_terms(scene))
    terms.push_back({{"name", t.name}, {"active", t.active}, {"reason", t.reason}});
  return {{"scene", origin}, {"valid", true}, {"keys", std::move(keys)}, {"derived", std::move(derived)},
          {"force_terms", std::move(terms)}, {"engine", flight_engine(scene)}};
}

namespace {
Json rest_summary(const RestStats& rest) {
  const double mean = rest.moments.mean_or_nan();
  return {{"n", rest.moments.n}, {"mean_D_ustar", mean}, {"stderr_D_ustar", rest.stderr_of_mean},
          {"std_D_ustar", rest.moments.std()}, {"mean_s", mean * rest.time_scale},
          {"stayed_at_rest", rest.stayed_at_rest}};
}
// Shares and moments are NaN (JSON null) without bed.entrainment = moment-balance.
Json rolling_summary(const RollingStats& r) {
  const auto moments = [](const Moments& m, double stderr_of_mean) {
    return Json{{"mean", m.mean_or_nan()}, {"std", m.std()}, {"stderr", stderr_of_mean}, {"n", m.n}};
  };
  return {{"length_D", moments(r.length, r.stderr_length)},
          {"duration_s", moments(r.duration, r.stderr_duration)},
          {"velocity_ustar", moments(r.velocity, r.stderr_velocity)},
          {"share_rest", r.share_rest},
          {"share_rolling", r.share_rolling},
          {"share_flight", r.share_flight},
          {"moving_velocity_ustar", r.moving_velocity.value},
          {"rocks", r.rocks}};
}
}  // namespace

Json ensemble_summary(const EnsembleResult& r) {
  Json quantities = Json::object();
  for (const auto& s : r.quantities)
    quantities[to_string(s.quantity)] = {{"units", units_of(s.quantity)}, {"mean", s.moments.mean_or_nan()},
                                         {"std", s.moments.std()}, {"stderr", s.stderr_of_mean},
                                         {"n", s.moments.n}, {"nonfinite", s.nonfinite}};
  Json correlations = Json::object();
  for (int j = 0; j < kJointCount; ++j) correlations[joint_name(j)] = r.joint[j].moments.correlation();
  Json outcomes = Json::object();
  for (int k = 0; k < kOutcomeCount; ++k) outcomes[to_string(static_cast<Outcome>(k))] = r.outcomes[k];
  outcomes["reentrainment"] = r.reentrainments;
  const double hops = static_cast<double>(r.hops_flown);
  return {{"grains", r.grains},
          {"hops_per_grain", r.hops_per_grain},
          {"burn_in", r.burn_in},
          {"seed", r.seed},
          {"quantities", quantities},
          {"velocity_flux", {{"units", "u*"}, {"value", r.velocity_flux.value}, {"stderr", r.velocity_flux.stderr_of_value}}},
          {"correlations", correlations},
          {"rest_time", rest_summary(r.rest)},
          {"rolling", rolling_summary(r.rolling)},
          {"outcomes", outcomes},
          {"hops_flown", r.hops_flown},
          {"rhs_evaluations_per_hop", r.hops_flown > 0 ? Json(static_cast<double>(r.rhs_evaluations) / hops) : Json()},
          {"grain_collisions_skipped_dilute", r.grain_collisions_skipped_dilute},
          {"threads", r.threads},
          {"engine", r.engine},
          {"ranks", r.ranks},
          {"wall_time_s", r.wall_time_s},
          {"hops_per_second", r.wall_time_s > 0.0 ? Json(hops / r.wall_time_s) : Json()}};
}

std::string run_header(const Scene& scene, const std::string& output) {
  return fmt::format("{} grains x {} hops (+{} burn-in) -> {}\n", scene.ensemble.grains, scene.ensemble.hops,
                     scene.ensemble.burn_in, output);
}

std::string run_report(const EnsembleResult& r) {
  std::string out = fmt::format("  {:<21} {:>14} {:>12} {:>12} {:>10}\n", "quantity", "mean", "stderr", "std", "n");
  for (const auto& s : r.quantities) {
    const std::string name = std::string(to_string(s.quantity)) + " [" + units_of(s.quantity) + "]";
    out += fmt::format("  {:<21} {:>14} {:>12} {:>12} {:>10}\n", name, format_number(s.moments.mean_or_nan(), 6),
                       format_number(s.stderr_of_mean, 3), format_number(s.moments.std(), 4), s.moments.n);
  }
  out += fmt::format("  {:<21} {:>14} {:>12}   (total length / total flight time)\n", "velocity_flux [u*]",
                     format_number(r.velocity_flux.value, 6), format_number(r.velocity_flux.stderr_of_value, 3));
  out += fmt::format("  correlations: incidence_takeoff r={} length_height r={}\n",
                     format_number(r.joint[0].moments.correlation(), 3), format_number(r.joint[1].moments.correlation(), 3));
  out += "  outcomes:";
  for (int k = 0; k < kOutcomeCount; ++k) out += fmt::format(" {}={}", to_string(static_cast<Outcome>(k)), r.outcomes[k]);
  out += fmt::format(" reentrainment={}\n", r.reentrainments);
  if (r.rest.moments.n > 0 || r.rest.stayed_at_rest > 0)
    out += fmt::format("  rest before re-entrainment: mean {} D/u* = {} s (stderr {} D/u*), n={}, stayed_at_rest={}\n",
                       format_number(r.rest.moments.mean_or_nan(), 4),
                       format_number(r.rest.moments.mean_or_nan() * r.rest.time_scale, 4),
                       format_number(r.rest.stderr_of_mean, 3), r.rest.moments.n, r.rest.stayed_at_rest);
  if (r.rolling.share_rolling >= 0.0)
    out += fmt::format("  rolling steps: n={} length {} D, duration {} s, velocity {} u*; time at rest {} %, rolling "
                       "{} %, in flight {} %; moving grains' velocity {} u*; {} lift-offs fell back into their "
                       "pocket\n",
                       r.rolling.length.n, format_number(r.rolling.length.mean_or_nan(), 4),
                       format_number(r.rolling.duration.mean_or_nan(), 4),
                       format_number(r.rolling.velocity.mean_or_nan(), 4), format_number(100.0 * r.rolling.share_rest, 3),
                       format_number(100.0 * r.rolling.share_rolling, 3), format_number(100.0 * r.rolling.share_flight, 3),
                       format_number(r.rolling.moving_velocity.value, 4), r.rolling.rocks);
  if (r.grain_collisions_skipped_dilute) out += "  grain-grain collisions skipped: dilute regime (C < 1e-3)\n";
  const double rate = r.wall_time_s > 0.0 ? static_cast<double>(r.hops_flown) / r.wall_time_s : 0.0;
  const std::string ranks = r.ranks > 1 ? fmt::format("{} ranks x ", r.ranks) : "";
  out += fmt::format("  {} s wall, {} hops/s on {}{} threads, {}\n", format_number(r.wall_time_s, 3),
                     format_number(rate, 4), ranks, r.threads, r.engine);
  return out;
}

Json trajectory_summary(const Trajectory& tr) {
  Json hops = Json::array();
  for (const auto& h : tr.hops) {
    const bool landed = h.flight.status == FlightStatus::Landed;
    hops.push_back({{"outcome", to_string(h.outcome)},
                    {"length_D", value(h, Quantity::Length)},
                    {"height_D", value(h, Quantity::Height)},
                    {"height_centre_D", value(h, Quantity::HeightCentre)},
                    {"start", to_string(h.start)},
                    {"duration_s", value(h, Quantity::Duration)},
                    {"takeoff_deg", value(h, Quantity::TakeoffAngle)},
                    {"incidence_deg", landed ? Json(value(h, Quantity::IncidenceAngle)) : Json()},
                    {"collision_deg", landed ? Json(value(h, Quantity::CollisionAngle)) : Json()},
                    {"velocity_ustar", value(h, Quantity::Velocity)}});
  }
  return {{"hops", hops}};
}

}  // namespace saltation
