#pragma once
/// @file
/// Impact noise of a run (docs/theory.md §14.6): the sound radiated by the
/// rail from its vertical velocity v(x_i, t) recorded along x around the
/// receivers (rail velocity probes, docs/input.md §17.5), by the sleepers
/// from their vertical velocities (sleeper velocity probes, one per sleeper
/// within rail_span of a receiver) and by each wheel from its rigid-body
/// vertical velocity (the central difference of its displacement channel
/// zw, at its position channel x, moving).
///
/// Per record (rail probes at x_i sorted, quadrature weights Δx_i = half the
/// distance between the neighbours, the end probes half their one interval;
/// sleepers k; wheels j): the record (mean removed) optionally high-passed by
/// a causal 4th-order Butterworth filter (noise.high_pass; seed 000's 100 Hz),
/// then its one-third-octave mean squares ⟨v²⟩_b by the FFT-band method
/// (analysis/octave.hpp) over the whole record. Per band (BEM and piston
/// efficiencies at the exact centre f_m, as §14.5):
///   W_rail = ρ c σ_V P Σ_i ⟨v_i²⟩_b Δx_i,  W_sleeper = ρ c σ_s S_s Σ_k ⟨v_k²⟩_b,
///   W_wheel = ρ c σ_w S_w Σ_j ⟨v_j²⟩_b                                 [W]
/// (σ_s the baffled rectangular piston sleeper_length × sleeper_width, S_s its
/// area; σ_w the baffled circular piston of radius wheel_radius, S_w = 2πa²).
/// Pressure at the receivers:
///   rail, section receiver: ⟨p²⟩ = |p₁(y_r, z_r − rail_height)|² ⟨v²⟩_b of the probe nearest x_r
///   rail, line receiver:    ⟨p²⟩ = Σ_i ρ c σ_V P ⟨v_i²⟩_b Δx_i [1/(4πR_i²) (+ 1/(4πR'_i²))]
///   sleepers: point sources on the ground plane (x_k, 0, 0), half space:
///             ⟨p²⟩ = Σ_k ρ c W_k /(2πR_k²)  (as raildyn freq)
///   wheels:   a point source at (x_j(t), 0, rail_height + section top + wheel_radius):
///             ⟨p²⟩ = ρ c σ_w S_w ⟨G_j(t) v_j,b(t)²⟩, G = 1/(4πR²) (+ 1/(4πR'²)),
///             v_j,b the band's part of the record (the FFT bins of the band)
/// (analysis::incoherent_line_pressure_squared; rigid ground adds the image).
/// Fast-weighted level vs time (IEC 61672-1, τ = 0.125 s) at each receiver:
/// the records band-passed per band (3rd-order Butterworth band-pass, 6 poles,
/// causal; multirate: each band at ≥ 8 times its upper edge, docs/theory.md
/// §14.6), p²(t) = Σ_b 10^{W(f_m)/10} Σ_k K_b,k v_k,b(t)² with K the factors
/// above (|p₁|² for the nearest probe, or ρcσ_V PΔx_i/(4πR_i²) …; G_j(t) for
/// a wheel), then y' = (p² − y)/τ (exact exponential step),
/// L_F = 10 log10(y/(20 µPa)²).
/// Modal wheels (model C with the modes file's radiation columns, docs/theory.md
/// §14.7): each mode k radiates incoherently from its modal velocity η̇_k
/// (channel etadot_<wheel>.mode<k>), a point source at its wheel's centre:
///   W_k = ρ c [σ_rad,n S_t R_k² + σ_ax,n S_d A_k²] ⟨η̇_k²⟩_b,
/// S_t = 2πab (tread), S_d = 2πa² (web, both faces), R_k, A_k the rms radial and
/// axial velocities per unit modal velocity; the radial part adds to "wheel",
/// the axial part is source "wheel_axial".

#include <string>
#include <vector>

#include "raildyn/simulation/case.hpp"
#include "raildyn/simulation/noise.hpp"

namespace raildyn {

/// A wheel's records: its contact position x(t) [m] and vertical displacement z(t) [m].
struct WheelNoiseRecord {
  std::string name;
  std::vector<double> position, displacement;
};

/// The velocity records [m/s] at the rail probe positions x [m] (any order),
/// of the sleepers at sleeper_x [m], and the wheels' records, sampled at fs
/// [Hz], all of the same length. Sleepers and wheels may be absent.
struct RailVelocityRecords {
  std::vector<double> x;
  std::vector<std::vector<double>> velocity;
  double sample_rate = 0;
  std::vector<double> sleeper_x;
  std::vector<std::vector<double>> sleeper_velocity;
  std::vector<WheelNoiseRecord> wheels;
  /// The radiating modal coordinates' velocities [m √kg / s] (NoiseSpec::wheel_modes,
  /// by vehicle DOF name "<wheel>.mode<k>"; the wheel must be among `wheels`).
  std::vector<std::string> mode_dofs;
  std::vector<std::vector<double>> mode_velocity;
};

/// The fast-weighted level vs time at the receivers (weighting noise.weighting).
struct FastLevels {
  std::vector<double> time;                ///< [s] from the first sample
  std::vector<std::vector<double>> level;  ///< per receiver [dB re 20 µPa]
};

/// A Recorder that passes every row on to `inner` (may be null) and keeps the
/// velocity channels of the probes noise.rail_probes and noise.sleeper_probes
/// (indices into `probes`) and, if noise.wheel, every wheel's x and zw channels.
/// The probes the reader added for the noise (rail_probes = "auto": noise0,
/// noise1, …; the sleepers: noise_sleeper<k>) are kept here and not passed on
/// (they are not written to the time series).
/// With the distributed contact (contact.springs = N > 1) the time series has
/// N contact points per wheel, "<wheel>.1" … "<wheel>.N", consecutive, all on
/// the one wheel body (the same zw): the recorder keeps the middle point's
/// x and zw only, under the wheel's name, so that each wheel radiates once
/// from its centre (points_per_wheel = N).
class RailVelocityRecorder final : public Recorder {
 public:
  /// `rows`: the number of rows expected (reserved; 0: unknown);
  /// `points_per_wheel`: contact.springs (1 for the point contact).
  RailVelocityRecorder(Recorder* inner, const NoiseSpec& noise, const std::vector<ProbeSpec>& probes,
                       std::size_t rows = 0, int points_per_wheel = 1);
  void begin(const std::vector<std::string>& channels) override;
  void record(const std::vector<double>& row) override;
  void end() override;
  /// The kept records, sampled at `sample_rate` [Hz], moved out (the recorder keeps none).
  RailVelocityRecords take_records(double sample_rate);

 private:
  Recorder* inner_;
  bool wheels_ = false;
  int points_per_wheel_ = 1;
  std::size_t rail_count_ = 0;  // names_ and x_: the rail probes, then the sleepers
  std::vector<std::string> names_, wheel_names_, mode_names_, hidden_;
  std::vector<std::size_t> passed_;  // columns passed on to inner_
  std::vector<double> row_;
  std::vector<double> x_;
  std::vector<std::size_t> columns_;
  std::vector<std::vector<double>> values_;
  std::size_t rows_ = 0;
};

/// Sources: the rail if noise.rail (its records are needed in any case); the
/// sleepers if noise.sleeper and records are given; the wheels if noise.wheel
/// and records are given.
/// @throws InputError if fewer than 2 rail probes, records of unequal length or
/// shorter than 16 samples, a band's upper edge above fs/2.
NoiseResult impact_noise(RailVelocityRecords records, const NoiseSpec& noise, FastLevels* fast = nullptr);

}  // namespace raildyn
