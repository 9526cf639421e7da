// Ensemble benchmark (not a test): hops per second per thread, RHS evaluations per hop and the
// parallel efficiency of run_ensemble on the default scene and its variants, at 1 and 2 threads.
//   bench_ensemble [SCENE] [--seconds T] [--lanes-only | --beds-only]   (default experiments/default.toml, ~T = 1 s
//   per run; --beds-only: the paper's bed and the random beds at the widest lanes, and their ratios)
// First the engine at widths 1 (scalar), 4 (AVX2) and the widest (integrator.lanes = 1, 4, 0; docs/performance.md
// "Lane widths"): hops per CPU-second, CPU ns per right-hand-side
// evaluation per grain (the whole run's CPU time over its evaluations), evaluations per hop, the speed over width 1
// in the same run (blind to the machine's drift), efficiency at 2 threads, and the random bed's hops/s over the
// default scene's at the widest lanes (measured next to each other); then the variants table, whose term
// sets outside the compiled ones run on the runtime-composed right-hand side (the engine column says so). Each
// measurement is the best of 3 runs, the 1- and 2-thread runs alternating (the machine's speed drifts); grains are scaled per
// variant so that one run takes about T seconds.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "saltation/ensemble/ensemble.hpp"
#include "saltation/config/scene.hpp"

using namespace saltation;

namespace {
struct Measurement {
  double hops_per_second;      // per wall second
  double hops_per_cpu_second;  // per second of CPU time summed over threads: blind to other load
  double rhs_per_hop;
  double flight_time_s;  // the mean recorded hop's duration: hops/cpu-s x this = flight simulated per CPU-second
  bool skipped_dilute;
  std::string engine;
};

struct Pair {
  Measurement one, two;  // at 1 and at 2 threads
};
// The best of 3 runs at 1 thread and of 3 at 2 threads, alternating: this machine's speed drifts by 10 % within a
// minute, and three 1-thread runs followed by three 2-thread runs read that drift as (in)efficiency.
Pair measure(const Scene& scene) {
  Pair best{{0.0, 0.0, 0.0, 0.0, false, ""}, {0.0, 0.0, 0.0, 0.0, false, ""}};
  for (int rep = 0; rep < 3; ++rep)
    for (const int threads : {1, 2}) {
      RunOptions options;
      options.threads = threads;
      const std::clock_t cpu0 = std::clock();
      const EnsembleResult r = run_ensemble(scene, options);
      const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
      const double hops = static_cast<double>(r.hops_flown);
      Measurement& m = threads == 1 ? best.one : best.two;
      if (hops / r.wall_time_s > m.hops_per_second)
        m = {hops / r.wall_time_s, hops / cpu, static_cast<double>(r.rhs_evaluations) / hops,
             r.stats(Quantity::Duration).moments.mean, r.grain_collisions_skipped_dilute, r.engine};
    }
  return best;
}
// Grains for about `seconds` of one thread, from a pilot run of 64 grains.
void size_to(Scene& scene, double seconds) {
  scene.ensemble.grains = 64;
  RunOptions pilot_options;
  pilot_options.threads = 1;
  const EnsembleResult pilot = run_ensemble(scene, pilot_options);
  const double per_grain = pilot.wall_time_s / 64.0;
  scene.ensemble.grains = std::max<std::uint64_t>(64, static_cast<std::uint64_t>(seconds / per_grain));
}

// The default bed's speed over the paper's bed's, at the widest lanes: per hop, per unit of flight simulated (hops
// differ in length from bed to bed) and per right-hand-side evaluation.
void bed_ratios(const char* name, const Measurement& bed, const Measurement& paper) {
  std::printf("over the paper's bed, widest lanes, 1 thread, %s: %.3f per hop, %.3f per flight second, %.3f per "
              "evaluation\n", name, bed.hops_per_cpu_second / paper.hops_per_cpu_second,
              bed.hops_per_cpu_second * bed.flight_time_s / (paper.hops_per_cpu_second * paper.flight_time_s),
              bed.hops_per_cpu_second * bed.rhs_per_hop / (paper.hops_per_cpu_second * paper.rhs_per_hop));
}

// beds_only: the paper's bed and the two random beds, at the widest lanes alone.
void scalar_versus_lanes(const std::string& scene_path, double seconds, bool beds_only) {
  struct Case {
    const char* name;
    std::vector<std::string> overrides;
  };
  // The paper's bed (the regular row, turbulent entrainment; fixed without turbulence) under every case but the
  // last two: the random bed with the same entrainment, and the default bed (random, moment-balance pockets).
  const std::vector<std::string> random_bed = {"bed.geometry=random"}, default_bed = {"bed.geometry=random",
                                                                                      "bed.entrainment=moment-balance"};
  const std::vector<Case> cases = {
      {"turbulence none, rtol 1e-6", {"flow.turbulence=none", "integrator.rtol=1e-6"}},
      {"turbulence none, rtol 1e-4", {"flow.turbulence=none", "integrator.rtol=1e-4", "integrator.atol=1e-7"}},
      {"turbulence none, default rtol", {"flow.turbulence=none"}},
      {"turbulent (default), rtol 1e-6", {"integrator.rtol=1e-6"}},
      {"turbulent (default), rtol 1e-4", {"integrator.rtol=1e-4", "integrator.atol=1e-7"}},
      {"turbulent (default), default rtol", {}},
      {"Basset (Mei-Adrian), turbulent", {"forces.basset=on"}},
      {"Basset (Mei-Adrian), turbulence none", {"forces.basset=on", "flow.turbulence=none"}},
      {"random bed (bed.geometry = random)", random_bed},
      {"default bed (random, moment-balance)", default_bed},
  };
  std::printf("lane widths; hops/s and ns/eval per CPU-second of one thread\n");
  std::printf("%-38s %-34s %12s %9s %8s %8s %7s %8s\n", "case", "engine", "hops/cpu-s", "ns/eval", "rhs/hop",
              "x width1", "effic.", "cpu-eff.");
  Measurement regular_widest{}, random_widest{}, default_widest{};
  for (const Case& c : cases) {
    if (beds_only && !(c.overrides.empty() || c.overrides == random_bed || c.overrides == default_bed)) continue;
    double scalar = 0.0;  // the case's width 1: the ratio to it is blind to the machine's drift
    for (const int lanes : {1, 4, 0}) {
      if (beds_only && lanes != 0) continue;
      std::vector<std::string> keys = {"bed.geometry=regular", "bed.entrainment=turbulent"};
      if (std::find(c.overrides.begin(), c.overrides.end(), "flow.turbulence=none") != c.overrides.end())
        keys[1] = "bed.entrainment=fixed";
      keys.insert(keys.end(), c.overrides.begin(), c.overrides.end());
      Scene scene = load_scene(scene_path, keys);
      if (lanes == 4 && !__builtin_cpu_supports("avx2")) continue;
      scene.integrator.lanes = lanes;
      size_to(scene, seconds);
      const auto [one, two] = measure(scene);
      if (lanes == 1) scalar = one.hops_per_cpu_second;
      if (lanes == 0 && c.overrides.empty()) regular_widest = one;
      if (lanes == 0 && c.overrides == random_bed) random_widest = one;
      if (lanes == 0 && c.overrides == default_bed) default_widest = one;
      std::printf("%-38s %-34s %12.0f %9.1f %8.1f %8.2f %7.3f %8.3f\n", c.name, one.engine.c_str(),
                  one.hops_per_cpu_second, 1e9 / (one.hops_per_cpu_second * one.rhs_per_hop), one.rhs_per_hop,
                  scalar > 0.0 ? one.hops_per_cpu_second / scalar : 1.0, two.hops_per_second / (2.0 * one.hops_per_second),
                  two.hops_per_cpu_second / one.hops_per_cpu_second);
      std::fflush(stdout);
    }
  }
  std::printf("parallel efficiency target: effic. >= 0.95 at 2 threads (wall; cpu-eff. is per CPU-second)\n");
  bed_ratios("random bed", random_widest, regular_widest);
  bed_ratios("default bed", default_widest, regular_widest);
  std::printf("\n");
}
}  // namespace

int main(int argc, char** argv) {
  std::string scene_path = (std::filesystem::path(__FILE__).parent_path().parent_path() / "experiments" /
                            "default.toml").string();
  double seconds = 1.0;
  bool lanes_only = false, beds_only = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--seconds" && k + 1 < argc)
      seconds = std::atof(argv[++k]);
    else if (a == "--lanes-only")
      lanes_only = true;
    else if (a == "--beds-only")
      lanes_only = beds_only = true;
    else
      scene_path = a;
  }
  std::printf("bench_ensemble: %s, ~%.3g s per run, best of 3\n", scene_path.c_str(), seconds);
  scalar_versus_lanes(scene_path, seconds, beds_only);
  if (lanes_only) return 0;
  struct Variant {
    const char* name;
    std::vector<std::string> overrides;
  };
  const std::vector<Variant> variants = {
      {"default (lift, added mass, turbulence)", {}},
      {"turbulence none", {"flow.turbulence=none"}},
      {"lift off", {"forces.lift=none"}},
      {"Basset on (Mei-Adrian)", {"forces.basset=on"}},
      {"Basset on, turbulence none", {"forces.basset=on", "flow.turbulence=none"}},
      {"Basset on (creeping), turbulence none", {"forces.basset=on", "forces.basset_kernel=creeping", "flow.turbulence=none"}},
      {"landing-position splash", {"bed.collision_angle_pdf=landing-position"}},
      {"mean-force collisions, C = 0.01", {"grain_collisions.mode=mean-force", "grain_collisions.concentration=0.01"}},
      {"stochastic collisions, C = 0.01", {"grain_collisions.mode=stochastic", "grain_collisions.concentration=0.01"}},
      {"mean-force, C = 1e-4 (dilute)", {"grain_collisions.mode=mean-force", "grain_collisions.concentration=1e-4"}},
  };
  std::printf("efficiency = wall hops/s at 2 threads / (2 x at 1 thread); cpu-eff. = the same per CPU second\n");
  std::printf("%-40s %7s %13s %13s %8s %7s %8s %8s  %s\n", "variant", "rtol", "hops/s 1 thr", "hops/s/thr 2",
              "rhs/hop", "effic.", "cpu-eff.", "skipped", "engine");
  for (const Variant& v : variants) {
    Scene scene = load_scene(scene_path, v.overrides);
    size_to(scene, seconds);
    const auto [one, two] = measure(scene);
    std::printf("%-40s %7.0e %13.0f %13.0f %8.1f %7.3f %8.3f %8s  %s\n", v.name, scene.integrator.rtol,
                one.hops_per_second, two.hops_per_second / 2.0, one.rhs_per_hop,
                two.hops_per_second / (2.0 * one.hops_per_second), two.hops_per_cpu_second / one.hops_per_cpu_second,
                one.skipped_dilute ? "dilute" : "-", one.engine.c_str());
    std::fflush(stdout);
  }
  return 0;
}
