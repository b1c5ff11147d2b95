/// \file run_driver.cpp
#include "apps/run_driver.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

#include "apps/scene_report.hpp"
#include "core/run/simulation.hpp"
#include "core/waves/analysis.hpp"
#include "parallel/mpi_session.hpp"
#include "parallel/snapshot_writer.hpp"

namespace reefsph {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream o(tmp);
    o << text;
    if (!o) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp);
    }
  }
  std::filesystem::rename(tmp, path);
}

namespace {

using Clock = std::chrono::steady_clock;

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
    std::snprintf(line, sizeof line, "%.9g,%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.9g,%.9g,%.17g\n", d.time, d.step,
                  d.mass, d.momentum.x(), d.momentum.y(), d.kinetic_energy, d.potential_energy, d.internal_energy,
                  d.max_speed, d.max_density_error, d.wall_energy);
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

/// gauges.csv and paddle.csv, one row per gauge interval; the records are
/// kept for the wave analysis at the end (waves.json).
class WaveRecorder {
 public:
  /// Every rank records (the gauges are collective); `writer` writes the files.
  WaveRecorder(const std::filesystem::path& dir, const Scene& sc, bool paddle, bool writer) : sc_(sc) {
    if (!sc.gauges.points.empty()) {
      records_.resize(sc.gauges.points.size());
      has_gauges_ = true;
    }
    if (!writer) return;
    if (has_gauges_) {
      gauges_.open(dir / "gauges.csv");
      gauges_ << "time";
      for (const auto& g : sc.gauges.points) gauges_ << "," << g.name;
      gauges_ << "\n";
    }
    if (paddle) {
      paddle_.open(dir / "paddle.csv");
      paddle_ << "time,position,velocity,eta_d,eta_0\n";
    }
  }
  void write(Simulation& sim) {
    const double t = sim.state().time;
    char buf[64];
    if (has_gauges_) {
      sim.gauge_elevations(eta_);
      for (std::size_t i = 0; i < eta_.size(); ++i) records_[i].push_back(eta_[i]);
      times_.push_back(t);
    }
    if (gauges_.is_open()) {
      std::snprintf(buf, sizeof buf, "%.9g", t);
      gauges_ << buf;
      for (const double e : eta_) {
        std::snprintf(buf, sizeof buf, ",%.9g", e);
        gauges_ << buf;
      }
      gauges_ << "\n";
      gauges_.flush();
    }
    if (paddle_.is_open()) {
      const auto& p = sim.state().paddle;
      char line[160];
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g\n", t, sim.paddle_position(), p.v, p.eta_d, p.eta_0);
      paddle_ << line;
      paddle_.flush();
    }
  }
  /// waves.json: the target wave and the analysis of every record
  /// (core/waves/analysis.hpp).
  nlohmann::ordered_json analysis(const Simulation& sim) const {
    nlohmann::ordered_json j;
    const auto& w = sc_.wave;
    std::optional<WaveTiming> timing;
    if (w.enabled) {
      j["target"] = {{"case", name_of(w.wave_case)},
                     {"height", w.height},
                     {"period", w.period},
                     {"depth", w.depth},
                     {"wave_number", sim.wave_maker().wave_number()},
                     {"piston_transfer_A", sim.wave_maker().transfer()}};
      timing = sim.wave_maker().timing();
    }
    const WaveAnalysis a = analyse_waves(times_, records_, sc_.gauges.points, timing, sc_.gauges.reflection_pair);
    if (a.reference_gauge) j["reference_gauge"] = *a.reference_gauge;
    auto gauges = nlohmann::ordered_json::object();
    for (const auto& g : a.gauges) {
      nlohmann::ordered_json o = {{"x", g.x},
                                  {"analysed_from", g.analysed_from},
                                  {"crossing_band", g.crossing_band},
                                  {"waves", g.waves.size()}};
      if (g.mean_height) {
        o["mean_height"] = *g.mean_height;
        o["mean_period"] = *g.mean_period;
      }
      auto heights = nlohmann::ordered_json::array();
      for (const auto& wv : g.waves)
        heights.push_back({{"start", wv.start}, {"height", wv.height}, {"period", wv.period}});
      o["zero_upcrossing"] = heights;
      if (g.ratio_to_reference) o["ratio_to_W2"] = *g.ratio_to_reference;
      gauges[g.name] = o;
    }
    j["gauges"] = gauges;
    if (a.reflection) {
      nlohmann::ordered_json refl = {{"gauges", a.reflection->gauges}};
      if (const auto& rf = a.reflection->result) {
        refl["window"] = {rf->t_from, rf->t_to};
        refl["incident_height"] = rf->incident_height;
        refl["reflected_height"] = rf->reflected_height;
        refl["coefficient"] = rf->coefficient;
      } else {
        refl["note"] = "run too short: less than one period after the ramp reached both gauges";
      }
      j["reflection"] = refl;
    }
    return j;
  }

 private:
  const Scene& sc_;
  bool has_gauges_ = false;
  std::ofstream gauges_, paddle_;
  std::vector<double> eta_, times_;
  std::vector<std::vector<double>> records_;
};

}  // namespace

/// run.json's "parallel" entry (collective): ranks, threads, and the
/// decomposition's own summary.
nlohmann::ordered_json parallel_summary(Domain& domain, int threads) {
  nlohmann::ordered_json j = {{"ranks", domain.ranks()}, {"threads", threads}};
  const nlohmann::ordered_json summary = to_json(domain.summary());
  for (const auto& [k, v] : summary.items()) j[k] = v;
  return j;
}

int run_scene(const Scene& scene, const RunOptions& opt, Domain& domain, const MpiSession& session) {
  // Rank 0 writes every file but snapshots.h5, which all ranks write.
  const bool writer = domain.rank() == 0;
  if (writer) std::filesystem::create_directories(opt.out);
  domain.barrier();
  const auto t_setup = Clock::now();
  Simulation sim(scene, domain, opt.threads > 1 ? Threading::openmp : Threading::serial);
  const double setup_s = std::chrono::duration<double>(Clock::now() - t_setup).count();

  nlohmann::ordered_json run;
  run["code_version"] = code_version();
  run["command"] = opt.command_line;
  run["started"] = utc_now();
  run["parameters"] = to_json(scene_report(scene));
  run["derived"] = to_json(derived_values(sim));
  run["parallel"] = parallel_summary(domain, opt.threads);
  run["outputs"] = {"run.json", "diagnostics.csv", "snapshots.h5", "snapshots.xdmf"};
  if (!scene.gauges.points.empty()) {
    run["outputs"].push_back("gauges.csv");
    run["outputs"].push_back("waves.json");
  }
  if (sim.has_wave_maker()) run["outputs"].push_back("paddle.csv");
  for (const auto& rec : domain.records()) run["outputs"].push_back(rec.first);
  run["warnings"] = sim.warnings();
  if (writer)
    for (const auto& w : sim.warnings()) std::cerr << "reefsph: warning: " << w << "\n";
  run["status"] = "running";
  const auto run_json = opt.out / "run.json";
  auto save_run = [&] {
    if (writer) write_atomically(run_json, run.dump(2) + "\n");
  };
  save_run();

  if (scene.settle.enabled) {
    // Before t = 0: the lattice comes to rest, then the gauges are zeroed.
    const auto ts = Clock::now();
    if (!opt.quiet && writer)
      std::cerr << "reefsph: settling for " << scene.settle.time << " s of simulated time before t = 0 ("
                << scene.settle_steps() << " steps)\n";
    long settle_steps = 0;
    try {
      settle_steps = sim.settle();
    } catch (const InstabilityError& e) {
      run["status"] = "unstable";
      run["message"] = std::string("while settling: ") + e.what();
      run["finished"] = utc_now();
      save_run();
      if (writer) std::cerr << "reefsph: " << run["message"].get<std::string>() << "\n";
      return kUnstable;
    }
    nlohmann::ordered_json zeros = nlohmann::ordered_json::object();
    const auto& z = sim.state().gauge_zero;
    for (std::size_t i = 0; i < z.size(); ++i) zeros[scene.gauges.points[i].name] = z[i];
    run["settle"] = {{"steps", settle_steps},
                     {"wall_seconds", std::chrono::duration<double>(Clock::now() - ts).count()},
                     {"gauge_zero", zeros},
                     {"eta0_zero", sim.state().eta0_zero}};
    save_run();
  }
  std::optional<DiagnosticsCsv> diag;
  if (writer) diag.emplace(opt.out / "diagnostics.csv");
  WaveRecorder waves(opt.out, scene, sim.has_wave_maker(), writer);
  const auto snapshot_writer = session.make_snapshot_writer(opt.out);
  SnapshotWriter& snaps = *snapshot_writer;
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
  auto write_diagnostics = [&] {
    const Diagnostics d = sim.diagnostics();  // collective
    if (diag) diag->write(d);
  };
  long next_snap = 0, next_diag = 0, next_gauge = 0;
  due(scene.output.snapshot_interval, next_snap);
  due(scene.output.diagnostics_interval, next_diag);
  due(scene.gauges.interval, next_gauge);
  snaps.write(sim.state());
  write_diagnostics();
  waves.write(sim);

  const bool progress = !opt.quiet && writer && isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  auto last_progress = t0;
  int code = kSuccess;
  std::string message;
  double wall = 0.0;
  try {
    sim.run_until(scene.steps(), [&](long done, long total) {
      const bool last = done == total;
      if (due(scene.output.diagnostics_interval, next_diag) || last) write_diagnostics();
      if (due(scene.gauges.interval, next_gauge)) waves.write(sim);
      if ((scene.output.snapshot_interval > 0.0 && due(scene.output.snapshot_interval, next_snap)) || last)
        snaps.write(sim.state());
      const auto now = Clock::now();
      if (progress && (now - last_progress > std::chrono::milliseconds(500) || last)) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double rate = static_cast<double>(done) / el;
        std::fprintf(stderr, "\r  t = %.4f s  %5.1f%%  %8.0f steps/s  ETA %s   ", sim.state().time,
                     100.0 * static_cast<double>(done) / static_cast<double>(total), rate,
                     duration(static_cast<double>(total - done) / rate).c_str());
      }
    });
    if (progress) std::fprintf(stderr, "\n");
  } catch (const InstabilityError& e) {
    if (progress) std::fprintf(stderr, "\n");
    code = kUnstable;
    message = e.what();
    if (writer) std::cerr << "reefsph: " << message << "\n";
  }
  wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const long steps = sim.state().step;
  const auto particles = sim.global_particles();
  run["finished"] = utc_now();
  run["status"] = code == kSuccess ? "completed" : "unstable";
  if (!message.empty()) run["message"] = message;
  run["timing"] = {{"setup_seconds", setup_s},
                   {"wall_seconds", wall},
                   {"steps", steps},
                   {"simulated_time", sim.state().time},
                   {"snapshots", snaps.count()},
                   {"particle_steps_per_second",
                    wall > 0 ? static_cast<double>(steps) * static_cast<double>(particles) / wall : 0.0}};
  run["parallel"] = parallel_summary(domain, opt.threads);
  if (writer) {
    for (const auto& [name, text] : domain.records()) write_atomically(opt.out / name, text);
    if (sim.has_wave_maker() || !scene.gauges.points.empty())
      write_atomically(opt.out / "waves.json", waves.analysis(sim).dump(2) + "\n");
  }
  save_run();
  return code;
}

}  // namespace reefsph
