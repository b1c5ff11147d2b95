/// \file builtin_scenes.cpp
/// Built-in scenes: the files of scenes/, embedded at build time, so that
/// `reefsph show-scene NAME` prints exactly what `reefsph run NAME` runs.
#include "core/scene/builtin_scenes.hpp"

#include "core/scene/scene.hpp"

namespace reefsph {

const std::vector<BuiltinScene>& builtin_scenes() {
  static const std::vector<BuiltinScene> scenes = [] {
    std::vector<BuiltinScene> out;
    for (const auto& e : detail::embedded_scenes()) {
      // The summary `reefsph scenes` shows is the scene's own description.
      const toml::table t = toml::parse(e.toml, std::string("builtin:") + e.name);
      out.push_back({e.name, t["scene"]["description"].value_or(std::string()), e.toml});
    }
    return out;
  }();
  return scenes;
}

const BuiltinScene* find_builtin(const std::string& name) {
  for (const auto& s : builtin_scenes())
    if (name == s.name) return &s;
  return nullptr;
}

}  // namespace reefsph
