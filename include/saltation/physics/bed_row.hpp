#pragma once
// The bed under a grain (docs/model.md "Bed geometry"), in the flight frame, unit D, mean crest at y = 0:
//   regular: touching spheres, centres (phase + k, -1/2) (the paper's bed, section 4.1);
//   random:  centres (phase + k + xi_k, -1/2 + z_k), xi_k uniform on [-j, j] (bed.spacing_jitter_D), z_k normal of
//            deviation sigma_b (bed.elevation_sd_D) truncated at 3 sigma_b (by inversion), independent from sphere
//            to sphere.
// A random bed's spheres come from a counter-based hash of the grain's bed key and k, so any sphere is found from x
// alone and the bed is the same whichever lane or thread flies the grain.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "saltation/numerics/random.hpp"

namespace saltation {

enum class BedGeometryKind { Regular, Random };

struct BedGeometry {
  BedGeometryKind kind = BedGeometryKind::Regular;
  double elevation_sd = 0.2;    // sigma_b / D
  double spacing_jitter = 0.1;  // j / D, below 1/2
  bool periodic() const { return kind == BedGeometryKind::Regular; }
};

// The elevations' truncation, in sigma_b.
inline constexpr double kElevationTruncation = 3.0;

struct BedSphere {
  double x, y;  // centre, unit D
};

// Sphere k of the random bed `key`, without the phase: (k + xi_k, -1/2 + z_k).
BedSphere random_bed_sphere(const BedGeometry& g, std::uint64_t key, std::int64_t k);

// The spheres of one random bed, each drawn when first asked for and kept while no other index of its slot
// (k mod kSlots) is asked for: the contact search and the splash ask for the same few spheres many times.
class BedSphereCache {
 public:
  BedSphereCache() = default;
  BedSphereCache(const BedGeometry& g, std::uint64_t key) : geometry_(g), key_(key) {}
  const BedSphere& operator()(std::int64_t k) const {
    const std::size_t slot = static_cast<std::size_t>(k) & (kSlots - 1);
    if (index_[slot] != k) {
      index_[slot] = k;
      sphere_[slot] = random_bed_sphere(geometry_, key_, k);
    }
    return sphere_[slot];
  }

 private:
  static constexpr std::size_t kSlots = 16;
  static constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::min();  // no sphere's index
  BedGeometry geometry_{};
  std::uint64_t key_ = 0;
  mutable std::array<std::int64_t, kSlots> index_ = filled(kNone);
  mutable std::array<BedSphere, kSlots> sphere_{};
  static constexpr std::array<std::int64_t, kSlots> filled(std::int64_t v) {
    std::array<std::int64_t, kSlots> a{};
    for (auto& x : a) x = v;
    return a;
  }
};

// The highest centre height at which a grain can touch the bed (the top of the highest contact circle): 1/2, or
// 1/2 + 3 sigma_b on the random bed.
double bed_contact_top(const BedGeometry& g);

// The bed level: the mean height of the bed's surface (the upper envelope of its spheres) below the mean crest,
// unit D, negative: pi/8 - 1/2 on the regular row; on the random bed the mean over 2^11 spheres of a fixed key.
double mean_bed_level(const BedGeometry& g);

// The pocket between bed spheres a and b: the grain's centre touching both (the upper crossing of their contact
// circles), or on top of the higher one when their centres are 2 D or more apart.
BedSphere pocket_centre(const BedSphere& a, const BedSphere& b);

// A bed key for a grain, from its stream (one draw; none on the regular bed, which needs no key).
std::uint64_t draw_bed_key(const BedGeometry& g, Engine& engine);

// The collision angles at which a straight path along (cos T, -sin T) first touches `struck`, not an earlier sphere
// among `others` (alpha, radians, as bed.hpp: the direction from the struck centre to the grain's centre): at most
// 4 intervals, with their total measure.
struct AlphaWindow {
  struct Part {
    double lo, hi;
  };
  std::array<Part, 4> parts{};
  int count = 0;
  double measure = 0.0;
};
AlphaWindow admissible_window(const BedSphere& struck, const BedSphere* others, int n_others, double incidence);

// alpha uniform on the window (the paper's p(alpha | Theta_in), applied to the struck sphere's neighbourhood).
double sample_uniform_alpha(const AlphaWindow& window, Engine& engine);

}  // namespace saltation
