#pragma once
/// @file
/// One name table per enum: the names a user writes (TOML, command line,
/// Python) for the values of an enum, in one place beside the enum.
///
/// A layer declares the table of its enum in its own header:
///
///     template <> struct EnumNames<RailEnd> {
///       static constexpr std::array<NamedValue<RailEnd>, 3> table{{
///           {RailEnd::clamped, "clamped"}, {RailEnd::pinned, "pinned"}, {RailEnd::free, "free"}}};
///     };
///
/// and everything else goes through name_of / parse_name / enum_names: the
/// readers (io/), the echo of the input in summary.json, error messages and
/// the Python module. The order of the table is the order in which the names
/// are listed to the user ("valid: …"). Several names may map to one value
/// (aliases); name_of gives the first.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "raildyn/core/error.hpp"

namespace raildyn {

/// One entry of a name table.
template <class E>
struct NamedValue {
  E value;
  std::string_view name;
};

/// The name table of enum E (specialised beside E; see the file comment).
template <class E>
struct EnumNames;

/// Edit distance (Levenshtein) of two names, for "did you mean".
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] != b[j - 1])});
      prev = cur;
    }
  }
  return d[b.size()];
}

/// The closest of `candidates` to `name` if it is a plausible misspelling
/// (edit distance ≤ 2 and less than the name's length), else nullopt.
inline std::optional<std::string> closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = 3;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_d && d < name.size()) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

/// The names of E's values, in the table's order.
template <class E>
std::vector<std::string> enum_names() {
  std::vector<std::string> out;
  for (const auto& e : EnumNames<E>::table) out.emplace_back(e.name);
  return out;
}

/// The names joined by ", " (the "valid: …" list of messages).
template <class E>
std::string enum_name_list() {
  return fmt::format("{}", fmt::join(enum_names<E>(), ", "));
}

/// The (first) name of a value. @throws std::logic_error if the table lacks it
/// (a programming error: a value added to the enum but not to its table).
template <class E>
std::string_view name_of(E value) {
  for (const auto& e : EnumNames<E>::table)
    if (e.value == value) return e.name;
  throw std::logic_error("name_of: an enum value without a name in its table");
}

/// The value of a name, or nullopt.
template <class E>
std::optional<E> find_name(std::string_view name) {
  for (const auto& e : EnumNames<E>::table)
    if (e.name == name) return e.value;
  return std::nullopt;
}

/// The value of a name. @throws InputError "unknown <what> '<name>' (valid:
/// a, b, c)", with "; did you mean 'x'?" inside the parentheses when one name
/// is a close misspelling.
template <class E>
E parse_name(std::string_view name, std::string_view what) {
  if (const auto v = find_name<E>(name)) return *v;
  const auto hint = closest_name(name, enum_names<E>());
  throw InputError(fmt::format("unknown {} '{}' (valid: {}{})", what, name, enum_name_list<E>(),
                               hint ? fmt::format("; did you mean '{}'?", *hint) : std::string()));
}

}  // namespace raildyn
