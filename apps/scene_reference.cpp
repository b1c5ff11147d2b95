/// \file scene_reference.cpp
/// Writes the scene reference: TEMPLATE with each `@keys SECTION@` line
/// replaced by that section's table of keys (core/scene/scene.cpp), to OUT.
/// Run by the `scene-reference` build target on docs/scenes.md.in.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/scene/scene.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: reefsph-scene-reference TEMPLATE OUT\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "reefsph-scene-reference: cannot read " << argv[1] << "\n";
    return 2;
  }
  std::stringstream tmpl;
  tmpl << in.rdbuf();
  try {
    const std::string text = reefsph::scene_reference(tmpl.str());
    const std::string tmp = std::string(argv[2]) + ".tmp";
    {
      std::ofstream out(tmp);
      out << text;
      if (!out) throw std::runtime_error(std::string("cannot write ") + tmp);
    }
    std::filesystem::rename(tmp, argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "reefsph-scene-reference: " << argv[1] << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}
