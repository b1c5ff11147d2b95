/// \file reefsph.cpp
/// The reefsph command line: run, check, calibrate, scenes, show-scene.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <memory>
#include <optional>

#include "apps/estimate.hpp"
#include "apps/run_driver.hpp"
#include "apps/scene_report.hpp"
#include "core/run/simulation.hpp"
#include "parallel/mpi_session.hpp"

using namespace reefsph;

namespace {

/// Run apps/plot_tank.py on the run, overlaying the other schemes' runs of
/// the same case whose folders exist beside this one.
int make_tank_figures(const std::filesystem::path& out, const std::string& case_name, const std::string& scheme) {
  const std::filesystem::path script = std::filesystem::path(REEFSPH_SOURCE_DIR) / "apps" / "plot_tank.py";
  if (!std::filesystem::exists(script)) {
    std::cerr << "reefsph: error: " << script.string() << " not found: no figures\n";
    return kOtherError;
  }
  std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + out.string() + "'";
  for (const auto& c : Choices<SchemeKind>::list) {
    if (c.name == scheme) continue;
    const auto sibling = out.parent_path() / ("reef-tank-" + case_name + "-" + c.name);
    if (std::filesystem::exists(sibling / "waves.json")) cmd += " '" + sibling.string() + "'";
  }
  std::cerr << "reefsph: figures:\n";
  std::cout.flush();
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    std::cerr << "reefsph: error: the figure script failed: " << cmd << "\n";
    return kOtherError;
  }
  return kSuccess;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // Blocks of a megabyte or more (the particle columns, the cells, the
  // wall images) straight from the system and back to it when freed. By
  // default glibc raises this threshold to the size of each large block
  // freed, so the set-up's reallocated columns came from its heap and
  // stayed resident: 35 MB above the run's steady state at 1.15 M
  // particles (perf/speed.md). A run allocates nothing this large inside a
  // step, so the system calls fall in the set-up.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
  // Under mpirun (or another MPI launcher) MPI starts here; otherwise not at all.
  std::unique_ptr<MpiSession> mpi;
  try {
    mpi = std::make_unique<MpiSession>(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "reefsph: error: " << e.what() << "\n";
    return kOtherError;
  }
  const bool lead = mpi->rank() == 0;  // the rank that speaks
  CLI::App app{"reefsph: weakly compressible SPH for free-surface water waves (2D)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(code_version()));
  app.footer(
      "Exit codes: 0 success, 2 bad input, 3 run stopped by a detected instability, 4 run stopped early with a\n"
      "checkpoint (SIGINT/SIGTERM, --stop-after-steps, --max-wall-time; `reefsph resume DIR` continues it),\n"
      "1 other error.\n"
      "Parallel runs: mpirun -np K reefsph run SCENE --threads T (slabs along x over K ranks, T OpenMP\n"
      "threads each; the same results as one process).\n"
      "Scene reference: docs/scenes.md");

  std::string scene;
  std::vector<std::string> sets;
  std::string out;
  // Default threads: OMP_NUM_THREADS, else the cores this process may use,
  // shared out among the ranks of a launch on the same node.
  int threads = omp_get_max_threads();
  if (mpi->active() && !std::getenv("OMP_NUM_THREADS")) threads = std::max(1, threads / mpi->local_size());
  bool quiet = false;

  auto* run = app.add_subcommand("run", "Run a scene (TOML file or built-in name)");
  run->add_option("SCENE", scene, "scene file or built-in scene name")->required();
  run->add_option("--out", out, "output folder (default results/<scene name>)");
  run->add_option("--set", sets, "override a scene key: KEY=VALUE with a dotted key, e.g. particles.dp=0.005")
      ->take_all();
  run->add_option("--threads", threads,
                  "OpenMP threads (default: OMP_NUM_THREADS, else all cores; under mpirun the cores shared among the "
                  "node's ranks)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--quiet", quiet, "no progress line");
  bool force = false;
  std::string resume_dir;
  long stop_after_steps = 0;
  double max_wall = 0.0;
  // What a run and a resumed run share: how the invocation may end early.
  auto add_limits = [&](CLI::App* cmd) {
    cmd->add_option("--stop-after-steps", stop_after_steps,
                    "stop after this many steps of this invocation (settling included), with a checkpoint (exit 4)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--max-wall-time", max_wall,
                    "stop when this many wall-clock seconds have passed, with a checkpoint (exit 4): a batch job's "
                    "time limit, less a margin for the checkpoint")
        ->check(CLI::PositiveNumber);
  };
  run->add_flag("--force", force, "overwrite the output folder when it holds a previous run");
  run->add_option("--resume", resume_dir,
                  "continue the run in this folder from its latest checkpoint (SCENE and --set must resolve to the "
                  "same parameters, but for a longer time.end)");
  add_limits(run);

  auto* check = app.add_subcommand(
      "check",
      "Validate a scene; print resolved parameters, derived values and an estimate of the run's cost (particle-steps, "
      "memory, wall time from this machine's calibration, and for wave scenes the wave's resolution and predicted "
      "height loss)");
  check->add_option("SCENE", scene, "scene file or built-in scene name")->required();
  check->add_option("--set", sets, "override a scene key (KEY=VALUE)")->take_all();
  check->add_option("--threads", threads, "threads the estimate is for (default: as `run`)")
      ->check(CLI::PositiveNumber);

  int calibration_steps = 200;
  auto* calibrate_cmd = app.add_subcommand(
      "calibrate",
      "Measure this machine's particle-steps per second for every scheme (the reef tank at dp = 10 and 5 mm, "
      "h = 1.25, 2 and 2.5 dp (the paper's kernel, the wave scenes' and the long flume's), 1 thread and "
      "--threads) and save them for `check`'s wall-time estimate (a few minutes)");
  calibrate_cmd->add_option("--threads", threads, "threads of the multi-threaded measurement (default: as `run`)")
      ->check(CLI::PositiveNumber);
  calibrate_cmd
      ->add_option(
          "--steps", calibration_steps,
          "steps per timed stretch at dp = 10 mm, three per measurement; a quarter as many at 5 mm (default 200)")
      ->check(CLI::PositiveNumber);
  calibrate_cmd->add_option("--out", out,
                            "calibration file (default: $REEFSPH_CALIBRATION, else "
                            "$XDG_CONFIG_HOME/reefsph/calibration.json, else ~/.config/reefsph/calibration.json)");

  std::string tank_case = "A4", tank_scheme = "delta-plus";  // the reef-tank scene's own
  double tank_dp = 0.0, tank_duration = 0.0;
  auto* tank = app.add_subcommand("tank", "Run the reef tank (built-in scene reef-tank) and make its figures");
  tank->add_option("--case", tank_case, "wave case of Table 1")->check(CLI::IsMember({"A1", "A2", "A3", "A4"}));
  tank->add_option("--dp", tank_dp, "particle spacing, m (default: the scene's 0.01; the paper's 0.0025)")
      ->check(CLI::PositiveNumber);
  tank->add_option("--duration", tank_duration, "simulated time, s (default: the scene's)")->check(CLI::PositiveNumber);
  std::vector<std::string> scheme_names;
  std::string scheme_help = "scheme.name:";
  for (const auto& c : Choices<SchemeKind>::list) {
    scheme_names.emplace_back(c.name);
    scheme_help += std::string(" ") + c.name;
  }
  tank->add_option("--scheme", tank_scheme, scheme_help + " (default delta-plus, the scene's)")
      ->check(CLI::IsMember(scheme_names));
  tank->add_option("--out", out, "output folder (default results/reef-tank-<case>-<scheme>)");
  tank->add_option("--set", sets, "further scene overrides (KEY=VALUE)")->take_all();
  tank->add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber);
  tank->add_flag("--quiet", quiet, "no progress line");
  tank->add_flag("--force", force, "overwrite the output folder when it holds a previous run");

  auto* resume = app.add_subcommand(
      "resume",
      "Continue a run from the latest checkpoint in its folder, with its own scene and --set overrides (bitwise the "
      "run it would have been; on any number of MPI ranks)");
  resume->add_option("DIR", resume_dir, "the run's output folder")->required();
  resume->add_option("--set", sets, "further overrides: time.end (a longer run), output.checkpoint_*, parallel.*")
      ->take_all();
  resume->add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber);
  resume->add_flag("--quiet", quiet, "no progress line");
  add_limits(resume);

  app.add_subcommand("scenes", "List the built-in scenes");
  auto* show = app.add_subcommand("show-scene", "Print a built-in scene as TOML");
  show->add_option("NAME", scene, "built-in scene name")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = lead ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 1);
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
    if (app.got_subcommand("calibrate")) {
      const std::filesystem::path file = out.empty() ? calibration_path() : std::filesystem::path(out);
      const auto cal = calibrate(threads, calibration_steps, std::cerr);
      std::error_code ec;
      if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
      try {
        write_atomically(file, cal.dump(2) + "\n");
      } catch (const std::runtime_error&) {
        throw InputError(file.string() + ": cannot write the calibration there");
      }
      std::cerr << "reefsph: calibration written to " << file.string() << "\n";
      return kSuccess;
    }
    const bool is_tank = app.got_subcommand("tank");
    if (is_tank) {
      // Exactly `reefsph run reef-tank --set ...`, then the figures.
      scene = "reef-tank";
      sets.insert(sets.begin(), {"wave.case=" + tank_case, "scheme.name=" + tank_scheme});
      // Shortest exact form: --dp 0.0000625 stays 6.25e-05, not 0.000063.
      if (tank_dp > 0.0) sets.push_back("particles.dp=" + toml_text(Value(tank_dp)));
      if (tank_duration > 0.0) sets.push_back("time.end=" + toml_text(Value(tank_duration)));
      if (out.empty()) out = "results/reef-tank-" + tank_case + "-" + tank_scheme;
    }
    // A resume reopens the run's own scene and overrides, then any new ones.
    std::optional<ResumePoint> resume_point;
    std::vector<std::string> all_sets = sets;
    const bool is_resume = app.got_subcommand("resume") || !resume_dir.empty();
    if (is_resume) {
      if (!out.empty() && std::filesystem::path(out) != std::filesystem::path(resume_dir))
        throw InputError("--out " + out + " and --resume " + resume_dir + ": a run resumes in its own folder");
      out = resume_dir;
      resume_point = load_resume_point(resume_dir);
      if (app.got_subcommand("resume")) {
        const auto& s = resume_point->meta.at("scene");
        scene = s.at("argument").get<std::string>();
        all_sets = s.at("sets").get<std::vector<std::string>>();
        all_sets.insert(all_sets.end(), sets.begin(), sets.end());
      }
    }
    Config cfg = open_scene(scene, all_sets);
    Scene sc = read_scene(cfg);
    if (resume_point) match_resume_point(sc, cfg, *resume_point, resume_dir);
    if (app.got_subcommand("check")) {
      SerialDomain domain;
      Simulation sim(sc, domain, Threading::serial);
      // Every resolved parameter as TOML, then the derived values.
      std::optional<nlohmann::json> cal;
      if (std::ifstream in(calibration_path()); in) {
        try {
          cal = nlohmann::json::parse(in);
          if (!cal->contains("rates")) cal.reset();
        } catch (const nlohmann::json::exception&) {
          cal.reset();
        }
      }
      Estimate est = estimate(sim, threads, cal);
      if (!cal && std::filesystem::exists(calibration_path()))
        est.warnings.insert(est.warnings.begin(), calibration_path().string() +
                                                      ": not a calibration (no \"rates\"): ignored; `reefsph "
                                                      "calibrate` writes a new one");
      Report derived;
      derived.tables.emplace_back("derived", derived_values(sim));
      derived.tables.emplace_back("estimate", std::move(est.report));
      std::cout << "# " << sc.source << ": valid\n";
      for (const auto& w : sim.warnings()) std::cout << "# warning: " << w << "\n";
      for (const auto& w : est.warnings) std::cout << "# warning: " << w << "\n";
      std::cout << toml_text(scene_report(sc)) << "\n" << toml_text(derived);
      return kSuccess;
    }
    RunOptions opt;
    opt.out = out.empty() ? std::filesystem::path("results") / sc.name : std::filesystem::path(out);
    opt.threads = threads;
    opt.quiet = quiet;
    opt.force = force;
    opt.stop_after_steps = stop_after_steps;
    opt.max_wall_seconds = max_wall;
    // A scene file by its absolute path, so that `reefsph resume` finds it
    // from any working folder; a built-in scene by its name.
    opt.scene_argument = !find_builtin(scene) && std::filesystem::is_regular_file(scene)
                             ? std::filesystem::absolute(scene).string()
                             : scene;
    opt.sets = all_sets;
    for (int i = 0; i < argc; ++i) opt.command_line += (i ? " " : "") + std::string(argv[i]);
    omp_set_num_threads(threads);
    const auto domain = mpi->make_domain(sc);
    if (!quiet && lead) {
      std::cerr << "reefsph: " << sc.name << " (" << name_of(sc.scheme.name) << ") -> " << opt.out.string();
      if (mpi->active()) std::cerr << " on " << domain->ranks() << " MPI rank(s) x " << threads << " thread(s)";
      std::cerr << "\n";
    }
    const int rc = run_scene(sc, opt, *domain, *mpi, resume_point ? &*resume_point : nullptr);
    if (rc == kSuccess && !quiet && lead) std::cerr << "reefsph: results in " << opt.out.string() << "\n";
    if (rc != kSuccess || !is_tank || !lead) return rc;
    return make_tank_figures(opt.out, tank_case, tank_scheme);
  } catch (const InputError& e) {
    // Scene errors are found alike on every rank: one says it, all stop.
    if (lead) std::cerr << "reefsph: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    // Possibly on some ranks only: the others would wait for ever.
    std::cerr << "reefsph: error" << (mpi->active() ? " on rank " + std::to_string(mpi->rank()) : std::string()) << ": "
              << e.what() << "\n";
    if (mpi->size() > 1) mpi->abort(kOtherError);
    // After a failed write (a full disk) HDF5 may still hold a file whose
    // close failed, and its exit handler would try again and crash: leave
    // without the exit handlers, the streams flushed and MPI finalised.
    std::cout.flush();
    std::cerr.flush();
    mpi.reset();
    std::_Exit(kOtherError);
  }
}
