/// \file report.cpp
/// What the key tables say about a scene: the report of its resolved values
/// (`reefsph check`, run.json) and the scene reference (docs/scenes.md).
#include <map>
#include <stdexcept>

#include "core/scene/scene.hpp"

namespace reefsph {

namespace {
template <class S>
Report report_of(const S& p, const std::vector<Key<S>>& keys) {
  Report r;
  r.values = report_keys(p, keys);
  return r;
}
}  // namespace

Report scene_report(const Scene& s) {
  Report r;
  r.tables.emplace_back("scene", report_of(s, Scene::keys()));
  r.tables.back().second.values.emplace_back("source", s.source);
  r.tables.emplace_back("time", report_of(s.time, TimeParams::keys()));
  r.tables.emplace_back("output", report_of(s.output, OutputParams::keys()));
  r.tables.emplace_back("fluid", report_of(s.fluid, FluidParams::keys()));
  r.tables.emplace_back("particles", report_of(s.particles, ParticleParams::keys()));
  r.tables.emplace_back("scheme", report_of(s.scheme, SchemeParams::keys()));
  Report walls = report_of(s.walls, WallParams::keys());
  std::vector<Report> lines;
  for (const auto& l : s.walls.lines) lines.push_back(report_of(l, WallParams::line_keys()));
  walls.arrays.emplace_back("line", std::move(lines));
  r.tables.emplace_back("walls", std::move(walls));
  std::vector<Report> water;
  for (const auto& w : s.water) water.push_back(report_of(w, WaterRegion::keys()));
  r.arrays.emplace_back("water", std::move(water));
  if (s.domain.explicit_box()) r.tables.emplace_back("domain", report_of(s.domain, DomainParams::keys()));
  r.tables.emplace_back("limits", report_of(s.limits, LimitParams::keys()));
  if (s.wave.enabled) r.tables.emplace_back("wave", report_of(s.wave, WaveParams::keys()));
  if (s.damping.enabled) r.tables.emplace_back("damping", report_of(s.damping, DampingParams::keys()));
  if (s.settle.enabled) r.tables.emplace_back("settle", report_of(s.settle, SettleParams::keys()));
  Report gauges = report_of(s.gauges, GaugeParams::keys());
  std::vector<Report> points;
  for (const auto& g : s.gauges.points) points.push_back(report_of(g, GaugePoint::keys()));
  gauges.arrays.emplace_back("point", std::move(points));
  r.tables.emplace_back("gauges", std::move(gauges));
  r.tables.emplace_back("run", report_of(s.run, RunParams::keys()));
  r.tables.emplace_back("parallel", report_of(s.parallel, ParallelParams::keys()));
  return r;
}

namespace {

std::string markdown_table(const std::vector<KeyDoc>& rows) {
  std::string t = "| key | type | default | meaning |\n|---|---|---|---|\n";
  for (const auto& k : rows) {
    std::string type = k.type + (k.unit.empty() ? "" : ", " + k.unit);
    std::string def = k.default_text;
    if (!k.allowed.empty() && k.allowed.rfind("one of", 0) != 0) def += (def.empty() ? "" : ", ") + k.allowed;
    t += "| `" + k.name + "` | " + type + " | " + def + " | " + k.help + " |\n";
  }
  return t;
}

const std::map<std::string, std::vector<KeyDoc>>& reference_sections() {
  static const std::map<std::string, std::vector<KeyDoc>> m{
      {"scene", key_docs(Scene::keys())},
      {"time", key_docs(TimeParams::keys())},
      {"output", key_docs(OutputParams::keys())},
      {"fluid", key_docs(FluidParams::keys())},
      {"particles", key_docs(ParticleParams::keys())},
      {"scheme", key_docs(SchemeParams::keys())},
      {"walls", key_docs(WallParams::keys())},
      {"walls.line", key_docs(WallParams::line_keys())},
      {"water", key_docs(WaterRegion::keys())},
      {"domain", key_docs(DomainParams::keys())},
      {"limits", key_docs(LimitParams::keys())},
      {"wave", key_docs(WaveParams::keys())},
      {"damping", key_docs(DampingParams::keys())},
      {"settle", key_docs(SettleParams::keys())},
      {"gauges", key_docs(GaugeParams::keys())},
      {"gauges.point", key_docs(GaugePoint::keys())},
      {"run", key_docs(RunParams::keys())},
      {"parallel", key_docs(ParallelParams::keys())},
  };
  return m;
}

}  // namespace

std::string scene_reference(const std::string& tmpl) {
  std::string out;
  std::size_t pos = 0;
  std::size_t used = 0;
  while (pos < tmpl.size()) {
    auto end = tmpl.find('\n', pos);
    if (end == std::string::npos) end = tmpl.size();
    const std::string line = tmpl.substr(pos, end - pos);
    if (line.rfind("@keys ", 0) == 0 && line.size() > 7 && line.back() == '@') {
      const std::string name = line.substr(6, line.size() - 7);
      const auto& sections = reference_sections();
      const auto it = sections.find(name);
      if (it == sections.end()) throw std::invalid_argument("scene reference template: no section '" + name + "'");
      out += markdown_table(it->second);
      ++used;
    } else {
      out += line + "\n";
    }
    pos = end + 1;
  }
  if (used != reference_sections().size())
    throw std::invalid_argument("scene reference template: " + std::to_string(used) + " @keys lines for " +
                                std::to_string(reference_sections().size()) + " sections");
  return out;
}

}  // namespace reefsph
