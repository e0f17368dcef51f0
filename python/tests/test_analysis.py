"""The analysis toolkit on NumPy arrays: closed forms and cross-checks."""
import math

import numpy as np
import pytest

import raildyn


def tone(f0, fs, n, amplitude=1.0, phase=0.0):
    t = np.arange(n) / fs
    return amplitude * np.cos(2 * np.pi * f0 * t + phase)


def test_psd_of_a_sine_peaks_at_its_frequency_with_its_mean_square():
    fs, f0, a = 1000.0, 125.0, 3.0  # 125 Hz = bin 32 of a 256-sample segment
    x = tone(f0, fs, 4096, a, 0.3)
    p = raildyn.welch_psd(x, fs, segment_length=256, scaling="spectrum")
    k = int(np.argmax(p["value"]))
    assert p["frequency"][k] == f0
    assert p["value"][k] == pytest.approx(a * a / 2, rel=1e-12)  # on a bin: A^2/2
    assert p["segments"] == (4096 - 128) // 128
    assert p["resolution"] == fs / 256
    d = raildyn.welch_psd(x, fs, segment_length=256)  # density: peak * ENBW = A^2/2
    assert d["scaling"] == "density"
    assert d["value"][k] * d["enbw"] == pytest.approx(a * a / 2, rel=1e-12)


def test_amplitude_spectrum_gives_amplitude_and_phase_of_an_on_bin_tone():
    fs, n = 512.0, 512
    s = raildyn.amplitude_spectrum(tone(40.0, fs, n, 2.5, 0.7), fs)
    assert s["magnitude"][40] == pytest.approx(2.5, rel=1e-12)
    assert s["phase"][40] == pytest.approx(0.7, abs=1e-12)
    assert s["amplitude"].dtype == np.complex128
    assert np.sum(raildyn.power_spectrum(tone(40.0, fs, n, 2.5))) == pytest.approx(2.5 ** 2 / 2, rel=1e-12)


def test_invalid_arguments_raise_value_error_with_the_cpp_message():
    with pytest.raises(ValueError, match="welch_psd"):
        raildyn.welch_psd(np.ones(100), 1000.0, segment_length=1)
    with pytest.raises(ValueError, match="unknown window 'hanning'"):
        raildyn.welch_psd(np.ones(100), 1000.0, window="hanning", segment_length=64)
    with pytest.raises(ValueError, match="1-D"):
        raildyn.rms(np.ones((3, 3)))


def test_lowpass_extrema_keep_a_slow_sine_and_remove_a_fast_one():
    fs = 10000.0
    t = np.arange(20000) / fs
    slow = np.sin(2 * np.pi * 10 * t)  # peaks exactly on samples (n = 250 + 1000 k)
    fast = 0.5 * np.sin(2 * np.pi * 2000 * t)
    r = raildyn.lowpass_extrema(slow + fast, fs, [100.0, 4000.0], order=4)
    assert list(r["cutoff_Hz"]) == [100.0, 4000.0]
    # fc = 100 Hz: |H(10 Hz)|^2 = 1/(1 + 0.1^8) = 1 - 1e-8 and the 2 kHz part is gone (|H|^2 ~ 1e-21);
    # what remains is the end transient of the forward-backward pass (3e-5 at the record's ends)
    assert r["max"][0] == pytest.approx(1.0, abs=1e-4)
    assert r["min"][0] == pytest.approx(-1.0, abs=1e-4)
    # fc = 4 kHz keeps both: the maximum is near 1.5
    assert r["max"][1] > 1.4
    sos = raildyn.butterworth_lowpass(4, 100.0, fs)
    assert sos.shape == (2, 6)
    h = raildyn.frequency_response(sos, np.array([100.0]), fs)
    assert abs(h[0]) == pytest.approx(1 / math.sqrt(2), rel=1e-12)  # -3 dB at the cut-off
    y = raildyn.sosfiltfilt(sos, slow + fast)
    assert np.max(y) == pytest.approx(r["max"][0], rel=1e-15)


def test_impact_indicators_of_a_synthetic_impact():
    fs = 10000.0
    t = np.arange(3000) / fs
    static = 100e3
    # a half-sine impact of +50 kN lasting 2 ms from t = 0.1 s, then a drop to zero (contact loss) for 1 ms
    x = np.full_like(t, static)
    on = (t >= 0.1) & (t < 0.102)
    x[on] += 50e3 * np.sin(np.pi * (t[on] - 0.1) / 0.002)
    x[(t >= 0.15) & (t < 0.151)] = 0.0
    i = raildyn.impact_indicators(x, fs, static_level=static)
    assert i["static_level"] == static and i["static_source"] == "given"
    assert i["max_value"] == pytest.approx(150e3, rel=1e-12)
    assert i["impact_factor"] == pytest.approx(1.5, rel=1e-12)
    assert i["min_value"] == 0.0
    assert i["contact_loss_episodes"] == 1
    # piecewise-linear: 10 zero samples span 0.9 ms, plus the two ramps crossing zero at their ends
    assert i["contact_loss_duration"] == pytest.approx(raildyn.duration_at_or_below(x, fs, 0.0), rel=1e-15)
    assert i["contact_loss_duration"] == pytest.approx(0.9e-3, rel=1e-9)
    assert i["impact_detected"]


def test_third_octave_level_of_a_tone():
    fs, n, a = 8192.0, 8192, 2.0  # 1 Hz bins: 1000 Hz is on a bin, well inside its band
    bands = raildyn.third_octave_bands(500, 2000)
    assert list(bands["label"]) == ["500", "630", "800", "1000", "1250", "1600", "2000"]
    s = raildyn.third_octave_levels(tone(1000.0, fs, n, a), fs, bands, 1.0)
    k = list(s["nominal"]).index(1000.0)
    assert s["level"][k] == pytest.approx(10 * math.log10(a * a / 2), abs=1e-9)
    assert s["overall_mean_square"] == pytest.approx(a * a / 2, rel=1e-9)
    by_index = raildyn.third_octave_levels(tone(1000.0, fs, n, a), fs, [0], 1.0)
    assert by_index["level"][0] == s["level"][k]


def test_cwt_of_a_tone_peaks_at_its_frequency():
    fs = 2000.0
    x = tone(100.0, fs, 4000)
    f = raildyn.log_spaced_frequencies(20.0, 400.0, 120)
    w = raildyn.cwt(x, fs, f)
    assert w.power.shape == (120, 4000)
    assert w.coefficients.dtype == np.complex128
    assert not w.power.flags.writeable
    mask = raildyn.coi_mask(w)
    assert mask.shape == w.power.shape and mask[:, 0].all() and not mask[-1, 2000]
    c = raildyn.characteristic_frequencies(w, 1.0)
    dominant = c["peaks"][c["dominant"]]
    assert dominant["frequency"] == pytest.approx(100.0, rel=1e-3)
    assert not dominant["in_coi"]
    streamed = raildyn.characteristic_frequencies(x, fs, f, np.array([1.0]))
    assert streamed[0]["peaks"] == c["peaks"]
    assert np.array_equal(streamed[0]["power"], raildyn.local_spectrum(w, 1.0))
    g = raildyn.global_spectrum(w, exclude_coi=True)
    assert f[int(np.nanargmax(g))] == pytest.approx(100.0, rel=0.03)  # grid spacing 2.5 %


def test_statistics():
    x = np.array([1.0, -3.0, 2.0, 4.0])
    assert raildyn.mean(x) == 1.0
    assert raildyn.rms(x) == pytest.approx(math.sqrt(30 / 4), rel=1e-15)
    assert raildyn.peak(x) == 4.0
    assert raildyn.percentile(x, 50) == np.percentile(x, 50)


def test_docstrings_come_from_the_cpp_comments():
    assert "scipy.signal.welch" in raildyn.welch_psd.__doc__
    assert "Torrence" in raildyn.cwt.__doc__
    assert "ValueError" in raildyn.__doc__
    assert "segment_length" in raildyn.welch_psd.__doc__  # the signature names the C++ fields
