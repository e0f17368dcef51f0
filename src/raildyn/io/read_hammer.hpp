#pragma once
/// @file
/// Reading a case for `raildyn hammer` (docs/input.md §16): the [track]
/// tables (read exactly as for `raildyn receptance`) and a [hammer] table —
/// the rail points, the hits (a half-sine pulse or a force history from a CSV
/// file) at named points, the sensors, the FRF quantities, the valid-band
/// criterion and the roving decay-rate options. The command is
/// commands/hammer.hpp.
///
/// Positions (`at`): "sleeper K", "midspan K" (K counted from the left),
/// "rail end left" / "rail end right" (the two rail ends at the track's only
/// rail joint; on a track without joints the track's ends x = 0 and x =
/// length), "rail end left J" / "rail end right J" (at joint J, counted from
/// the left), or `x` [m]. Every point becomes a rail node (exact nodal values).
///
/// Every bad input throws InputError naming file:line:key: a point outside
/// the rail or inside a joint's gap, a sensor separated from every hit by a
/// free gap (a hinge joint with k_θ = k_s = 0 and no joint bar: no FRF can
/// reach it through the rail), a force file with NaN or text (file:line:
/// column), a force history sampled too coarsely for hammer.f_max (its step
/// must be ≤ 1/(4 f_max)), a time step above 1/(4 f_max), a record shorter
/// than 100 steps.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raildyn/io/case_reader.hpp"
#include "raildyn/solver/frequency_response.hpp"

namespace raildyn {

/// A named rail point of [[hammer.point]].
struct HammerPoint {
  std::string name;  ///< column prefix
  double x = 0;      ///< [m]
  std::string at;    ///< as given ("rail end right", …), empty if by x
};

/// One hit of [[hammer.hit]]: a half-sine F0 sin(π t/T_p), 0 ≤ t ≤ T_p, or a
/// force history read from a CSV file (resampled linearly to hammer.time_step).
struct HammerHit {
  int point = 0;                ///< index into HammerSpec::points
  double pulse_duration = 0;    ///< T_p [s] (half-sine)
  double peak_force = 0;        ///< F0 [N] (half-sine)
  std::string force_file;       ///< resolved path, empty for a half-sine
  std::vector<double> history;  ///< force file: F(n Δt) [N], n = 0 … (zero afterwards)
};

struct HammerSpec {
  std::vector<HammerPoint> points;
  std::vector<HammerHit> hits;
  std::vector<int> sensors;                   ///< indices into points
  std::vector<FrfQuantity> quantities;        ///< FRF files written (default accelerance)
  double f_max = 0;                           ///< [Hz] upper end of the written FRFs
  double time_step = 0;                       ///< Δt [s], default 1/(40 f_max)
  double duration = 0.2;                      ///< record length [s]
  double window_decay = 0;                    ///< exponential window τ [s], 0 = none
  double valid_drop_dB = 10;                  ///< valid band: force spectrum within this of its peak [dB]
  bool roving = false;                        ///< EN 15461 decay rate (decay_rate.csv)
  bool roving_sensors = true;                 ///< true: sensors rove (seed 000 §3.4); false: the hammer roves
  int decay_point = 0;                        ///< the fixed hammer (or sensor) point, index into points
  std::vector<double> decay_distances;        ///< [m] from the decay point, increasing, first 0 (+x direction)
  double decay_f_min = 100, decay_f_max = 0;  ///< [Hz] one-third-octave bands with nominal frequency inside
  int decay_per_band = 10;
};

/// A hammer case as read: the track case (points as rail nodes) and [hammer].
struct LoadedHammerCase {
  LoadedTrackCase base;  ///< [track]; base.track has a node at every point
  HammerSpec hammer;
  std::vector<std::string> notes;
  nlohmann::ordered_json effective;  ///< effective input of [track] and [hammer]
};

/// Reads a hammer case file with the overrides "a.b.c=value" applied. @throws InputError.
LoadedHammerCase load_hammer_case(const std::string& path, const std::vector<std::string>& overrides = {});
/// Same, from TOML text; `name` names the file in messages and force files are relative to its folder.
LoadedHammerCase load_hammer_case_text(const std::string& text, const std::string& name,
                                       const std::vector<std::string>& overrides = {});

/// Column prefix of the FRF from hit point `hit` to sensor point `sensor`:
/// the point's name (direct) or "<hit>_to_<sensor>" (as `raildyn receptance`).
std::string hammer_frf_name(const HammerSpec& spec, int hit, int sensor);

}  // namespace raildyn
