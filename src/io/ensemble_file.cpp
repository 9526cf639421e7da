#include "saltation/io/ensemble_file.hpp"

#include <filesystem>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "output_common.hpp"
#include "saltation/ensemble/warnings.hpp"

namespace saltation {

namespace {
const Axis kCount{"", "1", 0.0};

// The bins of `edges` in `group`: the dimension scale `centre` (bin midpoints, CF `bounds`), `bounds`
// [bins, 2] along it and the netCDF dimension `group/nv` (made by the caller), and the edges as a dimension scale.
void write_bins(H5Writer& file, const std::string& group, const std::vector<double>& edges, const Axis& axis,
                const std::string& centre, const std::string& bounds, const std::string& edge_name) {
  std::vector<double> centres, pairs;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    centres.push_back(0.5 * (edges[k] + edges[k + 1]));
    pairs.insert(pairs.end(), {edges[k], edges[k + 1]});
  }
  const std::string c = group + "/" + centre, b = group + "/" + bounds, e = group + "/" + edge_name;
  file.write(c, centres);
  file.write(e, edges);
  file.write(b, pairs, 2);
  file.make_scale(c);
  file.make_scale(e);
  file.attach_scale(b, c, 0);
  file.attach_scale(b, group + "/nv", 1);
  describe(file, c, axis.long_name, axis);
  describe(file, e, "bin edges of " + axis.long_name, axis);
  describe(file, b, "lower and upper edge of each bin of " + axis.long_name, axis);
  file.attribute(c, "bounds", bounds);
}

// A scalar dataset `group/name` with its long name and units.
void write_stat(H5Writer& file, const std::string& group, const std::string& name, double value,
                const std::string& long_name, const Axis& axis) {
  file.write_scalar(group + "/" + name, value);
  describe(file, group + "/" + name, long_name, axis);
}
void write_stat(H5Writer& file, const std::string& group, const std::string& name, std::uint64_t value,
                const std::string& long_name) {
  file.write_scalar(group + "/" + name, value);
  describe(file, group + "/" + name, long_name, kCount);
}

// <root>/Q (/hops/Q, /hops_rebound/Q): counts along `centres`, and the statistics as scalar datasets.
void write_histogram(H5Writer& file, const std::string& root, const QuantityStats& s, const Scene& scene) {
  const std::string group = root + "/" + to_string(s.quantity);
  const Axis axis = axis_of(s.quantity, scene);
  file.write(group + "/counts", s.histogram.counts());
  file.make_dimension(group + "/nv", 2);
  write_bins(file, group, s.histogram.edges(), axis, "centres", "bounds", "edges");
  file.attach_scale(group + "/counts", group + "/centres", 0);
  describe(file, group + "/counts", "number of hops per bin of " + axis.long_name, kCount);
  const std::string& of = axis.long_name;
  write_stat(file, group, "mean", s.moments.mean_or_nan(), "mean " + of, axis);
  write_stat(file, group, "std", s.moments.std(), "sample standard deviation of " + of, axis);
  write_stat(file, group, "stderr", s.stderr_of_mean, "standard error of the mean " + of + " (batch means)", axis);
  write_stat(file, group, "n", s.moments.n, "number of finite values of " + of);
  write_stat(file, group, "underflow", s.histogram.underflow(), "finite values below the first edge");
  write_stat(file, group, "overflow", s.histogram.overflow(), "finite values at or above the last edge");
  write_stat(file, group, "nonfinite", s.nonfinite, "NaN or infinite values (in no count and no moment)");
}

// /rest: the rests of deposited grains before their re-entrainment (bed.entrainment), in D/u*.
void write_rest(H5Writer& file, const RestStats& rest) {
  const Axis axis{"", fmt::format("{} s", rest.time_scale), rest.time_scale};
  const std::string of = "rest of a deposited grain before its re-entrainment";
  file.attribute("/rest", "long_name", of);
  write_stat(file, "/rest", "n", rest.moments.n, "number of rests");
  write_stat(file, "/rest", "mean", rest.moments.mean_or_nan(), "mean " + of, axis);
  write_stat(file, "/rest", "std", rest.moments.std(), "sample standard deviation of the " + of, axis);
  write_stat(file, "/rest", "stderr", rest.stderr_of_mean, "standard error of the mean " + of, axis);
  write_stat(file, "/rest", "stayed_at_rest", rest.stayed_at_rest, "grains still at rest after bed.max_rest_time_D_ustar");
}

// /rolling (bed.entrainment = moment-balance): /rolling/{length,duration,velocity} of the rolling steps, each with
// its statistics as scalar datasets (as /hops/Q), and the shares of time and the moving grains' velocity.
void write_rolling(H5Writer& file, const RollingStats& r, const Scene& scene) {
  const double D = scene.sediment.diameter, u_star = scene.flow.shear_velocity;
  const auto moments = [&](const std::string& q, const Axis& axis, const Moments& m, double stderr_of_mean) {
    const std::string group = "/rolling/" + q, of = axis.long_name;
    write_stat(file, group, "mean", m.mean_or_nan(), "mean " + of, axis);
    write_stat(file, group, "std", m.std(), "sample standard deviation of " + of, axis);
    write_stat(file, group, "stderr", stderr_of_mean, "standard error of the mean " + of + " (batch means)", axis);
    write_stat(file, group, "n", m.n, "number of rolling steps");
  };
  file.attribute("/rolling", "long_name", std::string("rolling steps after the recorded hops, pocket to pocket"));
  moments("length", {"length of a rolling step", fmt::format("{} m", D), D}, r.length, r.stderr_length);
  moments("duration", {"duration of a rolling step", "s", 0.0}, r.duration, r.stderr_duration);
  moments("velocity", {"velocity of a rolling step", fmt::format("{} m/s", u_star), u_star}, r.velocity,
          r.stderr_velocity);
  write_stat(file, "/rolling", "share_rest", r.share_rest, "share of the recorded time at rest", kCount);
  write_stat(file, "/rolling", "share_rolling", r.share_rolling, "share of the recorded time rolling", kCount);
  write_stat(file, "/rolling", "share_flight", r.share_flight, "share of the recorded time in flight", kCount);
  const Axis velocity{"flight and rolling length over their time", fmt::format("{} m/s", u_star), u_star};
  write_stat(file, "/rolling", "moving_velocity", r.moving_velocity.value, "velocity of the moving grains", velocity);
  write_stat(file, "/rolling", "moving_velocity_stderr", r.moving_velocity.stderr_of_value,
             "standard error of the moving grains' velocity (batch ratios)", velocity);
  write_stat(file, "/rolling", "rocks", r.rocks, "lift-offs that fell back into the pocket they left (no hops)");
}

// /joint/<name>: counts[i, j] over x bin i and y bin j along the scales x and y, and Pearson r of the pairs.
void write_joint(H5Writer& file, const std::string& name, const JointStats& j, const Scene& scene) {
  const std::string group = "/joint/" + name;
  const JointHistogram& h = j.histogram;
  file.write(group + "/counts", h.counts, h.y_spec.bins);
  file.make_dimension(group + "/nv", 2);
  for (const auto& [axis, q, spec] : {std::tuple{"x", h.x, h.x_spec}, std::tuple{"y", h.y, h.y_spec}}) {
    write_bins(file, group, Histogram(spec).edges(), axis_of(q, scene), axis, std::string(axis) + "_bounds",
               std::string(axis) + "_edges");
    file.attribute(group, axis, std::string(to_string(q)));
  }
  file.attach_scale(group + "/counts", group + "/x", 0);
  file.attach_scale(group + "/counts", group + "/y", 1);
  describe(file, group + "/counts", "number of pairs per cell (axis 0: x bin, axis 1: y bin)", kCount);
  write_stat(file, group, "n", j.moments.n, "number of finite pairs");
  write_stat(file, group, "r", j.moments.correlation(), "Pearson correlation coefficient of the pairs", kCount);
  write_stat(file, group, "outside", h.outside, "finite pairs with a value outside its bins");
  write_stat(file, group, "nonfinite", h.nonfinite, "pairs with a NaN or infinite value");
}

// /outcomes: the hops by how they ended, along the dimension scale `outcome` of their names.
void write_outcomes(H5Writer& file, const EnsembleResult& r) {
  std::vector<std::string> names;
  for (int k = 0; k < kOutcomeCount; ++k) names.emplace_back(to_string(static_cast<Outcome>(k)));
  file.write("/outcomes/outcome", names);
  file.make_scale("/outcomes/outcome");
  file.attribute("/outcomes/outcome", "long_name", std::string("how a hop ended"));
  file.write("/outcomes/hops", std::vector<std::uint64_t>(r.outcomes.begin(), r.outcomes.end()));
  file.attach_scale("/outcomes/hops", "/outcomes/outcome", 0);
  describe(file, "/outcomes/hops", "flown hops (burn-in included) by how they ended", kCount);
  write_stat(file, "/outcomes", "reentrainment", r.reentrainments, "depositions followed by a new takeoff");
}

// /samples: one dataset per column along the dimension scale `sample`, one row per sampled hop.
void write_samples(H5Writer& file, const std::vector<HopSample>& samples, const Scene& scene) {
  std::vector<std::uint64_t> index, grain, hop;
  std::vector<std::string> start;
  for (const HopSample& h : samples) {
    index.push_back(index.size());
    grain.push_back(h.grain);
    hop.push_back(h.hop);
    start.emplace_back(to_string(h.start));
  }
  file.write("/samples/sample", index);
  file.make_scale("/samples/sample");
  describe(file, "/samples/sample", "index of the sampled hop", kCount);
  file.write("/samples/grain", grain);
  file.write("/samples/hop", hop);
  file.write("/samples/start", start);
  describe(file, "/samples/grain", "index of the grain", kCount);
  describe(file, "/samples/hop", "index of the hop within its grain, burn-in included", kCount);
  file.attribute("/samples/start", "long_name", std::string("how the hop started: rebound or entrainment"));
  for (int q = 0; q < kQuantityCount; ++q) {
    std::vector<double> column;
    for (const HopSample& h : samples) column.push_back(h.values[q]);
    const std::string dataset = std::string("/samples/") + to_string(static_cast<Quantity>(q));
    file.write(dataset, column);
    const Axis axis = axis_of(static_cast<Quantity>(q), scene);
    describe(file, dataset, axis.long_name, axis);
  }
  for (const char* column : {"grain", "hop", "start"}) file.attach_scale(std::string("/samples/") + column, "/samples/sample", 0);
  for (int q = 0; q < kQuantityCount; ++q)
    file.attach_scale(std::string("/samples/") + to_string(static_cast<Quantity>(q)), "/samples/sample", 0);
}
}  // namespace

void write_ensemble(H5Writer& file, const EnsembleResult& r, const Scene& scene) {
  write_provenance(file, kEnsembleFiletype, scene);
  file.attribute("/", "grains", r.grains);
  file.attribute("/", "hops_per_grain", r.hops_per_grain);
  file.attribute("/", "burn_in", r.burn_in);
  file.attribute("/", "batches", r.batches);
  file.attribute("/", "hops_flown", r.hops_flown);
  file.attribute("/", "steps", r.steps);
  file.attribute("/", "rhs_evaluations", r.rhs_evaluations);
  file.attribute("/", "grain_collisions", r.grain_collisions);
  file.attribute("/", "grain_collisions_skipped_dilute", std::uint64_t{r.grain_collisions_skipped_dilute});
  for (const auto& s : r.quantities) write_histogram(file, "/hops", s, scene);
  for (const auto& s : r.quantities_rebound) write_histogram(file, "/hops_rebound", s, scene);
  file.attribute("/hops_rebound", "long_name", std::string("the recorded hops that started with a rebound"));
  write_rest(file, r.rest);
  if (scene.bed.entrainment == EntrainmentLaw::MomentBalance) write_rolling(file, r.rolling, scene);
  for (int j = 0; j < kJointCount; ++j) write_joint(file, joint_name(j), r.joint[j], scene);
  const Axis flux_axis{"", fmt::format("{} m/s", scene.flow.shear_velocity), scene.flow.shear_velocity};
  const std::string flux = "total hop length / total flight time of the recorded hops";
  file.attribute("/velocity_flux", "long_name", flux);
  write_stat(file, "/velocity_flux", "value", r.velocity_flux.value, flux, flux_axis);
  write_stat(file, "/velocity_flux", "stderr", r.velocity_flux.stderr_of_value, "standard error of the " + flux, flux_axis);
  if (!r.samples.empty()) write_samples(file, r.samples, scene);
  write_outcomes(file, r);
  file.attribute("/", "warnings", run_warnings(r, scene));
}

std::string default_output_path(const std::string& scene_path) {
  return std::filesystem::path(scene_path).stem().string() + ".h5";
}

}  // namespace saltation
