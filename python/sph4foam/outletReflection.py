"""outletReflection: how much of a pressure pulse an open-boundary outlet reflects.

Case (built by ``write_case``; docs/design/openBoundaries.md, section 6 item 3)
    A 2D duct along x, periodic in y (``ny`` lattice columns wide, no walls along
    it), fluid at rest at p = pBack. A free-slip wall at x = 0, an outlet at
    x_out (rectangle footprint over the periodic width, normal (1 0 0), pressure
    p_out = pBack) with the treatment under test (``nonReflecting
    characteristic | none``). Lengths in units of dx:

        x0    = a               initial pulse centre (a = distance to the wall)
        x_p   = x0 + d1         probe
        x_out = x_p + d2        outlet marker

    Initial right-going Gaussian (the time-0 particle file is edited after
    sphSetParticles):

        p'(x) = A exp(-(x - x0)^2 / (2 w^2)),   A = amp rho0 c^2,   u_x = p'/(rho0 c)
        rho   = rho0 ((p'/B) + 1)^(1/gamma),    B = rho0 c^2/gamma   (the Tait law of
                constant/phaseProperties, p = B((rho/rho0)^gamma - 1) + pBack)

    The particles are also moved so that their spacing carries this density
    (dX/dx = rho(x)/rho0 between a lattice position X and the new x; the wall
    and the fluid left of the pulse stay, the fluid right of it and the outlet
    buffer shift by -int (rho/rho0 - 1) dx, 0.1 dx at the defaults): with
    summation density (the multiphase default) the density is the kernel sum
    over the positions, and a density written into the file alone would be
    overwritten at the first evaluation. With ``density continuity`` the written
    rho is the state and the positions are consistent with it. With summation
    the masses of the fluid and buffer particles are also divided by the
    lattice sum dx^2 sum_b W_ab = 1 + 6.3e-5 (quintic, h = dx), so that the
    fluid at rest is at p = pBack exactly: with the masses rho0 dx^2 of
    sphSetParticles it would sit 6.3e-5 rho0 c^2 (0.6 % of A) above the outlet
    pressure and start a wave of its own.

Measured numbers (``measure``)
    probe p'(t)
        at every written time, the mean of p - pBack over the fluid particles
        (kind fluid) within the slab |x - x_p| < dx.
    t_i = d1/c, t_r = (2 x_out - x_p - x0)/c = (d1 + 2 d2)/c
        expected arrival at the probe of the incident pulse (first passage) and
        of its reflection from the outlet marker.
    windows
        incident  |t - t_i| <= T,  reflected |t - t_r| <= T,  T = d2/c (half the
        separation, so the windows touch but do not overlap; the pulse's
        +-5 w/c fits inside for the default d2 = 5 w). The wall is far enough
        (a >= d2 + 5 w) that anything the initial state sends to the left
        comes back to the probe after the reflected window.
    A_i   the extremum of p' in the incident window of largest |p'| (signed;
          the peak is refined by a parabola through the sample and its two
          neighbours).
    A_r   the same in the reflected window (signed: negative for a pressure
          release, positive for a rigid-wall-like reflection).
    R     = A_r / A_i                         (signed peak reflection coefficient)
    R_E   = sqrt(int_refl p'^2 dt / int_inc p'^2 dt)   (trapezoidal rule over the
          written times inside each window; includes whatever else is in the
          reflected window, noise included)
    t_peak_i, t_peak_r
          the times of the two extrema (for the check that the windows catch the
          pulses: t_peak_i - t_i and t_peak_r - t_r should be small against w/c).
    A_0   the initial peak, max of p' of the fluid particles in the first
          evaluated write after t = 0 (in the incident window: A_i/A_0 measures
          the propagation loss over d1).

Command line::

    python -m sph4foam.outletReflection run --dir D [--treatments characteristic none]
        [--density summation|continuity] [--relaxTime auto|SECONDS] [--w 4] [--ny 10]
        [--c 10] [--dx 1e-3] [--amp 0.01] [--pBack 0] [--nu 1e-6] [--d1 --d2 --a (dx)]
        [--writeEvery 0.5 (dx/c)] [--csv D/outletReflection.csv]

builds D/<treatment>, runs sphSetParticles and sphFoam there (binaries from
$SPH4FOAM_BUILD/bin or <repo>/build/bin, OMP_NUM_THREADS=1 unless set), prints R and
R_E per treatment and writes the CSV (one row per treatment with every number above,
the wall-clock seconds of the sphFoam run and the parameters). Defaults: dx = 1 mm,
ny = 10, c = 10 m/s, rho0 = 1000, gamma = 7, nu = 1e-6, A = 1000 Pa, w = 4 dx,
d1 = d2 = 20 dx, a = 40 dx (80 dx of fluid, 800 particles, 320 steps).
"""

from __future__ import annotations

import csv
import math
import os
import shutil
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .particles import KIND_FLUID, KIND_OUTLET, read_particles, particle_series
from .common import cli

__all__ = ["Params", "write_case", "set_pulse", "probe_series", "measure", "run_case", "run", "main"]

TREATMENTS = ("characteristic", "none")


@dataclass
class Params:
    """Case parameters; lengths in units of dx unless named otherwise."""

    dx: float = 1e-3            # [m]
    ny: int = 10                # periodic width in lattice columns
    rho0: float = 1000.0
    c: float = 10.0             # [m/s]
    gamma: float = 7.0
    nu: float = 1e-6            # [m2/s], Cleary viscosity on
    pBack: float = 0.0          # background pressure = outlet pressure [Pa]
    amp: float = 0.01           # A / (rho0 c^2)
    w: float = 4.0              # Gaussian width (h = dx: w >= 4 h)
    d1: float | None = None     # pulse start -> probe (default 5 w)
    d2: float | None = None     # probe -> outlet (default 5 w)
    a: float | None = None      # wall -> pulse start (default d2 + 5 w)
    density: str = "summation"  # summation (multiphase default) | continuity
    writeEvery: float = 0.5     # write interval in dx/c
    relaxTime: str = "auto"     # the characteristic outlet's relaxTime entry

    def __post_init__(self):
        if self.d1 is None:
            self.d1 = 5*self.w
        if self.d2 is None:
            self.d2 = 5*self.w
        if self.a is None:
            self.a = self.d2 + 5*self.w
        for name in ("d1", "d2", "a"):
            v = getattr(self, name)
            if abs(v - round(v)) > 1e-9:
                raise cli.InputError(f"{name} = {v} is not a whole number of dx", f"--{name}", "give an integer")
            setattr(self, name, float(round(v)))
        # the windows: the pulse clear of the probe at t = 0, the incident and reflected
        # windows apart, the wall's echo of anything sent left after the reflected window
        for what, ok in (("d1 >= 5 w", self.d1 >= 5*self.w - 1e-9), ("d2 >= 5 w", self.d2 >= 5*self.w - 1e-9),
                         ("d1 >= d2", self.d1 >= self.d2 - 1e-9), ("a >= d2 + 5 w", self.a >= self.d2 + 5*self.w - 1e-9)):
            if not ok:
                raise cli.InputError(f"outletReflection needs {what}", f"d1 {self.d1}, d2 {self.d2}, a {self.a}, "
                                     f"w {self.w}", "change --d1, --d2, --a or --w")
        if self.density not in ("summation", "continuity"):
            raise cli.InputError(f"density {self.density!r}", "--density", "summation or continuity")

    # derived, in metres and seconds
    @property
    def A(self) -> float:
        return self.amp*self.rho0*self.c**2

    @property
    def B(self) -> float:
        return self.rho0*self.c**2/self.gamma

    @property
    def x0(self) -> float:
        return self.a*self.dx

    @property
    def xp(self) -> float:
        return (self.a + self.d1)*self.dx

    @property
    def xout(self) -> float:
        return (self.a + self.d1 + self.d2)*self.dx

    @property
    def t_inc(self) -> float:
        return (self.xp - self.x0)/self.c

    @property
    def t_refl(self) -> float:
        return (2*self.xout - self.xp - self.x0)/self.c

    @property
    def half_window(self) -> float:
        return self.d2*self.dx/self.c

    @property
    def end_time(self) -> float:
        return self.t_refl + self.half_window

    @property
    def write_interval(self) -> float:
        return self.writeEvery*self.dx/self.c


_HEADER = "FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"


def _num(v: float) -> str:
    return repr(float(v))


def write_case(case, prm: Params, treatment: str = "characteristic") -> Path:
    """Write the dictionaries of the duct case into ``case`` (created)."""
    if treatment not in TREATMENTS:
        raise ValueError(f"treatment {treatment!r}: one of {TREATMENTS}")
    case = Path(case)
    (case / "system").mkdir(parents=True, exist_ok=True)
    (case / "constant").mkdir(parents=True, exist_ok=True)
    dx = prm.dx
    W = prm.ny*dx
    layers = 3   # the quintic support at h = dx ('layers auto'); the domain leaves room for it
    dens = "" if prm.density == "summation" else f"density         {prm.density};\n"
    (case / "constant" / "phaseProperties").write_text(
        _HEADER.format(cls="dictionary", obj="phaseProperties")
        + "// outletReflection: a fluid at rest in a duct periodic in y\n"
        + "model           multiphase;\n"
        + "phases          (water);\n"
        + f"water {{ rho0 {_num(prm.rho0)}; nu {_num(prm.nu)}; c {_num(prm.c)}; gamma {_num(prm.gamma)}; "
          f"pBack {_num(prm.pBack)}; }}\n"
        + dens
        + "viscosity       cleary;\n"
        + "clearyCoefficient lattice;\n")
    (case / "constant" / "g").write_text(
        _HEADER.format(cls="uniformDimensionedVectorField", obj="g")
        + "dimensions      [0 1 -2 0 0 0 0];\nvalue           (0 0 0);\n")
    (case / "system" / "sphSchemes").write_text(
        _HEADER.format(cls="dictionary", obj="sphSchemes")
        + f"kernel          quintic;\nhByDx           1;\ntimeIntegration predictorCorrector;\n"
        + "timeStep        { C1 0.5; C2 0.06; C4 0.5; }\n")
    (case / "system" / "controlDict").write_text(
        _HEADER.format(cls="dictionary", obj="controlDict")
        + "application     sphFoam;\nstartFrom       latestTime;\nstartTime       0;\nstopAt          endTime;\n"
        + f"endTime         {_num(prm.end_time)};\n"
        + f"deltaT          {_num(0.25*dx/prm.c)};\n"
        + "adjustTimeStep  yes;\nwriteControl    adjustableRunTime;\n"
        + f"writeInterval   {_num(prm.write_interval)};\n"
        + "purgeWrite      0;\nparticleFormats (vtkhdf);\nlogInterval     100;\n")
    relax = "" if treatment == "none" else f"        relaxTime   {prm.relaxTime};\n"
    (case / "system" / "sphSetParticlesDict").write_text(
        _HEADER.format(cls="dictionary", obj="sphSetParticlesDict")
        + "// outletReflection: free-slip wall at x = 0, outlet at x_out, periodic in y\n"
        + "dimension       2;\n"
        + f"dx              {_num(dx)};\n"
        + "origin          (0 0 0);\n"
        + f"domain {{ min ({_num(-layers*dx)} 0 0); max ({_num(prm.xout + layers*dx)} {_num(W)} 0); periodic (y); }}\n"
        + "walls\n{\n    left { boundary freeSlip; geometry { type box; min (-1 -1 -1); max (0 1 1); } }\n}\n"
        + "openBoundaries\n{\n    outlet\n    {\n        type        outlet;\n"
        + f"        geometry    {{ type rectangle; centre ({_num(prm.xout)} {_num(W/2)} 0); normal (1 0 0); "
          f"halfExtents ({_num(W/2)} 0 0); }}\n"
        + "        layers      auto;\n"
        + f"        pressure    {_num(prm.pBack)};\n"
        + f"        nonReflecting {treatment};\n"
        + relax
        + "    }\n}\n"
        + "fluids\n{\n    duct { phase water; U (0 0 0); geometry { type box; min (0 -1 -1); max (1 1 1); } }\n}\n")
    return case


def _pulse(prm: Params, x):
    """p', rho of the initial pulse at positions x [m]."""
    xi = (np.asarray(x) - prm.x0)/(prm.w*prm.dx)
    dp = prm.A*np.exp(-0.5*xi*xi)
    rho = prm.rho0*(dp/prm.B + 1)**(1/prm.gamma)
    return dp, rho


def lattice_sum_quintic(dim: int = 2) -> float:
    """dx^dim sum_b W(|x_a - x_b|) over the square lattice, quintic kernel at h = dx (1 + 6.3e-5 in 2D)."""
    def W(q):
        s = sum(k*(a - q)**5 for a, k in ((3, 1), (2, -6), (1, 15)) if q < a)
        return 7/(478*math.pi)*s
    r = range(-3, 4)
    return sum(W(math.hypot(i, j)) for i in r for j in r) if dim == 2 else math.nan


def set_pulse(case, prm: Params) -> dict:
    """Edit the time-0 particle file in place: positions, U, rho, p, volume of the fluid and
    outlet-buffer particles (layout, ids, attributes untouched). Returns the changes made."""
    import h5py

    series = particle_series(case)
    if not series or series[0][0] != 0.0:
        raise RuntimeError(f"{case}: no particle file at time 0 (run sphSetParticles first)")
    path = series[0][1]
    # X(x) = x + int_0^x (rho/rho0 - 1) dx' on a fine grid; x(X) by interpolation
    dx = prm.dx
    xs = np.linspace(-3*dx, prm.xout + 4*dx, 200001)
    _, rho = _pulse(prm, xs)
    f = rho/prm.rho0 - 1
    X = xs + np.concatenate(([0.0], np.cumsum(0.5*(f[1:] + f[:-1])*np.diff(xs))))
    with h5py.File(path, "r+") as h:
        g = h["VTKHDF"]
        pd = g["PointData"]
        kind = pd["kind"][...]
        pts = g["Points"][...]
        m = pd["mass"][...]
        move = (kind == KIND_FLUID) | (kind == KIND_OUTLET)
        if prm.density == "summation":
            # the lattice sum of the kernel is 1 + 6.3e-5 (quintic, h = dx): masses rho0 dx^2
            # would sum to p - pBack = 6.3e-5 rho0 c^2 at rest, out of balance with the outlet
            m[move] /= lattice_sum_quintic(2)
            pd["mass"][...] = m
        xnew = np.interp(pts[move, 0], X, xs)
        shift = xnew - pts[move, 0]
        pts[move, 0] = xnew
        dp, rho_new = _pulse(prm, xnew)
        U = pd["U"][...]
        U[move, 0] = dp/(prm.rho0*prm.c)
        rho_all = pd["rho"][...]
        rho_all[move] = rho_new
        p_all = pd["p"][...]
        p_all[move] = dp + prm.pBack
        vol = pd["volume"][...]
        vol[move] = m[move]/rho_new
        g["Points"][...] = pts
        pd["U"][...] = U
        pd["rho"][...] = rho_all
        pd["p"][...] = p_all
        pd["volume"][...] = vol
    return {"path": str(path), "n": int(move.sum()), "shift_min": float(shift.min()/dx),
            "shift_max": float(shift.max()/dx), "peak": float(dp.max())}


def probe_series(case, prm: Params) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, p', n) at the probe: the mean p - pBack of the fluid particles with |x - x_p| < dx
    per written time, and the number of particles averaged."""
    ts, ps, ns = [], [], []
    for t, path in particle_series(case):
        d = read_particles(path)
        x = d["points"][:, 0]
        sel = (d["kind"] == KIND_FLUID) & (np.abs(x - prm.xp) < prm.dx)
        ts.append(t)
        ns.append(int(sel.sum()))
        ps.append(float(np.mean(d["p"][sel]) - prm.pBack) if sel.any() else math.nan)
    return np.array(ts), np.array(ps), np.array(ns)


def initial_peak(case, prm: Params) -> float:
    """Max p' of the fluid particles in the first written time after 0 (the solver's own
    evaluation of the initial state; time 0 holds what set_pulse wrote)."""
    for t, path in particle_series(case):
        if t > 0:
            d = read_particles(path)
            sel = d["kind"] == KIND_FLUID
            return float(np.max(d["p"][sel]) - prm.pBack)
    return math.nan


def _peak(t, p, lo, hi):
    """Signed extremum of p over lo <= t <= hi (largest |p|), parabola-refined; (value, time)."""
    idx = np.nonzero((t >= lo - 1e-12) & (t <= hi + 1e-12))[0]
    if len(idx) == 0:
        return math.nan, math.nan
    k = idx[np.argmax(np.abs(p[idx]))]
    if 0 < k < len(t) - 1 and lo <= t[k - 1] and t[k + 1] <= hi + 1e-12:
        t3, y3 = t[k - 1:k + 2], p[k - 1:k + 2]
        cf = np.polyfit(t3 - t[k], y3, 2)
        if cf[0] != 0:
            tv = -cf[1]/(2*cf[0])
            if abs(tv) <= max(t[k + 1] - t[k], t[k] - t[k - 1]):
                return float(np.polyval(cf, tv)), float(t[k] + tv)
    return float(p[k]), float(t[k])


def _energy(t, p, lo, hi):
    """int p^2 dt over the written times in [lo, hi] (trapezoidal rule)."""
    sel = (t >= lo - 1e-12) & (t <= hi + 1e-12)
    if sel.sum() < 2:
        return math.nan
    ts, q = t[sel], p[sel]**2
    return float(np.sum(0.5*(q[1:] + q[:-1])*np.diff(ts)))


def measure(t, p, prm: Params) -> dict:
    """A_i, A_r, R, R_E and the peak times from a probe series (see the module docstring)."""
    T = prm.half_window
    Ai, ti = _peak(t, p, prm.t_inc - T, prm.t_inc + T)
    Ar, tr = _peak(t, p, prm.t_refl - T, prm.t_refl + T)
    Ei = _energy(t, p, prm.t_inc - T, prm.t_inc + T)
    Er = _energy(t, p, prm.t_refl - T, prm.t_refl + T)
    return {"A_i": Ai, "A_r": Ar, "R": Ar/Ai, "R_E": math.sqrt(Er/Ei) if Ei > 0 else math.nan,
            "t_i": prm.t_inc, "t_peak_i": ti, "t_r": prm.t_refl, "t_peak_r": tr,
            "t_end_written": float(t[-1]) if len(t) else math.nan}


def _bin(name: str) -> Path:
    build = os.environ.get("SPH4FOAM_BUILD")
    root = Path(build) if build else Path(__file__).resolve().parents[2] / "build"
    path = root / "bin" / name
    if not path.is_file():
        raise FileNotFoundError(f"{path} missing: build first (cd build && ninja)")
    return path


def _run_app(name: str, case: Path, timeout: float = 600) -> str:
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "1")
    proc = subprocess.run([str(_bin(name)), "-case", str(case)], capture_output=True, text=True, env=env,
                          timeout=timeout)
    out = proc.stdout + proc.stderr
    (case / f"log.{name}").write_text(out)
    if proc.returncode != 0 or "FOAM FATAL" in out or not any(ln.strip() == "End" for ln in out.splitlines()):
        tail = "\n".join(out.splitlines()[-30:])
        raise RuntimeError(f"{name} failed on {case} (exit {proc.returncode}):\n{tail}")
    return out


def run_case(case, prm: Params, treatment: str) -> dict:
    """Build, initialise and run one treatment in ``case``; the measured numbers."""
    case = Path(case)
    write_case(case, prm, treatment)
    _run_app("sphSetParticles", case)
    info = set_pulse(case, prm)
    t0 = time.perf_counter()
    _run_app("sphFoam", case)
    seconds = time.perf_counter() - t0
    t, p, n = probe_series(case, prm)
    out = {"treatment": treatment}
    out.update(measure(t, p, prm))
    out["A_0"] = initial_peak(case, prm)
    out["A"] = prm.A
    out["probe_particles_min"] = int(n.min()) if len(n) else 0
    out["shift_dx"] = info["shift_min"]
    out["seconds"] = seconds
    return out


def run(directory, treatments=TREATMENTS, prm: Params | None = None, csv_path=None, echo=print) -> list[dict]:
    """Every treatment in ``directory/<treatment>``; rows of numbers (also to ``csv_path``)."""
    prm = prm or Params()
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    rows = []
    for tr in treatments:
        case = directory/tr
        if case.exists():
            shutil.rmtree(case)
        r = run_case(case, prm, tr)
        rows.append(r)
        echo(f"{tr:15s} R = {r['R']:+.4f}   R_E = {r['R_E']:.4f}   A_i = {r['A_i']:.2f} Pa "
             f"(A = {prm.A:.0f}, A_0 = {r['A_0']:.2f})   A_r = {r['A_r']:+.2f} Pa   "
             f"t_peak_r - t_r = {(r['t_peak_r'] - r['t_r'])*prm.c/prm.dx:+.2f} dx/c   {r['seconds']:.1f} s")
    if csv_path:
        pcols = asdict(prm)
        keys = list(rows[0].keys()) + list(pcols)
        with open(csv_path, "w", newline="") as f:
            wr = csv.writer(f)
            wr.writerow(keys)
            for r in rows:
                wr.writerow([r.get(k, pcols.get(k)) for k in keys])
    return rows


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.outletReflection", __doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="build, run and measure the duct case per treatment")
    r.add_argument("--dir", required=True)
    r.add_argument("--treatments", nargs="+", default=list(TREATMENTS), choices=TREATMENTS)
    r.add_argument("--csv", help="default: DIR/outletReflection.csv")
    d = Params()
    for name in ("dx", "rho0", "c", "gamma", "nu", "pBack", "amp", "w", "writeEvery"):
        r.add_argument(f"--{name}", type=float, default=getattr(d, name))
    for name in ("d1", "d2", "a"):
        r.add_argument(f"--{name}", type=float, default=None, help="in dx (default: see the docstring)")
    r.add_argument("--ny", type=int, default=d.ny)
    r.add_argument("--density", choices=("summation", "continuity"), default=d.density)
    r.add_argument("--relaxTime", default=d.relaxTime)
    a = ap.parse_args(argv)
    prm = Params(dx=a.dx, ny=a.ny, rho0=a.rho0, c=a.c, gamma=a.gamma, nu=a.nu, pBack=a.pBack, amp=a.amp, w=a.w,
                 d1=a.d1, d2=a.d2, a=a.a, density=a.density, writeEvery=a.writeEvery,
                 relaxTime=a.relaxTime)
    csv_path = a.csv or str(Path(a.dir) / "outletReflection.csv")
    run(a.dir, a.treatments, prm, csv_path)
    print(f"wrote {csv_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
