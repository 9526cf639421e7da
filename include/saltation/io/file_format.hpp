#pragma once
// What identifies the ensemble and trajectory HDF5 files (layout in docs/file_format.md).
#include <cstdint>
#include <vector>

namespace saltation {

constexpr const char* kEnsembleFiletype = "saltation-ensemble";
constexpr const char* kTrajectoryFiletype = "saltation-trajectory";

// [major, minor]: major changes when readers must change; minor when datasets or attributes are only added.
inline const std::vector<std::int64_t>& file_format_version() {
  static const std::vector<std::int64_t> version{3, 1};
  return version;
}

}  // namespace saltation
