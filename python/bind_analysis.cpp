/// @file
/// Python bindings of the analysis toolkit (src/raildyn/analysis/*.hpp,
/// docs/analysis.md) on NumPy arrays: spectra, filters, impact indicators,
/// one-third octaves, wavelets, statistics.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <cmath>
#include <complex>

#include "bindings.hpp"
#include "convert.hpp"
#include "raildyn/analysis/filter.hpp"
#include "raildyn/analysis/indicators.hpp"
#include "raildyn/analysis/octave.hpp"
#include "raildyn/analysis/spectrum.hpp"
#include "raildyn/analysis/statistics.hpp"
#include "raildyn/analysis/wavelet.hpp"
#include "raildyn/analysis/wavelet_peaks.hpp"

namespace raildyn::python {

namespace an = raildyn::analysis;
using namespace pybind11::literals;

namespace {

py::dict psd_dict(const an::Psd& p) {
  return py::dict("frequency"_a = to_array(p.frequency), "value"_a = to_array(p.value),
                  "scaling"_a = std::string(an::to_string(p.scaling)), "segments"_a = p.segments,
                  "overlap"_a = p.overlap, "resolution"_a = p.resolution, "enbw"_a = p.enbw);
}

py::dict peak_dict(const an::SpectrumPeak& p) {
  return py::dict("frequency"_a = p.frequency, "power"_a = p.power, "prominence_dB"_a = p.prominence_dB,
                  "index"_a = p.index, "in_coi"_a = p.in_coi);
}

py::dict characteristic_dict(const an::CharacteristicFrequencies& c) {
  py::list peaks;
  for (const auto& p : c.peaks) peaks.append(peak_dict(p));
  return py::dict(
      "time"_a = c.time, "coi_frequency"_a = c.coi_frequency, "frequencies"_a = to_array(c.frequencies),
      "power"_a = to_array(c.power), "peaks"_a = peaks,
      "dominant"_a = c.dominant < c.peaks.size() ? py::object(py::int_(c.dominant)) : py::object(py::none()));
}

an::SpectrumPeakOptions peak_options(double min_prominence_dB, double f_min, double f_max) {
  an::SpectrumPeakOptions o;
  o.min_prominence_dB = min_prominence_dB;
  o.f_min = f_min;
  o.f_max = f_max;
  return o;
}

an::CwtOptions cwt_options(double omega0, const std::string& padding, std::size_t decimation, const std::string& output,
                           const std::string& normalisation) {
  an::CwtOptions o;
  o.omega0 = omega0;
  o.padding = raildyn::parse_name<an::CwtPadding>(padding, "cwt padding");
  o.decimation = decimation;
  o.output = raildyn::parse_name<an::CwtOutput>(output, "cwt output");
  o.normalisation = raildyn::parse_name<an::PowerNormalisation>(normalisation, "cwt normalisation");
  return o;
}

/// Bands from the dict of third_octave_bands() (its "index") or a sequence of band indices k.
std::vector<an::ThirdOctaveBand> bands_of(py::handle bands) {
  py::object indices = py::isinstance<py::dict>(bands) ? py::reinterpret_borrow<py::dict>(bands)["index"]
                                                       : py::reinterpret_borrow<py::object>(bands);
  std::vector<an::ThirdOctaveBand> out;
  for (py::handle k : indices)
    out.push_back(an::third_octave_band(py::int_(py::reinterpret_borrow<py::object>(k)).cast<int>()));
  return out;
}

py::dict bands_dict(const std::vector<an::ThirdOctaveBand>& bands) {
  std::vector<int> index;
  std::vector<double> centre, nominal, lower, upper;
  std::vector<std::string> labels;
  for (const auto& b : bands) {
    index.push_back(b.index), centre.push_back(b.centre), nominal.push_back(b.nominal);
    lower.push_back(b.lower), upper.push_back(b.upper), labels.push_back(an::nominal_label(b));
  }
  return py::dict("index"_a = py::array_t<int>(static_cast<py::ssize_t>(index.size()), index.data()),
                  "centre"_a = to_array(centre), "nominal"_a = to_array(nominal), "lower"_a = to_array(lower),
                  "upper"_a = to_array(upper), "label"_a = labels);
}

py::dict band_spectrum_dict(const an::BandSpectrum& s) {
  std::vector<an::ThirdOctaveBand> bands;
  std::vector<double> ms, level, bins;
  for (const auto& b : s.bands) {
    bands.push_back(b.band), ms.push_back(b.mean_square), level.push_back(b.level), bins.push_back(b.bins);
  }
  py::dict d = bands_dict(bands);
  d["mean_square"] = to_array(ms);
  d["level"] = to_array(level);
  d["bins"] = to_array(bins);
  d["reference"] = s.reference;
  d["overall_mean_square"] = s.overall_mean_square;
  d["overall_level"] = s.overall_level;
  return d;
}

an::Sos sos_of(const Array& a) {
  if (a.ndim() != 2 || a.shape(1) != 6)
    throw InputError("sos: expected an array of shape (sections, 6) [b0 b1 b2 a0 a1 a2]");
  an::Sos s;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    std::array<double, 6> r;
    for (int j = 0; j < 6; ++j) r[j] = a.at(i, j);
    s.sections.push_back(r);
  }
  return s;
}

py::array_t<double> sos_array(const an::Sos& s) {
  py::array_t<double> a({static_cast<py::ssize_t>(s.sections.size()), py::ssize_t{6}});
  for (std::size_t i = 0; i < s.sections.size(); ++i)
    for (int j = 0; j < 6; ++j) a.mutable_at(i, j) = s.sections[i][j];
  return a;
}

const char* static_source_name(an::StaticLevelSource s) {
  return raildyn::name_of(s).data();
}  // literals: NUL-terminated

}  // namespace

void bind_analysis(py::module_& m) {
  // --- spectra ---
  m.def(
      "window_values",
      [](const std::string& window, std::size_t length, bool periodic) {
        return to_array(an::window_values(an::parse_window(window), length, periodic));
      },
      "window"_a, "length"_a, "periodic"_a = true,
      R"(The `length` values of a data window: "rectangular", "hann", "hamming" or "blackman",
w_n = sum_j (-1)^j a_j cos(2 pi j n / D), D = length (periodic, default) or length - 1 (symmetric).)");

  m.def(
      "amplitude_spectrum",
      [](const Array& x, double fs, const std::string& window) {
        const an::AmplitudeSpectrum s = an::amplitude_spectrum(span_of(x, "x"), fs, an::parse_window(window));
        return py::dict(
            "frequency"_a = to_array(s.frequency),
            "amplitude"_a =
                py::array_t<std::complex<double>>(static_cast<py::ssize_t>(s.amplitude.size()), s.amplitude.data()),
            "magnitude"_a = to_array(s.magnitude), "phase"_a = to_array(s.phase), "resolution"_a = s.resolution);
      },
      "x"_a, "fs"_a, "window"_a = "rectangular",
      R"(One-sided amplitude spectrum of the record x sampled at fs [Hz]:
c_k = g_k sum_n w_n x_n e^{-2 pi i kn/N} / sum_n w_n (g_k = 1 at DC and Nyquist, else 2), so that a
sinusoid A cos(2 pi f_k t + phi) on a bin shows c_k = A e^{i phi}.
Returns {"frequency" [Hz], "amplitude" (complex) [unit], "magnitude" [unit], "phase" [rad], "resolution" [Hz]}.)");

  m.def(
      "power_spectrum", [](const Array& x) { return to_array(an::power_spectrum(span_of(x, "x"))); }, "x"_a,
      R"(One-sided mean-square spectrum of the whole record (rectangular window) [unit^2]:
P_k = g_k |X_k|^2 / N^2, sum_k P_k = mean(x^2). Bin frequencies k fs / N.)");

  {
    const an::WelchOptions d{};
    m.def(
        "welch_psd",
        [](const Array& x, double fs, const std::string& window, std::size_t segment_length, double overlap_fraction,
           std::optional<std::size_t> overlap_samples, std::optional<std::size_t> fft_length,
           const std::string& detrend, const std::string& scaling) {
          an::WelchOptions o;
          o.window = an::parse_window(window);
          o.segment_length = segment_length;
          o.overlap_fraction = overlap_fraction;
          o.overlap_samples = overlap_samples;
          o.fft_length = fft_length;
          o.detrend = an::parse_detrend(detrend);
          o.scaling = an::parse_psd_scaling(scaling);
          return psd_dict(an::welch_psd(span_of(x, "x"), fs, o));
        },
        "x"_a, "fs"_a, "window"_a = std::string(an::to_string(d.window)), "segment_length"_a = d.segment_length,
        "overlap_fraction"_a = d.overlap_fraction, "overlap_samples"_a = py::none(), "fft_length"_a = py::none(),
        "detrend"_a = std::string(an::to_string(d.detrend)), "scaling"_a = std::string(an::to_string(d.scaling)),
        R"(Welch's averaged modified periodogram, one-sided, identical to
scipy.signal.welch(x, fs, window, nperseg=segment_length, noverlap, nfft=fft_length, detrend, scaling).

x: signal [unit], fs: sample rate [Hz] > 0. window: "hann" (default), "hamming", "blackman",
"rectangular" (periodic, length segment_length). segment_length: L samples, 2 <= L <= len(x).
overlap_fraction in [0, 1) (ignored if overlap_samples is given). fft_length >= L (zero padding).
detrend per segment: "mean" (default), "linear", "none". scaling: "density" [unit^2/Hz]
(integral = variance) or "spectrum" [unit^2] (a sinusoid of amplitude A on a bin shows A^2/2).
Returns {"frequency" [Hz], "value", "scaling", "segments", "overlap" [samples],
"resolution" [Hz], "enbw" [Hz]}.)");
  }

  m.def(
      "integrate_psd",
      [](const Array& frequency, const Array& density, double f_lo, double f_hi) {
        return an::integrate_psd(span_of(frequency, "frequency"), span_of(density, "density"), f_lo, f_hi);
      },
      "frequency"_a, "density"_a, "f_lo"_a, "f_hi"_a,
      R"(Integral of a sampled spectral density over [f_lo, f_hi] [Hz] by the trapezoidal rule, band
edges interpolated linearly [unit^2].)");

  // --- filters ---
  m.def(
      "butterworth_lowpass",
      [](int order, double fc, double fs) { return sos_array(an::butterworth_lowpass(order, fc, fs)); }, "order"_a,
      "fc"_a, "fs"_a,
      "Low-pass Butterworth of order N >= 1, cut-off fc in (0, fs/2) [Hz], as second-order sections, shape "
      "(sections, 6) [b0 b1 b2 a0 a1 a2] (= scipy.signal.butter(N, fc, fs=fs, output='sos')).");
  m.def(
      "butterworth_highpass",
      [](int order, double fc, double fs) { return sos_array(an::butterworth_highpass(order, fc, fs)); }, "order"_a,
      "fc"_a, "fs"_a, "High-pass Butterworth of order N >= 1, cut-off fc in (0, fs/2) [Hz], as SOS (sections, 6).");
  m.def(
      "butterworth_bandpass",
      [](int order, double f1, double f2, double fs) { return sos_array(an::butterworth_bandpass(order, f1, f2, fs)); },
      "order"_a, "f1"_a, "f2"_a, "fs"_a,
      "Band-pass Butterworth with N poles per edge (2N in all, as SciPy), edges 0 < f1 < f2 < fs/2 [Hz], as SOS.");
  m.def(
      "frequency_response",
      [](const Array& sos, const Array& f, double fs) {
        const an::Sos s = sos_of(sos);
        const auto fr = span_of(f, "f");
        std::vector<std::complex<double>> h;
        for (double x : fr) h.push_back(an::frequency_response(s, x, fs));
        return py::array_t<std::complex<double>>(static_cast<py::ssize_t>(h.size()), h.data());
      },
      "sos"_a, "f"_a, "fs"_a, "Complex response H(e^{2 pi i f/fs}) of the SOS cascade at the frequencies f [Hz].");
  m.def(
      "sosfilt", [](const Array& sos, const Array& x) { return to_array(an::sosfilt(sos_of(sos), span_of(x, "x"))); },
      "sos"_a, "x"_a, "Causal filtering, direct form II transposed, zero initial state (scipy.signal.sosfilt).");
  m.def(
      "sosfiltfilt",
      [](const Array& sos, const Array& x) { return to_array(an::sosfiltfilt(sos_of(sos), span_of(x, "x"))); }, "sos"_a,
      "x"_a,
      "Zero-phase forward-backward filtering as scipy.signal.sosfiltfilt with its defaults (odd extension of "
      "padlen samples); magnitude |H|^2, zero phase.");
  {
    const an::LowpassExtremaOptions d{};
    m.def(
        "lowpass_extrema",
        [](const Array& x, double fs, const Array& cutoffs_Hz, int order, bool zero_phase, double t0) {
          an::LowpassExtremaOptions o;
          o.order = order;
          o.zero_phase = zero_phase;
          o.t0 = t0;
          const auto r = an::lowpass_extrema(span_of(x, "x"), fs, span_of(cutoffs_Hz, "cutoffs_Hz"), o);
          std::vector<double> fc, mx, tmx, mn, tmn;
          for (const auto& e : r) {
            fc.push_back(e.cutoff_Hz), mx.push_back(e.max), tmx.push_back(e.t_max);
            mn.push_back(e.min), tmn.push_back(e.t_min);
          }
          return py::dict("cutoff_Hz"_a = to_array(fc), "max"_a = to_array(mx), "t_max"_a = to_array(tmx),
                          "min"_a = to_array(mn), "t_min"_a = to_array(tmn));
        },
        "x"_a, "fs"_a, "cutoffs_Hz"_a, "order"_a = d.order, "zero_phase"_a = d.zero_phase, "t0"_a = d.t0,
        R"(Maxima and minima of x low-pass filtered (Butterworth of `order`) at each cut-off in (0, fs/2) [Hz]
(seed 002 Fig. 13). zero_phase: sosfiltfilt (default) or causal sosfilt from the steady state at x[0].
t0: time of sample 0 [s]. Returns {"cutoff_Hz", "max", "t_max", "min", "t_min"} as arrays, one entry per cut-off.)");
  }

  // --- impact indicators ---
  {
    const an::ImpactOptions d{};
    m.def(
        "impact_indicators",
        [](const Array& x, double fs, double t0, double static_level, double static_window_begin,
           double static_window_end, double onset_time, double onset_threshold, double p1_window, double p2_window,
           double p2_cutoff_Hz, int p2_filter_order, double contact_loss_threshold, double settle_band,
           double excitation_duration) {
          an::ImpactOptions o;
          o.t0 = t0, o.static_level = static_level, o.static_window_begin = static_window_begin;
          o.static_window_end = static_window_end, o.onset_time = onset_time, o.onset_threshold = onset_threshold;
          o.p1_window = p1_window, o.p2_window = p2_window, o.p2_cutoff_Hz = p2_cutoff_Hz;
          o.p2_filter_order = p2_filter_order, o.contact_loss_threshold = contact_loss_threshold;
          o.settle_band = settle_band, o.excitation_duration = excitation_duration;
          const an::ImpactIndicators i = an::impact_indicators(span_of(x, "x"), fs, o);
          return py::dict("static_level"_a = i.static_level, "static_source"_a = static_source_name(i.static_source),
                          "max_value"_a = i.max_value, "t_max"_a = i.t_max, "min_value"_a = i.min_value,
                          "t_min"_a = i.t_min, "impact_factor"_a = i.impact_factor,
                          "max_loading_pct"_a = i.max_loading_pct, "max_unloading_pct"_a = i.max_unloading_pct,
                          "impact_detected"_a = i.impact_detected, "t_onset"_a = i.t_onset, "p1"_a = i.p1,
                          "t_p1"_a = i.t_p1, "p2"_a = i.p2, "t_p2"_a = i.t_p2, "t_forced_end"_a = i.t_forced_end,
                          "t_free_end"_a = i.t_free_end, "contact_loss_duration"_a = i.contact_loss_duration,
                          "contact_loss_episodes"_a = i.contact_loss_episodes,
                          "t_contact_loss_start"_a = i.t_contact_loss_start);
        },
        "x"_a, "fs"_a, "t0"_a = d.t0, "static_level"_a = d.static_level,
        "static_window_begin"_a = d.static_window_begin, "static_window_end"_a = d.static_window_end,
        "onset_time"_a = d.onset_time, "onset_threshold"_a = d.onset_threshold, "p1_window"_a = d.p1_window,
        "p2_window"_a = d.p2_window, "p2_cutoff_Hz"_a = d.p2_cutoff_Hz, "p2_filter_order"_a = d.p2_filter_order,
        "contact_loss_threshold"_a = d.contact_loss_threshold, "settle_band"_a = d.settle_band,
        "excitation_duration"_a = d.excitation_duration,
        R"(Impact indicators of a contact-force signal x sampled at fs [Hz] (docs/analysis.md §3):
quasi-static level P_s (given, median of [static_window_begin, static_window_end], or median before the
onset), P_max / P_min and times, impact factor P_max/P_s, max loading / unloading [%], onset (given or
first |P - P_ref| > onset_threshold P_ref), P1 (raw max in [t_onset, t_onset + p1_window]), P2 (max of
the p2_cutoff_Hz low-pass in [t_P1, t_onset + p2_window]), contact loss (total time with
P <= contact_loss_threshold, interpolated), ends of forced and free vibration (settle_band).
NaN means "not given" for the options and "undefined" in the result (times in s on the axis t0 + n/fs).)");
  }
  m.def(
      "duration_at_or_below",
      [](const Array& x, double fs, double threshold) {
        return an::duration_at_or_below(span_of(x, "x"), fs, threshold);
      },
      "x"_a, "fs"_a, "threshold"_a,
      "Total time [s] during which the linearly interpolated signal x (fs [Hz]) is <= threshold.");

  // --- one-third octaves ---
  m.def(
      "third_octave_bands", [](double f_min, double f_max) { return bands_dict(an::third_octave_bands(f_min, f_max)); },
      "f_min"_a, "f_max"_a,
      R"(The one-third-octave bands (IEC 61260-1, base 10) whose nominal frequency lies in [f_min, f_max] [Hz]:
{"index" k (f_m = 1000 10^{k/10} Hz), "centre" f_m, "nominal", "lower", "upper" [Hz], "label"}.)");
  m.def(
      "third_octave_levels",
      [](const Array& x, double fs, py::object bands, double reference, const std::string& split) {
        const auto b = bands_of(bands);
        return band_spectrum_dict(
            an::third_octave_levels(span_of(x, "x"), fs, b, reference, an::parse_bin_split(split)));
      },
      "x"_a, "fs"_a, "bands"_a, "reference"_a, "split"_a = "proportional",
      R"(Band levels of a time signal by the FFT-band method (one DFT of the whole record; bins split between
bands "proportional"ly or "whole"): L = 10 log10(<x^2>_band / reference^2) dB.
bands: the dict of third_octave_bands() or a list of band indices k. reference in the unit of x
(e.g. 1e-6 N, 1e-6 m/s^2, 1e-12 m). Returns the band table plus "mean_square", "level" [dB], "bins",
"reference", "overall_mean_square", "overall_level".)");
  m.def(
      "third_octave_levels_from_psd",
      [](const Array& frequency, const Array& psd, py::object bands, double reference) {
        const auto b = bands_of(bands);
        return band_spectrum_dict(
            an::third_octave_levels_from_psd(span_of(frequency, "frequency"), span_of(psd, "psd"), b, reference));
      },
      "frequency"_a, "psd"_a, "bands"_a, "reference"_a,
      "Band levels from a one-sided PSD [unit^2/Hz] (trapezoidal integration over each band); as third_octave_levels.");

  // --- wavelets ---
  py::class_<an::CwtResult>(m, "CwtResult",
                            R"(Result of cwt(): Morlet wavelet transform (Torrence & Compo 1998 normalisation).
Row j <-> frequencies[j], column c <-> input sample n = c * decimation. Arrays are read-only views.)")
      .def_readonly("sample_rate", &an::CwtResult::sample_rate, "fs of the input [Hz]")
      .def_readonly("n_samples", &an::CwtResult::n_samples, "N, input length")
      .def_readonly("decimation", &an::CwtResult::decimation, "m: columns are samples 0, m, 2m, ...")
      .def_readonly("padded_length", &an::CwtResult::padded_length, "N_pad used by the FFT")
      .def_readonly("omega0", &an::CwtResult::omega0, "Morlet omega0")
      .def_readonly("mean", &an::CwtResult::mean, "mean of x, removed before the transform [unit]")
      .def_readonly("variance", &an::CwtResult::variance, "variance of x [unit^2]")
      .def_property_readonly(
          "time",
          [](py::object self) {
            const auto& r = self.cast<const an::CwtResult&>();
            return view(r.time, {static_cast<py::ssize_t>(r.time.size())}, self);
          },
          "t_c = c m / fs [s]")
      .def_property_readonly(
          "frequencies",
          [](py::object self) {
            const auto& r = self.cast<const an::CwtResult&>();
            return view(r.frequencies, {static_cast<py::ssize_t>(r.frequencies.size())}, self);
          },
          "f_j [Hz]")
      .def_property_readonly(
          "scales",
          [](py::object self) {
            const auto& r = self.cast<const an::CwtResult&>();
            return view(r.scales, {static_cast<py::ssize_t>(r.scales.size())}, self);
          },
          "s_j [s]")
      .def_property_readonly(
          "power",
          [](py::object self) {
            const auto& r = self.cast<const an::CwtResult&>();
            return view(r.power, {static_cast<py::ssize_t>(r.n_frequencies()), static_cast<py::ssize_t>(r.n_times())},
                        self);
          },
          "|W|^2 [unit^2] (or |W|^2/sigma^2 with normalisation='variance'), shape (n_frequencies, n_times)")
      .def_property_readonly(
          "coefficients",
          [](py::object self) -> py::object {
            const auto& r = self.cast<const an::CwtResult&>();
            if (r.coefficients.empty()) return py::none();
            return view(r.coefficients,
                        {static_cast<py::ssize_t>(r.n_frequencies()), static_cast<py::ssize_t>(r.n_times())}, self);
          },
          "W (complex) [unit], shape (n_frequencies, n_times); None with output='power_only'")
      .def_property_readonly(
          "coi_time",
          [](py::object self) {
            const auto& r = self.cast<const an::CwtResult&>();
            return view(r.coi_time, {static_cast<py::ssize_t>(r.coi_time.size())}, self);
          },
          "distance to the nearest edge [s]")
      .def_property_readonly(
          "coi_period",
          [](py::object self) {
            const auto& r = self.cast<const an::CwtResult&>();
            return view(r.coi_period, {static_cast<py::ssize_t>(r.coi_period.size())}, self);
          },
          "Fourier period at the COI edge [s]")
      .def_property_readonly(
          "coi_frequency",
          [](py::object self) {
            const auto& r = self.cast<const an::CwtResult&>();
            return view(r.coi_frequency, {static_cast<py::ssize_t>(r.coi_frequency.size())}, self);
          },
          "f_coi [Hz]: below it the power is edge-affected (+inf at the two edge samples)")
      .def("in_coi", &an::CwtResult::in_coi, "j"_a, "c"_a, "True if (j, c) is inside the cone of influence.");

  {
    const an::CwtOptions d{};
    m.def(
        "cwt",
        [](const Array& x, double fs, const Array& frequencies, double omega0, const std::string& padding,
           std::size_t decimation, const std::string& output, const std::string& normalisation) {
          const an::CwtOptions o = cwt_options(omega0, padding, decimation, output, normalisation);
          const auto xs = span_of(x, "x");
          const auto fr = span_of(frequencies, "frequencies");
          py::gil_scoped_release release;
          return an::cwt(xs, fs, fr, o);
        },
        "x"_a, "fs"_a, "frequencies"_a, "omega0"_a = d.omega0, "padding"_a = "linear", "decimation"_a = d.decimation,
        "output"_a = "coefficients_and_power", "normalisation"_a = "none",
        R"(Continuous wavelet transform with the Morlet wavelet psi0 = pi^{-1/4} e^{i omega0 eta} e^{-eta^2/2},
Torrence & Compo (1998) normalisation (as seed 001), at the given frequencies [Hz] (each in (0, fs/2]).
The mean is removed. padding: "linear" (equals the direct sum, default) or "fast" (circular).
decimation m: keep columns 0, m, 2m, ... output: "coefficients_and_power" or "power_only".
normalisation of the power: "none" [unit^2] or "variance" (|W|^2/sigma^2).
A tone A cos(2 pi f0 t) peaks at f(s) = f0. Returns a CwtResult.)");
  }
  m.def(
      "local_spectrum", [](const an::CwtResult& r, double t) { return to_array(an::local_spectrum(r, t)); }, "result"_a,
      "t"_a, "Local wavelet spectrum: the power at every frequency at the column nearest to t [s].");
  m.def(
      "global_spectrum",
      [](const an::CwtResult& r, bool exclude_coi) { return to_array(an::global_spectrum(r, exclude_coi)); },
      "result"_a, "exclude_coi"_a = false,
      "Global wavelet spectrum (T&C Eq. 22): time average of the power per frequency; exclude_coi: only columns "
      "outside the cone of influence (NaN for a row with none).");
  m.def(
      "time_averaged_spectrum",
      [](const an::CwtResult& r, double t_begin, double t_end) {
        return to_array(an::time_averaged_spectrum(r, t_begin, t_end));
      },
      "result"_a, "t_begin"_a, "t_end"_a,
      "Time-averaged power over the columns with t in [t_begin, t_end] [s] (T&C Eq. 23).");
  m.def(
      "coi_mask",
      [](const an::CwtResult& r) {
        const auto mask = an::coi_mask(r);
        py::array_t<bool> a({static_cast<py::ssize_t>(r.n_frequencies()), static_cast<py::ssize_t>(r.n_times())});
        std::copy(mask.begin(), mask.end(), a.mutable_data());
        return a;
      },
      "result"_a, "Boolean mask (n_frequencies, n_times): True inside the cone of influence (edge-affected).");
  {
    const an::SpectrumPeakOptions d{};
    m.def(
        "spectrum_peaks",
        [](const Array& frequencies, const Array& power, double min_prominence_dB, double f_min, double f_max) {
          py::list out;
          for (const auto& p : an::spectrum_peaks(span_of(frequencies, "frequencies"), span_of(power, "power"),
                                                  peak_options(min_prominence_dB, f_min, f_max)))
            out.append(peak_dict(p));
          return out;
        },
        "frequencies"_a, "power"_a, "min_prominence_dB"_a = d.min_prominence_dB, "f_min"_a = d.f_min,
        "f_max"_a = d.f_max,
        R"(Peaks of a power spectrum P >= 0 on an ascending grid f > 0: local maxima of 10 log10 P with
prominence >= min_prominence_dB, sampled frequency in [f_min, f_max], refined by a parabola in (ln f, dB).
Returns a list of {"frequency", "power", "prominence_dB", "index", "in_coi"}, ascending in frequency.)");
    m.def(
        "characteristic_frequencies",
        [](const an::CwtResult& r, double t, double min_prominence_dB, double f_min, double f_max) {
          return characteristic_dict(
              an::characteristic_frequencies(r, t, peak_options(min_prominence_dB, f_min, f_max)));
        },
        "cwt"_a, "t"_a, "min_prominence_dB"_a = d.min_prominence_dB, "f_min"_a = d.f_min, "f_max"_a = d.f_max,
        R"(Characteristic frequencies (seed 001 Fig. 4b): the peaks of the local wavelet power spectrum of `cwt`
at time t [s], with the dominant one and whether each lies in the cone of influence.
Returns {"time", "coi_frequency", "frequencies", "power", "peaks" (list as spectrum_peaks), "dominant"
(index into peaks, or None)}.)");
    const an::CwtOptions c{};
    m.def(
        "characteristic_frequencies",
        [](const Array& x, double fs, const Array& frequencies, const Array& times, double omega0,
           const std::string& padding, double min_prominence_dB, double f_min, double f_max) {
          const an::CwtOptions o = cwt_options(omega0, padding, 1, "coefficients_and_power", "none");
          py::list out;
          for (const auto& cf : an::characteristic_frequencies(span_of(x, "x"), fs, span_of(frequencies, "frequencies"),
                                                               span_of(times, "times"), o,
                                                               peak_options(min_prominence_dB, f_min, f_max)))
            out.append(characteristic_dict(cf));
          return out;
        },
        "x"_a, "fs"_a, "frequencies"_a, "times"_a, "omega0"_a = c.omega0, "padding"_a = "linear",
        "min_prominence_dB"_a = d.min_prominence_dB, "f_min"_a = d.f_min, "f_max"_a = d.f_max,
        R"(Streaming form for long records: the characteristic frequencies of x (fs [Hz]) at each of `times` [s]
(0 = first sample), with the CWT at the ascending `frequencies` [Hz], in O(N) memory. Equals
characteristic_frequencies(cwt(x, fs, frequencies), t) for each t. Returns a list of dicts.)");
  }
  m.def(
      "log_spaced_frequencies",
      [](double f_min, double f_max, std::size_t count) {
        return to_array(an::log_spaced_frequencies(f_min, f_max, count));
      },
      "f_min"_a, "f_max"_a, "count"_a,
      "`count` >= 2 geometrically spaced frequencies from f_min to f_max [Hz] (both included).");
  m.def("morlet_scale", &an::morlet_scale, "frequency"_a, "omega0"_a = 6.0,
        "Scale s [s] whose Morlet Fourier frequency is `frequency` [Hz].");
  m.def("morlet_frequency", &an::morlet_frequency, "scale"_a, "omega0"_a = 6.0,
        "Fourier frequency [Hz] of the Morlet scale `scale` [s].");

  // --- statistics ---
  m.def(
      "mean", [](const Array& x) { return an::mean(span_of(x, "x")); }, "x"_a, "Arithmetic mean [unit].");
  m.def(
      "rms", [](const Array& x) { return an::rms(span_of(x, "x")); }, "x"_a,
      "Root mean square (mean not removed) [unit].");
  m.def(
      "peak", [](const Array& x) { return an::peak(span_of(x, "x")); }, "x"_a, "max |x| [unit].");
  m.def(
      "percentile", [](const Array& x, double q) { return an::percentile(span_of(x, "x"), q); }, "x"_a, "q"_a,
      "q-th percentile, q in [0, 100], linear interpolation (numpy.percentile's default).");
}

}  // namespace raildyn::python
