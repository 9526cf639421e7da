#pragma once
// What the ensemble file, the trajectory file and the run reports share: the provenance attributes,
// the coordinates' names and units, and a hop's value of a quantity.
#include <string>

#include "saltation/config/scene.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/io/h5file.hpp"

namespace saltation {

inline double value(const Hop& hop, Quantity q) { return hop.values[static_cast<int>(q)]; }

// Root attributes filetype, version, seed, the scene (as given and resolved) and the build, and /derived.
void write_provenance(H5Writer& file, const char* filetype, const Scene& scene);

// What a coordinate carries: a long name and UDUNITS-2 units; the quantities in D or u* get a scaled
// unit ("0.0005 m") and its value in SI (m, m/s) as units_si_factor (docs/file_format.md).
struct Axis {
  std::string long_name, units;
  double si_factor;  // 0: the units are SI already
};
Axis axis_of(Quantity q, const Scene& scene);

// Attributes long_name, units and (if axis.si_factor > 0) units_si_factor of `dataset`.
void describe(H5Writer& file, const std::string& dataset, const std::string& long_name, const Axis& axis);

}  // namespace saltation
