#include "saltation/config/quantities.hpp"

namespace saltation {

// Lengths from -2 D, velocities from -4 u*, heights from -1 D, incidence angles from -90 degrees and collision angles
// over [-90, 270): on the random bed a grain lifted from its pocket can land upstream of its start, a hop can stay
// below the mean crest, a rising grain can strike the side of a taller bed grain (an impact from below), and a
// contact can lie below a bed grain's equator.
const std::vector<HistogramQuantity>& histogram_quantities() {
  static const std::vector<HistogramQuantity> quantities = {
      {"length", "D", {-2.0, 60.0, 124}},
      {"height", "D", {-1.0, 10.0, 110}},
      {"duration", "s", {0.0, 1.0, 200}},
      {"takeoff_angle", "deg", {0.0, 90.0, 90}},
      {"incidence_angle", "deg", {-90.0, 180.0, 270}},
      {"collision_angle", "deg", {-90.0, 270.0, 360}},
      {"velocity", "u*", {-4.0, 20.0, 120}},
      {"height_centre", "D", {-1.0, 10.0, 110}},
      {"height_mean_bed", "D", {-1.0, 10.0, 110}},
  };
  return quantities;
}

const char* to_string(Quantity q) { return histogram_quantities()[static_cast<std::size_t>(q)].name; }

const char* units_of(Quantity q) { return histogram_quantities()[static_cast<std::size_t>(q)].units; }

HistogramSpec histogram_spec(const Scene& scene, Quantity q) {
  const HistogramQuantity& hq = histogram_quantities()[static_cast<std::size_t>(q)];
  const auto it = scene.histograms.find(hq.name);
  return it != scene.histograms.end() ? it->second : hq.defaults;
}

}  // namespace saltation
