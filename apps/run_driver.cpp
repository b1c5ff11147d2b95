/// \file run_driver.cpp
#include "apps/run_driver.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <sstream>

#include "apps/fault_injection.hpp"
#include "apps/run_outputs.hpp"
#include "apps/scene_report.hpp"
#include "apps/stop_signals.hpp"
#include "core/run/simulation.hpp"
#include "core/waves/analysis.hpp"
#include "parallel/checkpoint.hpp"
#include "parallel/mpi_session.hpp"
#include "parallel/snapshot_writer.hpp"

namespace reefsph {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A stop asked for by a signal or by a limit of this invocation.
struct StopRequested {
  std::string reason;
};

/// The output folder of a new run: a previous run's files are refused, or
/// with `force` removed (its checkpoints too: a later resume must never
/// find a stale one).
void clear_previous_run(const fs::path& dir, bool force, bool writer, Domain& domain) {
  const bool previous =
      fs::exists(dir / "run.json") || fs::exists(dir / "checkpoint.h5") || fs::exists(dir / "checkpoint.prev.h5");
  if (!previous) return;
  if (!force)
    throw InputError(dir.string() + " holds a previous run (run.json or a checkpoint): `--force` overwrites it, " +
                     "`reefsph resume " + dir.string() + "` continues it");
  domain.barrier();  // every rank has looked before rank 0 removes
  if (writer) {
    std::vector<std::string> names{"run.json",          "diagnostics.csv",    "gauges.csv",     "paddle.csv",
                                   "waves.json",        "snapshots.h5",       "snapshots.xdmf", "checkpoint.h5",
                                   "checkpoint.h5.tmp", "checkpoint.prev.h5", "unstable.h5",    "unstable.xdmf"};
    try {
      std::ifstream in(dir / "run.json");
      const auto previous_run = nlohmann::json::parse(in);  // kept alive for the loop over one of its members
      for (const auto& o : previous_run.at("outputs")) names.push_back(o.get<std::string>());
    } catch (const std::exception&) {
      // No readable list: the names above.
    }
    std::error_code ec;
    for (const auto& n : names)
      if (n.find('/') == std::string::npos) fs::remove(dir / n, ec);
  }
  domain.barrier();
}

/// run.json's "parallel" entry (collective): ranks, threads, and the
/// decomposition's own summary.
nlohmann::ordered_json parallel_summary(Domain& domain, int threads) {
  nlohmann::ordered_json j = {{"ranks", domain.ranks()}, {"threads", threads}};
  const nlohmann::ordered_json summary = to_json(domain.summary());
  for (const auto& [k, v] : summary.items()) j[k] = v;
  return j;
}

class RunDriver {
 public:
  RunDriver(const Scene& sc, const RunOptions& opt, Domain& domain, const MpiSession& session, ResumePoint* resume)
      : sc_(sc), opt_(opt), domain_(domain), session_(session), resume_(resume), writer_(domain.rank() == 0) {}

  /// The run; a failure to write (a full disk, a folder gone) is recorded
  /// in run.json where it still can be and rethrown naming the checkpoint
  /// the run can resume from.
  int run() {
    try {
      return run_steps();
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      std::string m = e.what();
      if (last_checkpoint_step_ >= 0)
        m += "; the last checkpoint (step " + std::to_string(last_checkpoint_step_) +
             ", t = " + toml_text(Value(last_checkpoint_time_)) + " s) is complete: `reefsph resume " +
             opt_.out.string() + "` continues the run once the cause is fixed";
      try {
        run_["status"] = "failed";
        run_["message"] = m;
        run_["finished"] = utc_now();
        save_run();
      } catch (const std::exception&) {
        // run.json cannot be written either (a full disk): the message
        // still reaches stderr.
      }
      throw std::runtime_error(m);
    }
  }

 private:
  int run_steps();
  const Scene& sc_;
  const RunOptions& opt_;
  Domain& domain_;
  const MpiSession& session_;
  ResumePoint* resume_;
  const bool writer_;  // rank 0 writes every file but snapshots.h5 and the checkpoints, which all ranks write
  std::unique_ptr<Simulation> sim_;
  nlohmann::ordered_json run_;
  nlohmann::ordered_json parameters_;  // the resolved scene, as run.json and every checkpoint record it
  std::optional<DiagnosticsCsv> diag_;
  std::unique_ptr<WaveRecorder> waves_;
  std::unique_ptr<SnapshotWriter> snaps_;
  std::unique_ptr<CheckpointWriter> checkpoints_;
  std::optional<RecordFiles> records_;  // rank 0's
  long next_snap_ = 0, next_diag_ = 0, next_gauge_ = 0, next_checkpoint_ = 0;
  long steps_taken_ = 0;      // by this invocation, settling included
  double wall_before_ = 0.0;  // run-proper wall seconds of earlier invocations
  double settle_wall_before_ = 0.0;
  Clock::time_point started_ = Clock::now(), last_checkpoint_ = Clock::now(), run_started_ = Clock::now();
  bool in_run_ = false;
  InjectedFault fault_;
  long last_checkpoint_step_ = -1;  // none written by this invocation
  double last_checkpoint_time_ = 0.0;

  void save_run() {
    if (writer_) write_atomically(opt_.out / "run.json", run_.dump(2) + "\n");
  }
  /// Output times are multiples of the intervals, taken at the first step
  /// at or after them (within half a step).
  bool due(double interval, long& next) const {
    if (interval <= 0.0) return true;
    const double t = sim_->state().time + 0.5 * sim_->dt();
    if (t < static_cast<double>(next) * interval) return false;
    while (t >= static_cast<double>(next) * interval) ++next;
    return true;
  }
  void write_diagnostics() {
    const Diagnostics d = sim_->diagnostics();  // collective
    if (diag_) diag_->write(d);
  }
  double run_wall() const { return wall_before_ + (in_run_ ? seconds_since(run_started_) : 0.0); }
  void start_run_json();
  void checkpoint(const char* phase);
  /// After every step (collective): a stop by signal or limit, or a
  /// checkpoint by the clock, agreed on by every rank.
  void after_any_step(const char* phase, bool checkpoint_due_by_time);
  int stopped(const StopRequested& s);
  int unstable(const InstabilityError& e, const char* when);
  /// unstable.h5 (collective).
  void write_unstable_state();
};

void RunDriver::start_run_json() {
  const bool fresh = resume_ == nullptr;
  parameters_ = to_json(scene_report(sc_));
  if (!fresh) {
    try {
      std::ifstream in(opt_.out / "run.json");
      run_ = nlohmann::ordered_json::parse(in);
    } catch (const std::exception&) {
      run_ = nlohmann::ordered_json::object();
    }
  }
  if (fresh || !run_.contains("parameters")) {
    run_["code_version"] = code_version();
    run_["command"] = opt_.command_line;
    run_["started"] = utc_now();
    run_["parameters"] = parameters_;
    run_["derived"] = to_json(derived_values(*sim_));
    run_["outputs"] = {"run.json", "diagnostics.csv", "snapshots.h5", "snapshots.xdmf", "checkpoint.h5"};
    if (!sc_.gauges.points.empty()) {
      run_["outputs"].push_back("gauges.csv");
      run_["outputs"].push_back("waves.json");
    }
    if (sim_->has_wave_maker()) run_["outputs"].push_back("paddle.csv");
    for (const auto& rec : domain_.records()) run_["outputs"].push_back(rec.first);
    run_["warnings"] = sim_->warnings();
  }
  if (!fresh) {
    const auto& ck = resume_->checkpoint;
    run_["parameters"]["time"]["end"] = sc_.time.end;
    run_["derived"]["steps"] = sc_.steps();
    run_["resumed"].push_back({{"at", utc_now()},
                               {"command", opt_.command_line},
                               {"code_version", code_version()},
                               {"checkpoint", ck.file.filename().string()},
                               {"phase", resume_->meta.at("phase")},
                               {"step", ck.state.step},
                               {"time", ck.state.time}});
    if (!resume_->skipped.empty()) run_["resumed"].back()["skipped"] = resume_->skipped;
    run_.erase("message");
    run_.erase("finished");
  }
  run_["parallel"] = parallel_summary(domain_, opt_.threads);
  run_["status"] = "running";
  save_run();
}

void RunDriver::checkpoint(const char* phase) {
  sim_->check_health();  // a checkpoint holds nothing non-finite
  nlohmann::ordered_json m;
  m["format"] = 1;
  m["code_version"] = code_version();
  m["written"] = utc_now();
  m["phase"] = phase;
  m["scene"] = {{"argument", opt_.scene_argument}, {"sets", opt_.sets}};
  m["time_end"] = sc_.time.end;
  m["intervals"] = {{"snapshot", sc_.output.snapshot_interval},
                    {"diagnostics", sc_.output.diagnostics_interval},
                    {"gauges", sc_.gauges.interval}};
  m["parameters"] = parameters_;
  m["counters"] = {
      {"snapshot", next_snap_}, {"diagnostics", next_diag_}, {"gauges", next_gauge_}, {"checkpoint", next_checkpoint_}};
  m["snapshots"] = snaps_ ? snaps_->count() : 0;
  FileSizes sizes;
  if (diag_) sizes["diagnostics.csv"] = diag_->size();
  if (waves_) waves_->sizes(sizes);
  if (records_) records_->write(domain_, &sizes);
  m["files"] = sizes;
  m["wall_seconds"] = run_wall();
  m["settle_wall_seconds"] = settle_wall_before_ + (in_run_ ? 0.0 : seconds_since(started_));
  static const std::vector<double> none;
  static const std::vector<std::vector<double>> no_records;
  checkpoints_->write(sim_->state(), m.dump(), waves_ ? waves_->times() : none,
                      waves_ ? waves_->records() : no_records);
  last_checkpoint_ = Clock::now();
  last_checkpoint_step_ = sim_->state().step;
  last_checkpoint_time_ = sim_->state().time;
}

void RunDriver::after_any_step(const char* phase, bool checkpoint_due_by_time) {
  ++steps_taken_;
  // The step limit is the same on every rank; a signal and the clocks (rank
  // 0's) are summed over the ranks every kPoll steps, so that all act at the
  // same step: [signal, clock checkpoint, wall-time limit].
  const bool limit = opt_.stop_after_steps > 0 && steps_taken_ >= opt_.stop_after_steps;
  double ask[3] = {0.0, 0.0, limit ? 1.0 : 0.0};
  constexpr long kPoll = 10;
  const bool many = domain_.ranks() > 1;
  if (!many || steps_taken_ % kPoll == 0) {
    ask[0] = stop_signal() != 0 ? 1.0 : 0.0;
    if (writer_) {
      const double every = sc_.output.checkpoint_wall_interval;
      ask[1] = every > 0.0 && seconds_since(last_checkpoint_) >= every ? 1.0 : 0.0;
      if (opt_.max_wall_seconds > 0.0 && seconds_since(started_) >= opt_.max_wall_seconds) ask[2] = 1.0;
    } else {
      ask[2] = 0.0;  // rank 0 speaks for the limits, the step limit included
    }
    if (many) domain_.sum(std::span<double>(ask, 3));
  }
  const bool stop = ask[0] > 0.0 || ask[2] > 0.0;
  if (stop || ask[1] > 0.0 || checkpoint_due_by_time) checkpoint(phase);
  if (!stop) return;
  std::string why;
  if (ask[0] > 0.0) {
    const int s = stop_signal();
    why = domain_.first_text(s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : s ? "a signal" : "");
  } else {
    why = limit ? "--stop-after-steps " + std::to_string(opt_.stop_after_steps)
                : "--max-wall-time " + toml_text(Value(opt_.max_wall_seconds)) + " s";
  }
  throw StopRequested{why};
}

int RunDriver::stopped(const StopRequested& s) {
  const auto& st = sim_->state();
  std::ostringstream m;
  m << "stopped by " << s.reason << (in_run_ ? "" : " while settling") << " at step " << st.step << ", t = " << st.time
    << " s, with a checkpoint: `reefsph resume " << opt_.out.string() << "` continues the run";
  run_["status"] = "stopped";
  run_["message"] = m.str();
  run_["finished"] = utc_now();
  save_run();
  if (writer_) std::cerr << "\nreefsph: " << m.str() << "\n";
  return kStopped;
}

void RunDriver::write_unstable_state() {
  // The state the run stopped in, for inspection, beside the results (which
  // the health check keeps free of it): unstable.h5 and unstable.xdmf.
  try {
    session_.make_snapshot_writer(opt_.out, std::nullopt, "unstable")->write(sim_->state());
    run_["outputs"].push_back("unstable.h5");
    run_["outputs"].push_back("unstable.xdmf");
  } catch (const std::exception& w) {
    run_["unstable_state_error"] = w.what();
  }
}

int RunDriver::unstable(const InstabilityError& e, const char* when) {
  write_unstable_state();
  run_["status"] = "unstable";
  run_["message"] = std::string(when) + e.what();
  run_["finished"] = utc_now();
  save_run();
  if (writer_) std::cerr << "reefsph: " << run_["message"].get<std::string>() << "\n";
  return kUnstable;
}

int RunDriver::run_steps() {
  fault_ = InjectedFault::from_environment();
  const bool fresh = resume_ == nullptr;
  const std::string phase0 = fresh ? "settle" : resume_->meta.at("phase").get<std::string>();
  if (!fresh && phase0 == "run" && resume_->checkpoint.state.step >= sc_.steps()) {
    if (writer_)
      std::cerr << "reefsph: " << opt_.out.string() << ": the run is complete (t = " << resume_->checkpoint.state.time
                << " s, time.end = " << sc_.time.end << " s): nothing to resume; --set time.end=... extends it\n";
    return kSuccess;
  }
  if (writer_) fs::create_directories(opt_.out);
  if (fresh) clear_previous_run(opt_.out, opt_.force, writer_, domain_);
  domain_.barrier();
  if (!fresh) {
    wall_before_ = resume_->meta.value("wall_seconds", 0.0);
    settle_wall_before_ = resume_->meta.value("settle_wall_seconds", 0.0);
  }
  // The decomposition's records (balance.csv) carry the phase and its step.
  const bool settle_now = sc_.settle.enabled && phase0 == "settle";
  domain_.set_phase(settle_now ? "settle" : "run", fresh ? 0 : resume_->checkpoint.state.step);
  if (writer_) {
    const FileSizes files = fresh ? FileSizes{} : resume_->meta.at("files").get<FileSizes>();
    records_.emplace(opt_.out, domain_, fresh ? nullptr : &files);
  }
  const auto t_setup = Clock::now();
  sim_ = std::make_unique<Simulation>(sc_, domain_, opt_.threads > 1 ? Threading::openmp : Threading::serial,
                                      fresh ? nullptr : &resume_->checkpoint.state);
  const double setup_s = seconds_since(t_setup);
  start_run_json();
  if (writer_ && fresh)
    for (const auto& w : sim_->warnings()) std::cerr << "reefsph: warning: " << w << "\n";
  if (writer_ && !fresh && !resume_->skipped.empty())
    std::cerr << "reefsph: warning: resuming from " << resume_->checkpoint.file.string() << ": " << resume_->skipped
              << "\n";
  checkpoints_ = session_.make_checkpoint_writer(opt_.out);
  install_stop_signals();
  started_ = last_checkpoint_ = Clock::now();

  if (settle_now) {
    // Before t = 0: the lattice comes to rest, then the gauges are zeroed.
    if (!opt_.quiet && writer_)
      std::cerr << "reefsph: settling for " << sc_.settle.time << " s of simulated time before t = 0 ("
                << sc_.settle_steps() << " steps)\n";
    try {
      // Checkpoints by simulated time on the settling's own clock (0 to
      // settle.time), at the step whose [t - dt/2, t + dt/2) holds a multiple
      // of the interval: no counter, so a resumed settling keeps the schedule.
      sim_->settle([&] {
        const double every = sc_.output.checkpoint_interval, t = sim_->state().time, half = 0.5 * sim_->dt();
        after_any_step("settle", every > 0.0 && std::floor((t + half) / every) > std::floor((t - half) / every));
      });
    } catch (const InstabilityError& e) {
      return unstable(e, "while settling: ");
    } catch (const StopRequested& s) {
      return stopped(s);
    }
    domain_.set_phase("run", 0);
    nlohmann::ordered_json zeros = nlohmann::ordered_json::object();
    const auto& z = sim_->state().gauge_zero;
    for (std::size_t i = 0; i < z.size(); ++i) zeros[sc_.gauges.points[i].name] = z[i];
    run_["settle"] = {{"steps", sc_.settle_steps()},
                      {"wall_seconds", settle_wall_before_ + seconds_since(started_)},
                      {"gauge_zero", zeros},
                      {"eta0_zero", sim_->state().eta0_zero}};
    save_run();
  }
  // The row files start with the run proper; a run resumed in it continues
  // them from the checkpoint's sizes and counters.
  const bool outputs_fresh = fresh || phase0 == "settle";
  FileSizes sizes;
  if (!outputs_fresh) sizes = resume_->meta.at("files").get<FileSizes>();
  if (writer_)
    diag_.emplace(opt_.out / "diagnostics.csv",
                  outputs_fresh ? std::nullopt : std::optional<std::uintmax_t>(sizes.at("diagnostics.csv")));
  waves_ =
      std::make_unique<WaveRecorder>(opt_.out, sc_, sim_->has_wave_maker(), writer_, outputs_fresh ? nullptr : &sizes);
  snaps_ = session_.make_snapshot_writer(
      opt_.out, outputs_fresh ? std::nullopt : std::optional<std::size_t>(resume_->meta.at("snapshots")));
  if (outputs_fresh) {
    due(sc_.output.snapshot_interval, next_snap_);
    due(sc_.output.diagnostics_interval, next_diag_);
    due(sc_.gauges.interval, next_gauge_);
    due(sc_.output.checkpoint_interval, next_checkpoint_);
    snaps_->write(sim_->state());
    write_diagnostics();
    waves_->write(*sim_);
  } else {
    const auto& c = resume_->meta.at("counters");
    next_snap_ = c.at("snapshot");
    next_diag_ = c.at("diagnostics");
    next_gauge_ = c.at("gauges");
    next_checkpoint_ = c.at("checkpoint");
    waves_->restore(resume_->checkpoint.gauge_times, resume_->checkpoint.gauge_records);
  }

  ProgressLine progress(!opt_.quiet && writer_ && isatty(STDERR_FILENO));
  const long first_step = sim_->state().step;
  in_run_ = true;
  run_started_ = Clock::now();
  int code = kSuccess;
  std::string message;
  try {
    sim_->run_until(sc_.steps(), [&](long done, long total) {
      const bool last = done == total;
      fault_.apply(*sim_, domain_.rank());
      const bool diag = due(sc_.output.diagnostics_interval, next_diag_);
      const bool gauge = due(sc_.gauges.interval, next_gauge_);
      const bool snap = sc_.output.snapshot_interval > 0.0 && due(sc_.output.snapshot_interval, next_snap_);
      // Between the checks every limits.check_interval steps, a step that
      // writes a row is checked first: nothing non-finite reaches a file.
      if (diag || gauge || snap || last) sim_->check_health();
      if (diag) write_diagnostics();
      if (gauge) waves_->write(*sim_);
      if (snap) snaps_->write(sim_->state());
      // The checkpoint holds the rows due by the schedule; the end's extra
      // rows follow it, so that a longer resumed run drops them.
      const bool by_time =
          last || (sc_.output.checkpoint_interval > 0.0 && due(sc_.output.checkpoint_interval, next_checkpoint_));
      after_any_step("run", by_time);
      if (last && !diag) write_diagnostics();
      if (last && !snap) snaps_->write(sim_->state());
      progress.update(done, total, sim_->state().time, sim_->state().step, sc_.steps());
    });
    progress.end();
  } catch (const InstabilityError& e) {
    progress.end();
    code = kUnstable;
    message = e.what();
    if (writer_) std::cerr << "reefsph: " << message << "\n";
    write_unstable_state();
  } catch (const StopRequested& s) {
    return stopped(s);
  }
  const double wall = seconds_since(run_started_);
  const long steps = sim_->state().step;
  const auto particles = sim_->global_particles();
  run_["finished"] = utc_now();
  run_["status"] = code == kSuccess ? "completed" : "unstable";
  if (!message.empty()) run_["message"] = message;
  const double total_wall = wall_before_ + wall;
  auto rate = [&](long n, double w) {
    return w > 0 ? static_cast<double>(n) * static_cast<double>(particles) / w : 0.0;
  };
  run_["timing"] = {{"setup_seconds", setup_s},
                    {"wall_seconds", total_wall},
                    {"steps", steps},
                    {"simulated_time", sim_->state().time},
                    {"snapshots", snaps_->count()},
                    {"particle_steps_per_second", rate(steps, total_wall)}};
  if (!fresh)
    run_["timing"]["this_invocation"] = {{"wall_seconds", wall},
                                         {"steps", steps - first_step},
                                         {"particle_steps_per_second", rate(steps - first_step, wall)}};
  run_["parallel"] = parallel_summary(domain_, opt_.threads);
  if (writer_) {
    records_->write(domain_);
    if (sim_->has_wave_maker() || !sc_.gauges.points.empty())
      write_atomically(opt_.out / "waves.json", waves_->analysis(*sim_).dump(2) + "\n");
  }
  save_run();
  return code;
}

}  // namespace

int run_scene(const Scene& scene, const RunOptions& opt, Domain& domain, const MpiSession& session,
              ResumePoint* resume) {
  RunDriver driver(scene, opt, domain, session, resume);
  return driver.run();
}

}  // namespace reefsph
