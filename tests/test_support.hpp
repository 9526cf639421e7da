#pragma once
// Helpers shared by test files: a scratch directory, whole-file reads, a sand scene built in code.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "saltation/config/scene.hpp"

namespace saltation::testing {

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty directory under the system temp dir, removed with everything in it on destruction.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("saltation-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(std::filesystem::directory_iterator(path), std::filesystem::directory_iterator{}));
  }
};

// The paper's bed (section 4.1): the regular row, a deposited grain restarting at once. The flight tests land on
// its contact plane, where their closed forms hold.
inline Scene paper_bed(Scene s) {
  s.bed.law.geometry.kind = BedGeometryKind::Regular;
  s.bed.entrainment = EntrainmentLaw::Fixed;
  return s;
}
// The scene-file overrides of the same.
inline const char* const kPaperBed[] = {"bed.geometry=regular", "bed.entrainment=fixed"};

// Default sand grain in a log-law flow, u* = 0.035 m/s, k_s = D, zero plane 0.25 D below the crest, on the paper's
// bed.
inline Scene sand_log_law() {
  Scene s = paper_bed(Scene{});
  s.flow.shear_velocity = 0.035;
  s.flow.roughness_height = s.sediment.diameter;
  s.flow.zero_plane_depth = 0.25 * s.sediment.diameter;
  return s;
}

// A uniform flow of 0.2 m/s, 1 m deep, with Stokes drag and no lift, on the paper's bed: the closed-form test flows.
inline Scene uniform_stokes_flow() {
  Scene s = paper_bed(Scene{});
  s.flow.profile = Profile::Uniform;
  s.flow.velocity = 0.2;
  s.flow.depth = 1.0;
  s.forces.drag = DragLaw::Stokes;
  s.forces.lift = LiftLaw::None;
  return s;
}

}  // namespace saltation::testing
