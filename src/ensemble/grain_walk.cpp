#include "grain_walk.hpp"

#include <utility>

#include "saltation/core/constants.hpp"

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
void measure(Hop& hop, const Scene& scene, double takeoff) {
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
  v[static_cast<int>(Quantity::CollisionAngle)] = hop.rebound.alpha * degrees_per_radian;
  v[static_cast<int>(Quantity::Velocity)] = f.mean_velocity / u_star;
  v[static_cast<int>(Quantity::HeightCentre)] = f.height / D + 0.5;  // the centre is D/2 above the lowest point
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

namespace detail {
Hop GrainWalk::land(const Flight& flight) {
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
    hop.rebound = splash(hop.flight.impact_velocity, hop.flight.contact_alpha, scene_.bed.law, engine_);
    start_ = hop.rebound.continues ? StartKind::Rebound : StartKind::Entrainment;
    place_ = hop.rebound.continues ? hop.flight.end : BedPlace{0.5, hop.flight.end.phase};  // a deposit: the plane
    if (hop.rebound.continues) {
      v_ = hop.rebound.velocity;
      takeoff_angle_ = hop.rebound.takeoff_angle;
    } else {
      hop.outcome = Outcome::Deposition;
      if (scene_.bed.on_failure == FailurePolicy::Reentrain && i_ < hops_) v_ = rest(hop, entrainment_, fluid_, engine_);
      ended_ = !hop.reentrained;
    }
  }
  measure(hop, scene_, takeoff);
  return hop;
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
  detail::GrainWalk walk(model.scene(), entrainment, takeoff, hops, engine, model.start_fluid(engine));
  while (walk.wants_hop()) {
    if (cancel && cancel->load(std::memory_order_relaxed)) break;
    on_hop(walk.land(model.fly(walk.takeoff(), engine, walk.fluid(), observer, dense_samples, walk.place())));
  }
  return walk.hops_flown();
}

}  // namespace saltation
