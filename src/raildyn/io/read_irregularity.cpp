// [[irregularity]] (docs/input.md §4.6): rail and wheel irregularities.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>

#include "raildyn/contact/hertz.hpp"
#include "raildyn/excitation/roughness.hpp"
#include "raildyn/excitation/wheel_flat.hpp"
#include "raildyn/io/case_sections.hpp"
#include "raildyn/io/signal_csv.hpp"

namespace raildyn::reader {

namespace {

constexpr double kPi = std::numbers::pi;
// Measured profile heights: above the limit an input error, above the note a
// note asking to check the unit (read_profile).
constexpr double kProfileHeightLimit = 1.0;   // [m]
constexpr double kProfileHeightNote = 0.025;  // [m]

/// A data file named in the case: relative paths are relative to the case file's folder.
std::string resolve_path(const std::string& file, const std::string& case_file) {
  const std::filesystem::path p(file);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(case_file).parent_path() / p).lexically_normal().string();
}

/// contact_filter = "none" (default) | "hertz" | a length such as "12 mm".
ContactFilterSpec read_filter(Table& t, const CaseSpec& c, std::vector<std::string>& notes, const std::string& what) {
  ContactFilterSpec f;
  const char* key = "contact_filter";
  if (!t.has(key)) {
    t.echo(key, "none");
    return f;
  }
  const std::string expected =
      "expected \"none\", \"hertz\" (the Hertz contact length under the static wheel load) or a length such as "
      "\"12 mm\"";
  if (t.dimension_of(key) == dim::length) {
    f.kind = ContactFilterSpec::Kind::length;
    f.length = t.quantity(key, dim::length);
    return f;
  }
  std::optional<std::string> word;
  try {
    word = t.string_opt(key);
  } catch (const InputError&) {  // not a string: a plain number of metres
  }
  if (!word) {
    f.kind = ContactFilterSpec::Kind::length;
    f.length = t.quantity(key, dim::length);
    return f;
  }
  if (*word != "none" && *word != "hertz") t.fail(key, expected);
  if (*word == "none") return f;
  f.kind = ContactFilterSpec::Kind::hertz;
  if (!(c.contact.geometry.wheel_curvature_x > 0))
    t.fail(key,
           "the Hertz contact length needs C_H computed from the curvatures ([contact] model = \"hertz\" "
           "without 'coefficient'); give the filter length instead, e.g. contact_filter = \"12 mm\"");
  std::map<double, std::vector<std::string>> by_length;
  for (const WheelSpec& w : c.vehicle.wheels) {
    const double b =
        hertz_contact_length(c.contact.geometry, c.contact.wheel_material, c.contact.rail_material, w.static_load);
    by_length[b].push_back(fmt::format("{} (W = {:.6g} kN)", w.name, w.static_load / 1e3));
  }
  std::vector<std::string> parts;
  for (const auto& [b, names] : by_length)
    parts.push_back(fmt::format("{:.4g} mm for {}", b * 1e3, fmt::join(names, ", ")));
  notes.push_back(
      fmt::format("{}: contact filter = moving average over the Hertz contact length (rolling direction) "
                  "under the static wheel load: {}",
                  what, fmt::join(parts, "; ")));
  return f;
}

/// The x-range [a, b] must lie on the rail.
void check_on_rail(Table& t, const char* key, double a, double b, const CaseSpec& c, const char* what) {
  if (a < 0 || b > rail_end(c))  // unbounded with a moving track window
    t.fail(key,
           fmt::format("the {} [{:.6g}, {:.6g}] m must lie on the rail [0, {:.6g}] m", what, a, b, c.track.length));
}

void read_cosine_dip(Table& t, CaseSpec& c, const std::string& what) {
  t.keys({"depth", "length", "start", "contact_filter"});
  CosineDipSpec d;
  d.depth = t.quantity("depth", dim::length);
  d.length = t.quantity("length", dim::length);
  d.start = t.quantity("start", dim::length, Check::any);
  check_on_rail(t, "start", d.start, d.start + d.length, c, "dip");
  d.filter = read_filter(t, c, c.notes, what);
  c.irregularities.emplace_back(d);
}

void read_wheel_flat(Table& t, CaseSpec& c, double radius, Table& wheel_where, const std::string& what) {
  t.keys({"shape", "length", "depth", "wheel", "start"});
  WheelFlatSpec f;
  f.shape = t.enum_choice<WheelFlatShape>("shape");
  if (!(radius > 0))
    throw InputError(
        fmt::format("{}[vehicle.wheel]: missing key 'radius' (the wheel rolling radius [m], e.g. "
                    "\"0.44 m\"), needed by the wheel flat {} (it recurs every 2πR)",
                    wheel_where.where(), t.path()));
  f.radius = radius;
  const double circumference = 2 * kPi * radius;
  f.length = t.quantity("length", dim::length);
  if (f.shape == WheelFlatShape::chordal) {
    if (!(f.length < 2 * radius))
      t.fail("length", fmt::format("a chord must be shorter than the wheel diameter 2R = {:.6g} m", 2 * radius));
    f.depth = chordal_flat_depth(f.length, radius);
    if (t.has("depth"))
      t.fail("depth", fmt::format("not used by shape = \"chordal\": the depth of a chord of length {:.6g} m on a "
                                  "wheel of radius {:.6g} m is R − √(R² − l²/4) = {:.6g} m; use shape = \"rounded\" "
                                  "for a flat of given length and depth",
                                  f.length, radius, f.depth));
    t.echo("depth", f.depth);
  } else {
    if (!(f.length < circumference))
      t.fail("length", fmt::format("must be shorter than the wheel circumference 2πR = {:.6g} m", circumference));
    f.depth = t.quantity("depth", dim::length);
  }
  // The wheel carrying the flat.
  std::vector<std::string> names;
  for (const WheelSpec& w : c.vehicle.wheels) names.push_back(w.name);
  std::optional<std::string> fallback;
  if (names.size() == 1) fallback = names.front();
  const std::string name = t.choice("wheel", names, fallback);
  f.wheel = static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
  f.start = t.quantity("start", dim::length, Check::any);
  if (f.start < 0 || f.start > rail_end(c))
    t.fail("start", fmt::format("must lie on the rail [0, {:.6g}] m", c.track.length));
  // Where the flat first meets the rail after t = 0.
  const double x0 = c.vehicle.position + c.vehicle.wheels[static_cast<std::size_t>(f.wheel)].offset;
  const double first = f.start + std::ceil((x0 - f.start) / circumference) * circumference;
  std::string shape_text =
      f.shape == WheelFlatShape::chordal
          ? fmt::format("new (chordal) flat, chord {:.6g} m, depth R − √(R² − l²/4) = {:.6g} m", f.length, f.depth)
          : fmt::format("rounded flat, length {:.6g} m, depth {:.6g} m", f.length, f.depth);
  c.notes.push_back(fmt::format(
      "{}: {} on wheel {} (R = {:.6g} m): its leading edge reaches the rail at x = {:.6g} m + n·{:.6g} m (2πR), first "
      "at x = {:.6g} m after t = 0; applied as the raw radial depth at the contact point (not as the wheel-centre "
      "trajectory of a rigid wheel pivoting on the flat's edges)",
      what, shape_text, name, radius, f.start, circumference, first));
  if (f.shape == WheelFlatShape::rounded && f.depth > f.length * f.length / (2 * kPi * kPi * radius))
    c.notes.push_back(fmt::format(
        "{}: the rounded flat is so deep for its length that the tread is concave at its centre (curvature 1/R − "
        "2π²d/l² = {:.4g} 1/m < 0); the Hertz contact law assumes a convex tread",
        what, 1 / radius - 2 * kPi * kPi * f.depth / (f.length * f.length)));
  c.irregularities.emplace_back(f);
}

void read_corrugation(Table& t, CaseSpec& c, const std::string& what) {
  t.keys({"wavelength", "amplitude", "peak_to_peak", "start", "end", "taper", "contact_filter"});
  CorrugationSpec s;
  s.wavelength = t.quantity("wavelength", dim::length);
  const bool peak = t.has("amplitude"), p2p = t.has("peak_to_peak");
  if (peak == p2p)
    throw InputError(
        fmt::format("{}[{}]: give exactly one of 'amplitude' (peak value a, r = a sin(...)) or "
                    "'peak_to_peak' (2a)",
                    t.where(peak ? "peak_to_peak" : ""), t.path()));
  s.amplitude = peak ? t.quantity("amplitude", dim::length) : 0.5 * t.quantity("peak_to_peak", dim::length);
  s.start = t.quantity("start", dim::length, Check::any);
  s.end = t.quantity("end", dim::length, Check::any);
  if (!(s.end > s.start)) t.fail("end", fmt::format("must be after start = {:.6g} m", s.start));
  check_on_rail(t, "end", s.start, s.end, c, "corrugated stretch");
  s.taper = t.quantity_or("taper", dim::length, 0.0, Check::non_negative);
  if (2 * s.taper > s.end - s.start)
    t.fail("taper", fmt::format("at most half the corrugated length, {:.6g} m", 0.5 * (s.end - s.start)));
  const double cycles = (s.end - s.start) / s.wavelength;
  if (s.taper == 0 && std::abs(cycles - std::round(cycles)) > 1e-6)
    c.notes.push_back(
        fmt::format("{}: the corrugated stretch holds {:.6g} wavelengths, not a whole number, and has "
                    "no taper: the depth jumps to 0 at end = {:.6g} m",
                    what, cycles, s.end));
  s.filter = read_filter(t, c, c.notes, what);
  c.irregularities.emplace_back(s);
}

/// A (wavelength [m], level [dB]) table from a CSV file with the columns
/// wavelength_m and level_dB.
std::vector<RoughnessBand> read_spectrum_file(const std::string& path) {
  const SignalTable table = read_signal_csv(path, {"wavelength_m", "level_dB"});
  const auto& wl = table.column("wavelength_m");
  const auto& level = table.column("level_dB");
  const std::vector<long>& lines = table.lines;
  std::vector<RoughnessBand> out;
  for (std::size_t i = 0; i < wl.size(); ++i) {
    const long line = i < lines.size() ? lines[i] : 0;
    if (!roughness_band_index(wl[i]))
      throw InputError(
          fmt::format("{}:{}: wavelength_m = {}: not the centre wavelength of a one-third-octave band "
                      "(e.g. 0.1, 0.08, 0.063, 0.05, 0.04 m)",
                      path, line, wl[i]));
    out.push_back({wl[i], level[i]});
  }
  return out;
}

void read_roughness(Table& t, CaseSpec& c, const std::string& case_file, const std::string& what) {
  t.keys({"spectrum", "wavelengths", "levels", "spectrum_file", "offset", "wavelength_min", "wavelength_max",
          "per_band", "seed", "start", "end", "contact_filter"});
  RoughnessSpec s;
  const int given = t.has("spectrum") + (t.has("wavelengths") || t.has("levels")) + t.has("spectrum_file");
  if (given != 1)
    throw InputError(
        fmt::format("{}[{}]: give exactly one spectrum: spectrum = \"iso3095\" (built-in), "
                    "wavelengths = [...] with levels = [...] (dB re 1 µm), or spectrum_file = \"file.csv\" "
                    "(columns wavelength_m, level_dB)",
                    t.where(), t.path()));
  if (t.has("spectrum")) {
    t.choice("spectrum", {"iso3095"});
    s.source = "ISO 3095 limit";
    s.spectrum = iso3095_limit_spectrum();
  } else if (t.has("spectrum_file")) {
    const std::string file = *t.string_opt("spectrum_file");
    s.source = file;
    s.spectrum = read_spectrum_file(resolve_path(file, case_file));
  } else {
    if (!t.has("wavelengths")) t.missing("wavelengths", "the band centre wavelengths [m] of the levels");
    if (!t.has("levels")) t.missing("levels", "the band levels [dB re 1 µm], one per wavelength");
    const std::vector<double> wl = t.quantities("wavelengths", dim::length);
    const std::vector<double> lv = t.quantities("levels", dim::dimensionless, Check::any);
    if (wl.size() != lv.size())
      t.fail("levels",
             fmt::format("{} levels for {} wavelengths: give one level per wavelength", lv.size(), wl.size()));
    for (std::size_t i = 0; i < wl.size(); ++i) {
      if (!roughness_band_index(wl[i]))
        t.fail("wavelengths", fmt::format("{} m is not the centre wavelength of a one-third-octave band (e.g. 0.1, "
                                          "0.08, 0.063, 0.05, 0.04 m)",
                                          wl[i]));
      s.spectrum.push_back({wl[i], lv[i]});
    }
    s.source = "table";
  }
  double longest = 0, shortest = std::numeric_limits<double>::infinity();
  for (const RoughnessBand& b : s.spectrum) {
    longest = std::max(longest, b.wavelength);
    shortest = std::min(shortest, b.wavelength);
  }
  s.offset = t.quantity_or("offset", dim::dimensionless, 0.0, Check::any);
  s.wavelength_max = t.quantity_or("wavelength_max", dim::length, longest);
  s.wavelength_min = t.quantity_or("wavelength_min", dim::length, shortest);
  if (!(s.wavelength_min <= s.wavelength_max))
    t.fail("wavelength_min", fmt::format("must not exceed wavelength_max = {:.6g} m", s.wavelength_max));
  s.per_band = static_cast<int>(t.integer_or("per_band", 20, 1, 1000));
  s.seed = static_cast<std::uint64_t>(t.integer_or("seed", 1, 0, std::numeric_limits<long>::max()));
  s.start = t.quantity_or("start", dim::length, 0.0, Check::non_negative);
  if (c.window.moving && !t.has("end")) {  // a moving track window: rough all the way
    s.end = std::numeric_limits<double>::infinity();
    t.echo("end", "inf");
  } else {
    s.end = t.quantity_or("end", dim::length, c.track.length, Check::non_negative);
  }
  if (!(s.end > s.start)) t.fail("end", fmt::format("must be after start = {:.6g} m", s.start));
  check_on_rail(t, "end", s.start, s.end, c, "rough stretch");
  std::vector<std::pair<int, double>> levels;
  try {
    levels = roughness_band_levels(s.spectrum, s.offset, s.wavelength_min, s.wavelength_max);
  } catch (const InputError& e) {
    t.fail(t.has("wavelength_min") ? "wavelength_min" : t.has("wavelength_max") ? "wavelength_max" : "type", e.what());
  }
  double ms = 0;
  for (const auto& [k, l] : levels) ms += 1e-12 * std::pow(10.0, l / 10.0);
  c.notes.push_back(fmt::format(
      "{}: random roughness, seed = {}, spectrum {}{}: {} one-third-octave bands {:.4g} … {:.4g} m × {} sinusoids, "
      "rms {:.4g} µm; the same seed gives the same profile",
      what, s.seed, s.source, s.offset != 0 ? fmt::format(" {:+g} dB", s.offset) : std::string(), levels.size(),
      roughness_band_nominal_wavelength(levels.front().first), roughness_band_nominal_wavelength(levels.back().first),
      s.per_band, std::sqrt(ms) * 1e6));
  s.filter = read_filter(t, c, c.notes, what);
  c.irregularities.emplace_back(s);
}

void read_profile(Table& t, CaseSpec& c, const std::string& case_file, const std::string& what) {
  t.keys({"file", "x_column", "height_column", "max_gap", "contact_filter"});
  ProfileSpec s;
  const auto file = t.string_opt("file");
  if (!file) t.missing("file", "a CSV file with the columns x [m] and height [m] (positive up)");
  const std::string x_col = t.string_opt("x_column").value_or("x_m");
  const std::string h_col = t.string_opt("height_column").value_or("height_m");
  t.echo("x_column", x_col);
  t.echo("height_column", h_col);
  const double max_gap = t.quantity_or("max_gap", dim::length, 0.01);
  const std::string path = resolve_path(*file, case_file);
  s.file = *file;
  SignalTable table;
  try {
    table = read_signal_csv(path, {x_col, h_col});
  } catch (const InputError& e) {
    throw InputError(fmt::format("{} (the profile of {}{})", e.what(), t.where("file"), t.dotted("file")));
  }
  s.x = table.column(x_col);
  const auto& h = table.column(h_col);
  const std::vector<long>& lines = table.lines;
  auto line = [&](std::size_t i) { return i < lines.size() ? lines[i] : 0L; };
  if (s.x.size() < 2) throw InputError(fmt::format("{}: a profile needs at least 2 rows, got {}", path, s.x.size()));
  for (std::size_t i = 1; i < s.x.size(); ++i) {
    if (!(s.x[i] > s.x[i - 1]))
      throw InputError(
          fmt::format("{}:{}: {} = {} m does not increase (previous row, line {}: {} m); the profile's x "
                      "must increase strictly",
                      path, line(i), x_col, s.x[i], line(i - 1), s.x[i - 1]));
    if (s.x[i] - s.x[i - 1] > max_gap)
      throw InputError(
          fmt::format("{}:{}: gap of {:.6g} m from x = {} m (line {}) to x = {} m exceeds "
                      "{}.max_gap = {:.6g} m; fill the gap or raise max_gap",
                      path, line(i), s.x[i] - s.x[i - 1], s.x[i - 1], line(i - 1), s.x[i], t.path(), max_gap));
  }
  if (s.x.front() < 0 || s.x.back() > rail_end(c))
    throw InputError(fmt::format("{}: the profile x = {:.6g} … {:.6g} m must lie on the rail [0, {:.6g}] m", path,
                                 s.x.front(), s.x.back(), c.track.length));
  // Plausibility of the heights: a profile in mm or µm read as metres (a unit
  // mix-up) would launch the wheel with forces of 1e10 N and more, which the
  // model would compute without complaint. Rail roughness, squats and joints
  // are below a few mm, track geometry below a few cm.
  const auto highest =
      std::max_element(h.begin(), h.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  const std::size_t ih = static_cast<std::size_t>(highest - h.begin());
  if (std::abs(*highest) > kProfileHeightLimit)
    throw InputError(
        fmt::format("{}:{}: column '{}': height {} m at x = {} m exceeds {} m in magnitude, which no rail "
                    "or track irregularity reaches; heights must be in metres (is the column in mm or "
                    "µm?)",
                    path, line(ih), h_col, *highest, s.x[ih], kProfileHeightLimit));
  if (std::abs(*highest) > kProfileHeightNote)
    c.notes.push_back(
        fmt::format("{}: the measured height reaches {:.4g} mm at x = {:.6g} m ({}:{}); rail roughness "
                    "and local defects are usually below a few mm: check that {} is in metres",
                    what, *highest * 1e3, s.x[ih], *file, line(ih), h_col));
  s.depth.resize(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) s.depth[i] = -h[i];  // height up → depth r = −height
  c.notes.push_back(
      fmt::format("{}: measured profile {}: {} rows, x = {:.6g} … {:.6g} m, depth r = −{} linearly "
                  "interpolated, 0 outside",
                  what, *file, s.x.size(), s.x.front(), s.x.back(), h_col));
  s.filter = read_filter(t, c, c.notes, what);
  c.irregularities.emplace_back(s);
}

}  // namespace

void read_irregularities(std::vector<Table>& list, CaseSpec& c, double wheel_radius, Table& vehicle_wheel_where,
                         const std::string& case_file) {
  for (Table& t : list) {
    t.keys({"type"});
    const std::string type = t.choice("type", {"cosine_dip", "wheel_flat", "corrugation", "roughness", "profile"});
    const std::string what = fmt::format("{} ({})", t.path(), type);
    if (type == "cosine_dip")
      read_cosine_dip(t, c, what);
    else if (type == "wheel_flat")
      read_wheel_flat(t, c, wheel_radius, vehicle_wheel_where, what);
    else if (type == "corrugation")
      read_corrugation(t, c, what);
    else if (type == "roughness")
      read_roughness(t, c, case_file, what);
    else
      read_profile(t, c, case_file, what);
    if (type != "wheel_flat") {  // a rail irregularity: on one rail of two, or on every rail
      t.keys({"rail"});
      const int side = read_rail_side(t, c.track.rails);
      std::visit(
          [side](auto& spec) {
            if constexpr (requires { spec.rail; }) spec.rail = side;
          },
          c.irregularities.back());
    }
    t.finish();
  }
}

}  // namespace raildyn::reader
