/// \file resume.cpp
/// Finding a run's checkpoint and making sure the scene resumed is the
/// scene that wrote it.
#include <map>
#include <sstream>

#include "apps/run_driver.hpp"
#include "apps/scene_report.hpp"
#include "core/scene/config.hpp"

namespace reefsph {

namespace {

/// "table.key" -> the value as JSON text, for every leaf of a report
/// (arrays of tables, such as the wall lines, whole).
void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (j.is_object() && !j.empty()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
    return;
  }
  out[prefix] = j.dump();
}

/// What may change on a resume: the run's length, how often it checkpoints,
/// how it is laid out over processes (which changes no result), the
/// least-squares span of the wave analysis written at the end (which reads
/// the gauge records and changes none of them; a checkpoint older than the
/// key lacks it), and where the scene came from, as the run was given it (a
/// relative path) and as a resume opens it (absolute): the same file, whose
/// every key is compared.
bool may_differ(const std::string& key) {
  return key == "time.end" || key.rfind("output.checkpoint_", 0) == 0 || key.rfind("parallel.", 0) == 0 ||
         key == "gauges.reflection_span" || key == "scene.source";
}

/// Keys added since checkpoints were first written, each with the value
/// that behaves as the engine did before it: a checkpoint without the key
/// ran that way, so it matches a scene that has that value now.
const std::map<std::string, std::string>& added_keys() {
  static const std::map<std::string, std::string> k{{"wave.generation", "\"first-order\""},
                                                    {"scheme.pair_precision", "\"double\""}};
  return k;
}

bool behaves_as_before(const std::string& key, const std::string& value) {
  const auto it = added_keys().find(key);
  return it != added_keys().end() && it->second == value;
}

}  // namespace

ResumePoint load_resume_point(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir.string() + ": no such run folder to resume");
  std::string why;
  auto ck = read_checkpoint(dir, why);
  if (!ck) throw InputError(dir.string() + ": no checkpoint to resume from (" + why + ")");
  // Resuming from checkpoint.prev.h5 says why checkpoint.h5 was passed over.
  ResumePoint rp{std::move(*ck), {}, why};
  try {
    rp.meta = nlohmann::json::parse(rp.checkpoint.meta);
    for (const char* k : {"phase", "scene", "time_end", "intervals", "parameters", "counters", "snapshots", "files"})
      if (!rp.meta.contains(k)) throw std::runtime_error(std::string("no '") + k + "'");
  } catch (const std::exception& e) {
    throw InputError(rp.checkpoint.file.string() + ": /meta is not a run record (" + e.what() + ")");
  }
  return rp;
}

void match_resume_point(Scene& sc, Config& cfg, const ResumePoint& rp, const std::filesystem::path& dir) {
  const auto& m = rp.meta;
  // Delta-plus's pair precision became single by default on 2026-12-25: a
  // run that left the key to its default continues as its checkpoint ran,
  // in double when the checkpoint says so or is older than the key.
  if (!cfg.root().table("scheme").has("pair_precision")) {
    std::string then = "double";
    const auto& par = m.at("parameters");
    if (par.contains("scheme") && par.at("scheme").contains("pair_precision"))
      then = par.at("scheme").at("pair_precision").get<std::string>();
    if (const auto p = choice_named<PairPrecision>(then)) sc.scheme.pair_precision = *p;
  }
  const double end0 = m.at("time_end").get<double>();
  const auto& iv = m.at("intervals");
  // An interval left to its default follows time.end; a longer run keeps
  // the first run's cadence (its files continue).
  auto adopt = [&](double& v, double divisor, const char* key) {
    const double before = iv.at(key).get<double>();
    if (v == sc.time.end / divisor && before == end0 / divisor) v = before;
  };
  if (sc.time.end != end0) {
    adopt(sc.output.snapshot_interval, 50.0, "snapshot");
    adopt(sc.output.diagnostics_interval, 500.0, "diagnostics");
    adopt(sc.gauges.interval, 1000.0, "gauges");
  }
  std::map<std::string, std::string> before, now;
  flatten(m.at("parameters"), "", before);
  flatten(to_json(scene_report(sc)), "", now);
  std::ostringstream diff;
  int differences = 0;
  for (const auto& [k, v] : before) {
    if (may_differ(k)) continue;
    const auto it = now.find(k);
    const std::string n = it == now.end() ? "(absent)" : it->second;
    if (n != v && differences++ < 8) diff << "\n  " << k << ": " << v << " in the checkpoint, " << n << " now";
  }
  for (const auto& [k, v] : now)
    if (!may_differ(k) && !before.count(k) && !behaves_as_before(k, v) && differences++ < 8)
      diff << "\n  " << k << ": absent in the checkpoint, " << v << " now";
  if (differences > 0)
    throw InputError(
        dir.string() + ": the scene is not the one the checkpoint's run had (" + std::to_string(differences) +
        " resolved parameter(s) differ; a resume may change only time.end, "
        "output.checkpoint_interval, output.checkpoint_wall_interval, gauges.reflection_span and [parallel]):" +
        diff.str());
  const auto& st = rp.checkpoint.state;
  if (m.at("phase") == "run" && sc.steps() < st.step)
    throw InputError(dir.string() + ": time.end = " + toml_text(Value(sc.time.end)) + " s (" +
                     std::to_string(sc.steps()) + " steps) is before the checkpoint's step " + std::to_string(st.step) +
                     ", t = " + toml_text(Value(st.time)) + " s");
}

}  // namespace reefsph
