"""Oscillating drop: mode-n shape-oscillation frequency against Lamb (1932).

A drop r = R (1 + eps cos n theta) (2D) oscillates about the circle at Lamb's frequency
w^2 = (n^3 - n) sigma / ((rho_l + rho_g) R^3) (validation file droplet_oscillation_lamb.csv,
whose formula is evaluated at the case's density ratio and checked against the CSV's rows).

Estimator: the deformation of the liquid particles from their second moments,
    eps_c(t) = sum m ((x - xc)^2 - (y - yc)^2) / (M R^2),   eps_s(t) = sum m 2 (x - xc)(y - yc) / (M R^2)
(xc the centre of mass, M the drop's mass, R = sqrt(A/pi) from its area A), which for
r = R (1 + eps cos n theta) is eps (n = 2) to first order in eps, and averages over every liquid
particle (no interface reconstruction: the noise of the boundary particles averages out). The
frequency and the damping rate come from a least-squares fit of eps_c(t) = A exp(-g t)
cos(w t + phi) + C (initial guess from the zero crossings, which also give a second estimate);
the kinetic energy, oscillating at 2 w, gives a third (informative).

Two corrections to the inviscid unbounded theory are evaluated (informative; the tolerance is
against the CSV's Lamb value): the periodic images of a drop in a square periodic box of side L
(inviscid, exact to first order: an outer potential r^-2 + g r^2 with g = 3 G4 / L^4, G4 the
square-lattice Eisenstein sum) and the viscosity (the exact linear normal mode of a viscous
cylinder in a viscous fluid, ``viscous_mode_2d``). Command line::

    python -m sph4foam.oscillation frequency --case R20=dir ... --sigma 1 --rho-l 1 --rho-ratio 1 \\
        --nu 0.002 --box 1 [--mode 2] [--csv droplet_oscillation_lamb.csv] [--tolerance 0.05 --check R20] \\
        [--out-csv X] [--out-png Y]

The tolerance is reported (log and CSV column ``within_tolerance``), not enforced: the exit
status is 0 unless the analysis itself fails.
"""

from __future__ import annotations

import csv
import math
import sys

import numpy as np

from .runlog import cost_columns

from .particles import KIND_FLUID, read_particles, particle_series
from .common import cli
from .common.tables import read_table
from .common.plotting import pyplot

__all__ = [
    "lamb_omega",
    "lamb_reference",
    "read_lamb_csv",
    "square_lattice_G4",
    "confinement_factor",
    "viscous_mode_2d",
    "deformation",
    "fit_damped_cosine",
    "zero_crossing_omega",
    "fit_kinetic_energy",
    "case_signal",
    "main",
]


# ----------------------------------------------------------------------------- theory

def lamb_omega(n, dim, rho_l, rho_g, sigma, R):
    """Lamb's inviscid frequency w [1/s] of mode n (2D: cylinder, 3D: sphere)."""
    if dim == 2:
        w2 = (n**3 - n)*sigma/((rho_l + rho_g)*R**3)
    elif dim == 3:
        w2 = n*(n - 1)*(n + 1)*(n + 2)*sigma/(R**3*((n + 1)*rho_l + n*rho_g))
    else:
        raise ValueError(f"dimension {dim}")
    return math.sqrt(w2)


def read_lamb_csv(path):
    """Rows of droplet_oscillation_lamb.csv as a list of dicts of floats."""
    t = read_table(path, ("dim", "n", "rho_ratio", "wt"))
    names = [k for k in t if k != "comments"]
    return [dict(zip(names, map(float, row))) for row in zip(*(t[k] for k in names))]


def lamb_reference(path, dim, n, rho_ratio):
    """Dimensionless Lamb frequency w sqrt(rho_l R^3/sigma) at rho_ratio = rho_g/rho_l.

    Evaluates the CSV's formula (so any density ratio works) and, for the ratios the CSV
    tabulates, checks the formula against its row (relative 1e-4: the CSV has 6 digits).
    Returns (wt, csv_row or None)."""
    wt = lamb_omega(n, dim, 1.0, rho_ratio, 1.0, 1.0)
    row = None
    for r in read_lamb_csv(path):
        if int(r["dim"]) == dim and int(r["n"]) == n and abs(r["rho_ratio"] - rho_ratio) <= 1e-12*max(1, rho_ratio):
            row = r
    if row is not None and abs(row["wt"]/wt - 1) > 1e-4:
        raise ValueError(f"{path}: wt {row['wt']} for dim {dim}, n {n}, rho_ratio {rho_ratio} "
                         f"differs from the formula's {wt}")
    return wt, row


def square_lattice_G4():
    """Eisenstein sum G4 = sum' (m + i n)^-4 over the Gaussian integers (square lattice of
    unit period): Gamma(1/4)^8 / (960 pi^2) = 3.15121."""
    return math.gamma(0.25)**8/(960*math.pi**2)


def confinement_factor(n, R, L, rho_l, rho_g):
    """w(periodic square box of side L)/w(unbounded) of mode n = 2 (inviscid, linear).

    In-phase periodic images add g r^n cos(n theta) to the outer potential r^-n cos(n theta);
    for n = 2, g = 3 G4/L^4 (the z^2 coefficient of the Weierstrass function), so the gas's
    added mass rho_g becomes rho_g (1 + b)/(1 - b) with b = g R^4. (A rigid circular wall of
    radius Rc gives the same form with b = (R/Rc)^4.) Other modes: not implemented."""
    if n != 2:
        raise ValueError("confinement_factor: mode 2 only")
    b = 3*square_lattice_G4()*(R/L)**4
    f = (1 + b)/(1 - b)
    return math.sqrt((rho_l + rho_g)/(rho_l + rho_g*f))


def _mode_matrix(s, n, R, sigma, rho1, rho2, nu1, nu2):
    """4x4 matrix M(s) of the linear normal-mode problem (unknowns: A, C inside, B, D outside).

    Velocity u = grad phi + curl(psi z), e^{st}; inside phi = A (r/R)^n cos, psi = C I_n(q1 r) sin;
    outside phi = B (r/R)^-n cos, psi = D K_n(q2 r) sin; q^2 = s/nu; pressure -rho s phi.
    Rows: u_r, u_theta continuous; tangential stress continuous; normal stress jump =
    sigma (n^2 - 1)/R^2 eta with s eta = u_r. Bessel functions exponentially scaled per
    column by analytic factors (I_n e^-z, K_n e^z: the roots do not change)."""
    from scipy.special import ive, kve

    def radial(kind, q):
        # returns phi, phi', phi'' and psi, psi', psi'' at r = R per unit coefficient
        r = R
        if kind == "in":
            ph, php, phpp = 1.0, n/r, n*(n - 1)/r**2          # (r/R)^n
            z = q*r
            ph_ = np.exp(-1j*z.imag)                         # ive = I_n e^-Re z: make it I_n e^-z
            ps = ive(n, z)*ph_                               # (analytic in s, for Newton)
            psp = q*(ive(n - 1, z)*ph_ - n/z*ps)             # I_n' = I_(n-1) - n/z I_n
        else:
            ph, php, phpp = 1.0, -n/r, n*(n + 1)/r**2         # (r/R)^-n
            z = q*r
            ps = kve(n, z)                                   # K_n e^z
            psp = q*(-kve(n - 1, z) - n/z*ps)                # K_n' = -K_(n-1) - n/z K_n
        pspp = (q*q + n*n/(r*r))*ps - psp/r
        return ph, php, phpp, ps, psp, pspp

    q1 = np.sqrt(s/nu1 + 0j)
    q2 = np.sqrt(s/nu2 + 0j)
    if q1.real < 0: q1 = -q1
    if q2.real < 0: q2 = -q2
    mu1, mu2 = rho1*nu1, rho2*nu2
    r = R
    cols = []
    # column order: A (potential in), C (vortical in), B (potential out), D (vortical out)
    for kind, q, rho, mu, sign in (("in", q1, rho1, mu1, 1), ("out", q2, rho2, mu2, -1)):
        ph, php, phpp, ps, psp, pspp = radial(kind, q)
        for part in ("pot", "vort"):
            if part == "pot":
                Ur, Urp = php, phpp
                Ut = -n*ph/r
                Utp = n*ph/r**2 - n*php/r
                p = -rho*s*ph
            else:
                Ur, Urp = n*ps/r, -n*ps/r**2 + n*psp/r
                Ut = -psp
                Utp = -pspp
                p = 0.0
            tang = mu*(Utp - Ut/r - n*Ur/r)          # r d/dr(Ut/r) - n Ur/r
            normal = p - 2*mu*Urp
            kin = sigma*(n*n - 1)/r**2*Ur/s if kind == "in" else 0.0
            cols.append([sign*Ur, sign*Ut, sign*tang, sign*normal - kin])
    return np.array(cols, dtype=complex).T


def viscous_mode_2d(n, R, sigma, rho1, rho2, nu1, nu2, s0=None):
    """Least-damped oscillatory normal mode s = -g + i w of a viscous cylinder (rho1, nu1, radius
    R) in an unbounded viscous fluid (rho2, nu2), mode n, 2D. Returns (w, g) [1/s].

    Solves det M(s) = 0 by Newton's method from the inviscid root (or s0)."""
    w0 = lamb_omega(n, 2, rho1, rho2, sigma, R)
    s = complex(s0) if s0 is not None else complex(-2*n*n*nu1/R**2, w0)

    # fixed column scales (from the starting point) so that det is O(1) and stays analytic
    scale = np.abs(_mode_matrix(s, n, R, sigma, rho1, rho2, nu1, nu2)).max(axis=0, keepdims=True)

    def f(z):
        return np.linalg.det(_mode_matrix(z, n, R, sigma, rho1, rho2, nu1, nu2)/scale)

    step = 1.0
    for _ in range(100):
        h = 1e-6*abs(s)
        fs = f(s)
        d = (f(s + h) - f(s - h))/(2*h)
        step = fs/d
        s = s - step
        if abs(step) < 1e-11*abs(s):
            break
    if not abs(step) < 1e-8*abs(s):
        raise RuntimeError("viscous_mode_2d: Newton did not converge")
    return s.imag, -s.real


# ----------------------------------------------------------------------------- estimators

def deformation(points, mass, n=2):
    """(eps_c, eps_s, R, centre) of a drop's particles (2D points (N, 2), masses (N,)).

    eps_c + i eps_s = sum m (z - zc)^n / (M R^n), z = x + i y, which is eps e^{i n theta0} to
    first order in eps for r = R (1 + eps cos(n (theta - theta0))) (the integral of
    r^(n+1) e^{i n theta} over the shape is pi eps R^(n+2)); for n = 2 the real part is
    sum m ((x-xc)^2 - (y-yc)^2) / (M R^2). R from the radial second moment,
    sum m r^2 / M = R^2/2 (1 + O(eps^2)) for a disc."""
    pts = np.asarray(points, dtype=float)[:, :2]
    m = np.asarray(mass, dtype=float)
    M = m.sum()
    c = (pts*m[:, None]).sum(0)/M
    d = pts - c
    z = d[:, 0] + 1j*d[:, 1]
    r2 = (m*(d**2).sum(1)).sum()/M
    R = math.sqrt(2*r2)
    e = (m*z**n).sum()/M/R**n
    return float(e.real), float(e.imag), R, c


def zero_crossing_omega(t, y):
    """Angular frequency from the mean spacing of the zero crossings of y - mean(y) (linear
    interpolation); None with fewer than 2 crossings."""
    t = np.asarray(t, float)
    y = np.asarray(y, float) - np.mean(y)
    s = np.sign(y)
    i = np.where(s[:-1]*s[1:] < 0)[0]
    if len(i) < 2:
        return None, []
    tz = t[i] - y[i]*(t[i + 1] - t[i])/(y[i + 1] - y[i])
    half = (tz[-1] - tz[0])/(len(tz) - 1)
    return math.pi/half, tz


def fit_damped_cosine(t, y, omega0=None):
    """Least-squares fit y = A exp(-g t) cos(w t + phi) + C; returns dict(w, g, A, phi, C,
    w_err, g_err, rms) (errors: one standard deviation from the covariance)."""
    from scipy.optimize import curve_fit

    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if omega0 is None:
        omega0, _ = zero_crossing_omega(t, y)
        if omega0 is None:
            # fall back to the FFT peak
            f = np.fft.rfftfreq(len(t), t[1] - t[0])
            F = np.abs(np.fft.rfft(y - y.mean()))
            omega0 = 2*math.pi*f[1 + np.argmax(F[1:])]
    A0 = (y.max() - y.min())/2
    # the phase guess: match y(t0)
    c0 = y.mean()
    ph0 = math.acos(max(-1, min(1, (y[0] - c0)/A0))) if A0 > 0 else 0.0
    ph0 = ph0 - omega0*t[0]

    def model(t, A, g, w, phi, C):
        return A*np.exp(-g*t)*np.cos(w*t + phi) + C

    best = None
    for phi_try in (ph0, -ph0):
        try:
            p, cov = curve_fit(model, t, y, p0=[A0, 0.0, omega0, phi_try, c0], maxfev=20000)
        except RuntimeError:
            continue
        rms = float(np.sqrt(np.mean((model(t, *p) - y)**2)))
        if best is None or rms < best[2]:
            best = (p, cov, rms)
    if best is None:
        raise RuntimeError("fit_damped_cosine: no fit")
    p, cov, rms = best
    A, g, w, phi, C = p
    if A < 0:
        A, phi = -A, phi + math.pi
    err = np.sqrt(np.abs(np.diag(cov))) if np.all(np.isfinite(cov)) else np.full(5, np.nan)
    return {"w": float(abs(w)), "g": float(g), "A": float(A), "phi": float(phi), "C": float(C),
            "w_err": float(err[2]), "g_err": float(err[1]), "rms": rms}


def fit_kinetic_energy(t, ke, omega0):
    """Fit ke = exp(-2 g t) (a + b cos(2 w t + phi)) + c; returns dict(w, g) or None."""
    from scipy.optimize import curve_fit

    t = np.asarray(t, float)
    ke = np.asarray(ke, float)

    def model(t, a, b, g, w, phi, c):
        return np.exp(-2*g*t)*(a + b*np.cos(2*w*t + phi)) + c

    s = ke.max()
    if not s > 0:
        return None
    try:
        p, _ = curve_fit(model, t, ke/s, p0=[0.5, -0.5, 0.0, omega0, 0.0, 0.0], maxfev=20000)
    except (RuntimeError, ValueError):
        return None
    return {"w": float(abs(p[3])), "g": float(p[2])}


# ----------------------------------------------------------------------------- cases

def case_signal(case_dir, drop_phase=0, n=2):
    """Time series of a case: dict of arrays t, eps_c, eps_s, ke (kinetic energy of all fluid
    particles), and scalars R0 (at t = 0), area0, dx, particles, dim."""
    ts, ec, es, ke = [], [], [], []
    R0 = area0 = dx = None
    npart = dim = None
    for t, path in particle_series(case_dir):
        p = read_particles(path)
        fl = p["kind"] == KIND_FLUID
        drop = fl & (p["phase"] == drop_phase)
        dim = int(p["dimension"])
        if dim != 2:
            raise ValueError(f"{path}: the oscillation analysis is 2D only")
        e_c, e_s, R, _ = deformation(p["points"][drop], p["mass"][drop], n)
        if R0 is None:
            area0 = float(p["volume"][drop].sum())
            R0 = math.sqrt(area0/math.pi)
            dx = float(p["dx"])
            npart = int(fl.sum())
        u2 = (p["U"][fl]**2).sum(1)
        ts.append(t); ec.append(e_c); es.append(e_s)
        ke.append(float(0.5*(p["mass"][fl]*u2).sum()))
    return {"t": np.array(ts), "eps_c": np.array(ec), "eps_s": np.array(es), "ke": np.array(ke),
            "R0": R0, "area0": area0, "dx": dx, "particles": npart, "dim": dim}


def analyse_case(case_dir, args):
    sig = case_signal(case_dir, n=args.mode)
    t, y = sig["t"], sig["eps_c"]
    R = sig["R0"]
    rho_g = args.rho_ratio*args.rho_l
    w_lamb = lamb_omega(args.mode, 2, args.rho_l, rho_g, args.sigma, R)
    scale = math.sqrt(args.rho_l*R**3/args.sigma)
    out = {"dx": sig["dx"], "R_over_dx": R/sig["dx"], "particles": sig["particles"], "R": R,
           "t_end": float(t[-1]), "periods": float(t[-1]*w_lamb/(2*math.pi)), "samples": len(t),
           "eps0": float(y[0]), "w_lamb": w_lamb, "signal": sig}
    m = t >= args.fit_start
    if m.sum() < 8:
        out.update(w=math.nan, g=math.nan, w_err=math.nan, w_zero=math.nan, w_ke=math.nan, rms=math.nan)
        return out
    wz, _ = zero_crossing_omega(t[m], y[m])
    fit = fit_damped_cosine(t[m], y[m], omega0=wz if wz else w_lamb)
    ke = fit_kinetic_energy(t[m], sig["ke"][m], fit["w"])
    out.update(w=fit["w"], g=fit["g"], w_err=fit["w_err"], g_err=fit["g_err"], rms=fit["rms"], fit=fit,
               w_zero=wz if wz else math.nan, w_ke=ke["w"] if ke else math.nan)
    out["wt"] = fit["w"]*scale
    return out


def cmd_frequency(args) -> int:
    rho_g = args.rho_ratio*args.rho_l
    wt_ref, row = lamb_reference(args.csv, 2, args.mode, args.rho_ratio) if args.csv else \
        (lamb_omega(args.mode, 2, 1.0, args.rho_ratio, 1.0, 1.0), None)
    rows = []
    for item in args.case:
        label, _, path = item.partition("=")
        r = analyse_case(path, args)
        r["label"] = label
        R = r["R"]
        scale = math.sqrt(args.rho_l*R**3/args.sigma)
        r["wt"] = r["w"]*scale
        r["wt_lamb"] = wt_ref
        r["error"] = r["wt"]/wt_ref - 1
        # informative corrections: periodic images (inviscid) and viscosity (unbounded)
        fc = confinement_factor(args.mode, R, args.box, args.rho_l, rho_g) if args.box else 1.0
        wv, gv = viscous_mode_2d(args.mode, R, args.sigma, args.rho_l, rho_g, args.nu, args.nu_gas or args.nu)
        r["w_theory"] = wv*fc
        r["g_theory"] = gv
        r["error_corrected"] = r["w"]/r["w_theory"] - 1
        r["f_box"] = fc
        r["f_visc"] = wv/r["w_lamb"]
        r["Oh"] = args.nu*args.rho_l/math.sqrt(args.rho_l*args.sigma*R)
        r["error_zero"] = r["w_zero"]*scale/wt_ref - 1
        r["error_ke"] = r["w_ke"]*scale/wt_ref - 1
        r.update(cost_columns(path))
        rows.append(r)

    tol = args.tolerance
    check = args.check or [rows[len(rows)//2]["label"]]
    print(f"# Mode-{args.mode} oscillation of a 2D drop, eps(t) from the liquid particles' second moments,")
    print(f"# fit eps = A exp(-g t) cos(w t + phi) + C for t >= {args.fit_start}; wt = w sqrt(rho_l R^3/sigma)")
    src = f"CSV row rho_ratio {row['rho_ratio']:g}" if row else "formula"
    print(f"# Lamb (inviscid, unbounded): wt = {wt_ref:.6g} at rho_g/rho_l = {args.rho_ratio:g} ({src})")
    print(f"# theory: Lamb x periodic-box factor (inviscid) x viscous factor (exact linear mode, unbounded)")
    hdr = ["label", "R/dx", "particles", "periods", "eps0", "wt", "wt_lamb", "error", "err_zero", "err_KE",
           "w_theory", "err_theory", "damping", "g_theory", "Oh", "kernel", "steps", "cpu_s"]
    print(" ".join(f"{h:>10s}" for h in hdr))
    for r in rows:
        vals = [r["label"], r["R_over_dx"], r["particles"], r["periods"], r["eps0"], r["wt"], r["wt_lamb"],
                r["error"], r["error_zero"], r["error_ke"], r["w_theory"], r["error_corrected"], r["g"],
                r["g_theory"], r["Oh"], r["kernel"], r["steps"], r["cpu_s"]]
        print(" ".join(f"{v:>10}" if isinstance(v, (str, int)) else f"{v:10.4g}" for v in vals))
    print(f"# box factor {rows[0]['f_box']:.5f} (side {args.box}), viscous factor {rows[0]['f_visc']:.5f}")
    for r in rows:
        r["checked"] = r["label"] in check
        r["within"] = bool(abs(r["error"]) <= tol) if math.isfinite(r["error"]) else False
        if r["checked"]:
            verdict = "met" if r["within"] else "NOT met"
            print(f"Tolerance {tol:.1%} on |wt/wt_lamb - 1| at {r['label']}: {r['error']:+.3%} -> {verdict}"
                  + ("" if args.enforce else " (reported, not enforced)"))

    if args.out_csv:
        cols = ["label", "dx", "R_over_dx", "particles", "R", "t_end", "periods", "samples", "eps0", "w", "w_err",
                "wt", "wt_lamb", "error", "error_zero", "error_ke", "w_theory", "error_corrected", "f_box",
                "f_visc", "g", "g_theory", "Oh", "kernel", "steps", "cpu_s", "tolerance", "checked", "within"]
        with open(args.out_csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols[:-3] + ["tolerance", "tolerance_applies", "within_tolerance"])
            for r in rows:
                r["tolerance"] = tol
                w.writerow([r.get(c, "") for c in cols])
    if args.out_png:
        _plot(rows, args, wt_ref)
    if args.enforce:
        return 0 if all(r["within"] for r in rows if r["checked"]) else 1
    return 0


def _plot(rows, args, wt_ref):
    plt = pyplot()

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for r in rows:
        s = r["signal"]
        w0 = r["w_lamb"]
        ax[0].plot(s["t"]*w0/(2*math.pi), s["eps_c"]/0.05 if abs(r["eps0"]) > 0 else s["eps_c"], "-",
                   lw=1, label=f"{r['label']} (R/dx {r['R_over_dx']:.0f})")
    r = rows[-1]
    if "fit" in r:
        f = r["fit"]
        t = r["signal"]["t"]
        tt = np.linspace(args.fit_start, t[-1], 600)
        yy = f["A"]*np.exp(-f["g"]*tt)*np.cos(f["w"]*tt + f["phi"]) + f["C"]
        ax[0].plot(tt*r["w_lamb"]/(2*math.pi), yy/0.05, "k:", lw=1, label=f"fit {r['label']}")
    # Lamb: the inviscid signal at the same initial amplitude, for the eye
    t = rows[-1]["signal"]["t"]
    w0 = rows[-1]["w_lamb"]
    ax[0].plot(t*w0/(2*math.pi), np.cos(w0*t), color="0.6", lw=0.8, label="Lamb cos(w t)")
    ax[0].set_xlabel("t / T_Lamb")
    ax[0].set_ylabel("eps(t) / 0.05")
    ax[0].set_title("mode-2 deformation from the second moments")
    ax[0].legend(fontsize=7)
    dx = [r["dx"] for r in rows]
    ax[1].plot(dx, [r["wt"] for r in rows], "o-", label="SPH (fit)")
    ax[1].axhline(wt_ref, color="k", lw=1, label=f"Lamb {wt_ref:.4g}")
    ax[1].plot(dx, [r["w_theory"]*math.sqrt(args.rho_l*r["R"]**3/args.sigma) for r in rows], "s--",
               label="Lamb x box x viscous")
    ax[1].fill_between([min(dx)*0.8, max(dx)*1.2], wt_ref*(1 - args.tolerance), wt_ref*(1 + args.tolerance),
                       color="g", alpha=0.15, label=f"+/- {args.tolerance:.0%}")
    ax[1].set_xscale("log")
    ax[1].set_xlabel("dx")
    ax[1].set_ylabel("w sqrt(rho_l R^3/sigma)")
    ax[1].set_title(f"mode-2 frequency, rho_g/rho_l = {args.rho_ratio:g}")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out_png, dpi=120)


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.oscillation", __doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("frequency")
    c.add_argument("--case", action="append", required=True, type=cli.labelled, help="label=case_dir (coarse to fine)")
    c.add_argument("--sigma", type=float, required=True)
    c.add_argument("--rho-l", type=float, default=1.0)
    c.add_argument("--rho-ratio", type=float, default=1.0, help="rho_gas/rho_liquid")
    c.add_argument("--nu", type=float, required=True, help="kinematic viscosity of the liquid")
    c.add_argument("--nu-gas", type=float, help="of the gas (default: --nu)")
    c.add_argument("--mode", type=int, default=2)
    c.add_argument("--box", type=float, help="side of the periodic square box (for the image correction)")
    c.add_argument("--fit-start", type=float, default=0.0, help="fit from this time on")
    c.add_argument("--csv", help="droplet_oscillation_lamb.csv")
    c.add_argument("--tolerance", type=float, default=0.05)
    c.add_argument("--check", action="append", help="labels the tolerance applies to (default: the middle one)")
    c.add_argument("--enforce", action="store_true", help="exit 1 when the tolerance is missed")
    c.add_argument("--out-csv")
    c.add_argument("--out-png")
    return cmd_frequency(ap.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
