#include "output_common.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "saltation/config/derived.hpp"
#include "saltation/core/build_info.hpp"
#include "saltation/io/file_format.hpp"
#include "saltation/io/report.hpp"

namespace saltation {

namespace {
// /derived: each quantity of `saltation check` under its --json key, with "<key>_units" ("1": dimensionless).
void write_derived(H5Writer& file, const Scene& scene) {
  const Derived d = derive(scene);
  for (const DerivedRow& r : derived_rows(d)) {
    file.attribute("/derived", r.key, r.value);
    file.attribute("/derived", std::string(r.key) + "_units", std::string(*r.unit ? r.unit : "1"));
  }
  file.attribute("/derived", "regime", std::string(to_string(d.regime)));
}
}  // namespace

void write_provenance(H5Writer& file, const char* filetype, const Scene& scene) {
  const BuildInfo& build = build_info();
  file.attribute("/", "filetype", std::string(filetype));
  file.attribute("/", "version", file_format_version());
  file.attribute("/", "seed", scene.ensemble.seed);
  file.attribute("/", "scene", scene.source_text);
  file.attribute("/", "scene_resolved", resolved_scene_toml(scene));
  file.attribute("/", "program_version", std::string(build.program_version));
  file.attribute("/", "git_commit", std::string(build.git_commit));
  file.attribute("/", "build_type", std::string(build.build_type));
  write_derived(file, scene);
}

Axis axis_of(Quantity q, const Scene& scene) {
  const double D = scene.sediment.diameter, u = scene.flow.shear_velocity;
  switch (q) {
    case Quantity::Length: return {"hop length", fmt::format("{} m", D), D};
    case Quantity::Height: return {"hop height", fmt::format("{} m", D), D};
    case Quantity::Duration: return {"hop duration", "s", 0.0};
    case Quantity::TakeoffAngle: return {"takeoff angle", "degree", 0.0};
    case Quantity::IncidenceAngle: return {"incidence angle", "degree", 0.0};
    case Quantity::CollisionAngle: return {"collision angle", "degree", 0.0};
    case Quantity::Velocity: return {"mean streamwise grain velocity", fmt::format("{} m/s", u), u};
    case Quantity::HeightCentre: return {"hop height of the grain centre", fmt::format("{} m", D), D};
  }
  throw std::logic_error("axis_of: unknown quantity");
}

void describe(H5Writer& file, const std::string& dataset, const std::string& long_name, const Axis& axis) {
  file.attribute(dataset, "long_name", long_name);
  file.attribute(dataset, "units", axis.units);
  if (axis.si_factor > 0.0) file.attribute(dataset, "units_si_factor", axis.si_factor);
}

}  // namespace saltation
