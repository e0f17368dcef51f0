// Reading [receptance] (`raildyn receptance`, docs/input.md §8): the rail
// points, the frequency grid, the FRF quantities and the decay-rate options.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/io/case_sections.hpp"
#include "raildyn/solver/decay_rate.hpp"
#include "raildyn/track/mesh_resolution.hpp"
#include "raildyn/track/track_forces.hpp"

namespace raildyn::reader {

namespace {

/// x of a named rail position (`at`): "sleeper K" (K = 1 … number of sleepers,
/// counted from the left), "midspan K" (half-way between sleepers K and K+1),
/// "rail end left" (x = 0), "rail end right" (x = track length).
double named_position(Table& p, const std::string& at, const TrackSpec& tr) {
  std::istringstream in(at);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  const auto& sup = tr.supports;
  const long n = static_cast<long>(sup.size());
  const std::string forms = fmt::format(
      "expected \"sleeper K\" (K = 1 … {}), \"midspan K\" (K = 1 … {}), \"rail end left\" or \"rail end right\"", n,
      n - 1);
  auto index = [&](const std::string& s, long hi, const char* what) {
    long k = 0;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), k);
    if (ec != std::errc() || ptr != s.data() + s.size())
      p.fail("at", fmt::format("'{}' is not a whole number; {}", s, forms));
    if (k < 1 || k > hi)
      p.fail("at", fmt::format("{} {} does not exist: the track has {} sleepers, numbered 1 … {} from the left, so {} "
                               "K must be in 1 … {}",
                               what, k, n, n, what, hi));
    return static_cast<std::size_t>(k);
  };
  if (w.size() == 2 && w[0] == "sleeper") return sup[index(w[1], n, "sleeper") - 1].position;
  if (w.size() == 2 && w[0] == "midspan") {
    if (n < 2) p.fail("at", "the track has a single sleeper: there is no mid-span between two sleepers");
    const std::size_t k = index(w[1], n - 1, "midspan");
    return 0.5 * (sup[k - 1].position + sup[k].position);
  }
  if (w.size() == 3 && w[0] == "rail" && w[1] == "end" && w[2] == "left") return 0.0;
  if (w.size() == 3 && w[0] == "rail" && w[1] == "end" && w[2] == "right") return tr.length;
  p.fail("at", forms);
}

/// The decay-rate keys of [receptance] (docs/input.md §8.2): EN 15461 track
/// decay rate from transfer FRFs at the standard positions.
void read_decay(Table& t, const TrackSpec& tr, ReceptanceSpec& r) {
  DecaySpec& d = r.decay;
  d.enabled = t.has("decay_rate") && t.boolean_or("decay_rate", false);  // absent: not echoed
  if (!d.enabled) {
    for (const char* k : {"decay_positions", "decay_at", "decay_f_min", "decay_f_max", "decay_track", "decay_per_band",
                          "decay_hammer_time_step", "decay_hammer_duration"})
      if (t.has(k)) t.fail(k, "is used only with receptance.decay_rate = true");
    return;
  }
  const std::string track_kind = t.choice("decay_track", {"finite", "infinite", "roving"}, "finite");
  d.infinite = track_kind == "infinite";
  d.roving = track_kind == "roving";
  if (d.roving && tr.rails == 2)
    t.fail("decay_track",
           "the simulated roving-hammer test hits the left rail only; on a two-rail track use "
           "decay_track = \"finite\", which gives the decay rate of each rail");
  if (d.roving && !tr.nonreflecting_ends.empty())
    t.fail("decay_track",
           "the simulated roving-hammer test is a time-domain simulation, and the non-reflecting rail ends "
           "(track.ends = \"nonreflecting\") exist in the frequency domain and in raildyn run only: use "
           "decay_track = \"finite\"");
  if (!d.roving)
    for (const char* k : {"decay_hammer_time_step", "decay_hammer_duration"})
      if (t.has(k)) t.fail(k, "is used only with receptance.decay_track = \"roving\" (simulated roving-hammer test)");
  d.per_band = static_cast<int>(t.integer_or("decay_per_band", 10, 1, 1000));
  d.f_min = t.quantity_or("decay_f_min", dim::frequency, 100.0);
  d.f_max = t.quantity_or("decay_f_max", dim::frequency, r.grid.f_max);
  if (!(d.f_min <= d.f_max)) t.fail("decay_f_min", fmt::format("must not exceed decay_f_max = {:.6g} Hz", d.f_max));
  if (d.f_max > r.grid.f_max)
    t.fail("decay_f_max",
           fmt::format("must not exceed receptance.f_max = {:.6g} Hz (the mesh is checked up to f_max)", r.grid.f_max));
  const auto bands = analysis::third_octave_bands(d.f_min, d.f_max);
  if (bands.empty())
    t.fail("decay_f_min",
           fmt::format("no one-third-octave band has its nominal frequency in [{:.6g}, {:.6g}] Hz", d.f_min, d.f_max));
  if (d.roving) {
    // Δt: 40 steps per period of the top band's upper edge (Newmark's period
    // elongation there ≈ (2π/40)²/12 = 0.2 %, which keeps the decay rate within
    // ≈ 0.5 % of the frequency-domain value; 20 steps gave 2 % in the lightly
    // damped bands); a record long enough for the track's response to die out.
    const double f_top = bands.back().upper;
    d.hammer_time_step = t.quantity_or("decay_hammer_time_step", dim::time, 1.0 / (40 * f_top));
    if (!(d.hammer_time_step <= 1.0 / (4 * f_top)))
      t.fail("decay_hammer_time_step",
             fmt::format("must resolve the top band (up to {:.6g} Hz) with at least 4 steps per period, i.e. be "
                         "<= {:.3g} s (40 steps, the default {:.3g} s, keep the period error at 0.2 %)",
                         f_top, 1.0 / (4 * f_top), 1.0 / (40 * f_top)));
    d.hammer_duration = t.quantity_or("decay_hammer_duration", dim::time, 0.2);
    if (!(d.hammer_duration >= 100 * d.hammer_time_step) || d.hammer_duration / d.hammer_time_step > 1e7)
      t.fail("decay_hammer_duration",
             fmt::format("must span 100 … 1e7 time steps of {:.3g} s (the record of each hit must outlast the "
                         "track's response)",
                         d.hammer_time_step));
  }
  const auto& sup = tr.supports;
  if (sup.size() < 2)
    t.fail("decay_rate", "needs a track with at least 2 sleepers (the positions are in sleeper spacings)");
  const double L = sup[1].position - sup[0].position;  // the spacing of the first two sleepers
  if (t.is_array("decay_positions")) {
    d.distances = t.quantities("decay_positions", dim::length, Check::non_negative);
    if (d.distances.size() < 2 || d.distances[0] != 0)
      t.fail("decay_positions", "must list at least 2 distances from the excitation point, the first 0 m");
    for (std::size_t n = 1; n < d.distances.size(); ++n)
      if (!(d.distances[n] > d.distances[n - 1])) t.fail("decay_positions", "the distances must increase");
  } else {
    t.choice("decay_positions", {"en15461"}, "en15461");
    d.distances = en15461_distances(L);
  }
  const double reach = d.distances.back();
  if (d.infinite) {
    try {
      (void)periodic_cell(tr);
    } catch (const InputError& e) {
      t.fail("decay_track", fmt::format("the infinite track continues [track] periodically, which needs identical, "
                                        "equally spaced sleepers: {}",
                                        e.what()));
    }
    if (tr.rails == 2)
      t.fail("decay_track",
             "the decay rate on two rails (track.rails = 2) is computed on the finite track: use "
             "decay_track = \"finite\"");
  }
  // The loaded mid-span: decay_at = "midspan K", or the one that centres the range on the rail.
  const long n = static_cast<long>(sup.size());
  long k = 0;
  if (auto at = t.string_opt("decay_at")) {
    std::istringstream in(*at);
    std::string word, rest;
    in >> word >> k;
    if (word != "midspan" || in.fail() || (in >> rest) || k < 1 || k > n - 1)
      t.fail("decay_at", fmt::format("expected \"midspan K\" with K = 1 … {} (the force is applied at a mid-span, "
                                     "as in EN 15461)",
                                     n - 1));
  } else {
    k = std::clamp(std::lround((tr.length - reach) / 2 / L), 1L, n - 1);
  }
  d.at = fmt::format("midspan {}", k);
  d.x_excitation = 0.5 * (sup[k - 1].position + sup[k].position);
  t.echo("decay_at", d.at);
  if (!d.infinite && !(d.x_excitation + reach < tr.length)) {
    const double need = reach + 1.5 * L;  // from midspan 1 (x = L for a uniform track) to the last position + ½ bay
    long k_max = 0;                       // the last mid-span that still fits
    for (long j = 1; j < n; ++j)
      if (0.5 * (sup[j - 1].position + sup[j].position) + reach < tr.length) k_max = j;
    if (t.has("decay_at") && k_max > 0)
      t.fail("decay_at", fmt::format("the decay positions reach {:.6g} m from the excitation at x = {:.6g} m, beyond "
                                     "the rail end at {:.6g} m: use a mid-span K ≤ {} or a longer track",
                                     reach, d.x_excitation, tr.length, k_max));
    t.fail(t.has("decay_at") ? "decay_at" : "decay_rate",
           fmt::format("the decay positions reach {:.6g} m from the excitation at x = {:.6g} m ({}), beyond the rail "
                       "end at {:.6g} m: the finite track must be longer than x_excitation + {:.6g} m, i.e. at least "
                       "{:.6g} m ({} bays of {:.6g} m) with the excitation at mid-span 1; about 3 times the range "
                       "({} bays) keeps the end reflections small. Or use decay_track = \"infinite\"",
                       reach, d.x_excitation, d.at, tr.length, reach, need, static_cast<long>(std::ceil(need / L)), L,
                       static_cast<long>(std::ceil(3 * reach / L))));
  }
  const double layer = tr.absorbing.length;  // absorbing rail ends: the positions stay between the layers
  if (!d.infinite && layer > 0 && (d.x_excitation < layer || d.x_excitation + reach > tr.length - layer))
    t.fail(t.has("decay_at") ? "decay_at" : "decay_rate",
           fmt::format("the decay positions run from x = {:.6g} m to {:.6g} m ({}), into an absorbing layer "
                       "(track.ends = \"absorbing\": x < {:.6g} m and x > {:.6g} m are damping layers, not track): "
                       "lengthen the track or use decay_track = \"infinite\"",
                       d.x_excitation, d.x_excitation + reach, d.at, layer, tr.length - layer));
}

}  // namespace

/// Reads [receptance] for the track `tr`, adds a rail node at every point
/// (tr.extra_nodes) and checks that the mesh resolves f_max.
void read_receptance(Table& t, TrackSpec& tr, ReceptanceSpec& r, std::vector<std::string>& notes) {
  t.keys({"quantity",
          "f_min",
          "f_max",
          "count",
          "spacing",
          "point",
          "excitation",
          "response",
          "pairs",
          "peak_prominence",
          "decay_rate",
          "decay_positions",
          "decay_at",
          "decay_f_min",
          "decay_f_max",
          "decay_track",
          "decay_per_band",
          "decay_hammer_time_step",
          "decay_hammer_duration",
          "support_stiffness",
          "rail"});
  r.quantities.clear();
  r.quantities = t.enum_choices("quantity", std::vector{FrfQuantity::receptance});
  FrequencyGrid& g = r.grid;
  g.f_min = t.quantity("f_min", dim::frequency, Check::non_negative);
  g.f_max = t.quantity("f_max", dim::frequency);
  g.count = static_cast<int>(t.integer_or("count", 400, 2, 1000000));
  g.logarithmic = t.choice("spacing", {"log", "linear"}, "log") == "log";
  if (!(g.f_min < g.f_max)) t.fail("f_min", fmt::format("must be below f_max = {:.6g} Hz", g.f_max));
  if (g.logarithmic && !(g.f_min > 0))
    t.fail("f_min",
           "a logarithmic grid (spacing = \"log\") needs f_min > 0; use spacing = \"linear\" to start at 0 Hz");
  r.peak_prominence_dB = t.quantity_or("peak_prominence", dim::dimensionless, 1.0, Check::non_negative);
  r.support_stiffness = t.boolean_or("support_stiffness", false);
  r.infinite = t.choice("rail", {"finite", "infinite"}, "finite") == "infinite";
  if (!r.infinite && !tr.non_periodic.empty())  // commands/receptance.cpp classify_peaks needs the infinite track
    notes.push_back(
        fmt::format("the track is not periodic ({}): the FRF peaks are not classified against the "
                    "infinite periodic track (it has no periodic reference)",
                    tr.non_periodic.front()));
  if (r.infinite) {
    try {
      (void)periodic_cell(tr);
    } catch (const InputError& e) {
      t.fail("rail", fmt::format("the infinite track continues [track] periodically, which needs identical, "
                                 "equally spaced sleepers: {}",
                                 e.what()));
    }
    if (!(g.f_min > 0)) t.fail("rail", "the infinite track has no static (0 Hz) receptance here: use f_min > 0");
  }

  auto points = t.tables("point");
  if (points.empty())
    t.missing("point", "at least one [[receptance.point]] with a name and either x or at, e.g. at = \"midspan 50\"");
  std::vector<std::string> names;
  for (Table& p : points) {
    p.keys({"name", "x", "at", "rail", "on"});
    FrfPoint pt;
    auto name = p.string_opt("name");
    if (!name) p.missing("name", "a name for the output columns, e.g. \"midspan\"");
    pt.name = *name;
    if (pt.name.empty() || pt.name.find_first_of(" ,\"\t") != std::string::npos)
      p.fail("name", "must be non-empty without spaces, commas or quotes");
    if (std::find(names.begin(), names.end(), pt.name) != names.end()) p.fail("name", "is used by another point");
    const bool by_x = p.has("x"), by_at = p.has("at");
    if (by_x == by_at)
      throw InputError(
          fmt::format("{}[{}]: give exactly one of 'x' (position [m]) or 'at' (\"sleeper K\", "
                      "\"midspan K\", \"rail end left\", \"rail end right\")",
                      p.where(by_x ? "at" : ""), p.path()));
    const std::string key = by_x ? "x" : "at";
    if (by_x) {
      pt.x = p.quantity("x", dim::length, Check::any);
      if (!(pt.x >= 0 && pt.x <= tr.length))
        p.fail("x", fmt::format("must lie on the rail [0, {:.6g}] m (track.bays × track.spacing)", tr.length));
    } else {
      pt.at = *p.string_opt("at");
      pt.x = named_position(p, pt.at, tr);
    }
    const double layer = tr.absorbing.length;
    if (layer > 0 && (pt.x < layer || pt.x > tr.length - layer))
      p.fail(key, fmt::format("x = {:.6g} m lies in an absorbing layer (track.ends = \"absorbing\": x < {:.6g} m and "
                              "x > {:.6g} m are damping layers, not track): choose a point between them",
                              pt.x, layer, tr.length - layer));
    const bool left = pt.x == 0, right = pt.x == tr.length;
    if ((left && tr.left_end != RailEnd::free) || (right && tr.right_end != RailEnd::free))
      p.fail(key, fmt::format("x = {:.6g} m is the {} rail end, which is {} (track.ends): the rail does not move "
                              "there and every FRF of this point is zero; use track.ends = \"free\" for a rail end "
                              "at a joint",
                              pt.x, left ? "left" : "right", name_of(left ? tr.left_end : tr.right_end)));
    const int side = read_rail_side(p, tr.rails);
    if (tr.rails == 2 && side < 0)
      p.fail("rail", "a receptance point on a two-rail track lies on one rail: \"left\" or \"right\"");
    pt.rail = std::max(side, 0);
    const std::string on =
        p.has("on") ? p.choice("on", {"rail", "sleeper", "ballast", "soil"}) : "rail";  // echoed only when given
    pt.sleeper = on != "rail";
    pt.body = on == "ballast" ? SupportBody::ballast : (on == "soil" ? SupportBody::soil : SupportBody::sleeper);
    if (pt.sleeper && r.infinite)
      p.fail("on", "points on the sleeper, ballast or soil need the finite track (rail = \"finite\")");
    if (on == "ballast" || on == "soil") {  // of the support nearest to x (a zone may have left it without)
      const SupportSpec& near = tr.supports[nearest_support_index(tr.supports, pt.x)];
      const SupportModel& seat = near.seat_model(pt.rail);
      const bool any = std::any_of(tr.supports.begin(), tr.supports.end(), [&](const SupportSpec& s) {
        return on == "ballast" ? s.seat_model(pt.rail).ballast_mass > 0 : s.seat_model(pt.rail).soil.stiffness > 0;
      });
      const char* what = on == "ballast" ? "ballast mass (track.ballast.mass)" : "soil ([track.soil])";
      if (!any) p.fail("on", fmt::format("the track has no {}", what));
      if (on == "ballast" ? seat.ballast_mass == 0 : !(seat.soil.stiffness > 0))
        p.fail("on", fmt::format("the support nearest to x = {:.6g} m (at {:.6g} m) has no {}: a [[track.zone]] "
                                 "leaves it without; choose a point over a support that has it",
                                 pt.x, near.position, what));
    }
    p.finish();
    names.push_back(pt.name);
    r.points.push_back(pt);
    if (pt.x > 0 && pt.x < tr.length) tr.extra_nodes.push_back(pt.x);  // exact nodal values
  }

  auto index_of = [&](const std::string& s) {
    return static_cast<int>(std::find(names.begin(), names.end(), s) - names.begin());
  };
  if (!t.has("excitation"))
    t.missing("excitation", fmt::format("the names of the points loaded by the unit force, e.g. [\"{}\"]", names[0]));
  const std::vector<std::string> exc = t.choices("excitation", names, {});
  const bool direct = t.choice("pairs", {"all", "direct"}, "all") == "direct";
  if (direct && t.has("response"))
    t.fail("response", "not used with pairs = \"direct\" (each excitation point is its own response point)");
  const std::vector<std::string> resp = direct ? exc : t.choices("response", names, exc);
  r.pairs.clear();
  for (const auto& e : exc)
    for (const auto& q : resp)
      if (!direct || e == q) r.pairs.push_back({index_of(e), index_of(q)});

  // The mesh must resolve the bending wave of the rail at f_max (track/mesh_resolution.hpp).
  const MeshResolution m = mesh_resolution(tr, g.f_max);
  if (!m.accurate()) {
    if (!m.resolved() && m.elements_per_bay_min > 1000)
      t.fail("f_max", fmt::format("the rail mesh cannot resolve this frequency: the bending wavelength at f_max is "
                                  "{:.3g} m, shorter than {:g} elements even with the largest track.elements_per_bay "
                                  "(1000); lower f_max to at most {:.0f} Hz for this mesh",
                                  m.wavelength, kMinElementsPerWavelength, std::floor(m.f_min)));
    if (!m.resolved())
      t.fail("f_max", fmt::format("the rail mesh cannot resolve this frequency: the bending wavelength at f_max is "
                                  "{:.3g} m, only {:.3g} elements of {:.3g} m (at least {:g} are needed, {:g} for a "
                                  "few % accuracy); raise track.elements_per_bay to at least {} ({} for {:g} per "
                                  "wavelength) or lower f_max to at most {:.0f} Hz",
                                  m.wavelength, m.per_wave, m.element, kMinElementsPerWavelength,
                                  kGoodElementsPerWavelength, m.elements_per_bay_min, m.elements_per_bay_good,
                                  kGoodElementsPerWavelength, std::floor(m.f_min)));
    notes.push_back(
        fmt::format("receptance.f_max = {:.6g} Hz: the rail bending wavelength there is {:.3g} m, {:.3g} "
                    "rail elements; above about {:.0f} Hz (fewer than 6 elements per wavelength) the FRFs "
                    "may be off by several % up to about 20 %; track.elements_per_bay = {} would give 6 "
                    "at f_max",
                    g.f_max, m.wavelength, m.per_wave, std::floor(m.f_good), m.elements_per_bay_good));
  }
  read_decay(t, tr, r);
  t.finish();
}

/// [receptance] in a case for `raildyn run`: checked like for `raildyn
/// receptance` (so that a typo is caught), then ignored.
void check_receptance_of_run(Table& t, CaseSpec& c) {
  TrackSpec track = c.track;
  ReceptanceSpec unused;
  std::vector<std::string> unused_notes;
  read_receptance(t, track, unused, unused_notes);
  c.notes.push_back("[receptance] is used by `raildyn receptance` only; `raildyn run` checked it and ignores it");
}

}  // namespace raildyn::reader
