// Work-precision benchmark (not a test): for each rtol, the cost per hop and the bias of six ensemble means
// against a reference at rtol 1e-9, in units of the Monte Carlo standard error of a 10^4 grains x 50 hops ensemble.
//   bench_precision [SCENE] [--grains G] [--seeds S] [--rtols a,b,...] [--threads T] [--atol A] [--csv FILE]
//                   [--set k=v]...
//   (default experiments/default.toml, G = 40000 per seed, S = 2, rtol 1e-3 3e-4 1e-4 3e-5 1e-5 3e-6 1e-6 1e-7,
//   T = 1)
// Seeds scene.seed ... scene.seed + S - 1; for each, the reference and every test rtol fly the same grain streams
// (keyed by seed and grain), so grain g's hops pair up. The bias of a mean is mean_test - mean_ref over ALL
// recorded hops, the grains whose chain of events left the reference's included; its standard deviation comes
// from the spread of the per-grain differences (grains are independent). SE_ref is the reference's batch-means
// standard error scaled to 10^4 grains, pooled over the seeds. atol = 1e-3 rtol (the ratio of the defaults), or
// A for the test rtols with --atol A.
// The stepper is the scene's (--set integrator.stepper=...). Plot: bench/plot_work_precision.py.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "saltation/config/scene.hpp"
#include "saltation/ensemble/ensemble.hpp"

using namespace saltation;

namespace {
constexpr Quantity kCompared[] = {Quantity::Length,   Quantity::Height,       Quantity::HeightCentre,
                                  Quantity::Velocity, Quantity::TakeoffAngle, Quantity::IncidenceAngle};
constexpr int kMeans = 6;
const char* const kMeanNames[kMeans] = {"length",   "height",        "height_centre",
                                        "velocity", "takeoff_angle", "incidence_angle"};
constexpr double kTargetGrains = 1e4, kReferenceRtol = 1e-9;

// Sum and count of one grain's finite recorded values, per compared quantity.
struct GrainSums {
  double sum[kMeans] = {}, count[kMeans] = {};
};

// One run at one rtol, accumulated over the seeds.
struct Run {
  double rtol = 0.0, atol = 0.0, cpu_s = 0.0, hops = 0.0, rhs = 0.0;
  double se2_target[kMeans] = {};  // squared standard error at 10^4 grains, summed over the seeds
  std::vector<GrainSums> grains;   // seed after seed, in grain order
  std::size_t diverged = 0;        // grains out of step with the reference (test runs only)
};

struct Options {
  std::uint64_t grains = 40000, seeds = 2;
  int threads = 1;
  double atol = 0.0;  // > 0: this atol for the test rtols, else 1e-3 rtol
  std::vector<double> rtols = {1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7};
  std::string csv;
};

EnsembleResult fly(Scene scene, double rtol, double atol, int threads, Run& run) {
  scene.integrator.rtol = rtol;
  scene.integrator.atol = atol > 0.0 ? atol : 1e-3 * rtol;
  RunOptions options;
  options.threads = threads;
  options.samples = scene.ensemble.grains * scene.ensemble.hops;
  const std::clock_t cpu0 = std::clock();
  EnsembleResult r = run_ensemble(scene, options);
  run.rtol = rtol;
  run.atol = scene.integrator.atol;
  run.cpu_s += static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  run.hops += static_cast<double>(r.hops_flown);
  run.rhs += static_cast<double>(r.rhs_evaluations);
  const double scale2 = static_cast<double>(scene.ensemble.grains) / kTargetGrains;
  for (int q = 0; q < kMeans; ++q) run.se2_target[q] += std::pow(r.stats(kCompared[q]).stderr_of_mean, 2) * scale2;
  const std::size_t first = run.grains.size();
  run.grains.resize(first + scene.ensemble.grains);
  for (const HopSample& h : r.samples)
    for (int q = 0; q < kMeans; ++q) {
      const double x = h.values[static_cast<int>(kCompared[q])];
      if (!std::isfinite(x)) continue;
      run.grains[first + h.grain].sum[q] += x;
      run.grains[first + h.grain].count[q] += 1.0;
    }
  return r;
}

// A hop in step with the reference's: the same hop, length, height and takeoff angle within 10 %.
bool in_step(const HopSample& a, const HopSample& b) {
  for (Quantity q : {Quantity::Length, Quantity::Height, Quantity::TakeoffAngle}) {
    const double x = a.values[static_cast<int>(q)], y = b.values[static_cast<int>(q)];
    if (!(std::abs(x - y) <= 0.1 * std::abs(y))) return false;
  }
  return a.grain == b.grain && a.hop == b.hop;
}

// The index of each grain's first recorded hop in a grain-ordered list, and one past the last grain's.
std::vector<std::size_t> grain_offsets(const std::vector<HopSample>& hops, std::uint64_t grains) {
  std::vector<std::size_t> first(grains + 1, 0);
  for (const HopSample& h : hops) ++first[h.grain + 1];
  for (std::uint64_t g = 0; g < grains; ++g) first[g + 1] += first[g];
  return first;
}

// Grains whose recorded hops are not all in step with the reference's (both lists in grain order).
std::size_t count_diverged(const std::vector<HopSample>& test, const std::vector<HopSample>& ref,
                           std::uint64_t grains) {
  const std::vector<std::size_t> t = grain_offsets(test, grains), r = grain_offsets(ref, grains);
  std::size_t n = 0;
  for (std::uint64_t g = 0; g < grains; ++g) {
    bool same = t[g + 1] - t[g] == r[g + 1] - r[g];
    for (std::size_t k = 0; same && k < t[g + 1] - t[g]; ++k) same = in_step(test[t[g] + k], ref[r[g] + k]);
    n += !same;
  }
  return n;
}

// The bias of mean q (test - reference) and its standard deviation, from the per-grain sums.
void bias(const Run& test, const Run& ref, int q, double& value, double& sigma) {
  double st = 0.0, nt = 0.0, sr = 0.0, nr = 0.0;
  for (std::size_t g = 0; g < ref.grains.size(); ++g) {
    st += test.grains[g].sum[q], nt += test.grains[g].count[q];
    sr += ref.grains[g].sum[q], nr += ref.grains[g].count[q];
  }
  const double mt = st / nt, mr = sr / nr;
  double z2 = 0.0;  // the grains' linearised contributions to mt - mr
  for (std::size_t g = 0; g < ref.grains.size(); ++g) {
    const double z = (test.grains[g].sum[q] - mt * test.grains[g].count[q]) -
                     (ref.grains[g].sum[q] - mr * ref.grains[g].count[q]);
    z2 += z * z;
  }
  const double n = static_cast<double>(ref.grains.size()), hops = 0.5 * (nt + nr);
  value = mt - mr;
  sigma = std::sqrt(z2 * n / (n - 1.0)) / hops;
}

double mean(const Run& run, int q) {
  double s = 0.0, n = 0.0;
  for (const GrainSums& g : run.grains) s += g.sum[q], n += g.count[q];
  return s / n;
}

double se_target(const Run& ref, int q, std::uint64_t seeds) { return std::sqrt(ref.se2_target[q] / seeds); }

// The reference and every test rtol, seed after seed; the reference's samples of a seed are kept for the
// divergence count of its test runs.
void run_all(const Scene& scene, const Options& o, Run& ref, std::vector<Run>& tests) {
  tests.assign(o.rtols.size(), Run{});
  for (std::uint64_t s = 0; s < o.seeds; ++s) {
    Scene seeded = scene;
    seeded.ensemble.seed = scene.ensemble.seed + s;
    const std::vector<HopSample> ref_hops = fly(seeded, kReferenceRtol, 0.0, o.threads, ref).samples;
    for (std::size_t k = 0; k < o.rtols.size(); ++k) {
      const EnsembleResult r = fly(seeded, o.rtols[k], o.atol, o.threads, tests[k]);
      tests[k].diverged += count_diverged(r.samples, ref_hops, seeded.ensemble.grains);
      std::fprintf(stderr, "seed %llu rtol %.0e: %.1f CPU s so far\n",
                   static_cast<unsigned long long>(seeded.ensemble.seed), o.rtols[k], tests[k].cpu_s);
    }
  }
}

void print_table(const std::vector<Run>& tests, const Run& ref, std::uint64_t seeds) {
  std::printf("%7s %8s %9s %9s", "rtol", "rhs/hop", "hops/cpu_s", "diverged");
  for (const char* name : kMeanNames) std::printf(" %19s", name);
  std::printf("  (bias +- sigma, in SE of 1e4 x hops)\n");
  for (const Run& t : tests) {
    std::printf("%7.0e %8.1f %9.4g %8.2f%%", t.rtol, t.rhs / t.hops, t.hops / t.cpu_s,
                100.0 * t.diverged / t.grains.size());
    for (int q = 0; q < kMeans; ++q) {
      double b, s;
      bias(t, ref, q, b, s);
      const double se = se_target(ref, q, seeds);
      std::printf("   %+8.3f +- %6.3f", b / se, s / se);
    }
    std::printf("\n");
  }
  std::printf("%7.0e %8.1f %9.4g  (reference)\n", ref.rtol, ref.rhs / ref.hops, ref.hops / ref.cpu_s);
}

void write_row(std::FILE* f, const Run& t, const Run& ref, std::uint64_t seeds, bool is_ref) {
  std::fprintf(f, "%.0e,%.0e,%.5g,%.5g,%.5g,%.5g", t.rtol, t.atol, t.rhs / t.hops, t.hops / t.cpu_s,
               1e6 * t.cpu_s / t.hops, is_ref ? 0.0 : static_cast<double>(t.diverged) / t.grains.size());
  for (int q = 0; q < kMeans; ++q) {
    double b = 0.0, s = 0.0;
    if (!is_ref) bias(t, ref, q, b, s);
    const double se = se_target(ref, q, seeds);
    std::fprintf(f, ",%.10g,%.5g,%.5g,%.5g", mean(t, q), b / se, s / se, se);
  }
  std::fprintf(f, "\n");
}

void write_csv(const Options& o, const Scene& scene, const std::vector<Run>& tests, const Run& ref) {
  std::FILE* f = std::fopen(o.csv.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "bench_precision: cannot write %s\n", o.csv.c_str());
    std::exit(1);
  }
  std::fprintf(f, "# bench_precision: %s, %llu seeds x %llu grains x %llu hops, %d thread(s), atol %s; "
               "bias = mean - mean(rtol %.0e) over all grains, in standard errors of 1e4 grains x %llu hops\n",
               to_string(scene.integrator.stepper), static_cast<unsigned long long>(o.seeds),
               static_cast<unsigned long long>(o.grains), static_cast<unsigned long long>(scene.ensemble.hops),
               o.threads, o.atol > 0.0 ? "fixed" : "= 1e-3 rtol", kReferenceRtol,
               static_cast<unsigned long long>(scene.ensemble.hops));
  std::fprintf(f, "rtol,atol,rhs_per_hop,hops_per_cpu_s,cpu_us_per_hop,diverged_fraction");
  for (const char* name : kMeanNames) std::fprintf(f, ",mean_%s,bias_%s_se,sigma_%s_se,se_%s", name, name, name, name);
  std::fprintf(f, "\n");
  for (const Run& t : tests) write_row(f, t, ref, o.seeds, false);
  write_row(f, ref, ref, o.seeds, true);
  std::fclose(f);
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) v.push_back(std::strtod(item.c_str(), nullptr));
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path root = std::filesystem::path(__FILE__).parent_path().parent_path();
  std::string scene_path = (root / "experiments" / "default.toml").string();
  Options o;
  o.csv = (root / "docs" / "figures" / "work_precision.csv").string();
  std::vector<std::string> overrides;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const bool value = k + 1 < argc;
    if (a == "--set" && value) overrides.push_back(argv[++k]);
    else if (a == "--grains" && value) o.grains = std::strtoull(argv[++k], nullptr, 10);
    else if (a == "--seeds" && value) o.seeds = std::strtoull(argv[++k], nullptr, 10);
    else if (a == "--threads" && value) o.threads = std::atoi(argv[++k]);
    else if (a == "--atol" && value) o.atol = std::strtod(argv[++k], nullptr);
    else if (a == "--rtols" && value) o.rtols = parse_list(argv[++k]);
    else if (a == "--csv" && value) o.csv = argv[++k];
    else scene_path = a;
  }
  Scene scene = load_scene(scene_path, overrides);
  scene.ensemble.grains = o.grains;
  std::printf("bench_precision: %s, %s, %llu seeds x %llu grains x %llu hops, %d thread(s)\n", scene_path.c_str(),
              to_string(scene.integrator.stepper), static_cast<unsigned long long>(o.seeds),
              static_cast<unsigned long long>(o.grains), static_cast<unsigned long long>(scene.ensemble.hops),
              o.threads);
  Run ref;
  std::vector<Run> tests;
  run_all(scene, o, ref, tests);
  print_table(tests, ref, o.seeds);
  std::printf("SE at 1e4 x %llu:", static_cast<unsigned long long>(scene.ensemble.hops));
  for (int q = 0; q < kMeans; ++q) std::printf(" %s %.4g", kMeanNames[q], se_target(ref, q, o.seeds));
  std::printf("\n");
  write_csv(o, scene, tests, ref);
  std::printf("wrote %s\n", o.csv.c_str());
  return 0;
}
