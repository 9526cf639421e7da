#pragma once
// The ensemble HDF5 file of `saltation run` (layout in docs/file_format.md).
#include <string>

#include "saltation/config/scene.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/io/file_format.hpp"
#include "saltation/io/h5file.hpp"

namespace saltation {

// Writes the whole ensemble layout into `file`, with the root attribute `warnings` (run_warnings, one line
// each, an empty list when none); the caller commits.
void write_ensemble(H5Writer& file, const EnsembleResult& result, const Scene& scene);

// "<scene file's stem>.h5" in the current directory.
std::string default_output_path(const std::string& scene_path);

}  // namespace saltation
