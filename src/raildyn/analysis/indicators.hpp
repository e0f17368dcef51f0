#pragma once
/// @file
/// Impact indicators of a wheel–rail contact-force signal (seed 001 §3.1 four stages,
/// seed 003 Table 5, Jenkins et al. 1974 P1/P2 forces) and the dB comparison of two
/// band spectra (seed 003 uses ±3 dB). Definitions in full: docs/analysis.md §3.
///
/// Signal: samples P_i = P(t_i), t_i = t0 + i/fs, compression positive (a contact force
/// is ≥ 0 while in contact). Any force unit may be used (N throughout raildyn); every
/// level below is in the unit of the signal. Times are in s on the signal's time axis.
/// Between samples the signal is taken as piecewise linear (crossing times and the
/// contact-loss duration are interpolated).
///
/// Definitions (P_s = quasi-static level, b = settle_band, δ = onset_threshold):
///   P_s        given; else the median of the samples in [static_window_begin, static_window_end];
///              else the median of the samples before the onset.
///   t_onset    given; else the first sample with |P − P_ref| > δ·P_ref, where P_ref is P_s if it
///              is given or taken from a window, otherwise the median of the whole record.
///   P_max, P_min and their times: over the whole record (first occurrence).
///   impact factor = P_max / P_s; max loading = (P_max − P_s)/P_s·100 %;
///   max unloading = (P_s − P_min)/P_s·100 % (100 % when contact is lost, > 100 % if P_min < 0).
///   P1         max of the raw signal in [t_onset, t_onset + p1_window] (the short, high-frequency
///              peak: Jenkins et al. observe it ≈ 0.25–0.5 ms after the joint).
///   P2         max of the signal low-pass filtered (Butterworth, p2_filter_order, zero phase, cut-off
///              p2_cutoff_Hz) in [t_P1, t_onset + p2_window] (the later, lower-frequency peak, ≈ 5–10 ms
///              after the joint, wheelset and rail moving together on the track stiffness).
///   contact loss: total time with P(t) ≤ contact_loss_threshold.
///   four stages (seed 001): quasi-static until t_onset; forced vibration t_onset … t_forced_end with
///              t_forced_end = t_onset + excitation_duration if given, else the first time at or after
///              t_P1 at which |P − P_s| ≤ b·P_s; free vibration t_forced_end … t_free_end with
///              t_free_end = max(t_forced_end, time after which |P − P_s| ≤ b·P_s up to the end of the
///              record); quasi-static after t_free_end.
///
/// All functions throw InputError on bad input, naming the argument and its valid range.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/core/names.hpp"

namespace raildyn::analysis {

/// Options of impact_indicators. NaN means "not given".
struct ImpactOptions {
  double t0 = 0.0;                                                 ///< time of sample 0 [s]
  double static_level = std::numeric_limits<double>::quiet_NaN();  ///< P_s if known [unit of P], > 0
  double static_window_begin =
      std::numeric_limits<double>::quiet_NaN();  ///< median window start [s] (give both or neither)
  double static_window_end = std::numeric_limits<double>::quiet_NaN();  ///< median window end [s]
  double onset_time =
      std::numeric_limits<double>::quiet_NaN();  ///< t_onset if known [s] (e.g. defect position / speed)
  double onset_threshold = 0.05;                 ///< δ in (0, 1): onset when |P − P_ref| first exceeds δ·P_ref [-]
  double p1_window = 2e-3;                       ///< T1 > 0: P1 sought in [t_onset, t_onset + T1] [s]
  double p2_window = 20e-3;             ///< T2 > T1: P2 sought in [t_P1, t_onset + T2] (clipped to the record) [s]
  double p2_cutoff_Hz = 200.0;          ///< low-pass cut-off for P2, in (0, fs/2) [Hz]
  int p2_filter_order = 4;              ///< Butterworth order of the P2 low-pass, ≥ 1 [-]
  double contact_loss_threshold = 0.0;  ///< contact counted as lost while P ≤ this [unit of P]
  double settle_band = 0.05;  ///< b in (0, 1): "back at the quasi-static level" means |P − P_s| ≤ b·P_s [-]
  double excitation_duration = std::numeric_limits<double>::quiet_NaN();  ///< ≥ 0: defect length / speed [s]; NaN: end
                                                                          ///< of forced vibration from the signal
};

/// How P_s was obtained.
enum class StaticLevelSource {
  given,            ///< ImpactOptions::static_level
  window_median,    ///< median of the samples in the static window
  pre_onset_median  ///< median of the samples before t_onset
};

/// Indicators of one impact. Levels in the unit of the signal, times in s, NaN where undefined.
struct ImpactIndicators {
  double static_level;              ///< P_s, quasi-static level [unit of P]
  StaticLevelSource static_source;  ///< how P_s was obtained
  double max_value;                 ///< P_max over the record [unit of P]
  double t_max;                     ///< time of P_max [s]
  double min_value;                 ///< P_min over the record [unit of P]
  double t_min;                     ///< time of P_min [s]
  double impact_factor;             ///< P_max / P_s [-]
  double max_loading_pct;           ///< (P_max − P_s)/P_s·100 [%]
  double max_unloading_pct;         ///< (P_s − P_min)/P_s·100 [%]
  bool impact_detected;          ///< false if the onset was neither given nor detected (then the fields below are NaN)
  double t_onset;                ///< start of the forced vibration [s]
  double p1;                     ///< P1 [unit of P]
  double t_p1;                   ///< time of P1 [s]
  double p2;                     ///< P2 (of the low-pass-filtered signal) [unit of P]
  double t_p2;                   ///< time of P2 [s]
  double t_forced_end;           ///< end of forced vibration [s] (NaN if the signal never returns)
  double t_free_end;             ///< end of free vibration [s] (NaN if not settled by the end of the record)
  double contact_loss_duration;  ///< total time with P ≤ threshold [s] (independent of the onset)
  std::size_t contact_loss_episodes;  ///< number of separate intervals with P ≤ threshold [-]
  double t_contact_loss_start;        ///< start of the first such interval [s] (NaN if none)
};

/// Impact indicators of the force signal x sampled at fs [Hz] (> 0); x must be non-empty and finite.
ImpactIndicators impact_indicators(std::span<const double> x, double fs, const ImpactOptions& options = {});

/// Total time [s] during which the linearly interpolated signal x (sampled at fs [Hz] > 0)
/// is ≤ threshold [unit of x]; 0 for fewer than two samples.
double duration_at_or_below(std::span<const double> x, double fs, double threshold);

// --- dB comparison of band spectra -------------------------------------------------------

/// What the values of a spectrum are.
enum class SpectrumQuantity {
  level_dB,  ///< levels already in dB (same reference): difference a − b
  power,     ///< power-like, > 0 (PSD, mean square, energy): 10·log10(a/b)
  amplitude  ///< amplitude-like, > 0 (rms, magnitude, peak): 20·log10(a/b)
};

/// Per-band difference of two spectra in dB (a relative to b); a.size() must equal b.size().
std::vector<double> spectrum_difference_dB(std::span<const double> a, std::span<const double> b,
                                           SpectrumQuantity quantity = SpectrumQuantity::level_dB);

/// Values of a spectrum on band centres (one-third-octave bands or any list of frequencies).
struct BandValues {
  std::vector<double> centre_Hz;  ///< band centre frequencies [Hz]
  std::vector<double> value;      ///< one value per band [dB or linear, see SpectrumQuantity]
};

/// Result of compare_spectra.
struct SpectrumComparison {
  std::vector<double> centre_Hz;      ///< band centres [Hz] (those of a)
  std::vector<double> difference_dB;  ///< a − b per band [dB]
  std::vector<std::size_t> failing;   ///< indices of the bands with |difference| > tolerance, ascending
  double tolerance_dB;                ///< N of the ±N dB check [dB]
  double max_abs_difference_dB;       ///< max |difference| [dB]
  bool pass;                          ///< no band fails
};

/// Compare a with b band by band; the band centres must agree to 1e-6 relative.
/// A band fails if |a − b| > tolerance_dB (finite, ≥ 0) in dB.
SpectrumComparison compare_spectra(const BandValues& a, const BandValues& b, double tolerance_dB = 3.0,
                                   SpectrumQuantity quantity = SpectrumQuantity::level_dB);

/// The same for two one-third-octave results (octave.hpp): compares the band levels
/// (BandLevel::level, exact centres BandLevel::band.centre); both must have the same reference.
SpectrumComparison compare_spectra(const BandSpectrum& a, const BandSpectrum& b, double tolerance_dB = 3.0);

}  // namespace raildyn::analysis

namespace raildyn {

/// Names of the static-level sources (as reported in results).
template <>
struct EnumNames<analysis::StaticLevelSource> {
  static constexpr std::array<NamedValue<analysis::StaticLevelSource>, 3> table{
      {{analysis::StaticLevelSource::given, "given"},
       {analysis::StaticLevelSource::window_median, "window_median"},
       {analysis::StaticLevelSource::pre_onset_median, "pre_onset_median"}}};
};

}  // namespace raildyn
