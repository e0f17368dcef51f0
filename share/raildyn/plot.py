#!/usr/bin/env python3
"""Figures of a raildyn result folder: `raildyn plot OUT [--format png|pdf]`.

Run by `raildyn plot` (src/raildyn/io/plot_command.cpp); it can also be run
directly: python3 plot.py OUT [--format png|pdf] [--dpi N] [--quiet].

The kind of folder is told by the files in it:
  run         summary.json with "wheels" + timeseries.csv or timeseries.h5 (psd.csv, wavelet_local.csv)
  receptance  summary.json "command" = "receptance" (receptance.csv, ..., decay_rate.csv)
  modes       modes.csv + mode_shapes.csv
  study       study.csv + study.json (Monte-Carlo: monte_carlo_psd.csv)
  freq        summary.json "command" = "freq" (contact_force.csv, rail_receptance.csv)
  analyze     summary.json "command" = "analyze" (psd.csv, octave.csv, cwt_*.csv, lowpass_max.csv)
  calibrate   calibration.json + fit.csv (measured vs fitted, residuals, correlation matrix)

It writes OUT/figures/ (built under a temporary name, then it replaces an
older OUT/figures/) with the figures and index.json: per figure its file,
title, the data files and columns (or summary.json keys) it shows, and a few
values read from them (e.g. P_max per wheel), so that tests can check that
each figure shows the data it claims (tests/cli/test_plot.cpp).

The wavelet power spectrum (WPS) map of a `raildyn run` folder is not written
by raildyn (only the local spectra, wavelet_local.csv): it is computed here
from the contact force in timeseries.csv with the same Morlet transform and
normalisation as raildyn (Torrence & Compo 1998, docs/analysis.md §2), on
the analysed record (after postprocess.skip) at the frequencies of
wavelet_local.csv. With output.every = 1 its column at the local-spectrum
time equals wavelet_local.csv (index.json: "local_spectrum_check"); with
every > 1 the series is decimated and the map is limited to f <= fs/4 of
the decimated series.

OUT/figures/ holds a marker file .raildyn-output listing the files written
(as every raildyn result folder does); an existing OUT/figures/ is replaced
only if its marker lists everything in it, so that nothing a user put there
is ever deleted.

Exit codes: 0 figures written, 2 not a result folder, unreadable data or a
figures/ folder not written by raildyn plot, 4 matplotlib or NumPy cannot be
imported (raildyn then tries another python3), 5 the system refused to write
(disk full, read-only or unwritable folder; raildyn exits 4).
"""

import argparse
import csv
import errno
import json
import math
import os
import shutil
import sys

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
except ImportError as e:  # raildyn tries the next interpreter on exit code 4, and says so if none works
    if os.environ.get("RAILDYN_PLOT_CALLER") != "raildyn":
        print(f"raildyn plot: cannot import matplotlib/numpy with {sys.executable}: {e}", file=sys.stderr)
    sys.exit(4)


class PlotError(Exception):
    """Bad or missing data: exit code 2."""


# ---------------------------------------------------------------------------
# Style

WIDTH = 6.5  # inches: the text width of a two-column journal page
COLOURS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000"]

plt.rcParams.update({
    "font.size": 9,
    "axes.titlesize": 9.5,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "lines.linewidth": 1.1,
    "axes.prop_cycle": matplotlib.cycler(color=COLOURS),
    "figure.constrained_layout.use": True,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.03,
    "pdf.fonttype": 42,
})


# ---------------------------------------------------------------------------
# Reading

def read_csv(path):
    """Columns of a raildyn CSV as float arrays (empty field -> NaN; text columns kept as str)."""
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such file")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise PlotError(f"{path}: empty")
    header, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(header):
        values = [r[j] if j < len(r) else "" for r in body]
        try:
            cols[name] = np.array([float(v) if v != "" else math.nan for v in values])
        except ValueError:
            cols[name] = values
    return header, cols


def read_timeseries(out):
    """The time series of a run folder: (file name, header, columns), from
    timeseries.csv or, with [output] format = "hdf5", timeseries.h5 (one
    dataset per column, their order in the file attribute "columns"; needs h5py)."""
    csv_path, h5_path = os.path.join(out, "timeseries.csv"), os.path.join(out, "timeseries.h5")
    if os.path.isfile(csv_path) or not os.path.isfile(h5_path):
        header, cols = read_csv(csv_path)
        return "timeseries.csv", header, cols
    try:
        import h5py
    except ImportError:
        raise PlotError(f"{h5_path}: reading HDF5 needs the Python package h5py (Debian: python3-h5py)")
    with h5py.File(h5_path, "r") as f:
        names = f.attrs.get("columns", "")
        names = names.decode() if isinstance(names, bytes) else str(names)
        header = [c for c in names.split(",") if c]
        missing = [c for c in header if c not in f]
        if not header or missing:
            raise PlotError(f"{h5_path}: the 'columns' attribute does not match the datasets")
        cols = {c: np.asarray(f[c][...], dtype=float) for c in header}
    return "timeseries.h5", header, cols


def read_json(path):
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such file")
    with open(path) as f:
        return json.load(f)


def need(cols, name, path):
    if name not in cols:
        raise PlotError(f"{path}: no column {name}")
    return cols[name]


# ---------------------------------------------------------------------------
# Figures and the manifest

class Figures:
    def __init__(self, folder, tmp, fmt, dpi):
        self.folder, self.tmp, self.fmt, self.dpi = folder, tmp, fmt, dpi
        self.entries = []

    def save(self, fig, name, title, data, values=None, notes=None):
        """Writes fig as <name>.<fmt>; `data`: list of {"file", "columns"} or {"file", "keys"}."""
        file = f"{name}.{self.fmt}"
        fig.savefig(os.path.join(self.tmp, file), dpi=self.dpi)
        plt.close(fig)
        entry = {"file": file, "title": title, "data": data}
        if values:
            entry["values"] = values
        if notes:
            entry["notes"] = notes
        self.entries.append(entry)


def case_title(fig, summary):
    """The case title (if any) above the figure."""
    if summary.get("title"):
        fig.suptitle(summary["title"], fontsize=8.5, color="0.25")


def interrupted_mark(summary):
    """'interrupted at t = … s' for a run stopped by SIGINT/SIGTERM (summary.json "status"), else None."""
    if summary.get("status") != "interrupted":
        return None
    return f"interrupted at t = {summary.get('interrupted_at_s', float('nan')):.6g} s"


def kilo(x):
    return np.asarray(x) / 1e3


def wheel_names(summary):
    return list(summary["wheels"].keys())


# ---------------------------------------------------------------------------
# Morlet CWT (Torrence & Compo 1998, as src/raildyn/analysis/wavelet.cpp; docs/analysis.md §2)

def morlet_factor(omega0):
    """Fourier period / scale."""
    return 4 * math.pi / (omega0 + math.sqrt(2 + omega0 ** 2))


def fast_size(n):
    """The smallest 2^a 3^b 5^c >= n (src/raildyn/analysis/fft.cpp)."""
    best = 1
    while best < n:
        best *= 2
    a = 1
    while a <= best:
        b = a
        while b <= best:
            c = b
            while c <= best:
                if n <= c < best:
                    best = c
                c *= 5
            b *= 3
        a *= 2
    return best


def cwt_power(x, dt, freqs, omega0):
    """|W_n(s)|^2 [unit^2] at the frequencies `freqs` (rows) and every sample (columns)."""
    x = np.asarray(x, float) - np.mean(x)
    n = len(x)
    scales = 1.0 / (np.asarray(freqs) * morlet_factor(omega0))
    # raildyn's padding (CwtPadding::linear, docs/analysis.md §2 "Zero padding"): 8 scales
    # of zeros up to s_coi, then the next 2^a 3^b 5^c. Scales above s_coi lie wholly
    # inside the cone of influence and see some wrap-around, the same as in raildyn.
    s_coi = (n - 1) * dt / (2 * math.sqrt(2))
    n_pad = fast_size(n + int(math.ceil(8 * min(scales.max(), s_coi) / dt)))
    xhat = np.fft.fft(x, n_pad) / n_pad
    k = np.arange(n_pad)
    omega = 2 * math.pi / (n_pad * dt) * np.where(k <= n_pad // 2, k, k - n_pad)
    power = np.empty((len(scales), n))
    for j, s in enumerate(scales):
        arg = s * omega - omega0
        psi = np.where((omega > 0) & (np.abs(arg) <= 9.5),
                       math.sqrt(2 * math.pi * s / dt) * math.pi ** -0.25 * np.exp(-0.5 * arg ** 2), 0.0)
        w = np.fft.ifft(xhat * psi) * n_pad
        power[j] = np.abs(w[:n]) ** 2
    return power


def coi_frequency(n, dt, omega0):
    """f below which a column is inside the cone of influence (inf at the two ends)."""
    d = np.minimum(np.arange(n), n - 1 - np.arange(n)) * dt
    with np.errstate(divide="ignore"):
        return np.where(d > 0, 1.0 / (morlet_factor(omega0) / math.sqrt(2) * d), np.inf)


def wps_panel(fig, ax_map, ax_loc, t, f, power, f_coi, t_local, local_f, local_p, peaks, unit_sq, cbar_label):
    """Seed 001 Fig. 4: (a) the WPS map with the COI and the local time, (b) the local WPS with its peaks."""
    pmax = np.nanmax(power)
    ax_map.grid(False)
    norm = LogNorm(vmin=pmax * 1e-4, vmax=pmax)
    mesh = ax_map.pcolormesh(t, f, np.maximum(power, pmax * 1e-4), norm=norm, cmap="turbo", shading="nearest",
                             rasterized=True)
    ax_map.set_yscale("log")
    ax_map.set_ylim(f.min(), f.max())
    fc = np.clip(f_coi, f.min(), f.max())
    with matplotlib.rc_context({"hatch.linewidth": 0.4}):
        ax_map.fill_between(t, f.min(), fc, facecolor="none", edgecolor=(1, 1, 1, 0.6), hatch="//", linewidth=0)
    ax_map.plot(t, fc, color="white", linestyle="--", linewidth=1.0, label="cone of influence")
    ax_map.axvline(t_local, color="black", linewidth=1.2, label=f"t = {t_local:.4g} s")
    ax_map.set_xlabel("time t [s]")
    ax_map.set_ylabel("frequency f [Hz]")
    ax_map.set_title("(a) wavelet power spectrum")
    ax_map.legend(loc="upper right", framealpha=0.85, fontsize=7.5)
    cb = fig.colorbar(mesh, ax=ax_map, pad=0.01)
    cb.set_label(cbar_label)
    ax_loc.loglog(local_p, local_f, color="black")
    for i, p in enumerate(peaks):
        coi = p.get("in_coi", False)
        ax_loc.plot(p["power"], p["f_Hz"], "o", color=COLOURS[1], mfc="white" if coi else COLOURS[1], markersize=4)
        text = f"f{i + 1} = {p['f_Hz']:.0f} Hz" + (" (in COI)" if coi else "")
        ax_loc.annotate(text, (p["power"], p["f_Hz"]), textcoords="offset points",
                        xytext=(-6, -3), ha="right", va="top", fontsize=7.5,
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8})
    ax_loc.set_ylim(f.min(), f.max())
    ax_loc.set_xlabel(f"local WPS [{unit_sq}]")
    ax_loc.set_title(f"(b) local WPS at {t_local:.4g} s")
    ax_loc.tick_params(axis="y", labelleft=False)


# ---------------------------------------------------------------------------
# raildyn run

def plot_run(out, figs, summary):
    ts_name, header, ts = read_timeseries(out)
    ts_path = os.path.join(out, ts_name)
    t = need(ts, "t_s", ts_path)
    wheels = wheel_names(summary)

    # Contact force per wheel, with the static load and P_max.
    fig, axes = plt.subplots(len(wheels), 1, sharex=True, figsize=(WIDTH, 1.0 + 1.45 * len(wheels)), squeeze=False)
    values, keys = {}, []
    for ax, w in zip(axes[:, 0], wheels):
        F = need(ts, f"F_{w}_N", ts_path)
        s = summary["wheels"][w]
        p_sta, p_max = s["static_contact_force_N"], float(np.nanmax(F))
        i_max = int(np.nanargmax(F))
        ax.plot(t, kilo(F), color=COLOURS[0], label="contact force P")
        ax.axhline(p_sta / 1e3, color="0.35", linestyle="--", linewidth=0.9, label=f"static load {p_sta / 1e3:.4g} kN")
        ax.plot(t[i_max], p_max / 1e3, "v", color=COLOURS[1], markersize=6,
                label=f"P_max = {p_max / 1e3:.4g} kN at {t[i_max]:.4g} s")
        ax.set_ylabel(f"P ({w}) [kN]")
        ax.legend(loc="upper right", ncol=3, framealpha=0.85)
        lo, hi = np.nanmin(F) / 1e3, p_max / 1e3
        pad = 0.12 * max(hi - lo, 1e-3 * max(abs(hi), 1))
        ax.set_ylim(lo - pad, hi + 2.8 * pad)
        values[f"{w}_P_max_N"] = p_max
        values[f"{w}_P_sta_N"] = p_sta
        keys += [f"wheels.{w}.static_contact_force_N"]
    axes[-1, 0].set_xlabel("time t [s]")
    axes[-1, 0].set_xlim(t[0], t[-1])
    title = summary.get("title") or "contact force"
    notes = None
    mark = interrupted_mark(summary)
    if mark:
        # An interrupted run (SIGINT/SIGTERM): the record ends early; say so on the figure.
        title = f"{title} — {mark}"
        for ax in axes[:, 0]:
            ax.text(0.01, 0.04, mark.upper(), transform=ax.transAxes, fontsize=8, color="#b00000",
                    fontweight="bold", va="bottom")
        values["interrupted_at_s"] = summary["interrupted_at_s"]
        keys += ["status", "interrupted_at_s"]
        notes = f"{mark}: the run stopped early; the record ends there"
    fig.suptitle(title, fontsize=9.5)
    figs.save(fig, "contact_force", "Contact force per wheel with the static load and P_max",
              [{"file": ts_name, "columns": ["t_s"] + [f"F_{w}_N" for w in wheels]},
               {"file": "summary.json", "keys": keys}], values, notes)

    # Probe channels (rail, sleeper, ballast responses), if any.
    wheel_cols = {"t_s"} | {f"{q}_{w}_{u}" for w in wheels for q, u in
                            [("x", "m"), ("F", "N"), ("zw", "m"), ("zr", "m"), ("delta", "m")]}
    probes = [c for c in header if c not in wheel_cols]
    if probes:
        fig, axes = plt.subplots(len(probes), 1, sharex=True, figsize=(WIDTH, 1.0 + 1.3 * len(probes)), squeeze=False)
        for ax, c in zip(axes[:, 0], probes):
            name, label, scale = probe_label(c)
            ax.plot(t, ts[c] * scale, color=COLOURS[2])
            ax.set_ylabel(label)
            ax.set_title(name, loc="left", fontsize=8.5)
        axes[-1, 0].set_xlabel("time t [s]")
        axes[-1, 0].set_xlim(t[0], t[-1])
        figs.save(fig, "probes", "Track response at the probes", [{"file": ts_name, "columns": ["t_s"] + probes}])

    post = summary.get("postprocess", {})
    # PSD of the contact force.
    if os.path.isfile(os.path.join(out, "psd.csv")):
        path = os.path.join(out, "psd.csv")
        h, psd = read_csv(path)
        f = need(psd, "f_Hz", path)
        fig, ax = plt.subplots(figsize=(WIDTH, 3.0))
        cols = [c for c in h if c.startswith("psd_F_")]
        for c in cols:
            ok = f > 0
            ax.loglog(f[ok], psd[c][ok], label=c[len("psd_F_"):-len("_N2_per_Hz")])
        res = next((post[w]["psd"]["resolution_Hz"] for w in wheels if isinstance(post.get(w), dict)
                    and "psd" in post[w]), None)
        ax.set_xlabel("frequency f [Hz]")
        ax.set_ylabel("PSD of the contact force [N²/Hz]")
        ax.set_title("Welch PSD of the contact force" + (f" (resolution {res:.4g} Hz)" if res else ""))
        ax.legend(title="wheel", ncol=min(4, len(cols)))
        figs.save(fig, "psd", "Welch PSD of the contact force per wheel", [{"file": "psd.csv", "columns": ["f_Hz"] + cols}])

    # Wavelet power spectrum map + local spectrum (seed 001 Fig. 4).
    if os.path.isfile(os.path.join(out, "wavelet_local.csv")):
        path = os.path.join(out, "wavelet_local.csv")
        _, loc = read_csv(path)
        f = need(loc, "f_Hz", path)
        inp = summary.get("input", {}).get("postprocess", {})
        omega0 = float(inp.get("wavelet_omega0", 6))
        skip = float(post.get("skip_s", 0.0))
        for w in wheels:
            entries = post.get(w, {}).get("wavelet") if isinstance(post.get(w), dict) else None
            if not entries:
                continue
            F = need(ts, f"F_{w}_N", ts_path)
            keep = t >= skip - 1e-12
            tk, Fk = t[keep], F[keep]
            dt = float(np.median(np.diff(tk)))
            fmask = f <= 1.0 / (4 * dt) * (1 + 1e-9)
            power = cwt_power(Fk, dt, f[fmask], omega0)
            f_coi = coi_frequency(len(tk), dt, omega0)
            e = entries[0]
            col = e["column"]
            n_loc = int(np.argmin(np.abs(tk - e["time_s"])))
            local = need(loc, col, path)
            check = float(np.max(np.abs(power[:, n_loc] - local[fmask])) / np.max(local[fmask]))
            peaks = [{"f_Hz": p["f_Hz"], "power": p["power_N2"], "in_coi": p["in_coi"]} for p in e["peaks"]]
            fig, (a, b) = plt.subplots(1, 2, figsize=(WIDTH, 3.3), width_ratios=[3.2, 1], sharey=True)
            wps_panel(fig, a, b, tk, f[fmask], power, f_coi, e["time_s"], f, local, peaks, "N²", "|W|² [N²]")
            fig.suptitle(f"Wavelet power spectrum of the contact force of {w} (Morlet, ω0 = {omega0:g})", fontsize=9.5)
            notes = (f"map computed by plot.py from {ts_name} (raildyn writes only the local spectrum); "
                     "local spectrum from wavelet_local.csv")
            if dt > summary["dt_s"] * 1.0001:
                notes += f"; {ts_name} is decimated (every {dt / summary['dt_s']:.0f}): map up to {1 / (4 * dt):.4g} Hz"
            figs.save(fig, f"wavelet_{w}", f"Wavelet power spectrum and local spectrum of the contact force of {w}",
                      [{"file": ts_name, "columns": ["t_s", f"F_{w}_N"]},
                       {"file": "wavelet_local.csv", "columns": ["f_Hz", col]},
                       {"file": "summary.json", "keys": [f"postprocess.{w}.wavelet", "postprocess.skip_s"]}],
                      {"local_time_s": e["time_s"], "local_spectrum_check": check,
                       "peaks_Hz": [p["f_Hz"] for p in peaks if not p["in_coi"]],
                       "peaks_in_coi_Hz": [p["f_Hz"] for p in peaks if p["in_coi"]]}, notes)


def probe_label(col):
    for suffix, q, unit, scale in [("_u_m", "displacement", "mm", 1e3), ("_v_m_per_s", "velocity", "m/s", 1.0),
                                   ("_a_m_per_s2", "acceleration", "m/s²", 1.0)]:
        if col.endswith(suffix):
            name = col[: -len(suffix)]
            short = {"displacement": "displ.", "velocity": "velocity", "acceleration": "accel."}[q]
            return f"{name}: {q} (down positive)", f"{short} [{unit}]", scale
    return col, col, 1.0


# ---------------------------------------------------------------------------
# raildyn receptance

QUANTITY_UNITS = {"receptance": ("m_per_N", "m/N"), "mobility": ("m_per_s_per_N", "m/(N s)"),
                  "accelerance": ("m_per_s2_per_N", "m/(N s²)")}


def plot_receptance(out, figs, summary):
    names = [frf["name"] for frf in summary["frfs"]]
    for file in summary.get("files", []):
        q = file[:-4]
        if q not in QUANTITY_UNITS:
            continue
        u, unit = QUANTITY_UNITS[q]
        path = os.path.join(out, file)
        _, d = read_csv(path)
        f = need(d, "f_Hz", path)
        fig, (am, ap) = plt.subplots(2, 1, sharex=True, figsize=(WIDTH, 4.6), height_ratios=[2, 1])
        cols = ["f_Hz"]
        values = {}
        for i, (frf, name) in enumerate(zip(summary["frfs"], names)):
            mag = need(d, f"{name}_abs_{u}", path)
            ph = need(d, f"{name}_phase_rad", path)
            cols += [f"{name}_abs_{u}", f"{name}_phase_rad"]
            c = COLOURS[i % len(COLOURS)]
            kind = frf.get("kind", "")
            label = f"{name} ({kind}, x = {frf['x_excitation_m']:.4g} m" + (
                f" → {frf['x_response_m']:.4g} m)" if kind == "transfer" else ")")
            am.loglog(f, mag, color=c, label=label)
            ap.semilogx(f, np.degrees(ph), color=c)
            for p in frf.get("peaks", {}).get(q, []):
                am.plot(p["f_Hz"], p[f"abs_{u}"], "o", color=c, markersize=3.5)
            values[f"{name}_max_abs_{u}"] = float(np.max(mag))
        am.set_ylabel(f"|{q}| [{unit}]")
        am.legend(loc="best")
        am.set_title(f"Track {q} (dots: resonance peaks)")
        case_title(fig, summary)
        ap.set_ylabel("phase [°]")
        ap.set_yticks([-180, -90, 0, 90, 180])
        ap.set_ylim(-190, 190)
        ap.set_xlabel("frequency f [Hz]")
        ap.set_xlim(f[0], f[-1])
        figs.save(fig, q, f"Track {q}: magnitude and phase per named point (dots: resonance peaks)",
                  [{"file": file, "columns": cols}, {"file": "summary.json", "keys": [f"frfs.peaks.{q}"]}], values)

    if os.path.isfile(os.path.join(out, "decay_rate.csv")):
        path = os.path.join(out, "decay_rate.csv")
        _, d = read_csv(path)
        fn, dr = need(d, "f_nominal_Hz", path), need(d, "decay_rate_dB_per_m", path)
        fig, ax = plt.subplots(figsize=(WIDTH, 3.0))
        third_octave_bars(ax, fn, dr, COLOURS[0], "track decay rate")
        ax.set_yscale("log")
        ax.set_ylabel("decay rate [dB/m]")
        ax.set_title("Track decay rate per one-third-octave band (EN 15461)")
        figs.save(fig, "decay_rate", "Track decay rate per one-third-octave band",
                  [{"file": "decay_rate.csv", "columns": ["f_nominal_Hz", "decay_rate_dB_per_m"]}])

    if os.path.isfile(os.path.join(out, "support_stiffness.csv")):
        path = os.path.join(out, "support_stiffness.csv")
        _, d = read_csv(path)
        f = need(d, "f_Hz", path)
        fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(WIDTH, 4.2))
        cols = ["f_Hz"]
        for part in ["pad", "ballast", "support"]:
            if f"{part}_abs_N_per_m" in d:
                a.loglog(f, d[f"{part}_abs_N_per_m"] / 1e6, label=part)
                b.semilogx(f, d[f"{part}_loss_factor"], label=part)
                cols += [f"{part}_abs_N_per_m", f"{part}_loss_factor"]
        a.set_ylabel("|k| [MN/m]")
        a.legend()
        a.set_title("Dynamic stiffness per rail seat")
        b.set_ylabel("loss factor Im k / Re k [–]")
        b.set_xlabel("frequency f [Hz]")
        figs.save(fig, "support_stiffness", "Dynamic stiffness of pad, ballast and support",
                  [{"file": "support_stiffness.csv", "columns": cols}])


def plot_calibrate(out, figs):
    """`raildyn calibrate`: measured vs fitted level and the residual per data set; the correlation matrix."""
    doc = read_json(os.path.join(out, "calibration.json"))
    path = os.path.join(out, "fit.csv")
    _, d = read_csv(path)
    sets = [s["name"] for s in doc["data"]]
    name = np.array(need(d, "dataset", path))
    f, meas, fit, res = (need(d, c, path) for c in ("f_Hz", "measured_level", "fitted_level", "residual_dB"))
    unit = need(d, "level_unit", path)
    fig, (am, ar) = plt.subplots(2, 1, sharex=True, figsize=(WIDTH, 5.0), height_ratios=[2, 1])
    values = {}
    for i, s in enumerate(sets):
        k = name == s
        c = COLOURS[i % len(COLOURS)]
        am.semilogx(f[k], meas[k], ".", color=c, markersize=3, label=f"{s} measured")
        am.semilogx(f[k], fit[k], "-", color=c, label=f"{s} fitted ({doc['data'][i]['rms_dB']:.2g} dB rms)")
        ar.semilogx(f[k], res[k], ".", color=c, markersize=3)
        values[f"{s}_rms_dB"] = doc["data"][i]["rms_dB"]
    units = sorted({u for u in unit})
    am.set_ylabel(f"level [{', '.join(units)}]")
    am.legend(loc="best", fontsize="small")
    am.set_title("Calibration: measured (dots) and fitted (lines)")
    ar.axhline(0, color="0.5", linewidth=0.8)
    ar.set_ylabel("fitted − measured [dB]")
    ar.set_xlabel("frequency f [Hz]")
    figs.save(fig, "calibration_fit", "Measured and fitted FRF levels / decay rates and the residuals",
              [{"file": "fit.csv", "columns": ["dataset", "f_Hz", "measured_level", "fitted_level", "residual_dB"]},
               {"file": "calibration.json", "keys": ["data.rms_dB"]}], values)

    keys = [p["key"] for p in doc["parameters"]]
    rho = np.array([[math.nan if v is None else v for v in row] for row in doc["correlation"]], dtype=float)
    fig, ax = plt.subplots(figsize=(WIDTH * 0.75, WIDTH * 0.65))
    im = ax.imshow(rho, vmin=-1, vmax=1, cmap="RdBu_r")
    ax.set_xticks(range(len(keys)), keys, rotation=45, ha="right", fontsize="small")
    ax.set_yticks(range(len(keys)), keys, fontsize="small")
    for i in range(len(keys)):
        for j in range(len(keys)):
            ax.text(j, i, f"{rho[i, j]:.2f}", ha="center", va="center", fontsize="x-small")
    fig.colorbar(im, ax=ax, label="correlation ρ")
    ax.set_title("Correlation of the fitted parameters (ln p)")
    figs.save(fig, "calibration_correlation", "Correlation matrix of the fitted parameters",
              [{"file": "calibration.json", "keys": ["correlation", "parameters.key"]}],
              {"max_abs_offdiagonal_rho": float(np.nanmax(np.abs(rho - np.eye(len(keys))))) if len(keys) > 1 else 0.0})


def third_octave_bars(ax, f_nominal, value, colour, label):
    """Bars at equal spacing labelled with the nominal band centres."""
    x = np.arange(len(f_nominal))
    ax.bar(x, value, width=0.75, color=colour, label=label)
    ax.set_xticks(x)
    ax.set_xticklabels([f"{v:g}" for v in f_nominal], rotation=90)
    ax.set_xlim(-0.6, len(x) - 0.4)
    ax.set_xlabel("one-third-octave band, nominal centre frequency [Hz]")
    ax.grid(axis="x", visible=False)
    return x


# ---------------------------------------------------------------------------
# raildyn modes

def plot_modes(out, figs):
    path = os.path.join(out, "modes.csv")
    _, m = read_csv(path)
    summary = read_json(os.path.join(out, "summary.json")) if os.path.isfile(os.path.join(out, "summary.json")) else {}
    mode, f = need(m, "mode", path), need(m, "f_Hz", path)
    shares = [c for c in ["rail_energy_share", "sleeper_energy_share", "ballast_energy_share"] if c in m]
    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(WIDTH, 4.4), height_ratios=[1.3, 1])
    a.plot(mode, f, ".", color=COLOURS[0], markersize=3)
    a.set_ylabel("natural frequency f [Hz]")
    classic = summary.get("classic_resonances", [])
    for i, r in enumerate(classic):
        a.plot(r["mode"], r["f_Hz"], "o", mfc="none", color=COLOURS[1 + i], markersize=8,
               label=f"{r['name'].replace('_', ' ')}: mode {r['mode']}, {r['f_Hz']:.4g} Hz")
    if classic:
        a.legend(loc="upper left")
    a.set_title("Natural frequencies of the track")
    case_title(fig, summary)
    bottom = np.zeros(len(mode))
    for i, c in enumerate(shares):
        b.bar(mode, m[c], bottom=bottom, width=1.0, color=COLOURS[i], label=c.replace("_energy_share", ""))
        bottom += m[c]
    b.set_ylabel("kinetic energy share [–]")
    b.set_xlabel("mode number")
    b.set_ylim(0, 1)
    b.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), title="share of")
    b.grid(axis="x", visible=False)
    figs.save(fig, "modes", "Natural frequencies and energy shares per mode",
              [{"file": "modes.csv", "columns": ["mode", "f_Hz"] + shares},
               {"file": "summary.json", "keys": ["classic_resonances"]}], {"count": int(len(mode))})

    spath = os.path.join(out, "mode_shapes.csv")
    if os.path.isfile(spath) and classic:
        _, s = read_csv(spath)
        x = need(s, "x_m", spath)
        fig, axes = plt.subplots(len(classic), 1, sharex=True, figsize=(WIDTH, 1.0 + 1.3 * len(classic)), squeeze=False)
        cols = ["x_m"]
        for ax, r in zip(axes[:, 0], classic):
            c = f"mode_{r['mode']}"
            ax.plot(x, need(s, c, spath), color=COLOURS[0])
            ax.set_ylabel("rail disp. [m/√kg]")
            ax.set_title(f"{r['name'].replace('_', ' ')}: mode {r['mode']}, {r['f_Hz']:.4g} Hz", loc="left",
                         fontsize=8.5)
            cols.append(c)
        axes[-1, 0].set_xlabel("x along the rail [m]")
        axes[-1, 0].set_xlim(x[0], x[-1])
        figs.save(fig, "mode_shapes", "Rail displacement of the classic resonance modes (mass-normalised)",
                  [{"file": "mode_shapes.csv", "columns": cols}])


# ---------------------------------------------------------------------------
# raildyn study

def plot_study(out, figs):
    path = os.path.join(out, "study.csv")
    header, d = read_csv(path)
    doc = read_json(os.path.join(out, "study.json"))
    if "monte_carlo" in doc:  # samples over roughness seeds: the distributions (docs/input.md §10.6)
        plot_monte_carlo(out, figs, doc, header, d)
        return
    variations = doc["variations"]
    ok = np.array([s == "ok" for s in d["status"]])
    first = next((c[: -len("_max_contact_force_N")] for c in header if c.endswith("_max_contact_force_N")), None)
    if first is None:
        raise PlotError(f"{path}: no <wheel>_max_contact_force_N column (no case ran)")
    pmax_col, psta_col = f"{first}_max_contact_force_N", f"{first}_static_contact_force_N"
    pmax, psta = d[pmax_col], d[psta_col]
    nv = len(variations)
    if nv == 0:
        raise PlotError(f"{path}: a study without variations has nothing to plot")
    values = {}
    fig, axes = plt.subplots(1, nv, figsize=(WIDTH, 2.9), squeeze=False, sharey=True)
    used = ["case", "status", pmax_col, psta_col]
    base = np.array([s == "base" for s in d["label"]])
    for k, (ax, v) in enumerate(zip(axes[0], variations)):
        key = v["key"]
        col = v["column"]
        x = d[col] if v["kind"] == "sweep" else d[f"{key}_factor"]
        used += [col] if v["kind"] == "sweep" else [f"{key}_factor"]
        xs, label = axis_of(v)
        if doc["mode"] == "one_at_a_time":
            others = [w for w in variations if w is not v]
            sel = ok & (base | varied_only(d, v, others))
        else:
            sel = ok
        order = np.argsort(x[sel])
        xv, yv = np.asarray(x[sel])[order] * xs, pmax[sel][order] / 1e3
        ax.plot(xv, yv, "o-", color=COLOURS[k % len(COLOURS)], markersize=4)
        if np.any(base & ok):
            xb = float(np.asarray(x[base & ok])[0] * xs)
            ax.plot(xb, pmax[base & ok][0] / 1e3, "s", color="black", markersize=5, label="base case")
        ax.axhline(np.nanmean(psta[ok]) / 1e3, color="0.4", linestyle="--", linewidth=0.9, label="static load")
        ax.legend(loc="best")
        if v["kind"] == "scale":
            ax.set_xscale("log")
            ax.set_xticks(sorted(set(np.round(xv, 6))))
            ax.set_xticklabels([frac_label(t) for t in sorted(set(np.round(xv, 6)))])
        ax.set_xlabel(label)
        values[f"{key}_points"] = int(len(xv))
    axes[0, 0].set_ylabel(f"P_max of {first} [kN]")
    title = doc.get("title") or "parameter study"
    stopped = int(sum(1 for s in d["status"] if s == "interrupted"))
    notes = None
    if stopped:  # an interrupted study: its figure shows the finished cases only
        title = f"{title} — interrupted: {stopped} of {len(d['status'])} cases not run"
        notes = f"interrupted study: {stopped} cases not run (raildyn study --resume completes it)"
        values["cases_interrupted"] = stopped
    fig.suptitle(title, fontsize=9.5)
    values["cases_ok"] = int(ok.sum())
    figs.save(fig, "study_pmax", "Peak contact force of the leading wheel vs each varied parameter",
              [{"file": "study.csv", "columns": used}, {"file": "study.json", "keys": ["variations", "mode"]}], values,
              notes)

    if any(c.endswith("_impact_factor") for c in header) and nv >= 1 and doc["mode"] == "one_at_a_time" and nv > 2:
        # Sensitivity bars (seed 001 §4 style): impact factor per case.
        fig, ax = plt.subplots(figsize=(WIDTH, 2.0 + 0.16 * ok.sum()))
        lab = [d["label"][i] for i in range(len(ok)) if ok[i]]
        ifac = d[f"{first}_impact_factor"][ok]
        y = np.arange(len(lab))
        ax.barh(y, ifac, color=COLOURS[0])
        ax.set_yticks(y)
        ax.set_yticklabels(lab)
        ax.invert_yaxis()
        ax.set_xlim(max(0.0, float(np.min(ifac)) - 0.05), float(np.max(ifac)) + 0.05)
        ax.set_xlabel(f"impact factor P_max / P_sta of {first} [–]")
        ax.grid(axis="y", visible=False)
        figs.save(fig, "study_impact_factor", "Impact factor of the leading wheel per case",
                  [{"file": "study.csv", "columns": ["label", f"{first}_impact_factor"]}])


MC_QUANTITIES = [("max_contact_force_N", "P_max"), ("min_contact_force_N", "P_min")]


def plot_monte_carlo(out, figs, doc, header, d):
    """A Monte-Carlo study: the distribution of P_max and P_min over the samples
    (one point: histograms of the samples with mean and the 5/50/95 % percentiles
    of study.json marked; several points: mean with the 5-95 % range per point),
    and the mean PSD of the contact force with its 95 % confidence band and the
    5-95 % range of the samples (monte_carlo_psd.csv)."""
    mc = doc["monte_carlo"]
    points = [p for p in mc["points"] if p["wheels"]]
    if not points:
        raise PlotError(f"{out}: no Monte-Carlo sample ran")
    wheels = list(points[0]["wheels"].keys())
    title = doc.get("title") or "Monte-Carlo study"
    stopped = int(sum(1 for s in d["status"] if s == "interrupted"))
    notes = None
    if stopped:
        title = f"{title} — interrupted: {stopped} of {len(d['status'])} cases not run"
        notes = f"interrupted study: statistics over the {len(d['status']) - stopped} cases that ran"
    n_samples = doc["samples"]["count"]
    ok = np.array([s == "ok" for s in d["status"]])
    values = {"samples": n_samples, "points": len(mc["points"])}
    used = ["case", "status"]
    fig, axes = plt.subplots(1, 2, figsize=(WIDTH, 2.9), squeeze=False)
    for ax, (q, name) in zip(axes[0], MC_QUANTITIES):
        if len(mc["points"]) == 1:
            p = points[0]
            first, last = p["cases"]
            rows = np.zeros(len(ok), dtype=bool)
            rows[first:last + 1] = True
            for k, w in enumerate(wheels):
                col = f"{w}_{q}"
                used.append(col)
                x = need(d, col, "study.csv")[rows & ok] / 1e3
                bins = max(5, min(30, int(round(2 * math.sqrt(len(x))))))
                colour = COLOURS[k % len(COLOURS)]
                ax.hist(x, bins=bins, histtype="step" if k else "stepfilled", alpha=1.0 if k else 0.35,
                        color=colour, label=f"{w} ({len(x)} samples)")
                st = p["wheels"][w][q]
                for key, style in (("p5", ":"), ("p50", "--"), ("p95", ":")):
                    ax.axvline(st[key] / 1e3, color=colour, linestyle=style, linewidth=1.0)
                ax.axvline(st["mean"] / 1e3, color=colour, linewidth=1.4)
                for key in ("mean", "p5", "p50", "p95"):
                    values[f"{w}_{name}_{key}_N"] = st[key]
            # The line styles, once, in black.
            ax.plot([], [], color="0.2", linewidth=1.4, label="mean")
            ax.plot([], [], color="0.2", linestyle="--", linewidth=1.0, label="median")
            ax.plot([], [], color="0.2", linestyle=":", linewidth=1.0, label="5 % and 95 %")
            ax.set_xlabel(f"{name} [kN]")
            ax.set_ylabel("samples")
            ax.set_title(f"{name} of each wheel over the samples", fontsize=8.5)
            ax.legend(loc="upper right", fontsize=7)
        else:
            labels = [p["label"] for p in mc["points"]]
            xs = np.arange(len(labels))
            for k, w in enumerate(wheels):
                m, lo, hi, med = [], [], [], []
                for p in mc["points"]:
                    st = p["wheels"].get(w, {}).get(q)
                    m.append(st["mean"] / 1e3 if st else math.nan)
                    lo.append(st["p5"] / 1e3 if st else math.nan)
                    hi.append(st["p95"] / 1e3 if st else math.nan)
                    med.append(st["p50"] / 1e3 if st else math.nan)
                m, lo, hi = np.array(m), np.array(lo), np.array(hi)
                off = (k - (len(wheels) - 1) / 2) * 0.12
                ax.errorbar(xs + off, m, yerr=[m - lo, hi - m], fmt="o", capsize=3, markersize=4,
                            color=COLOURS[k % len(COLOURS)], label=f"{w}: mean, 5-95 %")
                ax.plot(xs + off, med, "_", color=COLOURS[k % len(COLOURS)], markersize=8)
                values[f"{w}_{name}_mean_N"] = [x * 1e3 for x in m.tolist()]
            ax.set_xticks(xs)
            ax.set_xticklabels(labels, rotation=30, ha="right", fontsize=7)
            ax.set_ylabel(f"{name} [kN] over {n_samples} samples")
            ax.legend(loc="best")
    fig.suptitle(title, fontsize=9.5)
    figs.save(fig, "study_monte_carlo",
              f"P_max and P_min over {n_samples} roughness samples: distribution, mean and 5/50/95 % percentiles",
              [{"file": "study.csv", "columns": used}, {"file": "study.json", "keys": ["monte_carlo.points", "samples"]}],
              values, notes)

    psd_file = os.path.join(out, "monte_carlo_psd.csv")
    if not os.path.isfile(psd_file):
        return
    h, p = read_csv(psd_file)
    cols = ["point", "wheel", "f_Hz", "mean_N2_per_Hz", "ci95_low_N2_per_Hz", "ci95_high_N2_per_Hz",
            "p5_N2_per_Hz", "p95_N2_per_Hz"]
    for c in cols:
        need(p, c, psd_file)
    pt, wh = np.asarray(p["point"]), np.asarray(p["wheel"], dtype=str)
    with_psd = [q for q in mc["points"] if "psd" in q]
    one = len(with_psd) == 1
    panels = wheels if one else wheels[:1]
    fig, axes = plt.subplots(1, len(panels), figsize=(WIDTH, 2.9), squeeze=False, sharey=True)
    values = {"samples": with_psd[0]["psd"]["samples"] if with_psd else 0}
    for ax, w in zip(axes[0], panels):
        f_hi, y_lo, y_hi = 0.0, math.inf, 0.0
        for k, q in enumerate(with_psd if not one else with_psd[:1]):
            sel = (pt == q["point"]) & (wh == w)
            f = p["f_Hz"][sel]
            keep = f > 0
            f = f[keep]
            mean = p["mean_N2_per_Hz"][sel][keep]
            floor = np.nanmax(mean) * 1e-12 if mean.size else 1e-30
            clip = lambda v: np.maximum(np.nan_to_num(v, nan=floor), floor)
            colour = COLOURS[k % len(COLOURS)]
            if one:
                ax.fill_between(f, clip(p["p5_N2_per_Hz"][sel][keep]), clip(p["p95_N2_per_Hz"][sel][keep]),
                                color=colour, alpha=0.15, linewidth=0, label="5-95 % of the samples")
            ax.fill_between(f, clip(p["ci95_low_N2_per_Hz"][sel][keep]), clip(p["ci95_high_N2_per_Hz"][sel][keep]),
                            color=colour, alpha=0.4, linewidth=0, label="95 % confidence of the mean" if one else None)
            ax.semilogy(f, clip(mean), color=colour, linewidth=0.6,
                        label="mean PSD" if one else q["label"])
            peak = q["psd"]["wheels"].get(w)
            if peak:
                values[f"point{q['point']}_{w}_peak_f_Hz"] = peak["peak_f_Hz"]
            # Up to 1.25 x the frequency below which 99.99 % of the mean PSD's power lies
            # (above it, 40 dB below the total, are the harmonics of the time step and noise).
            power = np.cumsum(np.nan_to_num(mean))
            if mean.size and power[-1] > 0:
                j = int(np.searchsorted(power / power[-1], 0.9999))
                f_hi = max(f_hi, min(float(f[-1]), 1.25 * float(f[min(len(f) - 1, max(j, 9))])))
                shown = f <= f_hi
                band_lo = clip(p["p5_N2_per_Hz" if one else "ci95_low_N2_per_Hz"][sel][keep])[shown]
                band_hi = clip(p["p95_N2_per_Hz" if one else "ci95_high_N2_per_Hz"][sel][keep])[shown]
                y_lo, y_hi = min(y_lo, float(np.min(band_lo))), max(y_hi, float(np.max(band_hi)))
        if f_hi > 0:
            ax.set_xlim(0, f_hi)
            ax.set_ylim(y_lo / 2, y_hi * 2)
        ax.set_xlabel("frequency [Hz]")
        nps = with_psd[0]["psd"]["samples"] if with_psd else 0
        ax.set_title(f"contact force {w}: mean PSD over {nps} samples", fontsize=8.5)
        ax.legend(loc="best", fontsize=7)
    axes[0, 0].set_ylabel("PSD of the contact force [N²/Hz]")
    fig.suptitle(title, fontsize=9.5)
    figs.save(fig, "study_monte_carlo_psd", "Mean PSD of the contact force over the samples with its 95 % "
              "confidence band and the 5-95 % range of the samples",
              [{"file": "monte_carlo_psd.csv", "columns": cols},
               {"file": "study.json", "keys": ["monte_carlo.points"]}], values, notes)


def varied_only(d, v, others):
    """Rows where `v` is not at its base level and every other variation is ('base' in its label)."""
    lab = d["label"]
    return np.array([v["key"] in s and not any(w["key"] + " " in s or w["key"] + "=" in s for w in others)
                     for s in lab])


def axis_of(v):
    """(scale, label) of the x axis of a variation."""
    if v["kind"] == "scale":
        return 1.0, f"factor on {v['key']} [–]"
    unit = v["unit"]
    if unit in ("m/s", "m_per_s") and v["key"].endswith("speed"):
        return 3.6, f"{v['key']} [km/h]"
    if unit == "m" and ("depth" in v["key"] or "length" in v["key"]):
        return 1e3, f"{v['key']} [mm]"
    return 1.0, f"{v['key']} [{unit}]" if unit else v["key"]


def frac_label(x):
    for num, den in [(1, 3), (1, 2), (1, 4), (2, 3), (1, 5), (1, 10)]:
        if abs(x - num / den) < 1e-5:
            return f"{num}/{den}"
    return f"{x:g}"


# ---------------------------------------------------------------------------
# raildyn freq

def plot_freq(out, figs, summary):
    path = os.path.join(out, "contact_force.csv")
    _, d = read_csv(path)
    f = need(d, "f_Hz", path)
    wheels = [w["name"] for w in summary["wheels"]]
    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(WIDTH, 4.6), height_ratios=[2, 1])
    cols = ["f_Hz"]
    for i, w in enumerate(wheels):
        c = COLOURS[i % len(COLOURS)]
        a.loglog(f, need(d, f"{w}_abs_N_per_m", path), color=c, label=f"{w}, coupled")
        a.loglog(f, need(d, f"{w}_single_abs_N_per_m", path), color="black" if i == 0 else "0.5", linestyle="--",
                 linewidth=0.8, zorder=3, label=f"{w} alone on the rail")
        b.semilogx(f, need(d, f"{w}_ratio_dB", path), color=c, label=w)
        cols += [f"{w}_abs_N_per_m", f"{w}_single_abs_N_per_m", f"{w}_ratio_dB"]
    a.set_ylabel("|ΔP / r| [N/m]")
    a.legend(ncol=2)
    v = summary.get("speed_m_per_s")
    a.set_title("Contact force per unit roughness" + (f" at {v * 3.6:.4g} km/h" if v else ""))
    b.set_ylabel("coupled / alone [dB]")
    b.set_xlabel("frequency f [Hz]")
    b.set_xlim(f[0], f[-1])
    figs.save(fig, "freq_contact_force", "Contact force per unit roughness per wheel, coupled and alone",
              [{"file": "contact_force.csv", "columns": cols}])

    rpath = os.path.join(out, "rail_receptance.csv")
    if os.path.isfile(rpath):
        h, r = read_csv(rpath)
        g = [c for c in h if c.startswith("G_") and c.endswith("_abs_m_per_N")]
        fig, ax = plt.subplots(figsize=(WIDTH, 3.0))
        for c in g:
            ax.loglog(r["f_Hz"], r[c], label=c[2:-len("_abs_m_per_N")].replace("_", " ← ", 1))
        ax.set_xlabel("frequency f [Hz]")
        ax.set_ylabel("|G| [m/N]")
        ax.set_title("Rail receptance between the wheel positions (response ← force)")
        ax.legend(ncol=2)
        figs.save(fig, "freq_rail_receptance", "Rail receptance between wheel positions",
                  [{"file": "rail_receptance.csv", "columns": ["f_Hz"] + g}])


# ---------------------------------------------------------------------------
# raildyn analyze

UNIT_TEXT = {"N": "N", "m": "m", "m_per_s": "m/s", "m_per_s2": "m/s²", "Pa": "Pa"}


def plot_analyze(out, figs, summary):
    col, unit = summary["column"], summary["unit"]
    ut = UNIT_TEXT.get(unit, unit)
    if os.path.isfile(os.path.join(out, "psd.csv")):
        path = os.path.join(out, "psd.csv")
        h, d = read_csv(path)
        f = need(d, "f_Hz", path)
        c = h[1]
        fig, ax = plt.subplots(figsize=(WIDTH, 3.0))
        ok = f > 0
        ax.loglog(f[ok], d[c][ok], color=COLOURS[0])
        ax.set_xlabel("frequency f [Hz]")
        ax.set_ylabel(f"PSD [({ut})²/Hz]")
        ax.set_title(f"Welch PSD of {col}")
        figs.save(fig, "psd", f"Welch PSD of {col}", [{"file": "psd.csv", "columns": ["f_Hz", c]}])

    if os.path.isfile(os.path.join(out, "octave.csv")):
        path = os.path.join(out, "octave.csv")
        _, d = read_csv(path)
        fn, lv = need(d, "f_nominal_Hz", path), need(d, "level_dB", path)
        ref = summary.get("octave", {}).get(f"reference_{unit}")
        fig, ax = plt.subplots(figsize=(WIDTH, 3.2))
        x = third_octave_bars(ax, fn, lv, COLOURS[0], "levels")
        ax.step(np.r_[x - 0.5, x[-1] + 0.5], np.r_[lv + 3, lv[-1] + 3], where="post", color="black", linestyle=":",
                linewidth=1.0, label="±3 dB tolerance band")
        ax.step(np.r_[x - 0.5, x[-1] + 0.5], np.r_[lv - 3, lv[-1] - 3], where="post", color="black", linestyle=":",
                linewidth=1.0)
        ax.set_ylim(np.nanmin(lv) - 10, np.nanmax(lv) + 6)
        ax.set_ylabel(f"level [dB re {ref:g} {ut}]" if ref else "level [dB]")
        ax.set_title(f"One-third-octave band levels of {col}")
        ax.legend(loc="upper left")
        figs.save(fig, "octave", f"One-third-octave band levels of {col} with a ±3 dB tolerance band (seed 003)",
                  [{"file": "octave.csv", "columns": ["f_nominal_Hz", "level_dB"]}])

    if os.path.isfile(os.path.join(out, "cwt_power.csv")):
        path = os.path.join(out, "cwt_power.csv")
        h, d = read_csv(path)
        t = need(d, "t_s", path)
        pcols = h[1:]
        _, coi = read_csv(os.path.join(out, "cwt_coi.csv"))
        freqs = np.array([float(c.split("_")[1][:-2]) for c in pcols])
        power = np.array([d[c] for c in pcols])
        cw = summary.get("cwt", {})
        lpath = os.path.join(out, "cwt_local.csv")
        if os.path.isfile(lpath):
            lh, loc = read_csv(lpath)
            lf, lp = loc["f_Hz"], loc[lh[1]]
            t_local = cw.get("local_time_s", t[len(t) // 2])
        else:
            lf, lp, t_local = freqs, np.nanmean(power, axis=1), None
        fig, (a, b) = plt.subplots(1, 2, figsize=(WIDTH, 3.3), width_ratios=[3.2, 1], sharey=True)
        wps_panel(fig, a, b, t, freqs, power, coi["f_coi_Hz"], t_local if t_local is not None else t[0], lf, lp, [],
                  f"({ut})²", f"|W|² [({ut})²]")
        if t_local is None:
            b.set_title("(b) time-averaged WPS")
        fig.suptitle(f"Wavelet power spectrum of {col} (Morlet, ω0 = {cw.get('omega0', 6):g})", fontsize=9.5)
        figs.save(fig, "cwt", f"Wavelet power spectrum of {col}",
                  [{"file": "cwt_power.csv", "columns": ["t_s"] + pcols}, {"file": "cwt_coi.csv", "columns": ["t_s", "f_coi_Hz"]}]
                  + ([{"file": "cwt_local.csv", "columns": lh[:2]}] if os.path.isfile(lpath) else []))

    if os.path.isfile(os.path.join(out, "lowpass_max.csv")):
        path = os.path.join(out, "lowpass_max.csv")
        h, d = read_csv(path)
        fc = d[h[0]]
        fig, ax = plt.subplots(figsize=(WIDTH, 3.0))
        for c in h[1:3]:
            ax.semilogx(fc, d[c], "o-", markersize=4, label=c)
        ax.set_xlabel("low-pass cut-off frequency [Hz]")
        ax.set_ylabel(f"{col} [{ut}]")
        ax.set_title("Extremes of the low-pass-filtered signal (seed 002 Fig. 13)")
        ax.legend()
        figs.save(fig, "lowpass_max", "Extremes of the low-pass-filtered signal vs cut-off",
                  [{"file": "lowpass_max.csv", "columns": h[:3]}])


# ---------------------------------------------------------------------------

MARKER = ".raildyn-output"  # raildyn's result-folder marker (src/raildyn/io/result_writer.hpp)
# OSError numbers that mean the system refused to write, not bad data: exit 5.
SYSTEM_FAULTS = {errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EFBIG, errno.EIO}


def write_marker(folder):
    """The marker of a figures folder: the files raildyn plot wrote in it."""
    names = sorted(n for n in os.listdir(folder) if n != MARKER and os.path.isfile(os.path.join(folder, n)))
    with open(os.path.join(folder, MARKER), "w") as f:
        f.write("# raildyn result folder. `raildyn plot` replaces it only while it holds nothing but the\n"
                "# files listed here (docs/errors.md, \"--force\").\n")
        f.writelines(n + "\n" for n in names)


def foreign_in(folder):
    """Why `folder` may not be replaced ("" if raildyn plot wrote everything in it)."""
    marker = os.path.join(folder, MARKER)
    if not os.path.isfile(marker) or os.path.islink(marker):
        return f"has no {MARKER} marker"
    with open(marker) as f:
        listed = {line.rstrip("\n") for line in f if line.strip() and not line.startswith("#")}
    foreign = sorted(n for n in os.listdir(folder) if n != MARKER and
                     (n not in listed or os.path.islink(os.path.join(folder, n)) or
                      not os.path.isfile(os.path.join(folder, n))))
    return f"holds {', '.join(foreign[:3])}{' and more' if len(foreign) > 3 else ''}, which raildyn did not write" \
        if foreign else ""


def detect(out):
    has = lambda name: os.path.isfile(os.path.join(out, name))
    if has("study.csv") and has("study.json"):
        return "study", None
    if has("modes.csv") and has("mode_shapes.csv"):
        return "modes", None
    if has("calibration.json") and has("fit.csv"):
        return "calibrate", None
    if not has("summary.json"):
        raise PlotError(f"{out}: not a raildyn result folder (no summary.json, study.csv or modes.csv)")
    summary = read_json(os.path.join(out, "summary.json"))
    command = summary.get("command")
    if command in ("receptance", "freq", "analyze"):
        return command, summary
    if "wheels" in summary and (has("timeseries.csv") or has("timeseries.h5")):
        return "run", summary
    raise PlotError(f"{out}: summary.json of an unknown kind (command = {command!r})")


def main():
    ap = argparse.ArgumentParser(description="Figures of a raildyn result folder -> OUT/figures/")
    ap.add_argument("folder")
    ap.add_argument("--format", choices=["png", "pdf"], default="png")
    ap.add_argument("--dpi", type=int, default=200)
    ap.add_argument("-q", "--quiet", action="store_true")
    a = ap.parse_args()
    out = a.folder
    tmp = os.path.join(out, f".figures.tmp-{os.getpid()}")
    try:
        kind, summary = detect(out)
        os.makedirs(tmp)
        figs = Figures(out, tmp, a.format, a.dpi)
        if kind == "run":
            plot_run(out, figs, summary)
        elif kind == "receptance":
            plot_receptance(out, figs, summary)
        elif kind == "modes":
            plot_modes(out, figs)
        elif kind == "study":
            plot_study(out, figs)
        elif kind == "freq":
            plot_freq(out, figs, summary)
        elif kind == "analyze":
            plot_analyze(out, figs, summary)
        elif kind == "calibrate":
            plot_calibrate(out, figs)
        if not figs.entries:
            raise PlotError(f"{out}: nothing to plot")
        with open(os.path.join(tmp, "index.json"), "w") as f:
            json.dump({"folder_kind": kind, "format": a.format, "figures": figs.entries}, f, indent=2)
            f.write("\n")
        write_marker(tmp)
        final = os.path.join(out, "figures")
        if os.path.lexists(final):
            why = foreign_in(final) if os.path.isdir(final) and not os.path.islink(final) else "is not a folder"
            if why:
                raise PlotError(f"{final} exists and {why}; raildyn plot replaces only a figures folder it wrote: "
                                "move it away")
            shutil.rmtree(final)
        os.rename(tmp, final)
    except (PlotError, KeyError, ValueError, OSError) as e:
        shutil.rmtree(tmp, ignore_errors=True)
        what = f"missing key {e}" if isinstance(e, KeyError) else str(e)
        if isinstance(e, OSError) and e.errno in SYSTEM_FAULTS:
            print(f"raildyn: system error: raildyn plot {out}: {what}", file=sys.stderr)
            return 5
        print(f"raildyn: error: raildyn plot {out}: {what}", file=sys.stderr)
        return 2
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if not a.quiet:
        print(f"{kind} folder: wrote {', '.join(e['file'] for e in figs.entries)} and index.json in "
              f"{os.path.join(out, 'figures')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
