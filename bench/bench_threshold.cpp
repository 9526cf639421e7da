// The threshold of motion of bed.entrainment = moment-balance (not a test; docs/model.md "Pockets and rolling"):
// for each transport stage, the fraction of grains at rest in a pocket of the scene's bed (pivot angle drawn) that
// leave it, over its pivot or lifting off, within bed.max_rest_time_D_ustar.
//   bench_threshold SCENE GRAINS STAGE... [--set key=value ...]
// prints one line per stage: stage, fraction that left, its binomial standard error, the mean time to leave (D/u*).
// Grain i uses the stream make_stream(ensemble.seed, i) of run_ensemble; the result is the same at any thread count.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "saltation/config/scene.hpp"
#include "saltation/ensemble/rolling.hpp"
#include "saltation/flight/model.hpp"
#include "saltation/physics/bed_row.hpp"
#include "saltation/physics/pocket.hpp"

using namespace saltation;

namespace {
struct Left {
  std::uint64_t n = 0;
  double time = 0.0;  // D/u*, summed over the grains that left
};

Left leave_fraction(const Scene& scene, std::uint64_t grains) {
  const SaltationModel model(scene);
  const PocketBed bed(scene, model.turbulence());
  const double per_D_ustar = scene.flow.shear_velocity / scene.sediment.diameter;
  std::uint64_t left = 0;
  double time = 0.0;
#pragma omp parallel for schedule(dynamic) reduction(+ : left, time)
  for (std::uint64_t i = 0; i < grains; ++i) {
    Engine engine = make_stream(scene.ensemble.seed, i);
    FluidPath fluid = model.start_fluid(engine);
    // A pocket of the scene's bed: on the random bed, over sphere 1 of a bed drawn for the grain.
    const PocketSite site{draw_bed_key(scene.bed.law.geometry, engine), 1};
    const BedPhase phase = bed.run(*bed.settles(Vec2(0.0, 0.0), false, site, engine), fluid, engine);
    if (!phase.steps.empty() || phase.lifted_off) {
      ++left;
      time += phase.rest_time * per_D_ustar;
    }
  }
  return {left, time};
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: bench_threshold SCENE GRAINS STAGE... [--set key=value ...]\n");
    return 2;
  }
  std::vector<double> stages;
  std::vector<std::string> sets = {"bed.entrainment=moment-balance"};
  for (int a = 3; a < argc; ++a) {
    if (std::string(argv[a]) == "--set" && a + 1 < argc) sets.push_back(argv[++a]);
    else stages.push_back(std::atof(argv[a]));
  }
  const std::uint64_t grains = std::strtoull(argv[2], nullptr, 10);
  std::printf("stage fraction_left stderr mean_time_to_leave_D_ustar\n");
  for (double stage : stages) {
    std::vector<std::string> overrides = sets;
    overrides.push_back("flow.transport_stage=" + std::to_string(stage));
    const Scene scene = load_scene(argv[1], overrides);
    const Left l = leave_fraction(scene, grains);
    const double f = static_cast<double>(l.n) / static_cast<double>(grains);
    std::printf("%.3g %.4f %.4f %.4g\n", stage, f, std::sqrt(f * (1.0 - f) / static_cast<double>(grains)),
                l.n ? l.time / static_cast<double>(l.n) : NAN);
    std::fflush(stdout);
  }
}
