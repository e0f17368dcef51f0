#pragma once
/// @file
/// Plausibility of a time-domain case (issue 21 §2, docs/errors.md §1 and §5):
/// values that are valid but absurd — most often a unit slip such as "66.2 MN"
/// for "66.2 kN" or a bare number read in SI units — give an error or a
/// warning that names the value, the plausible range and the slip it
/// suggests, instead of a run that ends with exit 0 and meaningless numbers.
///
/// Errors (the case cannot give a time-domain result):
///  - fewer than kMinSteps time steps in the run, or a step longer than the run;
///  - (check_critical_speed(), skipped by --allow-large) a speed above the
///    track's critical speed v_cr.
/// Warnings (printed before the run and in summary.json "warnings"):
///  - the static rail deflection under a wheel outside [0.01, 10] mm
///    (beam on elastic foundation, static_rail_deflection());
///  - a wheel load outside [1, 500] kN; a support stiffness, a rail section
///    value or a mass outside the ranges of kRanges;
///  - a speed above kNearCritical · v_cr;
///  - an irregularity that no wheel reaches in the run (behind the wheels or
///    beyond the run, the latter not when the run's length was given with
///    --set: shortened on purpose), named by its index and kind.
/// Notes (stderr and summary.json "notes"):
///  - a speed given as a bare number (read as m/s): "100 m/s = 360 km/h";
///  - a run that lasts longer than asked by more than kLongerRunNote (a whole
///    number of coarse steps), by how much;
///  - rail elements shorter than kRailHeight / 5: beam theory does not
///    describe the rail on that scale (the finer mesh adds cost, not accuracy).
///
/// Critical speed of a moving load on an Euler–Bernoulli beam on a Winkler
/// foundation (docs/theory.md §11): v_cr = (4 EI k_f / m²)^{1/4} with k_f the
/// support stiffness per metre of track (the static pad, ballast and
/// subgrade stiffness of a rail seat in series, divided by the mean support
/// spacing) and m the rail's mass per length plus the sleeper (and ballast)
/// masses per length, which move with the rail at the speeds concerned.

#include <functional>
#include <string>
#include <vector>

#include "raildyn/simulation/case.hpp"

namespace raildyn {

/// Fewest time steps a run may have.
inline constexpr long kMinSteps = 30;
/// A run longer than asked by more than this fraction (a whole number of
/// steps of a coarse time step) gets a note.
inline constexpr double kLongerRunNote = 0.005;
/// Fraction of the critical speed above which a warning is given.
inline constexpr double kNearCritical = 0.7;
/// A typical rail height (UIC 60: 172 mm) [m], for the mesh note.
inline constexpr double kRailHeight = 0.172;

/// What the case reader knows about where a value came from.
struct InputLocator {
  /// Prefix naming where a dotted key was given, e.g. "case.toml:56: " or
  /// "--set solver.time_step: " ("" if unknown).
  std::function<std::string(const std::string& key)> where;
  /// True if the key's value was a bare number (no unit).
  std::function<bool(const std::string& key)> bare_number;
};

struct Plausibility {
  std::vector<std::string> errors;    ///< each a complete message (with where())
  std::vector<std::string> warnings;  ///< each naming the key and value
  std::vector<std::string> notes;
};

/// Support stiffness per metre of track k_f [N/m²]: the mean over the
/// supports of the static pad, ballast (and subgrade) stiffness in series,
/// divided by the mean support spacing.
double support_stiffness_per_length(const TrackSpec& track);

/// Static rail deflection under one wheel load W [N] on a Winkler beam:
/// w0 = W β / (2 k_f), β = (k_f / (4 EI))^{1/4} [m].
double static_rail_deflection(const TrackSpec& track, double wheel_load);

/// Critical speed v_cr = (4 EI k_f / m²)^{1/4} [m/s] (see above).
double critical_speed(const TrackSpec& track);

/// All the checks above except the critical-speed error. Never throws.
Plausibility check_plausibility(const CaseSpec& spec, const InputLocator& where = {});

/// For the case reader (one line): appends the warnings and notes of
/// check_plausibility() to spec.warnings / spec.notes.
/// @throws InputError with the first error.
void apply_plausibility(CaseSpec& spec, const InputLocator& where);

/// @throws InputError if the speed is above the critical speed (`what`
/// prefixes the message; the CLI skips this check with --allow-large).
void check_critical_speed(const CaseSpec& spec, const std::string& what);

}  // namespace raildyn
