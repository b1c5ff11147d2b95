/// \file estimate.cpp
#include "apps/estimate.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string_view>

#include "apps/run_driver.hpp"
#include "apps/scene_report.hpp"
#include "core/particles/particles.hpp"
#include "core/run/domain.hpp"
#include "core/scene/scene.hpp"

namespace reefsph {

namespace {

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

/// Seconds per particle-step from one calibrated size's entries (pairs per
/// particle, seconds per particle-step): linear in the pairs per particle
/// between the two kernels measured nearest (beyond them, along the nearest
/// two). The cost is not linear over the whole range (perf/accuracy,
/// "What check predicts"), so calibrate measures the wave scenes' h = 2 dp
/// besides the paper's 1.25 and 2.5.
double cost_at_kernel(std::vector<std::pair<double, double>> pts, double h_over_dp) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
            pts.end());
  const double p = pairs_per_particle(h_over_dp);
  if (pts.size() == 1) return pts.front().second * p / pts.front().first;
  std::size_t i = 1;  // the segment [i - 1, i] holding p, or the nearest one
  while (i + 1 < pts.size() && p > pts[i].first) ++i;
  const auto& [p0, c0] = pts[i - 1];
  const auto& [p1, c1] = pts[i];
  return std::max(c0 + (c1 - c0) * (p - p0) / (p1 - p0), 0.25 * pts.front().second);
}

/// Seconds per particle-step of `scheme` at `threads`, the scene's kernel and
/// `particles`, from the calibration: at each calibrated size, linear in
/// the pairs per particle between the nearest two kernels (cost_at_kernel);
/// across sizes, linear in 1 / sqrt(particles) through the smallest and the
/// largest (the share of particles near the walls and the surface, whose
/// work is extra, falls so in a tank of fixed shape), beyond them too, but
/// never under half the largest size's cost. A calibration of one size
/// (written before sizes were recorded) gives its rate at any size. nullopt
/// when the scheme is missing. `used_threads` says which thread count's
/// entries were used.
std::optional<double> cost_per_particle_step(const nlohmann::json& cal, const std::string& scheme, int threads,
                                             double h_over_dp, double particles, int& used_threads) {
  // The entries at the largest calibrated thread count not above `threads`.
  used_threads = 0;
  for (const auto& e : cal.at("rates"))
    if (e.at("scheme") == scheme && e.at("threads").get<int>() <= threads)
      used_threads = std::max(used_threads, e.at("threads").get<int>());
  if (used_threads == 0) return std::nullopt;
  // Per calibrated size: (pairs per particle, seconds per particle-step).
  std::map<double, std::vector<std::pair<double, double>>> sizes;
  const double whole = cal.value("particles", 0.0);
  for (const auto& e : cal.at("rates"))
    if (e.at("scheme") == scheme && e.at("threads").get<int>() == used_threads)
      sizes[e.value("particles", whole)].emplace_back(pairs_per_particle(e.at("h_over_dp").get<double>()),
                                                      1.0 / e.at("particle_steps_per_second").get<double>());
  if (sizes.empty()) return std::nullopt;
  const auto& [n0, small] = *sizes.begin();
  const auto& [n1, large] = *sizes.rbegin();
  const double c0 = cost_at_kernel(small, h_over_dp);
  if (sizes.size() == 1 || n0 <= 0.0) return c0;
  const double c1 = cost_at_kernel(large, h_over_dp);
  const double x = 1.0 / std::sqrt(std::max(particles, 1.0)), x0 = 1.0 / std::sqrt(n0), x1 = 1.0 / std::sqrt(n1);
  return std::max(c1 + (c0 - c1) * (x - x1) / (x0 - x1), 0.5 * c1);
}

}  // namespace

std::string rate_key(const Scene& s) {
  std::string key = name_of(s.scheme.name);
  if (s.scheme.name != SchemeKind::conventional && s.scheme.integrator == IntegratorKind::leap_frog)
    key += "+leap-frog";
  if (s.scheme.pair_precision == PairPrecision::single) key += "+single";
  return key;
}

std::filesystem::path calibration_path() {
  if (const char* p = std::getenv("REEFSPH_CALIBRATION"); p && *p) return p;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x)
    return std::filesystem::path(x) / "reefsph" / "calibration.json";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::filesystem::path(h) / ".config" / "reefsph" / "calibration.json";
  return "reefsph-calibration.json";
}

nlohmann::json calibrate(int threads, int steps, std::ostream& log) {
  nlohmann::json cal;
  cal["code_version"] = code_version();
  cal["date"] = utc_now();
  cal["cpu"] = cpu_name();
  cal["scene"] = "reef-tank (the built-in scene, dp = 10 mm and 5 mm)";
  cal["steps"] = steps;
  cal["rates"] = nlohmann::json::array();
  std::vector<int> thread_counts{1};
  if (threads > 1) thread_counts.push_back(threads);
  // Each scheme as it runs by default, delta-plus on both integrators
  // (rate_key names them: "delta-plus" is symplectic Euler's, as in
  // calibrations written before the leap-frog became its default), and the
  // leap-frog's schemes with their pairs in double and in single precision,
  // each named (delta-plus on the leap-frog is single unless told).
  struct Variant {
    const char *name, *integrator, *precision;
  };
  const std::array<Variant, 6> schemes{{{"improved", nullptr, nullptr},
                                        {"conventional", nullptr, "double"},
                                        {"delta-plus", "symplectic-euler", nullptr},
                                        {"delta-plus", "leap-frog", "double"},
                                        {"conventional", nullptr, "single"},
                                        {"delta-plus", "leap-frog", "single"}}};
  // Two sizes, so that check can tell a production run's rate from a
  // preview's: the share of particles near the walls and the surface, whose
  // work is extra, halves with dp (one thread, delta-plus in single
  // precision, 2026-12-25: 3.19 M particle-steps/s at dp = 10 mm, 3.83 M at
  // 5 mm, 3.9-4.0 M at 2.5 mm). The finer size's stretches are a quarter as
  // many steps, the same particle-steps.
  struct Size {
    double dp;
    int steps;
  };
  const std::array<Size, 2> sizes{{{0.01, steps}, {0.005, std::max(10, steps / 4)}}};
  for (const auto& [dp, size_steps] : sizes)
    for (const auto& [name, integrator, precision] : schemes)
      for (const double h : {1.25, 2.0, 2.5})
        for (const int t : thread_counts) {
          std::vector<std::string> sets{std::string("scheme.name=") + name, "particles.h_over_dp=" + std::to_string(h),
                                        "settle.time=0.01", "particles.dp=" + std::to_string(dp)};
          if (integrator) sets.push_back(std::string("scheme.integrator=") + integrator);
          if (precision) sets.push_back(std::string("scheme.pair_precision=") + precision);
          Config cfg = open_scene("reef-tank", sets);
          const Scene sc = read_scene(cfg);
          const std::string scheme = rate_key(sc);
          omp_set_num_threads(t);
          SerialDomain domain;
          Simulation sim(sc, domain, Threading::openmp);
          for (int i = 0; i < 10; ++i) sim.step();  // the neighbour list and image slots sized
          // The median of three timed stretches: one stretch slowed by another
          // job on the machine does not set the rate.
          std::array<double, 3> rates{};
          const double n = static_cast<double>(sim.global_particles());
          for (double& rate : rates) {
            const auto t0 = std::chrono::steady_clock::now();
            for (int i = 0; i < size_steps; ++i) sim.step();
            rate = n * size_steps / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          }
          std::sort(rates.begin(), rates.end());
          const double rate = rates[1];
          log << "reefsph: calibrate: " << scheme << ", dp = " << dp << " m (" << static_cast<long>(n)
              << " particles), h = " << h << " dp, " << t << " thread(s): " << rate / 1e6 << " M particle-steps/s\n";
          if (!cal.contains("particles")) cal["particles"] = static_cast<long>(n);  // the smallest size's
          cal["rates"].push_back({{"scheme", scheme},
                                  {"h_over_dp", h},
                                  {"threads", t},
                                  {"particles", static_cast<long>(n)},
                                  {"dp", dp},
                                  {"particle_steps_per_second", rate}});
        }
  omp_set_num_threads(threads);
  return cal;
}

std::optional<MeasuredLoss> measured_loss(const std::string& scheme, double h_over_dp, double wave_height_over_dp) {
  // Flat-bed flumes with the CI flume's wave (K depth = 1.0, H/L = 0.046):
  // the long flume over ten wavelengths, the CI flume over one. The sound
  // speed is not a key: the loss does not follow it (the long flume at
  // h = 2 dp lost 1.49% per wavelength at c0 = 8 m/s and 1.67% at 12), so
  // each row names the c0 it was measured at. At H/dp = 10 the fit over ten
  // wavelengths gave -0.06%, no loss it can tell: 0.
  static const struct {
    const char* scheme;
    double h_over_dp, H_over_dp, loss;
    bool long_flume;
    const char* source;
  } table[] = {
      {"delta-plus", 2.5, 10.0, 0.0, true, "long flume, 10 wavelengths, c0 = 8 m/s (perf/waves.md)"},
      {"delta-plus+leap-frog", 2.5, 5.1, 0.0060, true,
       "long flume, 10 wavelengths, c0 = 12 m/s (perf/accuracy/README.md)"},
      {"delta-plus+leap-frog", 2.0, 5.1, 0.0146, true,
       "long flume, 10 wavelengths, c0 = 8 m/s (perf/accuracy/README.md)"},
      {"delta-plus+leap-frog+single", 2.0, 5.1, 0.0147, true,
       "long flume, 10 wavelengths, c0 = 8 m/s (perf/accuracy/README.md)"},
      {"delta-plus+leap-frog+single", 2.0, 10.0, 0.0087, true,
       "long flume, 10 wavelengths, c0 = 8 m/s (perf/accuracy/README.md)"},
      {"delta-plus", 2.5, 5.1, 0.0054, true, "long flume, 10 wavelengths, c0 = 12 m/s (perf/still-water.md)"},
      {"delta-plus", 2.0, 5.1, 0.0154, true, "long flume, 10 wavelengths, c0 = 8 m/s (perf/still-water.md)"},
      {"delta-plus", 2.0, 8.0, 0.041, false, "CI flume, 1 wavelength (perf/waves.md)"},
      {"delta-plus", 2.0, 10.0, 0.026, false, "CI flume, 1 wavelength (perf/waves.md)"},
      {"delta-plus", 1.5, 5.0, 0.055, false, "CI flume, 1 wavelength (perf/waves.md)"},
      {"delta-plus", 1.5, 8.0, 0.043, false, "CI flume, 1 wavelength (perf/README.md)"},
      {"improved", 1.5, 10.0, 0.076, true, "long flume, 10 wavelengths, c0 = 8 m/s (perf/accuracy/README.md)"},
      {"improved", 1.5, 5.1, 0.101, true, "long flume, 10 wavelengths (perf/waves.md)"},
      {"improved", 1.25, 5.1, 0.103, true, "long flume, 10 wavelengths, c0 = 12 m/s (perf/still-water.md)"},
      {"improved", 1.5, 8.0, 0.132, false, "CI flume, 1 wavelength (perf/README.md)"},
      {"improved", 1.25, 8.0, 0.21, false, "CI flume, 1 wavelength (perf/README.md)"},
      {"conventional", 1.5, 8.0, 0.218, false, "CI flume, 1 wavelength (perf/README.md)"},
      {"conventional", 1.25, 8.0, 0.12, false, "CI flume, 1 wavelength (perf/README.md)"},
  };
  // In order of trust: (1) the long flume nearest in H/dp, within a factor
  // of two; (2) the finest long flume coarser than the scene, as an upper
  // bound: the loss falls with resolution (both schemes, perf/accuracy);
  // (3) the CI flume nearest within a factor of two. Its one wavelength
  // holds the paddle's near field, so it reads high: 2.6% and 4.1% at
  // H/dp = 10 and 8 where the long flume loses 1.54% at 5.1 (h = 2 dp).
  const double two = std::log(2.0);
  auto of = [&](const auto& e, bool long_flume) {
    return scheme == e.scheme && std::abs(e.h_over_dp - h_over_dp) <= 0.05 && e.long_flume == long_flume;
  };
  auto nearest = [&](bool long_flume) {
    std::optional<MeasuredLoss> best;
    double best_d = 0.0;
    for (const auto& e : table) {
      if (!of(e, long_flume)) continue;
      const double d = std::abs(std::log(e.H_over_dp / wave_height_over_dp));
      if (d <= two && (!best || d < best_d)) {
        best = MeasuredLoss{e.loss, e.H_over_dp, e.source, false};
        best_d = d;
      }
    }
    return best;
  };
  if (auto m = nearest(true)) return m;
  std::optional<MeasuredLoss> bound;
  for (const auto& e : table)
    if (of(e, true) && e.H_over_dp < wave_height_over_dp && (!bound || e.H_over_dp > bound->wave_height_over_dp))
      bound = MeasuredLoss{e.loss, e.H_over_dp, e.source, true};
  if (bound) return bound;
  if (auto m = nearest(false)) return m;
  // Single-precision pair terms carried the long flume's wave as double did
  // (1.47% against 1.46% per wavelength): where single has no row of its
  // own, the same scheme's double rows stand for it.
  constexpr std::string_view single = "+single";
  if (scheme.ends_with(single))
    return measured_loss(scheme.substr(0, scheme.size() - single.size()), h_over_dp, wave_height_over_dp);
  return std::nullopt;
}

Estimate estimate(Simulation& sim, int threads, const std::optional<nlohmann::json>& calibration) {
  const Scene& s = sim.scene();
  Estimate e;
  auto add = [&](const char* k, Value v) { e.report.values.emplace_back(k, std::move(v)); };
  const double n = static_cast<double>(sim.global_particles());
  const long steps = s.settle_steps() + s.steps();
  const double particle_steps = n * static_cast<double>(steps);
  add("steps", steps);
  add("particle_steps", particle_steps);
  // Peak resident memory: a run's process before its particles (13 MB:
  // libraries, MPI and HDF5's archive; a run of 925 particles peaks at
  // 13.3), the particles' columns and the cells as one process touches them
  // (Simulation::resident_bytes), the recorded pairs and wall images
  // (pair_and_image_bytes_per_particle), and 8 bytes per particle of
  // scratch (the walls' cell lists, buffers). Measured with /usr/bin/time
  // (perf/speed.md, 2026-12-25), this model in brackets: delta-plus in
  // single precision at 287,714 particles 58.0 MB (57.3), at 1,151,621
  // 183.1 (190.0); the model reads the wall images' 25 bytes a particle at
  // every size, where they scale with the walls' length, not the water's
  // area. Before the pressure and the masses left their columns and the
  // walls' lists their second start arrays, with 12 bytes of scratch: 62.0
  // MB (61.9) and 199.6 (208.4). Before the images' slots became bits and
  // the lattice's lists left the set-up's peak, with 20 bytes of
  // scratch and the process at 19 MB (pairs in double): at 287,714
  // delta-plus at h = 2 dp 80.5 MB (81.7), at 2.5 dp 82.6 (81.2), improved
  // at 1.5 dp 75.9 (75.5), conventional at 1.5 dp 61.4 (61.7); at 1,151,621
  // delta-plus at 2 dp 268.0 (269.7), improved at 1.5 dp 245.6 (244.8).
  const double bytes =
      13e6 + static_cast<double>(sim.resident_bytes()) + n * (8.0 + pair_and_image_bytes_per_particle(s));
  add("memory_bytes", static_cast<long>(bytes));
  add("threads", static_cast<long>(threads));
  const std::string scheme = rate_key(s);
  if (!calibration) {
    e.warnings.push_back("no calibration at " + calibration_path().string() +
                         ": `reefsph calibrate` measures this machine (a few minutes) so that check can predict the "
                         "wall time");
  } else {
    int used = 0;
    const auto cost = cost_per_particle_step(*calibration, scheme, threads, s.particles.h_over_dp, n, used);
    if (!cost) {
      e.warnings.push_back("the calibration has no rate for " + scheme + " at " + std::to_string(threads) +
                           " thread(s) or fewer: run `reefsph calibrate` again");
    } else {
      add("particle_steps_per_second", 1.0 / *cost);
      add("wall_seconds", particle_steps * *cost);
      add("wall_hours", particle_steps * *cost / 3600.0);
      add("calibration", calibration_path().string() + " (" + calibration->value("date", std::string("?")) + ", " +
                             calibration->value("cpu", std::string("?")) + ", " + std::to_string(used) + " thread(s))");
      if (used < threads)
        e.warnings.push_back("the calibration's rates are for " + std::to_string(used) + " thread(s), not " +
                             std::to_string(threads) + ": the wall time is overestimated");
    }
  }
  if (sim.has_wave_maker()) {
    const double L = 2.0 * std::numbers::pi / sim.wave_maker().wave_number();
    const double H_dp = s.wave.height / s.particles.dp;
    add("wave_height_over_dp", H_dp);
    add("particles_per_wavelength", L / s.particles.dp);
    // Ursell number H L^2 / h^3: past 8 pi^2 / 3 (about 26) Stokes' bound
    // harmonic exceeds a quarter of the first in shallow water, where the
    // second order that the second-order paddle makes no longer holds.
    const double ursell = s.wave.height * L * L / (s.wave.depth * s.wave.depth * s.wave.depth);
    add("ursell_number", ursell);
    if (s.wave.generation == WaveGeneration::second_order && ursell > 8.0 * std::numbers::pi * std::numbers::pi / 3.0) {
      std::ostringstream w;
      w << "wave.generation = \"second-order\" with an Ursell number H L^2 / h^3 = " << ursell
        << ", past 8 pi^2 / 3 = 26.3: Stokes' second order, which Madsen's paddle motion makes, no longer holds "
           "(the bound harmonic passes a quarter of the first)";
      e.warnings.push_back(w.str());
    }
    double last = -std::numeric_limits<double>::infinity();
    for (const auto& g : s.gauges.points)
      if (!g.on_paddle) last = std::max(last, g.x);
    const double x0 = sim.wave_maker().timing().paddle_x;
    if (std::isfinite(last) && last > x0) {
      const double travel = (last - x0) / L;
      add("wavelengths_to_last_gauge", travel);
      if (const auto m = measured_loss(scheme, s.particles.h_over_dp, H_dp)) {
        const double left = std::pow(1.0 - m->loss_per_wavelength, travel);
        add("measured_loss_per_wavelength", m->loss_per_wavelength);
        add("measured_at_wave_height_over_dp", m->wave_height_over_dp);
        add("measured_in", std::string(m->source));
        add("measured_loss_is_upper_bound", m->upper_bound);
        add("height_left_at_last_gauge", left);
        if (left < 0.95) {
          std::ostringstream w;
          w << "the wave is predicted to lose " << (m->upper_bound ? "up to " : "") << std::lround(100.0 * (1.0 - left))
            << "% of its height before the "
            << "last gauge (" << travel << " wavelengths at " << 100.0 * m->loss_per_wavelength << "% per "
            << "wavelength, measured with " << scheme << " at h = " << s.particles.h_over_dp
            << " dp, H/dp = " << m->wave_height_over_dp << (m->upper_bound ? ", coarser than this scene" : "") << ")";
          e.warnings.push_back(w.str());
        }
      } else {
        e.warnings.push_back(
            "no measured wave height loss for " + scheme + " at h = " + std::to_string(s.particles.h_over_dp) +
            " dp near H/dp = " + std::to_string(H_dp) + ": the loss before the last gauge is not predicted");
      }
    }
  }
  return e;
}

}  // namespace reefsph
