#pragma once
// The regression scenes (tests/regression/scenes/README.md): every experiments/*.toml and
// tests/regression/scenes/*.toml, named by their path in the source tree, and the reference that
// scripts/update_regression_reference.sh writes for them. For any test that runs the same scenes.
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace saltation::regression {

inline const std::string kSourceDir = SALTATION_SOURCE_DIR;

// The scene files, as paths relative to the source directory ("experiments/default.toml", ...).
inline std::set<std::string> scene_files() {
  std::set<std::string> scenes;
  for (const char* dir : {"experiments", "tests/regression/scenes"})
    for (const auto& entry : std::filesystem::directory_iterator(kSourceDir + "/" + dir))
      if (entry.path().extension() == ".toml") scenes.insert(std::string(dir) + "/" + entry.path().filename().string());
  return scenes;
}

inline nlohmann::json reference() {
  std::ifstream in(kSourceDir + "/tests/regression/reference.json");
  if (!in) throw std::runtime_error("cannot read tests/regression/reference.json");
  return nlohmann::json::parse(in);
}

// The --set overrides a scene runs with (the shipped scenes' small size and fixed seed; none for the others).
inline std::vector<std::string> overrides(const nlohmann::json& reference, const std::string& scene) {
  return reference.at("scenes").at(scene).at("set").get<std::vector<std::string>>();
}

}  // namespace saltation::regression
