#pragma once
// Independent check of the splash laws: a straight approach cast against the bed row (bed.hpp's
// geometry, unit D) from a landing offset, and a splash sampler for `saltation splash`.
#include <cstdint>
#include <functional>
#include <vector>

#include "saltation/physics/bed.hpp"

namespace saltation {

// alpha (radians) at the first contact (centre distance 1) with any bed sphere, centres (k, 0), of a
// grain whose centre moves along (cos Theta_in, -sin Theta_in) and crosses the crest plane y = 1 at
// x = offset. Theta_in in (0, pi).
double ray_cast_alpha(double incidence, double offset);

// alpha of `samples` ray casts with offsets uniform over one bed period, from stream (seed, 0).
std::vector<double> ray_cast_alphas(double incidence, std::uint64_t samples, std::uint64_t seed);

// `samples` splashes of a unit-speed straight approach at `incidence`, from stream (seed, 0).
std::vector<Rebound> sample_splashes(double incidence, const BedLaw& bed, std::uint64_t samples, std::uint64_t seed);
// The same splashes handed to `visit` one at a time, none kept (`saltation splash` at any sample count).
void for_each_splash(double incidence, const BedLaw& bed, std::uint64_t samples, std::uint64_t seed,
                     const std::function<void(const Rebound&)>& visit);

// The bed row seen from a flying grain (bed.collision_angle_pdf = landing-position), in the flight frame:
// unit D, crest at y = 0, bed sphere centres at (phase + k, -1/2) for integer k. A grain's place is its
// centre height and the row's phase relative to its x; the row is fixed in space, so a hop that ends
// at x = dx shifts the phase by -dx.
// On the random bed (bed_row.hpp) the phase is the offset of the bed's origin, not wrapped, and `key` names the
// grain's bed.
struct BedPlace {
  double y = 0.5;      // centre height above the crest, D
  double phase = 0.0;  // x of a bed sphere centre relative to the grain, in [0, 1) on the regular row
  std::uint64_t key = 0;
};

// A place on the contact plane over a phase uniform over one bed period, from the grain's stream.
BedPlace random_bed_place(Engine& engine);

// The place of a grain at (x, y) of a hop that started at `start` (x = 0 there); the phase wrapped into [0, 1)
// on a periodic bed.
BedPlace place_at(const BedPlace& start, double x, double y, bool periodic = true);

// x of the bed sphere centre nearest to x (the nearest sphere to any point with y > -1/2). Inline, with
// an integer cast for the rounding (|x - phase| < 2^62): the impact search evaluates it ~50 times a hop.
inline double nearest_bed_centre(double x, double phase) {
  const double r = x - phase;
  return phase + static_cast<double>(static_cast<long long>(r < 0.0 ? r - 0.5 : r + 0.5));
}

// |p - c|^2 - 1 for the nearest bed sphere centre c: negative inside the contact circle (distance D).
inline double bed_gap(double x, double y, double phase) {
  const double dx = x - nearest_bed_centre(x, phase), dy = y + 0.5;
  return dx * dx + dy * dy - 1.0;
}

// alpha of a grain centre at (x, y) on the nearest sphere's contact circle: the polar angle, from the
// horizontal, of the vector from that sphere's centre to the grain's centre (bed.hpp's convention).
double bed_contact_alpha(double x, double y, double phase);

// Two-sample Kolmogorov-Smirnov statistic sup |F_a - F_b| (the inputs are copied and sorted).
double ks_statistic(std::vector<double> a, std::vector<double> b);
// Asymptotic p-value of a two-sample statistic d for sample sizes n and m (Kolmogorov's series).
double ks_p_value(double d, std::size_t n, std::size_t m);

}  // namespace saltation
