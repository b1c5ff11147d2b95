/// \file reefsph.cpp
/// The reefsph command line: run, check, scenes, show-scene.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/run_driver.hpp"
#include "apps/scene_report.hpp"
#include "core/simulation.hpp"

using namespace reefsph;

int main(int argc, char** argv) {
  CLI::App app{"reefsph: weakly compressible SPH for free-surface water waves (2D)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(code_version()));
  app.footer(
      "Exit codes: 0 success, 2 bad input, 3 run stopped by a detected instability, 1 other error.\n"
      "Scene reference: docs/scenes.md");

  std::string scene;
  std::vector<std::string> sets;
  std::string out;
  int threads = omp_get_max_threads();
  bool quiet = false;

  auto* run = app.add_subcommand("run", "Run a scene (TOML file or built-in name)");
  run->add_option("SCENE", scene, "scene file or built-in scene name")->required();
  run->add_option("--out", out, "output folder (default results/<scene name>)");
  run->add_option("--set", sets, "override a scene key: KEY=VALUE with a dotted key, e.g. particles.dp=0.005")
      ->take_all();
  run->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--quiet", quiet, "no progress line");

  auto* check = app.add_subcommand("check", "Validate a scene; print resolved parameters and derived values");
  check->add_option("SCENE", scene, "scene file or built-in scene name")->required();
  check->add_option("--set", sets, "override a scene key (KEY=VALUE)")->take_all();

  app.add_subcommand("scenes", "List the built-in scenes");
  auto* show = app.add_subcommand("show-scene", "Print a built-in scene as TOML");
  show->add_option("NAME", scene, "built-in scene name")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kSuccess : kBadInput;
  }

  try {
    if (app.got_subcommand("scenes")) {
      for (const auto& s : builtin_scenes()) std::cout << s.name << "\t" << s.summary << "\n";
      return kSuccess;
    }
    if (app.got_subcommand("show-scene")) {
      const auto* b = find_builtin(scene);
      if (!b) throw InputError(scene + ": no such built-in scene (see `reefsph scenes`)");
      std::cout << b->toml;
      return kSuccess;
    }
    Config cfg = open_scene(scene, sets);
    const Scene sc = read_scene(cfg);
    if (app.got_subcommand("check")) {
      SerialDomain domain;
      Simulation sim(sc, domain, Threading::serial);
      nlohmann::ordered_json j = scene_parameters(sc);
      j["derived"] = derived_values(sim);
      std::cout << "# " << sc.source << ": valid\n";
      for (const auto& w : sim.warnings()) std::cout << "# warning: " << w << "\n";
      std::cout << as_text(j);
      return kSuccess;
    }
    RunOptions opt;
    opt.out = out.empty() ? std::filesystem::path("results") / sc.name : std::filesystem::path(out);
    opt.threads = threads;
    opt.quiet = quiet;
    for (int i = 0; i < argc; ++i) opt.command_line += (i ? " " : "") + std::string(argv[i]);
    omp_set_num_threads(threads);
    if (!quiet)
      std::cerr << "reefsph: " << sc.name << " (" << sc.scheme.name << ") -> " << opt.out.string() << "\n";
    const int rc = run_scene(sc, opt);
    if (rc == kSuccess && !quiet) std::cerr << "reefsph: results in " << opt.out.string() << "\n";
    return rc;
  } catch (const InputError& e) {
    std::cerr << "reefsph: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "reefsph: error: " << e.what() << "\n";
    return kOtherError;
  }
}
