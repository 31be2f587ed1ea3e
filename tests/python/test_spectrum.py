"""sphSpectrum (sph4foam.spectrum) and the probe-file reader (sph4foam.probes).

Known answers: a sum of two sines gives back both frequencies within the resolution 1/T
(T the record length; the zero padding makes the grid finer, not the resolution) and
their amplitudes within 1 % (the Blackman window's scalloping on a 4x padded grid is
below 0.3 %); the CSD of a signal and its copy shifted by tau gives the phase -2 pi f tau
at the peak within 0.01 rad (the Blackman window's leakage, -58 dB side lobes, bounds the
error far below that); rows at a variable step, resampled, give the same frequencies.
The reader: a file written here in OpenFOAM's layout (vectors, nan, a restart), and the
probes function object's own file from a real sphFoam -postProcess.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dropletcase import circle, droplet_case
from faults import expect_ok, run_python
from sph4foam.common.tables import read_table
from sph4foam.probes import read_probe_file, read_probe_series
from sph4foam.spectrum import (amplitude_spectrum, cross_spectrum, intact_length_pdf, spectral_peaks, time_shift,
                               uniform_samples)
from sphcase import run

DT, N = 1e-3, 1000                     # T = 1 s: resolution 1 Hz
F1, F2, A1, A2 = 37.3, 83.7, 1.0, 0.5  # off the bins on purpose
TAU = 2.3e-3


def _two_sines(t):
    return A1 * np.sin(2 * math.pi * F1 * t) + A2 * np.sin(2 * math.pi * F2 * t + 1.0)


def test_two_sines_give_back_their_frequencies():
    t = DT * np.arange(N)
    f, A = amplitude_spectrum(_two_sines(t) + 3.0, DT, pad=4)
    peaks = spectral_peaks(f, A, 2)
    resolution = 1 / (N * DT)
    assert f[1] == pytest.approx(resolution / 4)                 # the padded grid: 4x finer than 1/T
    assert f[peaks[0]] == pytest.approx(F1, abs=resolution)
    assert f[peaks[1]] == pytest.approx(F2, abs=resolution)
    assert A[peaks[0]] == pytest.approx(A1, rel=0.01) and A[peaks[1]] == pytest.approx(A2, rel=0.01)


def test_csd_of_shifted_signals_gives_the_shift_as_phase():
    t = DT * np.arange(N)
    x, y = np.sin(2 * math.pi * F1 * t), np.sin(2 * math.pi * F1 * (t - TAU))
    f, pxy = cross_spectrum(x, y, DT, pad=4)
    fp, phase, tau = time_shift(f, pxy)
    assert fp == pytest.approx(F1, abs=1 / (N * DT))
    assert phase == pytest.approx(-2 * math.pi * fp * TAU, abs=0.01)
    assert tau == pytest.approx(TAU, abs=0.01 / (2 * math.pi * fp))
    _, _, back = time_shift(*cross_spectrum(y, x, DT, pad=4))   # the other way round: the opposite shift
    assert back == pytest.approx(-tau, rel=1e-9)


def test_variable_step_is_resampled():
    rng = np.random.default_rng(3)
    t = np.cumsum(np.concatenate([[0], DT * (1 + 0.2 * rng.uniform(-1, 1, N - 1))]))
    tu, yu, resampled = uniform_samples(t, _two_sines(t))
    assert resampled and np.ptp(np.diff(tu)) < 1e-12
    f, A = amplitude_spectrum(yu, tu[1] - tu[0], pad=4)
    T = len(tu) * (tu[1] - tu[0])
    assert sorted(f[spectral_peaks(f, A, 2)]) == pytest.approx([F1, F2], abs=1 / T)
    same = uniform_samples(DT * np.arange(10), np.arange(10.0))
    assert not same[2] and np.array_equal(same[1], np.arange(10.0))


def test_intact_length_pdf():
    L = np.random.default_rng(4).normal(0.01, 0.001, 5000)
    edges, pdf, mean = intact_length_pdf(L, 25)
    assert (pdf * np.diff(edges)).sum() == pytest.approx(1, rel=1e-12)
    assert mean == pytest.approx(L.mean(), rel=1e-14)


HEAD = "# Probe 0 (0.1 0.05 0)\n# Probe 1 (0.2 0.05 0)\n#           Probe                 0                 1\n#            Time\n"


def _probe_file(path, times, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEAD + "".join(f"{t:>17.10g}" + "".join(f"{v:>17}" if isinstance(v, str) else f"{v:>17.10g}" for v in row) + "\n"
                                   for t, row in zip(times, rows)))


def test_reader_vectors_nan_and_restart(tmp_path):
    pp = tmp_path / "postProcessing" / "probes"
    _probe_file(pp / "0" / "U", [0, 0.1, 0.2, 0.3], [["(1 2 3)", "(0 0 0)"]] * 3 + [["(9 9 9)", "(nan nan nan)"]])
    _probe_file(pp / "0.25" / "U", [0.25, 0.35], [["(4 5 6)", "(1 1 1)"]] * 2)
    one = read_probe_file(pp / "0" / "U")
    assert one.is_vector and one.values.shape == (4, 2, 3) and one.labels == ["(0.1 0.05 0)", "(0.2 0.05 0)"]
    assert np.isnan(one.values[3, 1]).all() and list(one.values[0, 0]) == [1, 2, 3]
    joined = read_probe_series(tmp_path, "probes", "U")   # the restart at 0.25 replaces 0.3
    assert list(joined.time) == [0, 0.1, 0.2, 0.25, 0.35] and list(joined.values[3, 0]) == [4, 5, 6]


def test_reader_on_sphFoam_probes(tmp_path):
    probes = ("    points { type probes; fields (alpha.water U p); "
              "probeLocations ((0.1 0.0725 0) (0.25 0.1 0)); }\n")
    case = droplet_case(tmp_path / "c", circle("blob", 0.1, 0.0725, 0.03), probes)
    run("sphFoam", case, "-postProcess")
    alpha = read_probe_file(case / "postProcessing" / "points" / "0" / "alpha.water")
    U = read_probe_file(case / "postProcessing" / "points" / "0" / "U")
    assert alpha.values.shape == (1, 2) and not alpha.is_vector and U.values.shape == (1, 2, 3)
    assert alpha.values[0, 0] == pytest.approx(1, abs=0.05) and np.all(U.values[0, 0] == 0)
    assert alpha.labels[0] == "(0.1 0.0725 0)"


def test_command_line(tmp_path):
    """Two probes of two sines, the second shifted by TAU, and an intact-length series."""
    t = DT * np.arange(N)
    pp = tmp_path / "postProcessing"
    _probe_file(pp / "probes" / "0" / "p", t, np.column_stack([_two_sines(t), _two_sines(t - TAU)]))
    L = 0.01 + 0.002 * np.sin(np.arange(200))
    (pp / "droplets" / "0").mkdir(parents=True)
    (pp / "droplets" / "0" / "droplets.dat").write_text(
        "# Time\ttimeIndex\tnDroplets\tnDismissed\tdismissedParticles\tvolume\tintactLength\n"
        + "".join(f"{k * 1e-3}\t{k}\t1\t0\t0\t1e-6\t{x:.10g}\n" for k, x in enumerate(L)))
    res = expect_ok(run_python("spectrum", "-case", str(tmp_path), "-pad", "8"))
    out = pp / "sphSpectrum"
    peaks = read_table(out / "peaks.csv", required=("probe", "rank", "f", "resolution"))
    first = peaks["rank"] == 0
    assert peaks["f"][first] == pytest.approx([F1, F1], abs=1.0) and np.all(peaks["resolution"] == pytest.approx(1.0))
    assert "resolution 1/T = 1 Hz" in res.out, res.tail()
    csd = (out / "csd.csv").read_text()
    tau = float(csd.split("tau ")[1].split(" s")[0])
    assert tau == pytest.approx(TAU, abs=0.01 / (2 * math.pi * F1))
    assert f"mean {L.mean():.6g} m over 200 labelled steps" in res.out, res.tail()
    for name in ("spectrum.csv", "spectrum.png", "intactLength.csv", "intactLength.png"):
        assert (out / name).stat().st_size > 0
    res = expect_ok(run_python("spectrum", "-case", str(tmp_path), "-time", "0:0.0995", "-probe", "1"))
    assert "100 rows" in res.out and "resolution 1/T = 10 Hz" in res.out, res.tail()
    assert "over 100 labelled steps" in res.out and "CSD" not in res.out, res.tail()
