// saltation splash: samples grain-bed splashes of a straight unit-speed approach under either collision angle law.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "saltation/core/constants.hpp"
#include "saltation/core/errors.hpp"
#include "saltation/core/files.hpp"
#include "saltation/core/format.hpp"
#include "saltation/core/json.hpp"
#include "saltation/core/progress.hpp"
#include "saltation/physics/landing.hpp"

namespace saltation::cli {

namespace {
// 1e9 splashes take minutes (and 50 GB of CSV); the quantiles need far fewer.
constexpr std::int64_t kMaxSamples = 1'000'000'000;

CollisionAnglePdf parse_law(const std::string& law) {
  if (law == "uniform") return CollisionAnglePdf::Uniform;
  if (law == "landing-position") return CollisionAnglePdf::LandingPosition;
  throw InputError("--law must be one of uniform, landing-position, got '" + law + "'");
}

// Quantiles of angles in [0, 180] deg from integer counts in bins of 1e-4 deg: 14 MB whatever the sample count.
// The k-th smallest sample is placed evenly within its bin, so each quantile (linear interpolation between the
// order statistics around q (n - 1), as numpy's default) is within one bin, 1e-4 deg, of the samples' own.
class AngleQuantiles {
 public:
  void add(double angle_deg) {
    const double bin = std::floor(angle_deg / kWidth);
    ++counts_[static_cast<std::size_t>(std::clamp(bin, 0.0, static_cast<double>(counts_.size() - 1)))];
    ++n_;
  }
  double quantile(double q) const {
    const double pos = q * static_cast<double>(n_ - 1);
    const auto i = static_cast<std::uint64_t>(pos);
    const double low = order_statistic(i);
    return i + 1 >= n_ ? low : low + (pos - static_cast<double>(i)) * (order_statistic(i + 1) - low);
  }

 private:
  static constexpr double kWidth = 1e-4;
  double order_statistic(std::uint64_t k) const {
    std::uint64_t below = 0;
    std::size_t b = 0;
    while (below + counts_[b] <= k) below += counts_[b++];
    return (static_cast<double>(b) + (static_cast<double>(k - below) + 0.5) / static_cast<double>(counts_[b])) * kWidth;
  }
  std::vector<std::uint64_t> counts_ = std::vector<std::uint64_t>(static_cast<std::size_t>(180.0 / kWidth));
  std::uint64_t n_ = 0;
};

void write_row(const Rebound& r, std::ostream& out) {
  out << format_number(r.alpha / deg) << ',' << format_number(r.velocity.x()) << ',' << format_number(r.velocity.y())
      << ',' << format_number(r.takeoff_angle / deg) << ',' << (r.continues ? "rebound" : "deposition") << '\n';
}

// Samples the splashes one at a time: each goes to `csv` (when given) and, with `quantiles`, into its counts.
// A signal stops the loop within 2^16 samples. Returns the rebound count.
std::uint64_t sample(double incidence, const BedLaw& bed, std::uint64_t samples, std::uint64_t seed,
                     std::ostream* csv, AngleQuantiles* quantiles) {
  if (csv) *csv << "alpha_deg,v1_x,v1_y,takeoff_deg,outcome\n";
  std::uint64_t rebounds = 0, done = 0;
  for_each_splash(incidence, bed, samples, seed, [&](const Rebound& r) {
    if (csv) write_row(r, *csv);
    if (quantiles) quantiles->add(r.alpha / deg);
    rebounds += r.continues ? 1 : 0;
    if (++done % 65536 == 0 && interrupt_requested()) throw Interrupted();
  });
  return rebounds;
}

Json summary(const AngleQuantiles& alpha, std::uint64_t rebounds, std::uint64_t samples, double incidence_deg,
             const std::string& law) {
  Json q = Json::object();
  for (int p : {5, 25, 50, 75, 95}) q["q" + std::to_string(p)] = alpha.quantile(p / 100.0);
  return Json{{"incidence_deg", incidence_deg},
              {"law", law},
              {"samples", samples},
              {"alpha_deg_quantiles", q},
              {"rebound_fraction", static_cast<double>(rebounds) / static_cast<double>(samples)}};
}
}  // namespace

void add_splash_command(CLI::App& app) {
  struct Options {
    double incidence = 0.0;
    std::string law = "uniform", samples = "10000", seed = "1", output;
    ContactOptions contact;
    BedLaw bed;  // e = 1, f = 0, mass ratio 500: the paper's figure values, as `saltation bed`
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "splash", "Samples grain-bed splashes (alpha drawn by the law, then eq 11) of a straight unit-speed approach; "
                "defaults are the paper's, as `saltation bed`: --restitution 1, --friction 0, --friction-law paper, "
                "mass ratio 500");
  cmd->add_option("--incidence", opt->incidence, "incidence angle below the horizontal, deg, in (0, 90)")->required();
  cmd->add_option("--law", opt->law, "collision angle law: uniform (the paper's) or landing-position")
      ->capture_default_str();
  cmd->add_option("--samples", opt->samples, "number of splashes, in [1, 1e9] (memory does not grow with it)")
      ->capture_default_str();
  cmd->add_option("--seed", opt->seed, "random seed, >= 0")->capture_default_str();
  add_contact_options(*cmd, opt->bed.contact, opt->contact);
  cmd->add_option("--mass-ratio", opt->bed.mass_ratio, "bed sphere mass / grain mass, > 0 or inf")->capture_default_str();
  cmd->add_option("-o,--output", opt->output, "write the samples to FILE.csv (default: CSV on stdout)");
  cmd->add_flag("--json", opt->json, "print the alpha quantiles (5, 25, 50, 75, 95 %) and the rebound fraction");
  cmd->callback([opt] {
    if (!(opt->incidence > 0.0 && opt->incidence < 90.0))
      throw InputError("--incidence must be in (0, 90) deg, got " + format_number(opt->incidence));
    opt->bed.angle_pdf = parse_law(opt->law);
    const auto samples =
        static_cast<std::uint64_t>(parse_integer("--samples", "number of splashes", opt->samples, 1, kMaxSamples));
    const auto seed = static_cast<std::uint64_t>(parse_integer("--seed", "random seed", opt->seed, 0));
    apply_contact_options(opt->contact, opt->bed.contact);
    check_restitution(opt->bed.contact.restitution, "--restitution");
    check_friction(opt->bed.contact.friction, "--friction");
    check_mass(opt->bed.mass_ratio, "--mass-ratio", true);
    if (!opt->output.empty()) {
      output_extension(opt->output, "-o", {".csv"});
      reject_directory(opt->output, "-o");
    }
    // The quantile counts only for --json; the CSV to the file, else to stdout unless --json.
    const auto quantiles = opt->json ? std::make_unique<AngleQuantiles>() : nullptr;
    const auto run = [&](std::ostream* csv) {
      return sample(opt->incidence * deg, opt->bed, samples, seed, csv, quantiles.get());
    };
    std::uint64_t rebounds = 0;
    if (!opt->output.empty()) write_text_file(opt->output, [&](std::ostream& out) { rebounds = run(&out); });
    else rebounds = run(opt->json ? nullptr : &std::cout);
    if (opt->json) std::cout << summary(*quantiles, rebounds, samples, opt->incidence, opt->law).dump(2) << "\n";
  });
}

}  // namespace saltation::cli
