/// \file builtin_scenes.hpp
/// The files of scenes/, embedded at build time (embed_scenes.cmake).
#pragma once

#include <string>
#include <vector>

namespace reefsph::detail {

struct EmbeddedScene {
  const char* name;  // file name without .toml
  const char* toml;  // the file's text
};
const std::vector<EmbeddedScene>& embedded_scenes();

}  // namespace reefsph::detail
