/// \file keys.cpp
#include "core/scene/keys.hpp"

#include <charconv>
#include <cmath>

namespace reefsph {

namespace {

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;  // shortest exact form
  std::string s(buf, end);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // a TOML float needs one
  return s;
}

std::string quoted(const std::string& v) {
  std::string s = "\"";
  for (const char c : v) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (c == '\n') {
      s += "\\n";
    } else if (c == '\t') {
      s += "\\t";
    } else {
      s += c;
    }
  }
  return s + "\"";
}

std::string point_text(const Vec2& p) {
  std::string s = "[";
  s += number_text(p.x());
  s += ", ";
  s += number_text(p.y());
  s += "]";
  return s;
}

}  // namespace

std::string toml_text(const Value& v) {
  struct Visit {
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return number_text(d); }
    std::string operator()(const std::string& s) const { return quoted(s); }
    std::string operator()(const Vec2& p) const { return point_text(p); }
    std::string operator()(const std::vector<Vec2>& ps) const {
      std::string s = "[";
      for (std::size_t i = 0; i < ps.size(); ++i) {
        if (i) s += ", ";
        s += point_text(ps[i]);
      }
      return s + "]";
    }
    std::string operator()(const std::vector<long>& is) const {
      std::string s = "[";
      for (std::size_t i = 0; i < is.size(); ++i) {
        if (i) s += ", ";
        s += std::to_string(is[i]);
      }
      return s + "]";
    }
    std::string operator()(const std::vector<std::string>& ss) const {
      std::string s = "[";
      for (std::size_t i = 0; i < ss.size(); ++i) {
        if (i) s += ", ";
        s += quoted(ss[i]);
      }
      return s + "]";
    }
  };
  return std::visit(Visit{}, v);
}

std::string toml_text(const Report& r, const std::string& prefix) {
  std::string out;
  for (const auto& [k, v] : r.values) out += k + " = " + toml_text(v) + "\n";
  auto dotted = [&](const std::string& k) { return prefix.empty() ? k : prefix + "." + k; };
  for (const auto& [k, t] : r.tables) {
    const std::string name = dotted(k);
    if (!out.empty()) out += "\n";
    out += "[";
    out += name;
    out += "]\n";
    out += toml_text(t, name);
  }
  for (const auto& [k, list] : r.arrays) {
    const std::string name = dotted(k);
    for (const auto& t : list) {
      if (!out.empty()) out += "\n";
      out += "[[";
      out += name;
      out += "]]\n";
      out += toml_text(t, name);
    }
  }
  return out;
}

}  // namespace reefsph
