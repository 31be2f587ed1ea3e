"""sphSpectrum: spectra of probe signals and the intact-length PDF (paper section 2.4).

::

    sphSpectrum [-case DIR] [-time RANGES | -latestTime] [-probes probes] [-field p]
                [-component mag|x|y|z] [-probe 0,1] [-pair 0,1] [-pad 4] [-peaks 3]
                [-droplets droplets] [-bins 20] [-out DIR]

Input: a probe file of the probes or volumeProbes function object (sph4foam.probes,
restarts joined) and droplets.dat of the droplets function object (its intactLength
column; skipped with a note when the case has none). -time selects the rows (a time
window of the record); -latestTime the rows of the latest run (the last <startTime>).

Definitions (docs/analysis.md, sphSpectrum):
- the record y_n, n < N, at a uniform step dt (rows at a variable step, e.g. adjustTimeStep
  with writeControl timeStep, are resampled linearly on the median step first, and the
  output says so); T = N dt; the mean is removed;
- amplitude spectrum A(f) = 2 |sum_n w_n y_n exp(-2 pi i f n dt)| / sum_n w_n with the
  Blackman window w, on nfft = pad N points (zero padding): a sine of amplitude a reads a
  at its frequency;
- peaks: the largest local maxima of A at f >= 3/T (below, within the Blackman main lobe's
  half width of 0 Hz, a peak is not told from the record's mean and trend); the frequency
  resolution is 1/T. The padded bin spacing 1/(pad T) only interpolates the same spectrum:
  it is not the resolution;
- CSD of two probes x, y: scipy.signal.csd (one Blackman segment of the whole record, the
  same padding), P_xy = conj(X) Y; at the peak f_p of |P_xy| the phase is -2 pi f_p tau
  for y(t) = x(t - tau): tau = -phase / (2 pi f_p), y lagging x (modulo 1/f_p);
- intact length: the histogram (a density: sum pdf dL = 1) of the intactLength column of
  droplets.dat over the selected labelled steps, and its mean.

Outputs in -out (default <case>/postProcessing/sphSpectrum): spectrum.csv, peaks.csv,
csd.csv, spectrum.png, intactLength.csv, intactLength.png. Exit 0; 2 on a bad input.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from .common import cli
from .common.cli import InputError
from .common.plotting import pyplot
from .common.tables import write_table
from .droplets import read_droplet_series
from .probes import ProbeFile, probe_fields, read_probe_file, read_probe_series, start_directories

__all__ = ["uniform_samples", "amplitude_spectrum", "spectral_peaks", "cross_spectrum", "time_shift",
           "intact_length_pdf", "main"]

UNIFORM_RTOL = 1e-6  # written times carry 10 digits: a larger spread of dt is a variable step


def uniform_samples(t, y, rtol: float = UNIFORM_RTOL):
    """(t, y, resampled): y on a uniform step; a variable step is resampled linearly on the
    median step (interpolation damps frequencies near Nyquist only)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    dt = np.diff(t)
    step = float(np.median(dt))
    if np.ptp(dt) <= rtol * step:
        return t, y, False
    tu = t[0] + step * np.arange(int(math.floor((t[-1] - t[0]) / step + 1e-9)) + 1)
    return tu, np.interp(tu, t, y), True


def amplitude_spectrum(y, dt: float, pad: int = 4):
    """(f, A): one-sided amplitude spectrum, mean removed, Blackman window, nfft = pad N."""
    y = np.asarray(y, float) - np.mean(y)
    w = np.blackman(len(y))
    nfft = pad * len(y)
    return np.fft.rfftfreq(nfft, dt), 2 * np.abs(np.fft.rfft(w * y, nfft)) / w.sum()


MAIN_LOBE = 3.0  # half width of the Blackman window's main lobe, in 1/T


def spectral_peaks(f, A, n: int = 3, f_min: float = 0.0):
    """Indices of the n largest local maxima of A at f >= f_min, largest first."""
    from scipy.signal import find_peaks

    idx, _ = find_peaks(np.concatenate([[0.0], A[1:]]))   # DC is no peak (the mean is removed)
    idx = idx[f[idx] >= f_min]
    return idx[np.argsort(A[idx])[::-1][:n]]


def cross_spectrum(x, y, dt: float, pad: int = 4):
    """(f, P_xy) = scipy.signal.csd over one Blackman segment (the record), nfft = pad N."""
    from scipy.signal import csd

    n = len(x)
    return csd(x, y, fs=1.0 / dt, window="blackman", nperseg=n, nfft=pad * n, detrend="constant")


def time_shift(f, pxy, f_min: float = 0.0):
    """(f_p, phase, tau) at the largest local maximum of |P_xy| over f >= f_min (> 0):
    y(t) = x(t - tau), tau in (-1/(2 f_p), 1/(2 f_p)]."""
    peak = spectral_peaks(f, np.abs(pxy), 1, max(f_min, f[1]))
    k = int(peak[0]) if len(peak) else int(np.argmax(np.abs(pxy[1:]))) + 1   # no local maximum: the largest
    phase = float(np.angle(pxy[k]))
    return float(f[k]), phase, -phase / (2 * math.pi * f[k])


def intact_length_pdf(length, bins: int = 20):
    """(edges, pdf, mean) of the intact lengths (a density histogram)."""
    length = np.asarray(length, float)
    pdf, edges = np.histogram(length, bins=bins, density=True)
    return edges, pdf, float(length.mean())


# --- the command line ---------------------------------------------------------------------

def _record(a) -> ProbeFile:
    """The probe rows the options select."""
    field = a.field
    if field is None:
        fields = probe_fields(a.case, a.probes)
        if len(fields) != 1:
            raise InputError(f"the function object '{a.probes}' wrote {fields}: which one?",
                             a.case / "postProcessing" / a.probes, "give -field")
        field = fields[0]
    if a.latestTime:
        rec = read_probe_file(start_directories(a.case, a.probes)[-1] / field)
    else:
        rec = read_probe_series(a.case, a.probes, field)
        if a.time:
            ranges = cli.parse_time_ranges(a.time)
            keep = np.array([cli.time_selected(t, ranges) for t in rec.time])
            rec = ProbeFile(rec.time[keep], rec.values[keep], rec.labels, rec.path)
    if len(rec.time) < 8:
        raise InputError(f"{len(rec.time)} rows selected: a spectrum needs at least 8", rec.path,
                         "run the case longer or widen -time")
    return rec


def _signal(rec: ProbeFile, k: int, component: str) -> np.ndarray:
    if not 0 <= k < rec.n_probes:
        raise InputError(f"no probe {k}: the file has {rec.n_probes}", rec.path, "check -probe and -pair")
    v = rec.values[:, k]
    if rec.is_vector:
        v = np.linalg.norm(v, axis=1) if component == "mag" else v[:, "xyz".index(component)]
    bad = np.nonzero(~np.isfinite(v))[0]
    if len(bad):
        raise InputError(f"probe {k} has no value (nan) at {len(bad)} rows, first t = {rec.time[bad[0]]:g}", rec.path,
                         "no particle was there to sample: choose another probe or a -time window")
    return v


def _indices(text: str, what: str) -> list[int]:
    try:
        return [int(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise InputError(f"{what} {text!r} is not a list of probe numbers", None, f"give e.g. {what} 0,1") from None


def _write_csv(path: Path, header: list[str], cols, comments=()) -> None:
    write_table(path, dict(zip(header, cols)), comments)


def _spectra(a, rec: ProbeFile, out: Path) -> list[str]:
    probes = _indices(a.probe, "-probe") if a.probe else list(range(rec.n_probes))
    signals = {k: _signal(rec, k, a.component) for k in probes}
    t, _, resampled = uniform_samples(rec.time, rec.time)
    dt, T = t[1] - t[0], len(t) * (t[1] - t[0])
    signals = {k: uniform_samples(rec.time, v)[1] for k, v in signals.items()}
    note = (f"{len(rec.time)} rows at a variable step, resampled linearly on dt = {dt:.6g} s"
            if resampled else f"{len(t)} rows at dt = {dt:.6g} s")
    lines = [f"{rec.path}: {note}, T = {T:.6g} s, resolution 1/T = {1 / T:.6g} Hz "
             f"(padded bin {1 / (a.pad * T):.3g} Hz; peaks from 3/T = {MAIN_LOBE / T:.4g} Hz)"]
    spectra, peak_rows = {}, []
    for k, y in signals.items():
        f, A = amplitude_spectrum(y, dt, a.pad)
        spectra[k] = A
        for rank, i in enumerate(spectral_peaks(f, A, a.peaks, MAIN_LOBE / T)):
            peak_rows.append((k, rank, f[i], A[i], 1 / T))
            if rank == 0:
                lines.append(f"probe {k} {rec.labels[k]}: peak {f[i]:.6g} Hz +- {1 / T:.3g} Hz, amplitude {A[i]:.4g}")
    comments = [f"{rec.path}", note, f"Blackman window, zero padding x{a.pad}, resolution 1/T = {1 / T:.6g} Hz"]
    _write_csv(out / "spectrum.csv", ["f"] + [f"A_{k}" for k in spectra], [f, *spectra.values()], comments)
    _write_csv(out / "peaks.csv", ["probe", "rank", "f", "amplitude", "resolution"],
               np.array(peak_rows).T if peak_rows else np.zeros((5, 0)), comments)
    pair = _indices(a.pair, "-pair") if a.pair else probes[:2]
    csd_data = None
    if len(pair) == 2 and pair[0] != pair[1]:
        x, y = (uniform_samples(rec.time, _signal(rec, k, a.component))[1] for k in pair)
        fc, pxy = cross_spectrum(x, y, dt, a.pad)
        fp, phase, tau = time_shift(fc, pxy, MAIN_LOBE / T)
        _write_csv(out / "csd.csv", ["f", "abs", "phase"], [fc, np.abs(pxy), np.angle(pxy)],
                   comments + [f"probes {pair[0]} {pair[1]}: P_xy = conj(X) Y; peak {fp:.6g} Hz, phase {phase:.6g} rad, "
                               f"tau {tau:.6g} s"])
        lines.append(f"CSD probes {pair[0]},{pair[1]}: peak {fp:.6g} Hz, phase {phase:.4g} rad: "
                     f"probe {pair[1]} lags probe {pair[0]} by {tau:.6g} s (modulo {1 / fp:.4g} s)")
        csd_data = (pair, fc, pxy, fp)
    elif a.pair:
        raise InputError(f"-pair {a.pair!r} does not name two different probes", None, "give e.g. -pair 0,1")
    _plot_spectra(out / "spectrum.png", f, spectra, peak_rows, csd_data, rec)
    return lines


def _plot_spectra(path: Path, f, spectra, peak_rows, csd_data, rec: ProbeFile) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 2 if csd_data else 1, figsize=(11 if csd_data else 6, 4), squeeze=False)
    ax = axes[0, 0]
    for k, A in spectra.items():
        ax.semilogy(f[1:], A[1:], lw=0.8, label=f"probe {k}")
    for k, rank, fp, Ap, _ in peak_rows:
        ax.plot(fp, Ap, "kv", ms=4)
    ax.set(xlabel="f [Hz]", ylabel=f"amplitude of {rec.path.name}", title="Blackman window, zero padded")
    ax.legend(fontsize=7)
    if csd_data:
        pair, fc, pxy, fp = csd_data
        ax = axes[0, 1]
        ax.semilogy(fc[1:], np.abs(pxy[1:]), "C0", lw=0.8)
        ax.set(xlabel="f [Hz]", ylabel="|CSD|", title=f"CSD of probes {pair[0]}, {pair[1]}")
        ax2 = ax.twinx()
        ax2.plot(fc[1:], np.angle(pxy[1:]), "C1", lw=0.5)
        ax2.axvline(fp, color="k", lw=0.5, ls=":")
        ax2.set_ylabel("phase [rad]", color="C1")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _intact_length(a, out: Path) -> list[str]:
    try:
        starts = [d for d in start_directories(a.case, a.droplets) if (d / "droplets.dat").is_file()]
    except InputError:
        starts = []
    if not starts:
        if a.droplets_given:
            raise InputError("no droplets.dat", a.case / "postProcessing" / a.droplets,
                             "run sphFoam with a droplets function object of that name")
        return [f"no droplets.dat under {a.case / 'postProcessing' / a.droplets}: no intact length"]
    if a.latestTime:
        starts = starts[-1:]
    t, L = np.zeros(0), np.zeros(0)
    for s in starts:   # a restart's rows replace the earlier run's from its start on
        if not any(ln.strip() and not ln.startswith("#") for ln in (s / "droplets.dat").read_text().splitlines()):
            raise InputError("no rows (no labelled step yet)", s / "droplets.dat", "run the case longer")
        try:
            d = read_droplet_series(s / "droplets.dat")
        except ValueError as e:   # a row cut short
            raise InputError(f"unreadable rows ({e})", s / "droplets.dat", "a run stopped while writing it? "
                             "remove the last line") from None
        if "intactLength" not in d:
            raise InputError("no intactLength column", s / "droplets.dat", "is this a droplets.dat?")
        keep = t < d["Time"][0] - 1e-12 if len(d["Time"]) else np.ones(len(t), bool)
        t, L = np.concatenate([t[keep], d["Time"]]), np.concatenate([L[keep], d["intactLength"]])
    if a.time:
        ranges = cli.parse_time_ranges(a.time)
        sel = np.array([cli.time_selected(x, ranges) for x in t], bool)
        t, L = t[sel], L[sel]
    if len(L) == 0:
        raise InputError("no labelled step selected", starts[-1] / "droplets.dat", "check -time")
    edges, pdf, mean = intact_length_pdf(L, a.bins)
    _write_csv(out / "intactLength.csv", ["L_lo", "L_hi", "pdf"], [edges[:-1], edges[1:], pdf],
               [f"{len(L)} labelled steps, mean intact length {mean:.10g} m"])
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.stairs(pdf, edges, fill=True, alpha=0.6)
    ax.axvline(mean, color="k", ls="--", label=f"mean {mean:.4g} m")
    ax.set(xlabel="intact length [m]", ylabel="PDF [1/m]", title=f"{len(L)} labelled steps")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "intactLength.png", dpi=110)
    plt.close(fig)
    return [f"intact length: mean {mean:.6g} m over {len(L)} labelled steps"]


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.spectrum", __doc__)
    cli.add_case_options(ap)
    cli.add_time_options(ap)
    ap.add_argument("-probes", default="probes", help="name of the probes function object (default probes)")
    ap.add_argument("-field", default=None, help="the probe file (field) to analyse (default: the only one)")
    ap.add_argument("-component", choices=("mag", "x", "y", "z"), default="mag", help="of a vector field (default mag)")
    ap.add_argument("-probe", default=None, help="probe columns to analyse, e.g. 0,2 (default all)")
    ap.add_argument("-pair", default=None, help="two probes for the CSD, e.g. 0,1 (default the first two)")
    ap.add_argument("-pad", type=int, default=4, help="zero padding factor: nfft = pad N (default 4)")
    ap.add_argument("-peaks", type=int, default=3, help="peaks listed per probe (default 3)")
    ap.add_argument("-droplets", default=None, help="name of the droplets function object (default droplets)")
    ap.add_argument("-bins", type=int, default=20, help="bins of the intact-length PDF (default 20)")
    ap.add_argument("-out", type=Path, default=None, help="output directory (default <case>/postProcessing/sphSpectrum)")
    a = ap.parse_args(argv)
    if a.pad < 1 or a.peaks < 1 or a.bins < 1:
        raise InputError(f"-pad {a.pad}, -peaks {a.peaks}, -bins {a.bins}: each must be at least 1", None, "see -h")
    if not a.case.is_dir():
        raise InputError("no such case", a.case, "give -case DIR")
    a.droplets_given, a.droplets = a.droplets is not None, a.droplets or "droplets"
    rec = _record(a)
    out = a.out or a.case / "postProcessing" / "sphSpectrum"
    out.mkdir(parents=True, exist_ok=True)
    for line in _spectra(a, rec, out) + _intact_length(a, out):
        print(line)
    print(f"written: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
