/// \file config.cpp
#include "core/scene/config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace reefsph {

std::string Range::text() const {
  std::ostringstream s;
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (!lo_inf && hi_inf) {
    s << (lo_open ? "> " : ">= ") << lo;
  } else if (lo_inf && !hi_inf) {
    s << (hi_open ? "< " : "<= ") << hi;
  } else if (!lo_inf && !hi_inf) {
    s << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  }
  return s.str();
}

std::string Range::describe() const { return "must be " + text(); }

std::string to_text(const toml::node& n) {
  std::ostringstream s;
  n.visit([&](const auto& v) { s << v; });
  return s.str();
}

Section::Section(Config& cfg, const toml::table* table, std::string path)
    : cfg_(cfg), table_(table), path_(std::move(path)) {}

const toml::node* Section::node(const std::string& key) const {
  if (!table_) return nullptr;
  return table_->get(key);
}

bool Section::has(const std::string& key) const { return node(key) != nullptr; }

void Section::fail(const std::string& key, const std::string& why) const {
  const toml::node* n = node(key);
  std::string msg = cfg_.where(full(key), n) + ": " + full(key);
  if (n) msg += " = " + to_text(*n);
  throw InputError(msg + ": " + why);
}

double Section::real(const std::string& key, std::optional<double> def, Range range) {
  const toml::node* n = node(key);
  cfg_.mark_used(full(key));
  double v;
  if (!n) {
    if (!def) fail(key, "required key is missing (a number)");
    return *def;
  }
  if (n->is_floating_point()) {
    v = n->as_floating_point()->get();
  } else if (n->is_integer()) {
    v = static_cast<double>(n->as_integer()->get());
  } else {
    fail(key, "expected a number");
  }
  if (!std::isfinite(v)) fail(key, "must be finite");
  if (!range.contains(v)) fail(key, range.describe());
  return v;
}

std::optional<double> Section::real_or_auto(const std::string& key, std::optional<double> def, Range range) {
  const toml::node* n = node(key);
  if (n && n->is_string()) {
    cfg_.mark_used(full(key));
    if (n->as_string()->get() != "auto") fail(key, "expected a number or \"auto\"");
    return std::nullopt;
  }
  return real(key, def, range);
}

long Section::integer(const std::string& key, std::optional<long> def, Range range) {
  const toml::node* n = node(key);
  cfg_.mark_used(full(key));
  if (!n) {
    if (!def) fail(key, "required key is missing (an integer)");
    return *def;
  }
  if (!n->is_integer()) fail(key, "expected an integer");
  const long v = static_cast<long>(n->as_integer()->get());
  if (!range.contains(static_cast<double>(v))) fail(key, range.describe());
  return v;
}

bool Section::boolean(const std::string& key, std::optional<bool> def) {
  const toml::node* n = node(key);
  cfg_.mark_used(full(key));
  if (!n) {
    if (!def) fail(key, "required key is missing (true or false)");
    return *def;
  }
  if (!n->is_boolean()) fail(key, "expected true or false");
  return n->as_boolean()->get();
}

std::string Section::text(const std::string& key, std::optional<std::string> def,
                          const std::vector<std::string>& choices) {
  const toml::node* n = node(key);
  cfg_.mark_used(full(key));
  std::string v;
  if (!n) {
    if (!def) fail(key, "required key is missing (a string)");
    v = *def;
  } else {
    if (!n->is_string()) fail(key, "expected a string");
    v = n->as_string()->get();
  }
  if (!choices.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& c : choices) {
      ok = ok || c == v;
      list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
    }
    if (!ok) fail(key, "must be one of " + list);
  }
  return v;
}

namespace {
bool read_xy(const toml::node& n, Vec2& out) {
  const auto* a = n.as_array();
  if (!a || a->size() != 2) return false;
  for (int d = 0; d < 2; ++d) {
    const auto& e = (*a)[static_cast<std::size_t>(d)];
    if (e.is_floating_point()) {
      out[d] = e.as_floating_point()->get();
    } else if (e.is_integer()) {
      out[d] = static_cast<double>(e.as_integer()->get());
    } else {
      return false;
    }
    if (!std::isfinite(out[d])) return false;
  }
  return true;
}
}  // namespace

std::vector<Vec2> Section::points(const std::string& key, std::size_t min_points) {
  const toml::node* n = node(key);
  cfg_.mark_used(full(key));
  if (!n) fail(key, "required key is missing (a list of [x, y] points, m)");
  const auto* a = n->as_array();
  if (!a) fail(key, "expected a list of [x, y] points");
  std::vector<Vec2> pts;
  for (const auto& e : *a) {
    Vec2 p;
    if (!read_xy(e, p)) fail(key, "every entry must be an [x, y] pair of numbers");
    pts.push_back(p);
  }
  if (pts.size() < min_points) fail(key, "needs at least " + std::to_string(min_points) + " points");
  return pts;
}

std::vector<std::string> Section::strings(const std::string& key) {
  const toml::node* n = node(key);
  cfg_.mark_used(full(key));
  std::vector<std::string> out;
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a) fail(key, "expected a list of strings");
  for (const auto& e : *a) {
    if (!e.is_string()) fail(key, "expected a list of strings");
    out.push_back(e.as_string()->get());
  }
  return out;
}

std::optional<Vec2> Section::point(const std::string& key) {
  const toml::node* n = node(key);
  cfg_.mark_used(full(key));
  if (!n) return std::nullopt;
  Vec2 p;
  if (!read_xy(*n, p)) fail(key, "expected an [x, y] pair of numbers");
  return p;
}

Section Section::table(const std::string& key) {
  const toml::node* n = node(key);
  if (n && !n->is_table()) fail(key, "expected a table [" + full(key) + "]");
  return Section(cfg_, n ? n->as_table() : nullptr, full(key));
}

std::vector<Section> Section::tables(const std::string& key) {
  std::vector<Section> out;
  const toml::node* n = node(key);
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a || !a->is_array_of_tables()) fail(key, "expected an array of tables [[" + full(key) + "]]");
  for (std::size_t i = 0; i < a->size(); ++i)
    out.emplace_back(cfg_, (*a)[i].as_table(), full(key) + "[" + std::to_string(i) + "]");
  return out;
}

Config Config::from_file(const std::string& path) {
  // A folder opens as an empty stream: say what it is.
  if (std::filesystem::is_directory(path))
    throw InputError(path + ": is a folder, not a scene file (a run's folder is continued with `reefsph resume " +
                     path + "`)");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read scene file");
  return from_string(ss.str(), path);
}

Config Config::from_string(const std::string& text, const std::string& source) {
  Config c;
  c.source_ = source;
  try {
    c.root_ = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(s.str());
  }
  return c;
}

void Config::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected KEY=VALUE with a dotted key, e.g. particles.dp=0.005");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  // Walk/create the tables of the dotted path.
  toml::table* t = &root_;
  std::size_t pos = 0;
  std::string part;
  while (true) {
    const auto dot = key.find('.', pos);
    part = key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    if (part.empty()) throw InputError("--set " + assignment + ": empty part in key '" + key + "'");
    if (dot == std::string::npos) break;
    toml::node* n = t->get(part);
    if (!n) {
      t->insert(part, toml::table{});
      n = t->get(part);
    }
    if (!n->is_table()) throw InputError("--set " + assignment + ": '" + key.substr(0, dot) + "' is not a table");
    t = n->as_table();
    pos = dot + 1;
  }
  t->insert_or_assign(part, *parsed.get("v"));
  overrides_[key] = "--set " + assignment;
}

std::string Config::where(const std::string& dotted, const toml::node* n) const {
  if (auto it = overrides_.find(dotted); it != overrides_.end()) return it->second;
  if (n && n->source().begin.line > 0) return source_ + ":" + std::to_string(n->source().begin.line);
  return source_;
}

namespace {
void collect_unused(const toml::table& t, const std::string& prefix, const std::set<std::string>& used,
                    const Config& cfg) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      collect_unused(*sub, key, used, cfg);
    } else if (const auto* arr = v.as_array(); arr && arr->is_array_of_tables() && !arr->empty()) {
      for (std::size_t i = 0; i < arr->size(); ++i)
        collect_unused(*(*arr)[i].as_table(), key + "[" + std::to_string(i) + "]", used, cfg);
    } else if (!used.count(key)) {
      throw InputError(cfg.where(key, &v) + ": " + key + " = " + to_text(v) +
                       ": unknown key (see docs/scenes.md for the scene reference)");
    }
  }
}
}  // namespace

void Config::check_all_used() const { collect_unused(root_, "", used_, *this); }

}  // namespace reefsph
