#include "grain_walk.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "saltation/core/constants.hpp"
#include "saltation/physics/bed_row.hpp"

namespace saltation {

namespace {
Outcome outcome_of(FlightStatus status) {
  switch (status) {
    case FlightStatus::Landed: return Outcome::Rebound;
    case FlightStatus::AboveSurface: return Outcome::AboveSurface;
    case FlightStatus::Suspended: return Outcome::Suspended;
    case FlightStatus::StepFailure: return Outcome::StepFailure;
    case FlightStatus::NoTakeoff: return Outcome::NoTakeoff;
  }
  return Outcome::StepFailure;
}

// `takeoff` = takeoff_angle(f.takeoff_velocity), radians, known to the caller (the previous rebound's).
void measure(Hop& hop, const Scene& scene, double takeoff, double bed_level) {
  const double D = scene.sediment.diameter, u_star = scene.flow.shear_velocity;
  const Flight& f = hop.flight;
  auto& v = hop.values;
  v[static_cast<int>(Quantity::Length)] = f.length / D;
  v[static_cast<int>(Quantity::Height)] = f.height / D;
  v[static_cast<int>(Quantity::Duration)] = f.duration;
  v[static_cast<int>(Quantity::TakeoffAngle)] = takeoff * degrees_per_radian;
  const bool splashed = f.status == FlightStatus::Landed;  // splash computed Theta_in
  v[static_cast<int>(Quantity::IncidenceAngle)] =
      (splashed ? hop.rebound.incidence : incidence_angle(f.impact_velocity)) * degrees_per_radian;
  // alpha in [-90, 270) degrees: a contact below the struck grain's upstream equator (random bed) stays next to 180.
  double alpha = std::fmod(hop.rebound.alpha + 0.5 * pi, 2.0 * pi);
  alpha = (alpha < 0.0 ? alpha + 2.0 * pi : alpha) - 0.5 * pi;
  v[static_cast<int>(Quantity::CollisionAngle)] = alpha * degrees_per_radian;
  v[static_cast<int>(Quantity::Velocity)] = f.mean_velocity / u_star;
  v[static_cast<int>(Quantity::HeightCentre)] = f.height / D + 0.5;  // the centre is D/2 above the lowest point
  v[static_cast<int>(Quantity::HeightMeanBed)] = f.height / D - bed_level;
}

// The bed phase after a landing that did not clear the next pocket's rim; returns the next takeoff velocity. On
// the random bed the next hop starts where the grain lifted off (`place`, in the frame of the landing `end`), from
// the pocket `lifted_from`.
Vec2 roll(Hop& hop, const PocketBed& bed, const ArcState& state, FluidPath& fluid, Engine& engine,
          const BedPlace& end, BedPlace& place, bool periodic, std::optional<PocketSite>& lifted_from) {
  BedPhase phase = bed.run(state, fluid, engine);
  hop.rest_time = phase.rested ? phase.rest_time : std::numeric_limits<double>::quiet_NaN();
  hop.reentrained = phase.lifted_off;
  hop.stayed_at_rest = !phase.lifted_off;
  hop.rolling = std::move(phase.steps);
  lifted_from.reset();
  if (!periodic) {
    const Vec2 c = bed.centre(phase.end);
    place = place_at(end, c.x() + end.phase, c.y(), false);
    if (phase.lifted_off) lifted_from = PocketSite{phase.end.key, phase.end.sphere};
  }
  return phase.velocity;
}

// The rest after a deposition; returns the takeoff velocity of the grain's next hop.
Vec2 rest(Hop& hop, const Entrainment& entrainment, FluidPath& fluid, Engine& engine) {
  const Restart restart = entrainment.restart(fluid, engine);
  hop.rest_time = restart.rest_time;
  hop.reentrained = restart.entrained;
  hop.stayed_at_rest = !restart.entrained;
  return restart.velocity;
}
}  // namespace

std::int64_t detail::highest_near(const BedGeometry& g, std::uint64_t key, std::int64_t k) {
  for (;;) {
    const double y = random_bed_sphere(g, key, k).y;
    if (random_bed_sphere(g, key, k + 1).y > y) ++k;
    else if (random_bed_sphere(g, key, k - 1).y > y) --k;
    else return k;
  }
}

namespace {
// g' = (s - 1) g / (s + C_m): the submerged weight per unit inertia (grain and added mass), m/s^2.
double reduced_gravity(const Scene& scene) {
  const double s = scene.sediment.density / scene.fluid.density;
  return (s - 1.0) * scene.fluid.gravity / (s + scene.forces.added_mass_coefficient);
}

// Whether a rebound from the centre `at` (unit D) at velocity v (in D per unit time, under g' in D per unit time
// squared) passes over the next bed sphere: its ballistic path reaches the sphere's centre line above the top of
// its contact circle without entering the circle on the way (8 points along the way). A rebound that runs into
// the next grain's face stays in the pocket between the two.
bool passes_over(const BedSphere& at, const Vec2& v, double g, const BedSphere& next) {
  if (!(v.x() > 0.0) || next.x <= at.x) return true;  // not moving towards it
  const double reach = (next.x - at.x) / v.x();
  for (int i = 1; i <= 8; ++i) {
    const double t = reach * i / 8.0, dx = at.x + v.x() * t - next.x, dy = at.y + (v.y() - 0.5 * g * t) * t - next.y;
    if (dx * dx + dy * dy < 1.0 || (i == 8 && dy < 1.0)) return false;
  }
  return true;
}
}  // namespace

BedPlace detail::initial_place(const BedLaw& bed, Engine& engine) {
  if (bed.geometry.periodic())
    return bed.angle_pdf == CollisionAnglePdf::LandingPosition ? random_bed_place(engine) : BedPlace{};
  const std::uint64_t key = draw_bed_key(bed.geometry, engine);
  const BedSphere crest = random_bed_sphere(bed.geometry, key, highest_near(bed.geometry, key, 0));
  return {crest.y + 1.0, -crest.x, key};
}

namespace detail {
Rebound GrainWalk::splash_landed(const Flight& flight) {
  const BedLaw& bed = scene_.bed.law;
  if (bed.geometry.periodic()) {
    const Rebound r = splash(flight.impact_velocity, flight.contact_alpha, bed, engine_);
    place_ = r.continues ? flight.end : BedPlace{0.5, flight.end.phase};  // a deposit: the plane
    return r;
  }
  // The struck sphere and its neighbours in the frame of the hop's end (the grain's centre at x = 0).
  constexpr int kSide = 3;  // neighbours on each side that can shadow a contact (docs/collisions.md)
  const auto sphere = [&](std::int64_t k) {
    const BedSphere& s = spheres_(k);  // the grain's bed: flight.end.key
    return BedSphere{s.x + flight.end.phase, s.y};
  };
  const std::int64_t k = flight.struck_sphere;
  std::array<BedSphere, 2 * kSide> neighbours{};
  for (int i = 1, n = 0; i <= kSide; ++i) {
    neighbours[n++] = sphere(k - i);
    neighbours[n++] = sphere(k + i);
  }
  const BedSphere struck = sphere(k);
  Rebound r = splash_on_sphere(flight.impact_velocity, *flight.contact_alpha, struck, neighbours.data(), 2 * kSide,
                               bed, engine_);
  BedSphere at{struck.x + std::cos(r.alpha), struck.y + std::sin(r.alpha)};
  // A rebound that cannot carry the centre over the next sphere's contact circle against the submerged weight
  // (ballistically, g' the submerged weight per unit inertia) stays in the pocket: a deposit.
  const double D = scene_.sediment.diameter;
  if (r.continues && !passes_over(at, r.velocity / D, reduced_gravity(scene_) / D, sphere(k + 1))) r.continues = false;
  // A deposit rests in the pocket downstream. Restarted at a given velocity (bed.entrainment fixed or turbulent) it
  // takes off from a crest, as the first takeoff does: from the pocket such a velocity could point into a taller
  // neighbour.
  if (!r.continues) {
    const BedSphere crest = sphere(highest_near(bed.geometry, flight.end.key, k + 1));
    at = entrainment_.pockets() ? pocket_centre(struck, sphere(k + 1)) : BedSphere{crest.x, crest.y + 1.0};
  }
  place_ = place_at(flight.end, at.x, at.y, false);
  return r;
}

bool GrainWalk::rocks_back(const Hop& hop, const PocketSite& site) const {
  return scene_.bed.pocket_return == PocketReturn::Rest && held_ && lifted_from_ &&
         hop.start == StartKind::Entrainment && site.key == lifted_from_->key && site.sphere == lifted_from_->sphere;
}

void GrainWalk::rock(const Hop& hop, const ArcState& settled) {
  i_ = hop.index;  // no hop
  Hop after;
  v_ = roll(after, *entrainment_.pockets(), settled, fluid_, engine_, hop.flight.end, place_, false, lifted_from_);
  Hop& held = *held_;
  const auto or_zero = [](double t) { return std::isfinite(t) ? t : 0.0; };
  held.rest_time = or_zero(held.rest_time) + hop.flight.duration + or_zero(after.rest_time);  // rocking is resting
  held.reentrained = after.reentrained;
  held.stayed_at_rest = after.stayed_at_rest;
  held.rolling.insert(held.rolling.end(), after.rolling.begin(), after.rolling.end());
  held.rocks.count += 1;
  held.rocks.steps += hop.flight.steps;
  held.rocks.rhs_evaluations += hop.flight.rhs_evaluations;
  held.rocks.grain_collisions += hop.flight.grain_collisions;
  ended_ = !after.reentrained;
}

void GrainWalk::release(std::vector<Hop>& completed) {
  if (held_) completed.push_back(std::move(*held_));
  held_.reset();
}

void GrainWalk::finish(std::vector<Hop>& completed) { release(completed); }

void GrainWalk::land(const Flight& flight, std::vector<Hop>& completed) {
  Hop hop;
  hop.index = i_++;
  hop.start = start_;
  hop.flight = flight;
  hop.outcome = outcome_of(hop.flight.status);
  ended_ = hop.outcome != Outcome::Rebound;
  // The previous rebound's Theta_out when this flight started from it (the same atan2), else computed.
  const double takeoff =
      takeoff_angle_ && flight.takeoff_velocity == v_ ? *takeoff_angle_ : takeoff_angle(flight.takeoff_velocity);
  takeoff_angle_.reset();
  if (hop.flight.status == FlightStatus::Landed) {
    const bool periodic = scene_.bed.law.geometry.periodic();
    hop.rebound = splash_landed(hop.flight);
    const PocketBed* bed = entrainment_.pockets();
    // The pocket downstream of the struck sphere (random bed).
    const PocketSite site{hop.flight.end.key, hop.flight.struck_sphere + 1};
    const std::optional<ArcState> settled =
        bed ? bed->settles(hop.rebound.velocity, hop.rebound.continues, site, engine_) : std::nullopt;
    const bool continues = bed ? !settled : hop.rebound.continues;
    start_ = continues ? StartKind::Rebound : StartKind::Entrainment;
    // A rebound that the pocket keeps (moment-balance) starts from the deposit's plane on the regular bed.
    if (continues != hop.rebound.continues && periodic)
      place_ = BedPlace{0.5, hop.flight.end.phase, hop.flight.end.key};
    if (continues) {
      v_ = hop.rebound.velocity;
      takeoff_angle_ = hop.rebound.takeoff_angle;
    } else {
      hop.outcome = Outcome::Deposition;
      if (bed && rocks_back(hop, site)) return rock(hop, *settled);
      if (scene_.bed.on_failure == FailurePolicy::Reentrain && i_ < hops_)
        v_ = bed ? roll(hop, *bed, *settled, fluid_, engine_, hop.flight.end, place_, periodic, lifted_from_)
                 : rest(hop, entrainment_, fluid_, engine_);
      ended_ = !hop.reentrained;
    }
  }
  measure(hop, scene_, takeoff, bed_level_);
  release(completed);
  if (lifted_from_ && hop.reentrained)
    held_ = std::move(hop);
  else
    completed.push_back(std::move(hop));
}}  // namespace detail

std::uint64_t follow_grain(const SaltationModel& model, const Vec2& takeoff, std::uint64_t hops, Engine& engine,
                           const std::function<void(const Hop&)>& on_hop, const TrajectoryObserver& observer,
                           int dense_samples, const std::atomic<bool>* cancel) {
  const Entrainment entrainment(model.scene(), model.turbulence());
  return follow_grain(model, entrainment, takeoff, hops, engine, on_hop, observer, dense_samples, cancel);
}

std::uint64_t follow_grain(const SaltationModel& model, const Entrainment& entrainment, const Vec2& takeoff,
                           std::uint64_t hops, Engine& engine, const std::function<void(const Hop&)>& on_hop,
                           const TrajectoryObserver& observer, int dense_samples, const std::atomic<bool>* cancel) {
  detail::GrainWalk walk(model.scene(), entrainment, takeoff, hops, engine, model.start_fluid(engine),
                         model.bed_level());
  return detail::fly_walk(walk, model, engine, on_hop, observer, dense_samples, cancel);
}

std::uint64_t detail::fly_walk(GrainWalk& walk, const SaltationModel& model, Engine& engine,
                               const std::function<void(const Hop&)>& on_hop, const TrajectoryObserver& observer,
                               int dense_samples, const std::atomic<bool>* cancel,
                               const std::function<void(const Flight&)>& after_landing) {
  std::vector<Hop> completed;
  const auto hand_on = [&] {
    for (const Hop& hop : completed) on_hop(hop);
    completed.clear();
  };
  while (walk.wants_hop()) {
    if (cancel && cancel->load(std::memory_order_relaxed)) break;
    const Flight flight = model.fly(walk.takeoff(), engine, walk.fluid(), observer, dense_samples, walk.place());
    walk.land(flight, completed);
    if (after_landing) after_landing(flight);
    hand_on();
  }
  walk.finish(completed);
  hand_on();
  return walk.hops_flown();
}

}  // namespace saltation
