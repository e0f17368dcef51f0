#pragma once
/// @file
/// Track decay rate from transfer functions along the rail, as in EN 15461:2008
/// (and Jones, Thompson & Diehl 2006; docs/theory.md §7.2):
///
///     DR = 10·log10(e) / Σ_n ( ⟨|A(x_n)|²⟩ / ⟨|A(x_0)|²⟩ · Δx_n )   [dB/m],
///
/// A(x_n) the transfer FRF from a point force at x_0 (a mid-span) to the rail
/// at distance d_n = x_n − x_0 ≥ 0 (d_0 = 0: the point FRF), ⟨·⟩ the average
/// over a frequency band (energy, over frequency in Hz), Δx_n the spacing
/// weights: half the distance between the neighbouring positions, i.e.
/// Δx_0 = (d_1 − d_0)/2, Δx_n = (d_{n+1} − d_{n−1})/2, Δx_N = (d_N − d_{N−1})/2
/// (the sum is the trapezoid rule for ∫_{d_0}^{d_N} |A|²/|A_0|² dx), and
/// 10·log10(e) = 4.343 dB, the constant EN 15461 writes. Only
/// ratios enter, so receptance, mobility or accelerance give the same DR.
/// For one wave |A(x)|² = |A_0|² e^{−2βx} over a long, finely sampled range,
/// DR = 20·log10(e)·β = 8.686 β dB/m.
///
/// The finite-track version solves the FE track (track_receptances: one LU per
/// frequency for all positions); the infinite-track version uses the periodic
/// track (PeriodicTrack::receptances). The rail between nodes is read with the
/// element shape functions (plus the bubble term in the loaded element).

#include <utility>
#include <vector>

#include "raildyn/solver/hammer_test.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {

/// The EN 15461 distances from the excitation point in multiples of the
/// sleeper spacing L: 0, ¼, ½, ¾, 1, 5/4, 3/2, 7/4, 2, 3, 4, 5, 6, 8, 10,
/// 12, 16, 20, 24, 30, 36, 42, 48, 54, 66 (25 positions), times `spacing` [m].
std::vector<double> en15461_distances(double spacing);

/// Spacing weights Δx_n [m] of increasing distances (≥ 2 of them), see above.
/// Throws InputError unless the distances increase strictly.
std::vector<double> decay_weights(const std::vector<double>& distances);

/// DR [dB/m] from band-averaged squared magnitudes |A(d_n)|² (any unit; only
/// ratios to ratio2[0] enter) at the increasing `distances` [m] (d_0 the
/// excitation point). Throws InputError for sizes that differ or are
/// < 2, non-increasing distances, or |A(d_0)|² not > 0.
double decay_rate_from_squares(const std::vector<double>& distances, const std::vector<double>& squares);

/// A frequency band [lower, upper] [Hz], 0 < lower < upper.
using FrequencyBand = std::pair<double, double>;

/// `per_band` ≥ 1 frequencies [Hz] in a band: the centres (in log f) of
/// per_band equal log-intervals of [lower, upper].
std::vector<double> band_frequencies(const FrequencyBand& band, int per_band);

/// Decay rates per band.
struct DecayRate {
  std::vector<FrequencyBand> bands;  ///< as given
  std::vector<double> rate;          ///< [dB/m] per band
  std::vector<double> distances;     ///< [m] from the excitation point
};

/// Finite FE track: force at x_excitation, responses at x_excitation + d_n
/// (all on the rail, else std::out_of_range), force and responses on `rail`
/// (0 = left or the only rail, 1 = right of a two-rail track, else
/// std::out_of_range); A from track_point_receptances (with the rail's loss
/// factor as structural damping). |A|² averaged over per_band frequencies per
/// band (band_frequencies), weighted by f (the mean over the band in Hz).
/// `threads` as for track_receptances.
DecayRate track_decay_rate(const Track& track, double x_excitation, const std::vector<double>& distances,
                           const std::vector<FrequencyBand>& bands, int per_band = 10, int threads = 1, int rail = 0);

/// track_decay_rate of every rail of the track (index = rail), from one
/// factorisation of D(ω) per frequency for all rails' excitations.
std::vector<DecayRate> track_decay_rate_per_rail(const Track& track, double x_excitation,
                                                 const std::vector<double>& distances,
                                                 const std::vector<FrequencyBand>& bands, int per_band = 10,
                                                 int threads = 1);

/// The same for the infinite periodic track (x relative to a sleeper, as in
/// PeriodicTrack::receptances; a mid-span is x = L/2).
DecayRate infinite_track_decay_rate(const PeriodicTrack& track, double x_excitation,
                                    const std::vector<double>& distances, const std::vector<FrequencyBand>& bands,
                                    int per_band = 10);

/// Simulated roving-hammer measurement on the finite FE track, as EN 15461
/// is carried out on site: the accelerometer stays at x_sensor, the hammer
/// hits the rail at x_sensor + d_n, one time-domain hammer test per position
/// (simulated_hammer_test with `hammer`, its default half-sine pulse unless
/// force histories are given), and A(d_n; f) = U(f)/F(f) is the ratio of the
/// Fourier transforms of the recorded rail displacement and the force,
/// evaluated at the same band frequencies as track_decay_rate (a direct DFT
/// of the records, not the FFT bins), so both estimates weigh the bands
/// alike. By reciprocity A(d_n) equals the transfer receptance from x_sensor
/// to x_sensor + d_n, so the result approaches track_decay_rate as Δt → 0 and
/// the record length grows (Newmark's period elongation (ωΔt)²/12 and the
/// truncation of the record are the only differences, and, with a rail loss
/// factor, its viscous equivalent in the time domain, exact at f_ref only,
/// docs/theory.md §1.10). All positions are
/// marched in one Newmark loop (simulated_hammer_tests), split into `threads`
/// blocks side by side. @throws InputError if a band reaches above the
/// valid band of the pulse or for the errors of track_decay_rate and
/// simulated_hammer_test.
DecayRate roving_decay_rate(const Track& track, double x_sensor, const std::vector<double>& distances,
                            const std::vector<FrequencyBand>& bands, int per_band, const HammerOptions& hammer,
                            int threads = 1);

/// Simulated roving-sensor measurement on the finite FE track, as seed 000
/// §3.4 measured the decay rate at an insulated joint: the hammer stays at
/// x_hammer, the accelerometers are at x_hammer + d_n (all of them recorded
/// in one time-domain hammer test), and A(d_n; f) = U_n(f)/F(f) by direct DFT
/// at the band frequencies, reduced exactly as roving_decay_rate. On the
/// (reciprocal) FE track the two give the same transfer FRFs, so the results
/// agree up to the time discretisation; this one needs one simulation instead
/// of one per position. @throws as roving_decay_rate.
DecayRate roving_sensor_decay_rate(const Track& track, double x_hammer, const std::vector<double>& distances,
                                   const std::vector<FrequencyBand>& bands, int per_band, const HammerOptions& hammer);

}  // namespace raildyn
