#include "saltation/io/ensemble_file.hpp"

#include <filesystem>
#include <tuple>
#include <vector>

#include "output_common.hpp"
#include "saltation/ensemble/warnings.hpp"

namespace saltation {

namespace {
// <root>/Q (/hops/Q, /hops_rebound/Q): counts along the dimension scale `centres` (with CF `bounds`), and the
// edges as their own dimension.
void write_histogram(H5Writer& file, const std::string& root, const QuantityStats& s, const Scene& scene) {
  const std::string group = root + "/" + to_string(s.quantity);
  const std::vector<double> edges = s.histogram.edges();
  std::vector<double> centres, bounds;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    centres.push_back(0.5 * (edges[k] + edges[k + 1]));
    bounds.insert(bounds.end(), {edges[k], edges[k + 1]});
  }
  file.write(group + "/counts", s.histogram.counts());
  file.write(group + "/edges", edges);
  file.write(group + "/centres", centres);
  file.write(group + "/bounds", bounds, 2);
  file.make_dimension(group + "/nv", 2);
  file.make_scale(group + "/centres");
  file.make_scale(group + "/edges");
  file.attach_scale(group + "/counts", group + "/centres", 0);
  file.attach_scale(group + "/bounds", group + "/centres", 0);
  file.attach_scale(group + "/bounds", group + "/nv", 1);
  const Axis axis = axis_of(s.quantity, scene);
  describe(file, group + "/centres", axis.long_name, axis);
  describe(file, group + "/edges", "bin edges of " + axis.long_name, axis);
  describe(file, group + "/bounds", "lower and upper edge of each bin of " + axis.long_name, axis);
  file.attribute(group + "/centres", "bounds", std::string("bounds"));
  describe(file, group + "/counts", "number of hops per bin of " + axis.long_name, {"", "1", 0.0});
  file.attribute(group, "units", std::string(units_of(s.quantity)));
  file.attribute(group, "mean", s.moments.mean_or_nan());
  file.attribute(group, "std", s.moments.std());
  file.attribute(group, "stderr", s.stderr_of_mean);
  file.attribute(group, "n", s.moments.n);
  file.attribute(group, "underflow", s.histogram.underflow());
  file.attribute(group, "overflow", s.histogram.overflow());
  file.attribute(group, "nonfinite", s.nonfinite);
}

// /rest: the rests of deposited grains before their re-entrainment (bed.entrainment), as attributes.
void write_rest(H5Writer& file, const RestStats& rest) {
  file.attribute("/rest", "long_name", std::string("rest of a deposited grain before its re-entrainment"));
  file.attribute("/rest", "n", rest.moments.n);
  file.attribute("/rest", "mean_D_ustar", rest.moments.mean_or_nan());
  file.attribute("/rest", "std_D_ustar", rest.moments.std());
  file.attribute("/rest", "stderr_D_ustar", rest.stderr_of_mean);
  file.attribute("/rest", "mean_s", rest.moments.mean_or_nan() * rest.time_scale);
  file.attribute("/rest", "D_ustar_s", rest.time_scale);
  file.attribute("/rest", "stayed_at_rest", rest.stayed_at_rest);
}

// /joint/<name>: counts[i, j] over x bin i and y bin j, with both edge arrays, and Pearson r of the pairs.
void write_joint(H5Writer& file, const std::string& name, const JointStats& j, const Scene& scene) {
  const std::string group = "/joint/" + name;
  const JointHistogram& h = j.histogram;
  file.write(group + "/counts", h.counts, h.y_spec.bins);
  describe(file, group + "/counts", "number of pairs per cell (axis 0: x bin, axis 1: y bin)", {"", "1", 0.0});
  for (const auto& [axis, q, spec] : {std::tuple{"x", h.x, h.x_spec}, std::tuple{"y", h.y, h.y_spec}}) {
    const std::string edges = group + "/" + axis + "_edges";
    file.write(edges, Histogram(spec).edges());
    const Axis a = axis_of(q, scene);
    describe(file, edges, "bin edges of " + a.long_name, a);
    file.attribute(group, axis, std::string(to_string(q)));
    file.attribute(group, std::string(axis) + "_units", std::string(units_of(q)));
  }
  file.attribute(group, "n", j.moments.n);
  file.attribute(group, "r", j.moments.correlation());
  file.attribute(group, "outside", h.outside);
  file.attribute(group, "nonfinite", h.nonfinite);
}

// /samples: one plain dataset per column, one row per sampled hop.
void write_samples(H5Writer& file, const std::vector<HopSample>& samples, const Scene& scene) {
  std::vector<std::uint64_t> grain, hop;
  std::vector<std::string> start;
  for (const HopSample& h : samples) {
    grain.push_back(h.grain);
    hop.push_back(h.hop);
    start.emplace_back(to_string(h.start));
  }
  file.write("/samples/grain", grain);
  file.write("/samples/hop", hop);
  file.write("/samples/start", start);
  describe(file, "/samples/grain", "index of the grain", {"", "1", 0.0});
  describe(file, "/samples/hop", "index of the hop within its grain, burn-in included", {"", "1", 0.0});
  file.attribute("/samples/start", "long_name", std::string("how the hop started: rebound or entrainment"));
  for (int q = 0; q < kQuantityCount; ++q) {
    std::vector<double> column;
    for (const HopSample& h : samples) column.push_back(h.values[q]);
    const std::string dataset = std::string("/samples/") + to_string(static_cast<Quantity>(q));
    file.write(dataset, column);
    const Axis axis = axis_of(static_cast<Quantity>(q), scene);
    describe(file, dataset, axis.long_name, axis);
  }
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
  for (int j = 0; j < kJointCount; ++j) write_joint(file, joint_name(j), r.joint[j], scene);
  file.attribute("/velocity_flux", "value", r.velocity_flux.value);
  file.attribute("/velocity_flux", "stderr", r.velocity_flux.stderr_of_value);
  file.attribute("/velocity_flux", "units", std::string("u*"));
  file.attribute("/velocity_flux", "long_name", std::string("total hop length / total flight time of the recorded hops"));
  if (!r.samples.empty()) write_samples(file, r.samples, scene);
  for (int k = 0; k < kOutcomeCount; ++k)
    file.write(std::string("/outcomes/") + to_string(static_cast<Outcome>(k)), std::vector<std::uint64_t>{r.outcomes[k]});
  file.write("/outcomes/reentrainment", std::vector<std::uint64_t>{r.reentrainments});
  file.attribute("/", "warnings", run_warnings(r, scene));
}

std::string default_output_path(const std::string& scene_path) {
  return std::filesystem::path(scene_path).stem().string() + ".h5";
}

}  // namespace saltation
