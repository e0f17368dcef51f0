#pragma once
/// @file
/// Internal to the io layer: the strict TOML table reader shared by the case
/// section readers (case_reader.cpp, read_track.cpp, read_vehicle.cpp,
/// read_irregularity.cpp). Not part of the public API.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "raildyn/core/error.hpp"
#include "raildyn/core/names.hpp"
#include "raildyn/core/units.hpp"
#include "raildyn/simulation/plausibility.hpp"

namespace raildyn::reader {

using json = nlohmann::ordered_json;

/// Rejects a byte >= 0x80 outside strings and comments, where TOML 1.0 allows
/// only ASCII (bare keys, whitespace, values): Debian's toml++ 3.3 reaches an
/// `unreachable` (undefined behaviour) for some non-ASCII code points where
/// whitespace may stand (found by fuzz/fuzz_case; fuzz/known/README.md), so
/// such text must never reach it. Basic and literal strings (single- and
/// multi-line) and comments may hold any UTF-8.
/// @throws InputError naming `name` and the line.
inline void check_ascii_outside_strings(const std::string& text, const std::string& name) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') {  // a comment, to the end of the line
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const std::string fence(3, c);
      const bool multi = text.compare(i, 3, fence) == 0;
      for (i += multi ? 3 : 1; i < text.size(); ++i) {
        if (text[i] == '\n') {
          if (!multi) break;  // an unterminated string: toml++ reports it
          ++line;
        } else if (c == '"' && text[i] == '\\') {
          if (i + 1 < text.size() && text[i + 1] == '\n') ++line;
          ++i;  // the escaped character
        } else if (text[i] == c && (!multi || text.compare(i, 3, fence) == 0)) {
          if (multi) i += 2;
          break;
        }
      }
      if (i < text.size() && text[i] == '\n') --i;  // the outer loop counts this newline
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      throw InputError(
          fmt::format("{}:{}: invalid TOML: a non-ASCII character outside a quoted string or a comment "
                      "(keys, values and spacing must be ASCII; quote text such as \"µm\")",
                      name, line));
    }
  }
}

/// toml::parse after check_ascii_outside_strings, with parse errors as
/// InputError "name:line: invalid TOML: ...". A UTF-8 byte-order mark at the
/// start (written by some Windows editors) is skipped; a UTF-16 one is named.
inline toml::table parse_toml_text(const std::string& text, const std::string& name) {
  const bool bom = text.compare(0, 3, "\xEF\xBB\xBF") == 0;
  if (text.compare(0, 2, "\xFF\xFE") == 0 || text.compare(0, 2, "\xFE\xFF") == 0)
    throw InputError(
        fmt::format("{}:1: invalid TOML: the file is UTF-16 (it starts with a UTF-16 byte-order mark); "
                    "save it as UTF-8",
                    name));
  const std::string body = bom ? text.substr(3) : text;
  check_ascii_outside_strings(body, name);
  try {
    return toml::parse(body, name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: invalid TOML: {}", name, e.source().begin.line, e.description()));
  }
}

/// Where a value came from, for messages.
struct Source {
  std::string file;
  std::set<std::string> overridden;  // dotted paths set on the command line
};

/// Where the keys of a case document were given (for simulation/plausibility.hpp):
/// "--set KEY: " for an overridden key, else "file:line: " ("file: " if not
/// found); and whether a key's value is a bare number (no unit). `root` and
/// `src` must outlive the result.
inline InputLocator locator(const toml::table& root, const Source& src) {
  InputLocator loc;
  loc.where = [&root, &src](const std::string& key) {
    for (const auto& o : src.overridden)
      if (key == o || key.rfind(o + ".", 0) == 0) return fmt::format("--set {}: ", o);
    const toml::node* n = root.at_path(key).node();
    const auto line = n ? n->source().begin.line : 0;
    return line > 0 ? fmt::format("{}:{}: ", src.file, line) : fmt::format("{}: ", src.file);
  };
  loc.bare_number = [&root](const std::string& key) { return root.at_path(key).is_number(); };
  return loc;
}

inline std::string example_of(const Dimension& d) {
  static const std::vector<std::pair<Dimension, const char*>> table = {{dim::stiffness, "120 MN/m"},
                                                                       {dim::damping, "25 kN s/m"},
                                                                       {dim::mass, "125 kg"},
                                                                       {dim::length, "0.65 m"},
                                                                       {dim::velocity, "100 km/h"},
                                                                       {dim::time, "2e-5 s"},
                                                                       {dim::force, "66.2 kN"},
                                                                       {dim::bending_stiffness, "6.4 MN m^2"},
                                                                       {dim::rotary_inertia_per_length, "0.24 kg m"},
                                                                       {dim::mass_per_length, "60 kg/m"},
                                                                       {dim::pressure, "210 GPa"},
                                                                       {dim::hertz_coefficient, "9.3e10 N/m^1.5"},
                                                                       {dim::frequency, "100 Hz"}};
  for (const auto& [dd, ex] : table)
    if (dd == d) return ex;
  return fmt::format("1 {}", si_unit(d));
}

inline std::string describe_dimension(const Dimension& d) {
  const std::string name = dimension_name(d);
  if (d == dim::dimensionless) return "a plain number";
  return fmt::format("{} [{}]", name.empty() ? "a quantity" : "a " + name, si_unit(d));
}

inline const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

inline std::string show(const toml::node& n) {
  if (n.is_string()) return '"' + *n.value<std::string>() + '"';
  if (n.is_table()) return "{...}";
  if (n.is_array()) return "[...]";
  if (n.is_boolean()) return *n.value<bool>() ? "true" : "false";
  if (n.is_integer()) return fmt::format("{}", *n.value<int64_t>());
  if (n.is_floating_point()) return fmt::format("{}", *n.value<double>());
  return "(date/time)";
}

/// Edit distance, for "did you mean" (core/names.hpp).
inline std::size_t distance(const std::string& a, const std::string& b) { return edit_distance(a, b); }

enum class Check { any, positive, non_negative };

/// Reads one TOML table, remembering which keys were used, echoing every
/// value read into `echo`.
class Table {
 public:
  /// `echo` is the root of the effective-input document; this table's values
  /// go to `echo[ptr]` (addressed by pointer, never by reference: inserting
  /// into an ordered_json object moves its elements).
  Table(const toml::table& t, std::string path, const Source& src, json& echo,
        json::json_pointer ptr = json::json_pointer())
      : t_(t), path_(std::move(path)), src_(src), root_(echo), ptr_(std::move(ptr)) {}

  const std::string& path() const { return path_; }
  /// Name of the case file (as given to the reader; files named in the case
  /// are relative to its folder).
  const std::string& file() const { return src_.file; }
  bool has(const std::string& key) const { return t_.get(key) != nullptr; }
  bool is_string(const std::string& key) const {
    const toml::node* n = t_.get(key);
    return n && n->is_string();
  }
  bool is_array(const std::string& key) const {
    const toml::node* n = t_.get(key);
    return n && n->is_array();
  }

  /// Location prefix for a key of this table (or the table itself if key empty).
  std::string where(const std::string& key = "") const {
    const std::string full = dotted(key);
    // The override that gave this value (itself or a table holding it), else one inside this table.
    for (const auto& o : src_.overridden)
      if (full == o || full.rfind(o + ".", 0) == 0) return fmt::format("--set {}: ", o);
    for (const auto& o : src_.overridden)
      if (o.rfind(full + ".", 0) == 0) return fmt::format("--set {}: ", o);
    const toml::node* n = key.empty() ? nullptr : t_.get(key);
    const auto line = n ? n->source().begin.line : (path_.empty() ? 0 : t_.source().begin.line);
    if (line > 0) return fmt::format("{}:{}: ", src_.file, line);
    return fmt::format("{}: ", src_.file);
  }
  /// Location prefix of a key of this table as written: its line in the file,
  /// or "--set …: " if it came with an override (a table or array value of
  /// `--set` / [study.set]: its keys carry the line of the override's own
  /// text, which is not a line of the file).
  std::string key_location(const toml::key& k) const {
    const std::string key(k.str()), full = dotted(key);
    for (const auto& o : src_.overridden)
      if (full == o || full.rfind(o + ".", 0) == 0) return where(key);
    const auto line = k.source().begin.line;
    return line > 0 ? fmt::format("{}:{}: ", src_.file, line) : where(key);
  }
  std::string dotted(const std::string& key) const {
    if (key.empty()) return path_;
    return path_.empty() ? key : path_ + "." + key;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const toml::node* n = t_.get(key);
    if (n && !n->is_table() && !n->is_array())
      throw InputError(fmt::format("{}{} = {}: {}", where(key), dotted(key), show(*n), what));
    throw InputError(fmt::format("{}{}: {}", where(key), dotted(key), what));
  }

  [[noreturn]] void missing(const std::string& key, const std::string& what) const {
    misspelled(key);
    throw InputError(fmt::format("{}{}missing required key '{}' ({})", where(),
                                 path_.empty() ? "" : "[" + path_ + "]: ", key, what));
  }

  /// If an unknown key of this table looks like `wanted`, reports it as a misspelling.
  void misspelled(const std::string& wanted) const {
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (used_.count(key) || known_.count(key) || distance(key, wanted) > 2) continue;
      const std::string loc = key_location(k);
      throw InputError(
          fmt::format("{}{}: unknown key (did you mean '{}'? it is required here)", loc, dotted(key), wanted));
    }
  }

  [[noreturn]] void fail_value(const std::string& key, const toml::node& n, const std::string& what) const {
    throw InputError(fmt::format("{}{} = {}: {}", where(key), dotted(key), show(n), what));
  }

  /// Converts one TOML value of `key` to SI, checking dimension and sign.
  double convert(const std::string& key, const toml::node& n, const Dimension& d, Check check,
                 bool allow_infinite) const {
    double v = 0;
    if (n.is_integer() || n.is_floating_point()) {
      v = *n.value<double>();
    } else if (n.is_string()) {
      const std::string text = *n.value<std::string>();
      if (allow_infinite && text == "inf") {
        v = std::numeric_limits<double>::infinity();
      } else {
        Quantity q;
        try {
          q = parse_quantity(text);
        } catch (const UnitError& e) {
          std::string what = e.what();
          const std::string quoted = '"' + text + "\": ";
          if (what.rfind(quoted, 0) == 0) what = what.substr(quoted.size());
          fail_value(key, n, what);
        }
        if (!(q.dim == d))
          fail_value(
              key, n,
              fmt::format("has the dimension of {}, expected {}", describe_dimension(q.dim), describe_dimension(d)));
        v = q.value;
      }
    } else {
      fail_value(key, n,
                 fmt::format("expected {} — a number in SI or a string with units such as \"{}\"; got {}",
                             describe_dimension(d), example_of(d), type_name(n)));
    }
    if (std::isnan(v) || (std::isinf(v) && !allow_infinite))
      fail_value(key, n, fmt::format("must be a finite number [{}]", si_unit(d)));
    if (check == Check::positive && !(v > 0)) fail_value(key, n, fmt::format("must be > 0 [{}]", si_unit(d)));
    if (check == Check::non_negative && !(v >= 0)) fail_value(key, n, fmt::format("must be >= 0 [{}]", si_unit(d)));
    return v;
  }

  /// A physical quantity in SI. Returns nullopt if absent.
  std::optional<double> quantity_opt(const std::string& key, const Dimension& d, Check check = Check::positive,
                                     bool allow_infinite = false) {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    used_.insert(key);
    const double v = convert(key, *n, d, check, allow_infinite);
    echo_at(key) = std::isinf(v) ? json("inf") : json(v);
    return v;
  }

  double quantity(const std::string& key, const Dimension& d, Check check = Check::positive) {
    auto v = quantity_opt(key, d, check);
    if (!v) missing(key, fmt::format("{}, e.g. \"{}\"", describe_dimension(d), example_of(d)));
    return *v;
  }

  double quantity_or(const std::string& key, const Dimension& d, double fallback, Check check = Check::positive) {
    auto v = quantity_opt(key, d, check);
    if (!v) {
      echo_at(key) = fallback;
      return fallback;
    }
    return *v;
  }

  /// One quantity or an array of them; missing → error.
  std::vector<double> quantities(const std::string& key, const Dimension& d, Check check = Check::positive) {
    const toml::node* n = t_.get(key);
    if (!n || !n->is_array()) return {quantity(key, d, check)};
    used_.insert(key);
    std::vector<double> out;
    for (const auto& e : *n->as_array()) out.push_back(convert(key, e, d, check, false));
    if (out.empty()) fail(key, "must not be empty");
    echo_at(key) = out;
    return out;
  }

  void echo(const std::string& key, const json& value) { echo_at(key) = value; }

  /// Dimension of a quantity-valued key (dimensionless for plain numbers); the
  /// value itself is read (and validated) by quantity().
  Dimension dimension_of(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n || !n->is_string()) return dim::dimensionless;
    try {
      return parse_quantity(*n->value<std::string>()).dim;
    } catch (const UnitError&) {
      return dim::dimensionless;  // quantity() reports the parse error
    }
  }

  bool boolean_or(const std::string& key, bool fallback) {
    const toml::node* n = t_.get(key);
    if (!n) {
      echo_at(key) = fallback;
      return fallback;
    }
    used_.insert(key);
    if (!n->is_boolean()) fail(key, fmt::format("expected true or false, got {}", type_name(*n)));
    const bool v = *n->value<bool>();
    echo_at(key) = v;
    return v;
  }

  std::optional<long> integer_opt(const std::string& key, long lo, long hi) {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    used_.insert(key);
    if (!n->is_integer()) fail(key, fmt::format("expected an integer, got {}", type_name(*n)));
    const long v = static_cast<long>(*n->value<int64_t>());
    if (v < lo || v > hi) fail(key, fmt::format("must be an integer in [{}, {}]", lo, hi));
    echo_at(key) = v;
    return v;
  }

  long integer_or(const std::string& key, long fallback, long lo, long hi) {
    auto v = integer_opt(key, lo, hi);
    if (!v) {
      echo_at(key) = fallback;
      return fallback;
    }
    return *v;
  }

  long integer(const std::string& key, long lo, long hi) {
    auto v = integer_opt(key, lo, hi);
    if (!v) missing(key, fmt::format("an integer in [{}, {}]", lo, hi));
    return *v;
  }

  std::optional<std::string> string_opt(const std::string& key) {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    used_.insert(key);
    if (!n->is_string()) fail(key, fmt::format("expected a string, got {}", type_name(*n)));
    const std::string v = *n->value<std::string>();
    echo_at(key) = v;
    return v;
  }

  /// One of a fixed set of names; the error lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& valid,
                     std::optional<std::string> fallback = std::nullopt) {
    auto v = string_opt(key);
    const std::string list = fmt::format("{}", fmt::join(valid, ", "));
    if (!v) {
      if (!fallback) missing(key, "one of: " + list);
      echo_at(key) = *fallback;
      return *fallback;
    }
    if (std::find(valid.begin(), valid.end(), *v) == valid.end())
      fail(key, fmt::format("unknown value (valid: {})", list));
    return *v;
  }

  /// One of the names of enum E (its EnumNames table, core/names.hpp), as
  /// choice(): the error lists the names in the table's order.
  template <class E>
  E enum_choice(const std::string& key, std::optional<E> fallback = std::nullopt) {
    std::optional<std::string> fallback_name;
    if (fallback) fallback_name = std::string(name_of(*fallback));
    return *find_name<E>(choice(key, enum_names<E>(), fallback_name));
  }

  /// A sub-table; nullopt if absent and not required.
  std::optional<Table> table_opt(const std::string& key) {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    used_.insert(key);
    if (!n->is_table()) fail(key, fmt::format("expected a table [{}], got {}", dotted(key), type_name(*n)));
    if (!echo_at(key).is_object()) echo_at(key) = json::object();
    return Table(*n->as_table(), dotted(key), src_, root_, ptr_ / key);
  }

  Table table(const std::string& key) {
    auto t = table_opt(key);
    if (!t) misspelled(key);
    if (!t) throw InputError(fmt::format("{}missing required table [{}]", where(), dotted(key)));
    return *t;
  }

  /// An array of tables ([[key]]); empty if absent.
  std::vector<Table> tables(const std::string& key) {
    std::vector<Table> out;
    const toml::node* n = t_.get(key);
    if (!n) return out;
    used_.insert(key);
    if (!n->is_array() || (!n->as_array()->empty() && !n->as_array()->is_array_of_tables()))
      fail(key, fmt::format("expected an array of tables [[{}]]", dotted(key)));
    echo_at(key) = json::array();
    const toml::array& a = *n->as_array();
    for (std::size_t i = 0; i < a.size(); ++i) echo_at(key).push_back(json::object());
    for (std::size_t i = 0; i < a.size(); ++i)
      out.emplace_back(*a[i].as_table(), fmt::format("{}.{}", dotted(key), i), src_, root_, ptr_ / key / i);
    return out;
  }

  /// A key holding a list of strings from a fixed set.
  std::vector<std::string> choices(const std::string& key, const std::vector<std::string>& valid,
                                   const std::vector<std::string>& fallback) {
    const toml::node* n = t_.get(key);
    if (!n) {
      echo_at(key) = fallback;
      return fallback;
    }
    used_.insert(key);
    std::vector<std::string> out;
    const std::string list = fmt::format("{}", fmt::join(valid, ", "));
    auto take = [&](const toml::node& e) {
      if (!e.is_string()) fail(key, fmt::format("expected a string or an array of strings (valid: {})", list));
      const std::string s = *e.value<std::string>();
      if (std::find(valid.begin(), valid.end(), s) == valid.end())
        fail(key, fmt::format("unknown value '{}' (valid: {})", s, list));
      out.push_back(s);
    };
    if (n->is_array()) {
      for (const auto& e : *n->as_array()) take(e);
      if (out.empty()) fail(key, fmt::format("must not be empty (valid: {})", list));
    } else {
      take(*n);
    }
    for (std::size_t i = 0; i < out.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (out[i] == out[j]) fail(key, fmt::format("'{}' is listed twice", out[i]));
    echo_at(key) = out;
    return out;
  }

  /// choices() with the names of enum E.
  template <class E>
  std::vector<E> enum_choices(const std::string& key, const std::vector<E>& fallback) {
    std::vector<std::string> fallback_names;
    for (E e : fallback) fallback_names.emplace_back(name_of(e));
    std::vector<E> out;
    for (const std::string& n : choices(key, enum_names<E>(), fallback_names)) out.push_back(*find_name<E>(n));
    return out;
  }

  /// Throws for keys that were never read.
  void finish() const {
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (used_.count(key)) continue;
      std::vector<std::string> valid;
      for (const auto& u : known_) valid.push_back(u);
      std::string hint;
      std::size_t best = 3;
      for (const auto& c : valid)
        if (const std::size_t d = distance(key, c); d < best) {
          best = d;
          hint = fmt::format("did you mean '{}'? ", c);
        }
      const std::string loc = key_location(k);
      throw InputError(fmt::format("{}{}: unknown key ({}valid keys here: {})", loc, dotted(key), hint,
                                   valid.empty() ? "none" : fmt::format("{}", fmt::join(valid, ", "))));
    }
  }

  /// Declares the keys valid in this table (for messages); call before finish().
  Table& keys(std::initializer_list<const char*> k) {
    for (const char* s : k) known_.insert(s);
    return *this;
  }

 private:
  const toml::table& t_;
  std::string path_;
  const Source& src_;
  json& echo_at(const std::string& key) { return root_[ptr_ / key]; }
  json& root_;
  json::json_pointer ptr_;
  std::set<std::string> used_;
  std::set<std::string> known_;
};

/// Accepts the tables `keys` of `top` that a command does not use, without
/// checking them, and drops them from the effective input `echo`; returns
/// their names as written ("[solver]", "[[irregularity]]") for a note.
inline std::vector<std::string> ignore_tables(Table& top, json& echo, std::initializer_list<const char*> keys) {
  std::vector<std::string> ignored;
  for (const char* key : keys) {
    if (!top.has(key)) continue;
    if (std::string(key) == "irregularity") {
      top.tables(key);
      ignored.push_back("[[irregularity]]");
    } else {
      top.table_opt(key);
      ignored.push_back(fmt::format("[{}]", key));
    }
    echo.erase(key);
  }
  return ignored;
}

}  // namespace raildyn::reader
