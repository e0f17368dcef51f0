#pragma once
/// @file
/// A simulation case as plain data (what a TOML file or a Python dict
/// describes), its assembly into a CoupledModel, and the time-domain run.
///
/// The run: static equilibrium at t = 0 (no drop onto the rail), then
/// time steps of the scheme; every `output.every`-th step is passed to a Recorder as
/// one row of named channels (SI units in the names), and per-wheel extremes
/// are tracked over *all* steps.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "raildyn/analysis/filter.hpp"
#include "raildyn/analysis/indicators.hpp"
#include "raildyn/analysis/spectrum.hpp"
#include "raildyn/analysis/wavelet_peaks.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/excitation/roughness.hpp"
#include "raildyn/excitation/wheel_flat.hpp"
#include "raildyn/solver/coupled_model.hpp"
#include "raildyn/solver/newmark.hpp"

namespace raildyn {

/// Hertz constant: given directly, from Zhai's G(R), or computed from the curvatures.
struct ContactSpec {
  double coefficient = 0;    ///< C_H [N/m^1.5]; 0 = Zhai's G(R) if zhai_wheel_radius > 0, else from geometry
  double zhai_wheel_radius = 0;  ///< R [m] > 0: C_H = G^{-3/2}, G = 4.57 R^{-0.149}·1e-8 (zhai_hertz_coefficient)
  HertzGeometry geometry;    ///< principal curvatures [1/m]
  ElasticMaterial wheel_material{210e9, 0.3};
  ElasticMaterial rail_material{210e9, 0.3};
};

// --- Irregularities (docs/theory.md §3, docs/input.md §4.6) ---------------

/// Contact filter of a rail irregularity (seed 002 §5): moving average over b.
struct ContactFilterSpec {
  enum class Kind {
    none,    ///< raw profile
    hertz,   ///< b = Hertz contact length 2a_x of each wheel under its static load
    length,  ///< b = `length`
  };
  Kind kind = Kind::none;
  double length = 0;  ///< b [m] for Kind::length
};

/// Cosine dip r = (A/2)(1 − cos(2π(x − x0)/L)), x0 < x < x0 + L.
struct CosineDipSpec {
  double depth = 0;   ///< A [m]
  double length = 0;  ///< L [m]
  double start = 0;   ///< x0 [m]
  ContactFilterSpec filter{};
};

/// Wheel flat on one wheel (WheelFlat), met every revolution.
struct WheelFlatSpec {
  WheelFlatShape shape = WheelFlatShape::rounded;
  double length = 0;  ///< l [m]: chord (chordal) or arc length (rounded)
  double depth = 0;   ///< d [m] (rounded: given; chordal: unused, follows from l and R)
  double radius = 0;  ///< R [m], wheel rolling radius (period 2πR)
  int wheel = 0;      ///< index into vehicle.wheels
  /// A rail position x [m] at which the flat's leading edge reaches the
  /// contact point; the flat also does at x + n·2πR for every integer n.
  double start = 0;
};

/// Sinusoidal corrugation r = a w(x) sin(2π(x − start)/λ) on [start, end].
struct CorrugationSpec {
  double wavelength = 0;  ///< λ [m]
  double amplitude = 0;   ///< a [m], PEAK (half of peak-to-peak)
  double start = 0, end = 0;  ///< [m]
  double taper = 0;       ///< T [m], cosine ramps at both ends
  ContactFilterSpec filter{};
};

/// Random roughness from a one-third-octave level spectrum (Roughness).
struct RoughnessSpec {
  std::string source;                  ///< "iso3095", "table" or the CSV file (for messages)
  std::vector<RoughnessBand> spectrum; ///< band levels [dB re 1 µm]
  double offset = 0;                   ///< [dB] added to every level
  double wavelength_min = 0, wavelength_max = 0;  ///< [m] bands generated
  int per_band = 20;                   ///< sinusoids per band
  std::uint64_t seed = 1;
  double start = 0, end = 0;           ///< [m] stretch with roughness
  ContactFilterSpec filter{};
};

/// Measured rail profile (MeasuredProfile).
struct ProfileSpec {
  std::string file;              ///< for messages
  std::vector<double> x;         ///< [m], increasing
  std::vector<double> depth;     ///< r = −height [m]
  ContactFilterSpec filter{};
};

using IrregularitySpec =
    std::variant<CosineDipSpec, WheelFlatSpec, CorrugationSpec, RoughnessSpec, ProfileSpec>;

enum class ProbeTarget { rail, sleeper, ballast };
enum class ProbeQuantity { displacement, velocity, acceleration };

/// A response channel: the rail at x, or the sleeper / ballast mass nearest to x.
struct ProbeSpec {
  std::string name;
  ProbeTarget target = ProbeTarget::rail;
  double x = 0;  ///< [m]
  std::vector<ProbeQuantity> quantities{ProbeQuantity::displacement};
};

struct OutputSpec {
  /// File format of the time series: timeseries.csv, or timeseries.h5 (io/hdf5_writer.hpp).
  enum class Format { csv, hdf5 };
  Format format = Format::csv;
  int every = 1;  ///< record every n-th step (extremes use all steps)
  std::vector<ProbeSpec> probes;
};

/// Post-processing of each wheel's contact force at the full time-step rate
/// (the analysis toolkit, docs/analysis.md), reported in summary.json.
struct PostprocessSpec {
  bool enabled = false;
  double skip = 0;                     ///< ignore t < skip [s] (e.g. the start transient)
  bool indicators = false;             ///< impact indicators (static level = the static contact force)
  std::vector<double> lowpass_cutoffs; ///< maxima of the low-pass-filtered force at these cut-offs [Hz]
  int lowpass_order = 4;               ///< Butterworth order (zero-phase)
  bool psd = false;                    ///< Welch PSD of the force, written to psd.csv
  double psd_segment = 0;              ///< Welch segment length [s]; 0 = longest power of two ≤ ¼ of the signal
  double psd_overlap = 0.5;            ///< [-]
  analysis::Window psd_window = analysis::Window::hann;
  bool wavelet = false;                ///< local wavelet power spectra and their peaks → wavelet_local.csv
  std::vector<double> wavelet_times{std::numeric_limits<double>::quiet_NaN()};  ///< [s] of the run; NaN = the wheel's time of P_max
  double wavelet_f_min = 20;           ///< [Hz]
  double wavelet_f_max = 2000;         ///< [Hz], ≤ 1/(4 time_step)
  int wavelet_count = 200;             ///< log-spaced frequencies
  double wavelet_omega0 = 6;           ///< Morlet ω0 [-]
  double wavelet_prominence = 1;       ///< minimum peak prominence [dB]
};

/// The track as a window moving with the vehicle (simulation/window.hpp,
/// docs/theory.md §6.2, docs/input.md §4.7).
struct WindowSpec {
  bool moving = false;  ///< false: the fixed track [0, track.length]
  int shift = 1;        ///< bays per shift, ≥ 1
};

struct CaseSpec {
  std::string title;
  TrackSpec track;
  VehicleSpec vehicle;
  ContactSpec contact;
  std::vector<IrregularitySpec> irregularities;
  TimeSettings time;     ///< [solver] time step, Newmark β, γ (solver/time_integrator.hpp)
  SchemeSettings scheme; ///< [solver] scheme and its settings (docs/input.md §4.7)
  WindowSpec window;
  double duration = 0;  ///< simulated time [s]
  OutputSpec output;
  PostprocessSpec postprocess;
  std::vector<std::string> notes;  ///< remarks for the user about the input (ignored values)
  /// Doubts about the input that do not stop the run (e.g. a time step too
  /// coarse for an irregularity): printed before the run and in summary.json.
  std::vector<std::string> warnings;
};

/// End of the rail in global x [m] on which irregularities may lie: the track
/// length, or unbounded with a moving window.
inline double rail_end(const CaseSpec& c) {
  return c.window.moving ? std::numeric_limits<double>::infinity() : c.track.length;
}

/// Builds the coupled model. @throws InputError (via std::invalid_argument
/// from the components) for non-physical data.
CoupledModel assemble(const CaseSpec& spec);

struct WheelSummary {
  std::string name;
  double static_force = 0;   ///< [N] from the static equilibrium
  double max_force = 0;      ///< [N]
  double min_force = 0;      ///< [N]
  double time_of_max = 0;    ///< [s]
  double x_of_max = 0;       ///< [m]
  double impact_factor = 0;  ///< max_force / static_force
  double contact_loss = 0;   ///< total time with P = 0 [s]
};

/// Post-processing results of one wheel.
struct WheelPostprocess {
  std::optional<analysis::ImpactIndicators> indicators;
  std::vector<analysis::LowpassExtremum> lowpass;
  std::optional<analysis::Psd> psd;
  std::vector<analysis::CharacteristicFrequencies> wavelet;  ///< one per PostprocessSpec::wavelet_times (times on the run's axis)
};

struct RunSummary {
  long steps = 0;
  double time_step = 0;  ///< [s]
  int dofs = 0;          ///< track + vehicle
  int track_dofs = 0, vehicle_dofs = 0;
  double wall_time = 0;  ///< [s], assembly + static + time stepping
  int max_contact_iterations = 0;
  long window_shifts = 0;  ///< moves of a moving track window (solver.window = "moving")
  /// scheme = "modal": track modes kept (a conjugate pair counts once) and the
  /// highest natural frequency |λ|/2π among them [Hz].
  int modal_modes = 0;
  double modal_highest_frequency = 0;
  /// Moving window: most roughness grid points tabulated at once (SlidingRoughness), 16 bytes each.
  long window_roughness_points = 0;
  double hertz_coefficient = 0;  ///< C_H of the first wheel [N/m^1.5]
  std::vector<WheelSummary> wheels;
  std::vector<WheelPostprocess> postprocess;  ///< per wheel, if asked for
  /// Stopped early by request_stop() (core/interrupt.hpp): `steps` steps were
  /// done, the last at t = interrupted_at [s]; no post-processing.
  bool interrupted = false;
  double interrupted_at = 0;
};

/// Receives the recorded channels.
class Recorder {
 public:
  virtual ~Recorder() = default;
  virtual void begin(const std::vector<std::string>& channels) = 0;
  virtual void record(const std::vector<double>& row) = 0;
  virtual void end() = 0;
};

/// Number of time steps of a case (duration / Δt, rounded up).
long step_count(const CaseSpec& spec);

/// Runs the case. `progress` (optional) is called now and then with the
/// fraction done. @throws NumericalError on numerical failure.
RunSummary run(const CaseSpec& spec, Recorder* recorder,
               const std::function<void(double)>& progress = {});

}  // namespace raildyn
