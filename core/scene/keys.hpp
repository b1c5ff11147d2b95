/// \file keys.hpp
/// One declaration per scene key. Each section of a scene file has a table
/// of Key entries, one per key: its name, the member of the section's struct
/// it fills, its default, its allowed range, its unit and its help text.
/// That table alone drives
///   - reading and validating the key (read_keys),
///   - the report of its resolved value (`reefsph check`, run.json: report),
///   - its row in the scene reference, docs/scenes.md (generated from the
///     tables by scene_reference(), with a test that the file is current).
/// Choices (scheme.name, run.loop, ...) are enums parsed once, here, from
/// the names in their Choices<E> list.
#pragma once

#include <array>
#include <concepts>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/scene/config.hpp"

namespace reefsph {

/// A resolved value, as reported. monostate: an optional key that is absent.
using Value = std::variant<std::monostate, bool, long, double, std::string, Vec2, std::vector<Vec2>,
                           std::vector<std::string>, std::vector<long>>;

/// TOML text of a value: numbers in their shortest exact form (a float
/// always with a '.' or an exponent), strings quoted, points as [x, y].
std::string toml_text(const Value& v);

/// One named value of an enumerated key.
template <class E>
struct Choice {
  E value;
  const char* name;  // as written in a scene file
  const char* help;  // for the reference
};

/// Specialise for every enumerated key type with
/// `static constexpr std::array list{Choice<E>{...}, ...};`.
template <class E>
struct Choices;

/// The scene-file name of a choice.
template <class E>
const char* name_of(E e) {
  for (const auto& c : Choices<E>::list)
    if (c.value == e) return c.name;
  return "?";
}

/// The choice a scene-file name names, nullopt for none.
template <class E>
std::optional<E> choice_named(std::string_view name) {
  for (const auto& c : Choices<E>::list)
    if (name == c.name) return c.value;
  return std::nullopt;
}

/// Marks a key without a default.
struct RequiredTag {};
inline constexpr RequiredTag required{};

/// A key's default: a fixed value, required, or derived from keys read
/// before it (or from the scene, when the section's reader sets the member
/// before reading the table). `text` is what the reference shows.
template <class T, class S>
struct Default {
  std::optional<T> value;
  std::function<std::optional<T>(const S&)> derive;
  bool preset = false;  // the member's value on entry is the default
  std::string text;

  Default(RequiredTag) : text("**required**") {}
  template <class U>
  requires std::convertible_to<U, T> Default(U&& v) : value(T(std::forward<U>(v))) {}
  /// Computed from the keys above it in the table; nullopt = required here.
  static Default derived(std::string text, std::function<std::optional<T>(const S&)> fn) {
    Default d(required);
    d.derive = std::move(fn);
    d.text = std::move(text);
    return d;
  }
  /// Set by the section's reader before the table is read (it depends on
  /// other sections, e.g. output intervals on time.end).
  static Default from_scene(std::string text) {
    Default d(required);
    d.preset = true;
    d.text = std::move(text);
    return d;
  }
  std::optional<T> resolve(const S& s, const T& current) const {
    if (preset) return current;
    if (derive) return derive(s);
    return value;
  }
};

/// What the reference says of a key: its row in docs/scenes.md.
struct KeyDoc {
  std::string name;
  std::string type;          // number, integer, bool, string, [x, y], ...
  std::string unit;          // SI unit; empty when dimensionless
  std::string default_text;  // as the reference shows it
  std::string allowed;       // range or choices; empty when any value is allowed
  std::string help;
};

/// One key of section struct S: its reference row, and how to read it into
/// S and report its value from S.
template <class S>
struct Key {
  KeyDoc doc;
  std::function<void(Section&, S&)> read;
  std::function<Value(const S&)> value;
};

namespace keys_detail {
template <class T, class S>
std::string default_text(const Default<T, S>& d) {
  if (!d.text.empty()) return d.text;
  if (!d.value) return "";
  // Appended rather than "literal" + string: GCC 12 warns falsely
  // (-Wrestrict) on that form where it inlines it.
  std::string out = "`";
  if constexpr (std::is_enum_v<T>) {
    out += '"';
    out += name_of(*d.value);
    out += '"';
  } else {
    out += toml_text(Value(*d.value));
  }
  out += '`';
  return out;
}
}  // namespace keys_detail

template <class S>
Key<S> number(std::string name, double S::*m, Default<double, S> def, Range range, std::string unit, std::string help) {
  Key<S> k{{name, "number", std::move(unit), keys_detail::default_text(def), range.text(), std::move(help)}, {}, {}};
  k.read = [=](Section& s, S& p) { p.*m = s.real(name, def.resolve(p, p.*m), range); };
  k.value = [m](const S& p) { return Value(p.*m); };
  return k;
}

/// A number that the scene may also give as "auto": `is_auto` is then set
/// and the scene reader derives the value (it reports the derived number).
template <class S>
Key<S> number_or_auto(std::string name, double S::*m, bool S::*is_auto, Default<double, S> def, Range range,
                      std::string unit, std::string help) {
  Key<S> k{
      {name, "number or `\"auto\"`", std::move(unit), keys_detail::default_text(def), range.text(), std::move(help)},
      {},
      {}};
  k.read = [=](Section& s, S& p) {
    // A default of "auto" set by the section's reader: kept when the key is absent.
    if (def.preset && p.*is_auto && !s.has(name)) return;
    const auto v = s.real_or_auto(name, def.resolve(p, p.*m), range);
    p.*is_auto = !v;
    p.*m = v ? *v : 0.0;
  };
  k.value = [m](const S& p) { return Value(p.*m); };
  return k;
}

template <class S>
Key<S> integer(std::string name, long S::*m, Default<long, S> def, Range range, std::string help) {
  Key<S> k{{name, "integer", "", keys_detail::default_text(def), range.text(), std::move(help)}, {}, {}};
  k.read = [=](Section& s, S& p) { p.*m = s.integer(name, def.resolve(p, p.*m), range); };
  k.value = [m](const S& p) { return Value(p.*m); };
  return k;
}

template <class S>
Key<S> flag(std::string name, bool S::*m, Default<bool, S> def, std::string help) {
  Key<S> k{{name, "bool", "", keys_detail::default_text(def), "", std::move(help)}, {}, {}};
  k.read = [=](Section& s, S& p) { p.*m = s.boolean(name, def.resolve(p, p.*m)); };
  k.value = [m](const S& p) { return Value(p.*m); };
  return k;
}

template <class S>
Key<S> text(std::string name, std::string S::*m, Default<std::string, S> def, std::string help) {
  Key<S> k{{name, "string", "", keys_detail::default_text(def), "", std::move(help)}, {}, {}};
  k.read = [=](Section& s, S& p) { p.*m = s.text(name, def.resolve(p, p.*m), {}); };
  k.value = [m](const S& p) { return Value(p.*m); };
  return k;
}

/// An enumerated key: the scene names its choice, the struct holds an E.
template <class S, class E>
Key<S> choice(std::string name, E S::*m, std::type_identity_t<Default<E, S>> def, std::string help) {
  std::vector<std::string> names;
  std::string allowed;
  for (const auto& c : Choices<E>::list) {
    names.emplace_back(c.name);
    allowed += std::string(allowed.empty() ? "" : ", ") + "`\"" + c.name + "\"`";
    help += std::string(" `\"") + c.name + "\"`: " + c.help;
  }
  Key<S> k{{name, "string", "", keys_detail::default_text(def), "one of " + allowed, std::move(help)}, {}, {}};
  k.read = [=](Section& s, S& p) {
    const auto d = def.resolve(p, p.*m);
    const std::string v = s.text(name, d ? std::optional<std::string>(name_of(*d)) : std::nullopt, names);
    if (const auto e = choice_named<E>(v)) p.*m = *e;
  };
  k.value = [m](const S& p) { return Value(std::string(name_of(p.*m))); };
  return k;
}

/// A required list of [x, y] points, at least `min_points` of them.
template <class S>
Key<S> points(std::string name, std::vector<Vec2> S::*m, std::size_t min_points, std::string help) {
  Key<S> k{
      {name, "list of [x, y]", "m", "**required**", ">= " + std::to_string(min_points) + " points", std::move(help)},
      {},
      {}};
  k.read = [=](Section& s, S& p) { p.*m = s.points(name, min_points); };
  k.value = [m](const S& p) { return Value(p.*m); };
  return k;
}

/// An optional [x, y] point.
template <class S>
Key<S> point(std::string name, std::optional<Vec2> S::*m, std::string default_text, std::string help) {
  Key<S> k{{name, "[x, y]", "m", std::move(default_text), "", std::move(help)}, {}, {}};
  k.read = [=](Section& s, S& p) { p.*m = s.point(name); };
  k.value = [m](const S& p) { return (p.*m) ? Value(*(p.*m)) : Value(); };
  return k;
}

/// An optional list of strings.
template <class S>
Key<S> strings(std::string name, std::vector<std::string> S::*m, std::string default_text, std::string help) {
  Key<S> k{{name, "list of strings", "", std::move(default_text), "", std::move(help)}, {}, {}};
  k.read = [=](Section& s, S& p) { p.*m = s.strings(name); };
  k.value = [m](const S& p) { return Value(p.*m); };
  return k;
}

/// Read every key of the table into p, in table order.
template <class S>
void read_keys(Section& s, S& p, const std::vector<Key<S>>& keys) {
  for (const auto& k : keys) k.read(s, p);
}

/// The resolved values of p, in table order (absent optional keys left out).
template <class S>
std::vector<std::pair<std::string, Value>> report_keys(const S& p, const std::vector<Key<S>>& keys) {
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& k : keys) {
    Value v = k.value(p);
    if (!std::holds_alternative<std::monostate>(v)) out.emplace_back(k.doc.name, std::move(v));
  }
  return out;
}

template <class S>
std::vector<KeyDoc> key_docs(const std::vector<Key<S>>& keys) {
  std::vector<KeyDoc> out;
  for (const auto& k : keys) out.push_back(k.doc);
  return out;
}

/// A resolved scene or part of one: values, sub-tables and arrays of tables,
/// each in declaration order. reefsph check prints it as TOML, run.json as
/// JSON.
/// A named table of a report, used as a pair (first, second). Not std::pair:
/// a report holds reports, and std::pair of a type still being defined is
/// not portable (libstdc++'s pair asks whether it is default-constructible
/// before the type is complete, which clang refuses).
template <class T>
struct Named {
  std::string first;
  T second;
  Named(std::string name, T value) : first(std::move(name)), second(std::move(value)) {}
};

struct Report {
  std::vector<std::pair<std::string, Value>> values;
  std::vector<Named<Report>> tables;
  std::vector<Named<std::vector<Report>>> arrays;
};

/// TOML text of a report: values, then [tables] and [[arrays]], with dotted
/// names below `prefix`.
std::string toml_text(const Report& r, const std::string& prefix = "");

}  // namespace reefsph
