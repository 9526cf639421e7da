#include "saltation/ensemble/rolling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <boost/random/normal_distribution.hpp>

#include "saltation/config/derived.hpp"
#include "saltation/core/constants.hpp"
#include "saltation/flight/forces.hpp"
#include "saltation/flight/turbulent_flow.hpp"
#include "saltation/numerics/ar1_exit.hpp"
#include "saltation/physics/drag.hpp"
#include "saltation/physics/bed_row.hpp"
#include "saltation/physics/pocket.hpp"

namespace saltation {

namespace {
constexpr double kStep = 0.02;     // the arc's longest time step, D/U: a pocket takes ~0.5 D/u* to climb at u*
constexpr double kArcStep = 0.02;  // and its longest step along the arc, radians (fast grains)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Vec2 tangent(double beta) { return {std::cos(beta), std::sin(beta)}; }
Vec2 normal(double beta) { return {-std::sin(beta), std::cos(beta)}; }
double centre_height(const ArcState& s) { return s.base + std::cos(s.beta) - 0.5; }
// The height the fluctuations are seen at: the centre, but not below the crest (the centre of a grain in a deep
// pocket is below the log law's zero plane, where T_L and the sampling interval vanish).
double fluid_height(const ArcState& s) { return std::max(centre_height(s), 0.0); }
// Samples in a row below the tangent half-plane after which a rest's fluid state is taken as quasi-stationary:
// the memory of the start decays as (lambda_2 / lambda_1)^K <= 0.61^24 ~ 1e-5 (scripts/ar1_exit_table.py).
constexpr int kQuasiStationary = 24;

// The fluid seen at a fixed height y (a grain at rest), sampled every T_L(y) / 2 by the exact update `advance`,
// with its factors and fluctuation's profiles computed once (the same bits as advance and fluctuation(t, s, y)). The state (w, c) is an AR(1)
// with factor a = e^-1/2 about the mean (w_mean, 0), w_mean = T_L dsigma_v/dy.
struct FixedPoint {
  double tl, dt, sigma_u, sigma_v, rho, rho_c, dsigma_v_dy, w_mean;
  OuFactors factors;
  FixedPoint(const OpenChannelTurbulence& t, double y)
      : tl(t.lagrangian_time(y)), dt(0.5 * tl), sigma_u(t.sigma_u(y)), sigma_v(t.sigma_v(y)),
        rho(t.correlation(y)), rho_c(std::sqrt(1.0 - rho * rho)), dsigma_v_dy(t.dsigma_v_dy(y)),
        w_mean(tl * dsigma_v_dy), factors(ou_factors(0.5)) {}
  FluidSample next(const FluidSample& s, Engine& engine) const { return advance_by(factors, tl, dsigma_v_dy, s, engine); }
  Vec2 fluctuation(const FluidSample& s) const { return Vec2(sigma_u * (rho * s.w + rho_c * s.c), sigma_v * s.w); }
  // The state about its mean, and back.
  Vec2 centred(const FluidSample& s) const { return Vec2(s.w - w_mean, s.c); }
  FluidSample state(const Vec2& x) const { return {x.x() + w_mean, x.y()}; }
};

// The half-plane normal . x > level of the centred fluid state x (FixedPoint::centred) that holds the states which
// move a resting grain: the tangent at the point of that region nearest to the mean (unit variance in every
// direction), FORM's design point.
struct RestRegion {
  Vec2 normal;
  double level;
};
}  // namespace

PocketBed::PocketBed(const Scene& s, const OpenChannelTurbulence* turbulence)
    : drag_(s.forces.drag), bed_law_(s.bed.law), pocket_(s.bed.pocket), geometry_(s.bed.law.geometry) {
  const double u_star = s.flow.shear_velocity, D = s.sediment.diameter, rho_s = s.sediment.density / s.fluid.density;
  const double cm = s.forces.added_mass_coefficient;
  if (turbulence) turbulence_ = *turbulence;
  velocity_scale_ = turbulence ? u_star / turbulence->shear : u_star;
  time_scale_ = D / velocity_scale_;
  if (s.flow.profile == Profile::LogLaw) log_law_ = make_log_law(s, velocity_scale_);
  else uniform_velocity_ = s.flow.velocity / velocity_scale_;
  reynolds_ = velocity_scale_ * D / s.fluid.kinematic_viscosity;
  lift_ = 0.75 * s.forces.lift_coefficient;
  weight_ = (rho_s - 1.0) * s.fluid.gravity * D / (velocity_scale_ * velocity_scale_);
  free_mass_ = rho_s + cm;
  rolling_mass_ = free_mass_ + 0.4 * rho_s;
  friction_ = s.bed.rolling_friction;
  fluid_accel_ = turbulence ? 1.0 + cm : 0.0;
  max_rest_ = s.bed.max_rest_time * velocity_scale_ / u_star;  // D/u* to D/U
  free_gravity_si_ = (rho_s - 1.0) * s.fluid.gravity * D / free_mass_;  // times D: v^2 per unit rim height
  exposure_ = calibrated_exposure(s);
  rest_sampling_ = s.bed.rest_sampling;
}

double PocketBed::mean_velocity(double y) const { return log_law_ ? log_law_->velocity(y) : uniform_velocity_; }

PocketBed::Profiles PocketBed::profiles(double y) const {
  Profiles p{mean_velocity(y), mean_velocity(y + 0.5), mean_velocity(y - 0.5)};
  if (turbulence_) turbulence_->sigma_u_ratios(y, p.ratio_top, p.ratio_bottom);
  return p;
}

Vec2 PocketBed::force(const Profiles& p, const Vec2& v, const Vec2& u_prime, const Vec2& fluid_accel) const {
  const Vec2 ur = Vec2(p.u, 0.0) + u_prime - v;
  const double mag = ur.norm();
  Vec2 fluid = mag > 0.0 ? Vec2(0.75 * drag_coefficient(drag_, reynolds_ * mag) * mag * ur) : Vec2(0.0, 0.0);
  const double top = p.top + u_prime.x() * p.ratio_top - v.x(), bottom = p.bottom + u_prime.x() * p.ratio_bottom - v.x();
  fluid.y() += lift_ * (top * top - bottom * bottom);
  fluid += fluid_accel_ * fluid_accel;  // (1 + C_m) Du_f/Dt, the flight's pressure gradient and added mass
  return exposure_ * fluid - Vec2(0.0, weight_);
}

Vec2 PocketBed::force(double y, const Vec2& v, const FluidSample& sample, const FluidSample& rate) const {
  if (!turbulence_) return force(profiles(y), v, Vec2(0.0, 0.0), Vec2(0.0, 0.0));
  // The flight's fluctuation and its rate along the grain's path (turbulent_flow.hpp), one exp for the profiles.
  const flight::Fluctuation f =
      flight::fluctuation_from(turbulence_->local(std::max(y, 0.0)), sample.w, sample.c, rate.w, rate.c, v.y());
  return force(profiles(y), v, Vec2(f.u, f.v), Vec2(f.du, f.dv));
}

// The median pocket (phi = bed.pivot_angle_mean_deg) at rest under the flow at tau*c, u* scaled by
// sqrt(tau*c / tau*), with the streamwise fluctuation bed.threshold_sigmas sigma_u: the exposure that makes its
// moment balance neutral (log law only; 1 for the uniform profile, which has no tau*c).
double PocketBed::calibrated_exposure(const Scene& s) const {
  if (!log_law_ || !(s.flow.critical_shields > 0.0)) return 1.0;
  const double R = submerged_specific_gravity(s.sediment.density, s.fluid.density);
  const double ratio =
      std::sqrt(s.flow.critical_shields / shields_number(s.flow.shear_velocity, R, s.fluid.gravity, s.sediment.diameter));
  const double phi = s.bed.pocket.mean_deg * deg, y = std::cos(phi) - 0.5;
  const double sigma = turbulence_ ? s.bed.threshold_sigmas * turbulence_->sigma_u(y) : 0.0;
  const double ur = ratio * (mean_velocity(y) + sigma);
  const double top = ratio * (mean_velocity(y + 0.5) + sigma), bottom = ratio * (mean_velocity(y - 0.5) + sigma);
  const double drag = ur > 0.0 ? 0.75 * drag_coefficient(drag_, reynolds_ * ur) * ur * ur : 0.0;
  const double lift = lift_ * (top * top - bottom * bottom);
  const double moment = drag * std::cos(phi) + lift * std::sin(phi);
  return moment > 0.0 ? weight_ * std::sin(phi) / moment : 1.0;
}

double PocketBed::energy(const ArcState& st) const {
  return 0.5 * rolling_mass_ * st.speed * st.speed + weight_ * centre_height(st);
}

// One bed phase, step by step: the fluid's samples (turbulent flows) or steps of kStep (mean flow).
struct PocketBed::Motion {
  const PocketBed& bed;
  ArcState st;
  FluidPath& fluid;
  Engine& engine;
  BedPhase out;
  double t = 0.0;
  double rest_start = kNaN;    // when the current rest began (NaN: the grain has not rested since it last crossed)
  double motion_start = 0.0;   // when the current motion began
  std::uint64_t crossed = 0;   // pockets crossed in it
  bool moving = true;
  // The region of the last pocket rested in at its pivot, keyed by its pivot angle and base (all it depends on).
  std::optional<RestRegion> region = std::nullopt;
  double region_pivot = kNaN, region_base = kNaN;
  // The fluid and the flow at the height of the last rest (the same at every rest in one pocket).
  std::optional<FixedPoint> rest_point = std::nullopt;
  Profiles rest_profiles{0.0, 0.0, 0.0};
  double rest_height = kNaN;
  // The pivot grain and the next one on the random bed (sphere `spheres_of` of bed `spheres_key`).
  BedSphere pivot_sphere{0.0, 0.0}, next_sphere{0.0, 0.0};
  std::int64_t spheres_of = 0;
  std::uint64_t spheres_key = 0;
  bool spheres_known = false;
  // tangent(beta) at beta = trig_of: a step's contact test and the next step's forces take it at one beta.
  Vec2 trig{1.0, 0.0};
  double trig_of = kNaN;

  const Vec2& tangent_now() {
    if (st.beta != trig_of) {
      trig = tangent(st.beta);
      trig_of = st.beta;
    }
    return trig;
  }

  FluidSample sample(double at) const { return bed.turbulence_ ? fluid.at(at) : FluidSample{}; }
  FluidSample rate() const { return bed.turbulence_ ? fluid.rate() : FluidSample{}; }
  // The normal reaction and the tangential acceleration on the arc now, for the fluid sample s.
  // `leaves`: the reaction is negative under the force on the exposed grain as well (the flight's force, with no
  // bed.exposure shielding), so that the flight from the lift-off moves away from the pivot grain.
  void forces(const FluidSample& s, const FluidSample& rate, double& reaction, double& accel, bool& leaves) {
    const Vec2 t_hat = tangent_now(), n_hat(-t_hat.y(), t_hat.x());  // normal(beta)
    const Vec2 f = bed.force(st.base + t_hat.x() - 0.5, st.speed * t_hat, s, rate);  // at centre_height(st)
    const Vec2 weight(0.0, bed.weight_), exposed = (f + weight) / bed.exposure_ - weight;
    const double centripetal = bed.free_mass_ * st.speed * st.speed;
    reaction = -centripetal - f.dot(n_hat);
    leaves = reaction < 0.0 && -centripetal - exposed.dot(n_hat) < 0.0;
    const double ft = f.dot(t_hat), resist = bed.friction_ * std::max(reaction, 0.0);
    if (st.speed != 0.0) accel = (ft - std::copysign(resist, st.speed)) / bed.rolling_mass_;
    else if (ft > resist) accel = (ft - resist) / bed.rolling_mass_;
    else if (ft < -resist && st.beta < st.pivot) accel = (ft + resist) / bed.rolling_mass_;  // the upstream grain
    else accel = 0.0;                                                                        // holds it at the pivot
  }
  void end_motion() {
    if (crossed > 0) out.steps.push_back({static_cast<double>(crossed), (t - motion_start) * bed.time_scale_});
    crossed = 0;
  }
  // A rest begins now after a crossing, else it began when the motion in this pocket did.
  void come_to_rest() {
    st.speed = 0.0;
    moving = false;
    out.rested = true;
    if (std::isnan(rest_start)) rest_start = crossed > 0 ? t : motion_start;
    end_motion();
  }
  void lift_off(const Vec2& velocity) {
    out.lifted_off = true;
    out.velocity = velocity * bed.velocity_scale_;
    if (!std::isnan(rest_start)) out.rest_time += (motion_start - rest_start) * bed.time_scale_;
    end_motion();
    if (bed.turbulence_) {
      fluid.shift(t);
      if (fluid.t_to <= 0.0) fluid.next(*bed.turbulence_, fluid_height(st), engine);
    }
  }
  void start_moving() {
    moving = true;
    motion_start = t;
  }
  // The tangential fluid force on the grain at rest for the fluctuation u', and the friction that holds it.
  struct Hold {
    double tangential, resist;
  };
  Hold hold(const Profiles& p, const Vec2& u_prime) const;
  double rest_accel(const Profiles& p, const Vec2& u_prime) const;
  std::optional<RestRegion> rest_region(const Profiles& p, const FixedPoint& point) const;
  const std::optional<RestRegion>& pocket_region(const Profiles& p, const FixedPoint& point);
  bool rest_over();
  void next_sample(const FixedPoint& point);
  bool exit_rest(const FixedPoint& point, const RestRegion& region);
  bool rest_explicit(const Profiles& p, const FixedPoint& point);
  bool rest_quasi_stationary(const Profiles& p, const FixedPoint& point, const RestRegion& region);
  bool meets_next();
  bool cross();
  bool step(double dt);
  bool rest();
  bool run();
};

// Whether the grain touches the next bed grain before the top of its pivot (random bed): it then goes on into
// the next pocket.
bool PocketBed::Motion::meets_next() {
  if (bed.geometry_.periodic()) return false;
  if (!spheres_known || spheres_of != st.sphere || spheres_key != st.key) {
    pivot_sphere = random_bed_sphere(bed.geometry_, st.key, st.sphere);
    next_sphere = random_bed_sphere(bed.geometry_, st.key, st.sphere + 1);
    spheres_of = st.sphere;
    spheres_key = st.key;
    spheres_known = true;
  }
  const Vec2& t_hat = tangent_now();  // (cos beta, sin beta)
  const double dx = pivot_sphere.x - t_hat.y() - next_sphere.x, dy = st.base - 0.5 + t_hat.x() - next_sphere.y;
  return dx * dx + dy * dy < 1.0;
}

// Over the top into the next pocket: the descent's energy balance, then the next pivot grain's contact. True when
// the grain lifts off there.
bool PocketBed::Motion::cross() {
  if (crossed++ == 0 && !std::isnan(rest_start)) {
    out.rest_time += (motion_start - rest_start) * bed.time_scale_;
    rest_start = kNaN;
  }
  const double phi = draw_pivot_angle(bed.pocket_, engine);
  const double base = bed.pivot_base(st.key, st.sphere + 1);
  // The descent from the top of this pivot grain to the next pocket (none when the next grain stands higher).
  const double drop = std::max(st.base + 1.0 - base - std::cos(phi), 0.0);
  const double v = std::sqrt(st.speed * st.speed + 2.0 * bed.weight_ / bed.rolling_mass_ * drop);
  const double vt = std::max(v * std::cos(2.0 * phi), 0.0), vn = v * std::sin(2.0 * phi);
  const double e = impact_restitution(bed.bed_law_, vn * bed.velocity_scale_);
  st = {phi, phi, vt, base, st.sphere + 1, st.key};
  const Vec2 rebound = vt * tangent(phi) + e * vn * normal(phi);
  if (bed.clears(rebound.y() * bed.velocity_scale_, pocket_rim_height(phi))) {
    lift_off(rebound);
    return true;
  }
  if (vt == 0.0) come_to_rest();
  return false;
}

// One semi-implicit Euler step on the arc; true when the grain lifted off.
bool PocketBed::Motion::step(double dt) {
  double reaction, accel;
  bool leaves;
  forces(sample(t), rate(), reaction, accel, leaves);
  if (leaves && st.speed > 0.0 && st.beta > 0.0) {
    lift_off(st.speed * tangent(st.beta));
    return true;
  }
  const double v0 = st.speed;
  st.speed += accel * dt;
  if (v0 != 0.0 && st.speed * v0 < 0.0) st.speed = 0.0;  // friction stops, never reverses, the motion
  st.beta -= st.speed * dt;
  t += dt;
  if (st.beta >= st.pivot) {  // back in the pocket: the upstream grain stops it
    st.beta = st.pivot;
    if (st.speed < 0.0 || accel <= 0.0) come_to_rest();
  }
  if (st.beta <= 0.0 || meets_next()) return cross();
  if (st.speed == 0.0 && accel == 0.0) come_to_rest();
  return false;
}

PocketBed::Motion::Hold PocketBed::Motion::hold(const Profiles& p, const Vec2& u_prime) const {
  const Vec2 f = bed.force(p, Vec2(0.0, 0.0), u_prime, Vec2(0.0, 0.0));
  return {f.dot(tangent(st.beta)), bed.friction_ * std::max(-f.dot(normal(st.beta)), 0.0)};
}

// The tangential acceleration of the grain at rest for the fluctuation u' (0: it stays), and whether it lifts.
double PocketBed::Motion::rest_accel(const Profiles& p, const Vec2& u_prime) const {
  const Hold h = hold(p, u_prime);
  if (h.tangential > h.resist) return (h.tangential - h.resist) / bed.rolling_mass_;
  if (h.tangential < -h.resist && st.beta < st.pivot) return (h.tangential + h.resist) / bed.rolling_mass_;
  return 0.0;
}

// The design point of the region where the grain at the pivot moves, g = F.t - mu_r N > 0 in the centred state x,
// by the Hasofer-Lind-Rackwitz-Fiessler iteration x' = (grad g . x - g) grad g / |grad g|^2 from the mean;
// nullopt when it does not converge.
std::optional<RestRegion> PocketBed::Motion::rest_region(const Profiles& p, const FixedPoint& point) const {
  constexpr double h = 1e-6;
  const auto g = [&](const Vec2& x) {
    const Hold f = hold(p, point.fluctuation(point.state(x)));
    return f.tangential - f.resist;
  };
  Vec2 x(0.0, 0.0);
  for (int i = 0; i < 50; ++i) {
    const double g0 = g(x);
    const Vec2 grad((g(x + Vec2(h, 0.0)) - g0) / h, (g(x + Vec2(0.0, h)) - g0) / h);
    const double norm2 = grad.squaredNorm();
    if (!(norm2 > 0.0) || !std::isfinite(norm2)) return std::nullopt;
    const Vec2 next = (grad.dot(x) - g0) / norm2 * grad;
    const bool converged = (next - x).norm() < 1e-6;
    x = next;
    if (converged) return RestRegion{grad / std::sqrt(norm2), grad.dot(x) / std::sqrt(norm2)};
  }
  return std::nullopt;
}

// rest_region for the pocket the grain rests in, once per pocket.
const std::optional<RestRegion>& PocketBed::Motion::pocket_region(const Profiles& p, const FixedPoint& point) {
  if (st.pivot != region_pivot || st.base != region_base) {
    region = rest_region(p, point);
    region_pivot = st.pivot;
    region_base = st.base;
  }
  return region;
}

// Whether the rest has outlasted bed.max_rest_time_D_ustar at the next sample (then counted to it).
bool PocketBed::Motion::rest_over() {
  if (fluid.t_to - rest_start < bed.max_rest_) return false;
  out.rest_time += (fluid.t_to - rest_start) * bed.time_scale_;
  return true;
}

void PocketBed::Motion::next_sample(const FixedPoint& point) {
  fluid.from = fluid.to;
  fluid.to = point.next(fluid.from, engine);
  fluid.t_from = fluid.t_to;
  fluid.t_to += point.dt;
}

// From the quasi-stationary law below the level, on to the first sample over it (Ar1Exit): its component along the
// level's normal from the exit law, the other one's the AR(1)'s after those samples. True when the rest outlasts
// bed.max_rest_time_D_ustar first.
bool PocketBed::Motion::exit_rest(const FixedPoint& point, const RestRegion& region) {
  const double cap = std::max(std::ceil((rest_start + bed.max_rest_ - fluid.t_to) / point.dt), 1.0);
  const double n = Ar1Exit::samples_to_exit(region.level, cap, engine);
  if (n >= cap) {
    out.rest_time += (fluid.t_to + cap * point.dt - rest_start) * bed.time_scale_;
    return true;
  }
  const Vec2 along(-region.normal.y(), region.normal.x());
  const double decay = std::pow(point.factors.a, n);
  const double s = decay * along.dot(point.centred(fluid.to)) +
                   std::sqrt(1.0 - decay * decay) * boost::random::normal_distribution<double>(0.0, 1.0)(engine);
  fluid.to = point.state(Ar1Exit::exit_state(region.level, engine) * region.normal + s * along);
  fluid.from = fluid.to;
  fluid.t_to += n * point.dt;
  fluid.t_from = fluid.t_to - point.dt;
  return false;
}

// Every sample tested until the grain moves; true when the rest outlasts bed.max_rest_time_D_ustar.
bool PocketBed::Motion::rest_explicit(const Profiles& p, const FixedPoint& point) {
  for (;;) {
    if (rest_over()) return true;
    t = fluid.t_to;
    if (rest_accel(p, point.fluctuation(fluid.to)) != 0.0) return start_moving(), false;
    next_sample(point);
  }
}

// The samples below the region's half-plane cannot move the grain; after kQuasiStationary of them in a row the
// state is quasi-stationary and the first sample over the half-plane is drawn (exit_rest). A sample over it moves
// the grain when it lies in the region.
bool PocketBed::Motion::rest_quasi_stationary(const Profiles& p, const FixedPoint& point, const RestRegion& region) {
  int below = 0;
  for (;;) {
    if (rest_over()) return true;
    t = fluid.t_to;
    if (region.normal.dot(point.centred(fluid.to)) > region.level) {
      if (rest_accel(p, point.fluctuation(fluid.to)) != 0.0) return start_moving(), false;
      below = 0;
    } else if (++below == kQuasiStationary) {
      below = 0;
      if (exit_rest(point, region)) return true;
      continue;
    }
    next_sample(point);
  }
}

// At rest until the fluid moves the grain; true when the rest outlasts bed.max_rest_time_D_ustar (at once under
// the mean flow, which never changes). The fluid at rest is sampled every T_L / 2 (FixedPoint): a shorter gust
// cannot lift the centre over the pivot. At the pivot under bed.rest_sampling = quasi-stationary, by
// rest_quasi_stationary; else (and where the design point is not found) every sample is tested.
bool PocketBed::Motion::rest() {
  const double y = centre_height(st);
  if (y != rest_height) {
    rest_profiles = bed.profiles(y);
    if (bed.turbulence_) rest_point.emplace(*bed.turbulence_, fluid_height(st));
    rest_height = y;
  }
  const Profiles& p = rest_profiles;
  if (!bed.turbulence_) {
    if (rest_accel(p, Vec2(0.0, 0.0)) != 0.0) return start_moving(), false;
    out.rest_time += bed.max_rest_ * bed.time_scale_;
    return true;
  }
  const double yf = fluid_height(st);
  const FixedPoint& point = *rest_point;
  if (rest_accel(p, fluctuation(*bed.turbulence_, fluid.at(t), yf)) != 0.0) return start_moving(), false;
  if (bed.rest_sampling_ == RestSampling::QuasiStationary && st.beta == st.pivot)
    if (const std::optional<RestRegion>& r = pocket_region(p, point)) return rest_quasi_stationary(p, point, *r);
  return rest_explicit(p, point);
}

bool PocketBed::Motion::run() {
  for (;;) {
    const double t_end = bed.turbulence_ ? fluid.t_to : t + kStep;
    if (t >= t_end) {
      fluid.next(*bed.turbulence_, fluid_height(st), engine);
      continue;
    }
    if (!moving) {
      if (rest()) return false;
      continue;
    }
    if (t - motion_start > bed.max_rest_) {  // rolling without end: it ends there, as a rest would
      end_motion();
      return false;
    }
    while (moving && t < t_end) {
      const double dt = std::min({t_end - t, kStep, kArcStep / std::max(std::abs(st.speed), 1e-300)});
      if (!(t + dt > t)) {  // a remainder below t's rounding
        t = t_end;
        break;
      }
      if (step(dt)) return true;
    }
  }
}

BedPhase PocketBed::run(ArcState state, FluidPath& fluid, Engine& engine) const {
  Motion m{*this, state, fluid, engine, {}};
  if (state.speed == 0.0) {
    m.moving = false;
    m.rest_start = 0.0;
    m.out.rested = true;
  }
  m.run();
  m.out.end = m.st;
  return std::move(m.out);
}

std::optional<ArcState> PocketBed::settles(const Vec2& rebound, bool continues, const PocketSite& site,
                                           Engine& engine) const {
  const double phi = draw_pivot_angle(pocket_, engine);
  if (continues && clears(rebound.y(), pocket_rim_height(phi))) return std::nullopt;
  return ArcState{phi, phi, std::max(rebound.dot(tangent(phi)) / velocity_scale_, 0.0),
                  pivot_base(site.key, site.sphere), site.sphere, site.key};
}

double PocketBed::pivot_base(std::uint64_t key, std::int64_t sphere) const {
  return geometry_.periodic() ? 0.0 : random_bed_sphere(geometry_, key, sphere).y + 0.5;
}


Vec2 PocketBed::centre(const ArcState& s) const {
  const double x = geometry_.periodic() ? 0.0 : random_bed_sphere(geometry_, s.key, s.sphere).x;
  constexpr double kClear = 1.0 + 1e-9;  // off the contact circle: the flight starts cleared of the pivot
  Vec2 c(x - kClear * std::sin(s.beta), s.base - 0.5 + kClear * std::cos(s.beta));
  if (geometry_.periodic()) return c;
  const BedSphere up = random_bed_sphere(geometry_, s.key, s.sphere - 1);
  const double dx = c.x() - up.x;
  if (std::abs(dx) < 1.0) c.y() = std::max(c.y(), up.y + std::sqrt(1.0 - dx * dx));
  return c;
}

}  // namespace saltation
