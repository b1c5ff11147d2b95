/// \file run_driver.cpp
#include "apps/run_driver.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>

#include "apps/scene_report.hpp"
#include "core/simulation.hpp"
#include "parallel/snapshot_writer.hpp"

namespace reefsph {

namespace {

using Clock = std::chrono::steady_clock;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

/// Write through a temporary file and a rename: never a half-written file.
void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream o(tmp);
    o << text;
    if (!o) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

class DiagnosticsCsv {
 public:
  explicit DiagnosticsCsv(const std::filesystem::path& path) : out_(path) {
    if (!out_) throw std::runtime_error("cannot write " + path.string());
    // The first ten columns are an interface users' scripts rely on; new
    // columns go at the end.
    out_ << "time,step,mass,momentum_x,momentum_y,kinetic_energy,potential_energy,internal_energy,"
            "max_speed,max_density_error,wall_energy\n";
  }
  void write(const Diagnostics& d) {
    char line[512];
    std::snprintf(line, sizeof line, "%.9g,%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.9g,%.9g,%.17g\n", d.time,
                  d.step, d.mass, d.momentum.x(), d.momentum.y(), d.kinetic_energy, d.potential_energy,
                  d.internal_energy, d.max_speed, d.max_density_error, d.wall_energy);
    out_ << line;
    out_.flush();
  }

 private:
  std::ofstream out_;
};

std::string duration(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else
    std::snprintf(buf, sizeof buf, "%.0fh%02.0fm", std::floor(s / 3600), std::fmod(s / 60, 60));
  return buf;
}

}  // namespace

int run_scene(const Scene& scene, const RunOptions& opt) {
  std::filesystem::create_directories(opt.out);
  const auto t_setup = Clock::now();
  SerialDomain domain;
  Simulation sim(scene, domain, opt.threads > 1 ? Threading::openmp : Threading::serial);
  const double setup_s = std::chrono::duration<double>(Clock::now() - t_setup).count();

  nlohmann::ordered_json run;
  run["code_version"] = code_version();
  run["command"] = opt.command_line;
  run["started"] = utc_now();
  run["parameters"] = scene_parameters(scene);
  run["derived"] = derived_values(sim);
  run["parallel"] = {{"ranks", domain.ranks()}, {"threads", opt.threads}};
  run["outputs"] = {"run.json", "diagnostics.csv", "snapshots.h5", "snapshots.xdmf"};
  run["status"] = "running";
  const auto run_json = opt.out / "run.json";
  write_atomically(run_json, run.dump(2) + "\n");

  DiagnosticsCsv diag(opt.out / "diagnostics.csv");
  SnapshotWriter snaps(opt.out);
  const long total_steps = scene.steps();
  const double dt = sim.dt();
  // Output times are multiples of the intervals, taken at the first step at
  // or after them (within half a step).
  auto due = [&](double interval, long& next) {
    if (interval <= 0.0) return true;
    if (sim.state().time + 0.5 * dt >= static_cast<double>(next) * interval) {
      while (sim.state().time + 0.5 * dt >= static_cast<double>(next) * interval) ++next;
      return true;
    }
    return false;
  };
  long next_snap = 0, next_diag = 0;
  due(scene.output.snapshot_interval, next_snap);
  due(scene.output.diagnostics_interval, next_diag);
  snaps.write(sim.state());
  diag.write(sim.diagnostics());

  const bool progress = !opt.quiet && isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  auto last_progress = t0;
  int code = kSuccess;
  std::string message;
  double wall = 0.0;
  try {
    for (long s = 0; s < total_steps; ++s) {
      sim.step();
      const bool last = s + 1 == total_steps;
      if (due(scene.output.diagnostics_interval, next_diag) || last) diag.write(sim.diagnostics());
      if ((scene.output.snapshot_interval > 0.0 && due(scene.output.snapshot_interval, next_snap)) || last)
        snaps.write(sim.state());
      const auto now = Clock::now();
      if (progress && (now - last_progress > std::chrono::milliseconds(500) || last)) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double rate = static_cast<double>(s + 1) / el;
        std::fprintf(stderr, "\r  t = %.4f s  %5.1f%%  %8.0f steps/s  ETA %s   ", sim.state().time,
                     100.0 * static_cast<double>(s + 1) / static_cast<double>(total_steps), rate,
                     duration(static_cast<double>(total_steps - s - 1) / rate).c_str());
      }
    }
    if (progress) std::fprintf(stderr, "\n");
  } catch (const InstabilityError& e) {
    if (progress) std::fprintf(stderr, "\n");
    code = kUnstable;
    message = e.what();
    std::cerr << "reefsph: " << message << "\n";
  }
  wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const long steps = sim.state().step;
  run["finished"] = utc_now();
  run["status"] = code == kSuccess ? "completed" : "unstable";
  if (!message.empty()) run["message"] = message;
  run["timing"] = {{"setup_seconds", setup_s},
                   {"wall_seconds", wall},
                   {"steps", steps},
                   {"simulated_time", sim.state().time},
                   {"snapshots", snaps.count()},
                   {"particle_steps_per_second",
                    wall > 0 ? static_cast<double>(steps) * static_cast<double>(sim.global_particles()) / wall : 0.0}};
  write_atomically(run_json, run.dump(2) + "\n");
  return code;
}

}  // namespace reefsph
