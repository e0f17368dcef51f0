/// @file
/// Parsing of quantity strings ("120 MN/m") into SI values. See units.hpp for
/// the grammar. All tables are constant; the parser keeps no state between
/// calls.

#include "raildyn/core/units.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <optional>
#include <system_error>

namespace raildyn {

bool Dimension::operator==(const Dimension& o) const {
  constexpr double tol = 1e-9;
  return std::abs(mass - o.mass) <= tol && std::abs(length - o.length) <= tol && std::abs(time - o.time) <= tol;
}

namespace {

/// A unit symbol: its SI factor and dimension, and whether it takes an SI prefix.
struct UnitSymbol {
  std::string_view symbol;
  double factor;
  Dimension dim;
  bool prefixable;
};

constexpr UnitSymbol kUnits[] = {
    {"m", 1.0, dim::length, true},
    {"g", 1e-3, dim::mass, true},  // so that "kg" = k + g
    {"s", 1.0, dim::time, true},
    {"N", 1.0, dim::force, true},
    {"Pa", 1.0, dim::pressure, true},
    {"Hz", 1.0, dim::frequency, true},
    {"J", 1.0, Dimension{1, 2, -2}, true},
    {"W", 1.0, Dimension{1, 2, -3}, true},
    {"rad", 1.0, dim::dimensionless, true},
    {"h", 3600.0, dim::time, false},
    {"min", 60.0, dim::time, false},
    {"t", 1000.0, dim::mass, false},  // tonne
};

struct Prefix {
  std::string_view symbol;
  double factor;
};

constexpr Prefix kPrefixes[] = {
    {"G", 1e9},         {"M", 1e6},  {"k", 1e3},         {"c", 1e-2},
    {"m", 1e-3},        {"u", 1e-6}, {"\xC2\xB5", 1e-6},  // U+00B5 MICRO SIGN
    {"\xCE\xBC", 1e-6},                                   // U+03BC GREEK SMALL LETTER MU
    {"n", 1e-9},
};

/// Named dimensions with their name and SI unit for messages.
struct NamedDimension {
  Dimension dim;
  std::string_view name;
  std::string_view unit;
};

constexpr NamedDimension kNamed[] = {
    {dim::dimensionless, "dimensionless", "1"},
    {dim::mass, "mass", "kg"},
    {dim::length, "length", "m"},
    {dim::time, "time", "s"},
    {dim::velocity, "velocity", "m/s"},
    {dim::acceleration, "acceleration", "m/s^2"},
    {dim::force, "force", "N"},
    {dim::stiffness, "stiffness", "N/m"},
    {dim::damping, "damping", "N s/m"},
    {dim::mass_per_length, "mass per length", "kg/m"},
    {dim::bending_stiffness, "bending stiffness", "N m^2"},
    {dim::rotary_inertia_per_length, "rotary inertia per length", "kg m"},
    {dim::pressure, "pressure", "Pa"},
    {dim::frequency, "frequency", "Hz"},
    {dim::hertz_coefficient, "Hertz coefficient", "N/m^1.5"},
    {dim::inertia, "inertia", "kg m^2"},
    {dim::curvature, "curvature", "1/m"},
    {dim::rotational_stiffness, "rotational stiffness", "N m/rad"},
    {dim::rotational_damping, "rotational damping", "N m s/rad"},
};

constexpr std::string_view kExample = R"(e.g. "120 MN/m", "25 kN s/m", "100 km/h", "9.3e10 N/m^1.5")";

const NamedDimension* find_named(const Dimension& d) {
  for (const auto& n : kNamed)
    if (n.dim == d) return &n;
  return nullptr;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Parses all of `s` as a finite double (an optional leading '+' allowed).
std::optional<double> parse_full_double(std::string_view s) {
  if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// Looks up a unit symbol, whole token first ("min", "m"), then prefix + symbol
/// ("mm", "kN", "µm"). Returns the SI factor and dimension.
std::optional<Quantity> lookup_symbol(std::string_view sym) {
  for (const auto& u : kUnits)
    if (u.symbol == sym) return Quantity{u.factor, u.dim};
  for (const auto& p : kPrefixes) {
    if (!sym.starts_with(p.symbol)) continue;
    const std::string_view rest = sym.substr(p.symbol.size());
    for (const auto& u : kUnits)
      if (u.prefixable && u.symbol == rest) return Quantity{p.factor * u.factor, u.dim};
  }
  return std::nullopt;
}

std::string known_units() {
  std::string list;
  for (const auto& u : kUnits) list += fmt::format("{}{}", list.empty() ? "" : ", ", u.symbol);
  return fmt::format("known units: {}; SI prefixes G, M, k, c, m, u or \xC2\xB5, n except on h, min, t", list);
}

/// Parses one quantity string; `text` is the original input, quoted in errors.
class QuantityParser {
 public:
  explicit QuantityParser(std::string_view text) : text_(text) {}

  Quantity parse() const {
    const std::string_view s = trim(text_);
    if (s.empty()) throw UnitError(fmt::format("empty value: expected a number followed by a unit, {}", kExample));

    // The number: the longest prefix that std::from_chars accepts.
    std::string_view num = s;
    if (num.size() > 1 && num.front() == '+' && (is_digit(num[1]) || num[1] == '.')) num.remove_prefix(1);
    double value = 0;
    const auto [ptr, ec] = std::from_chars(num.data(), num.data() + num.size(), value);
    if (ec == std::errc::invalid_argument) fail(R"(expected a number followed by a unit, e.g. "120 MN/m")");
    const std::string_view number_text = s.substr(0, static_cast<std::size_t>(ptr - s.data()));
    if (ec == std::errc::result_out_of_range) fail(fmt::format("number '{}' is out of range", number_text));
    if (!std::isfinite(value)) fail(fmt::format("'{}' is not a finite number", number_text));

    std::string_view rest = s.substr(number_text.size());
    // "1.5.3 m", "5e m", "3-4 m": the number continues but is not valid.
    if (!rest.empty() &&
        (is_digit(rest.front()) || std::string_view(".eE+-").find(rest.front()) != std::string_view::npos)) {
      const auto end = s.find_first_of(" \t");
      fail(fmt::format("malformed number '{}'", s.substr(0, end)));
    }
    rest = trim(rest);
    if (rest.empty()) return Quantity{value, dim::dimensionless};
    const Quantity unit = parse_expression(rest);
    return Quantity{value * unit.value, unit.dim};
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw UnitError(fmt::format("\"{}\": {}", text_, what)); }

  /// Parses a unit expression (trimmed, non-empty) into its SI factor and dimension.
  Quantity parse_expression(std::string_view expr) const {
    Quantity acc{1.0, dim::dimensionless};
    int group = 0;            // 0: numerator; every group after a '/' is a denominator
    bool group_empty = true;  // no factor yet in the current group
    bool after_star = false;  // a '*' waits for its right-hand factor
    std::size_t i = 0;
    while (true) {
      while (i < expr.size() && is_space(expr[i])) ++i;
      const bool at_end = i == expr.size();
      if (at_end || expr[i] == '/') {
        if (after_star) fail(fmt::format("misplaced '*' in '{}' (write e.g. \"kN*s/m\")", expr));
        if (group > 0 && group_empty)
          fail(at_end ? fmt::format("nothing after '/' in '{}'", expr)
                      : fmt::format("two '/' with nothing between them in '{}' (write e.g. \"kN/m\")", expr));
        if (at_end) return acc;
        ++group;
        group_empty = true;
        ++i;
        continue;
      }
      if (expr[i] == '*') {
        if (group_empty || after_star) fail(fmt::format("misplaced '*' in '{}' (write e.g. \"kN*s/m\")", expr));
        after_star = true;
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < expr.size() && !is_space(expr[j]) && expr[j] != '*' && expr[j] != '/') ++j;
      const std::string_view token = expr.substr(i, j - i);
      i = j;
      after_star = false;

      if (token == "1") {  // "1/s": allowed only as the entire numerator
        std::size_t k = i;
        while (k < expr.size() && is_space(expr[k])) ++k;
        if (group != 0 || !group_empty || k == expr.size() || expr[k] != '/')
          fail(
              fmt::format("unexpected number '1' in '{}' (a '1' must be the whole numerator, as in "
                          "\"1/s\")",
                          expr));
        group_empty = false;
        continue;
      }
      const Quantity f = parse_factor(token, expr);
      const double sign = group == 0 ? 1.0 : -1.0;
      acc.value = group == 0 ? acc.value * f.value : acc.value / f.value;
      acc.dim = Dimension{acc.dim.mass + sign * f.dim.mass, acc.dim.length + sign * f.dim.length,
                          acc.dim.time + sign * f.dim.time};
      group_empty = false;
    }
  }

  /// Parses one factor "symbol[^exponent]" of expression `expr`.
  Quantity parse_factor(std::string_view token, std::string_view expr) const {
    const auto caret = token.find('^');
    const std::string_view sym = token.substr(0, caret);
    const std::string where = token == expr ? std::string{} : fmt::format(" in '{}'", expr);
    if (sym.empty()) fail(fmt::format("missing unit before '^' in '{}'", token));

    double exponent = 1.0;
    if (caret != std::string_view::npos) {
      const std::string_view exp_text = token.substr(caret + 1);
      const auto e = parse_full_double(exp_text);
      if (!e)
        fail(
            fmt::format("bad exponent '{}' in '{}' (expected a number, e.g. 'm^2', 's^-1', "
                        "'m^1.5')",
                        exp_text, token));
      exponent = *e;
    }

    const auto unit = lookup_symbol(sym);
    if (!unit) {
      if (is_digit(sym.front()) || sym.front() == '.' || sym.front() == '+' || sym.front() == '-')
        fail(
            fmt::format("unexpected number '{}'{} (only the leading number and a '1' before '/' "
                        "are allowed, as in \"1/s\")",
                        sym, where));
      const auto last_alpha = sym.find_last_not_of("0123456789");
      if (last_alpha + 1 < sym.size() && lookup_symbol(sym.substr(0, last_alpha + 1)))
        fail(fmt::format("unknown unit '{}'{}: write exponents with '^', e.g. '{}^{}'", sym, where,
                         sym.substr(0, last_alpha + 1), sym.substr(last_alpha + 1)));
      fail(fmt::format("unknown unit '{}'{} ({}; {})", sym, where, known_units(), kExample));
    }
    return Quantity{std::pow(unit->value, exponent),
                    Dimension{unit->dim.mass * exponent, unit->dim.length * exponent, unit->dim.time * exponent}};
  }

  std::string_view text_;
};

}  // namespace

Quantity parse_quantity(std::string_view text) { return QuantityParser(text).parse(); }

std::string si_unit(const Dimension& d) {
  if (const auto* n = find_named(d)) return std::string(n->unit);
  // Fallback "kg^a m^b s^c", zero exponents omitted and "^1" not written.
  std::string out;
  const auto add = [&out](std::string_view base, double e) {
    if (std::abs(e) <= 1e-9) return;
    if (!out.empty()) out += ' ';
    out += base;
    if (std::abs(e - 1.0) > 1e-9) out += fmt::format("^{:.6g}", e);
  };
  add("kg", d.mass);
  add("m", d.length);
  add("s", d.time);
  return out.empty() ? "1" : out;
}

std::string dimension_name(const Dimension& d) {
  const auto* n = find_named(d);
  return n ? std::string(n->name) : std::string{};
}

}  // namespace raildyn
