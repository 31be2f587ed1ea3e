"""Open boundaries (inlets, outlets): ids, restart, mass bookkeeping, -postProcess, errors.

The 2D cases are the channelInletOutlet tutorial at H/dx = 10 for a tenth of a
second or so (particles are injected and deleted every few steps); the 3D case is
a coaxial pipe inflow, a central disc inlet of one phase inside an annular inlet of
another, both with their laminar profiles.
"""

import math
import re
import shutil

import h5py
import numpy as np
import pytest

from sph4foam.massflow import read_mass_flow
from sph4foam.particles import read_particles, time_series
from sphcase import TUTORIALS, copy_case, run, write

KIND_INLET, KIND_OUTLET = 2, 3


def _channel(tmp_path, name="channel", end=0.1, write_interval=0.01, profile="uniform", fluctuations=False,
             flux_control="writeTime"):
    case = copy_case(TUTORIALS / "channelInletOutlet" / "channel", tmp_path / name)
    write(case, "system/parameters", f"spacing 1e-4;\nUbar 0.01;\ninletProfile {profile};\n")
    if fluctuations:
        d = (case / "system/sphSetParticlesDict").read_text()
        d = d.replace("profile     { type $inletProfile; mean $Ubar; }",
                      "profile     { type turbulent; law powerLaw; n 7; mean $Ubar;\n"
                      "                      fluctuations { intensity 0.05; lengthScale 5e-4; modes 32; seed 3; } }")
        assert "fluctuations" in d
        (case / "system/sphSetParticlesDict").write_text(d)
    c = (case / "system/controlDict").read_text()
    c = re.sub(r"writeControl    runTime;\n\s*writeInterval   0.01;",
               f"writeControl    {flux_control};\n        writeInterval   1;", c)
    (case / "system/controlDict").write_text(c)
    write(case, "system/controlDict.quick", f"endTime {end};\nwriteInterval {write_interval};\n")
    return case


def _attrs(path):
    with h5py.File(path, "r") as f:
        g = f["sph4foam"]
        return int(g.attrs["nextId"]), np.asarray(g.attrs.get("boundaryState", []))


def test_ids_unique_across_injection_and_deletion(tmp_path):
    """Every written time: ids unique, new ids above every id handed out before, deleted ids never back."""
    case = _channel(tmp_path, end=0.2)
    run("sphSetParticles", case)
    run("sphFoam", case)
    seen, prev_next, prev_ids = set(), None, None
    injected = deleted = 0
    for t, path in time_series(case):
        ids = read_particles(path)["id"].astype(np.int64)
        assert len(np.unique(ids)) == len(ids), f"duplicate ids at t = {t}"
        next_id, _ = _attrs(path)
        assert next_id > ids.max()
        if prev_ids is not None:
            new = np.setdiff1d(ids, prev_ids)
            gone = np.setdiff1d(prev_ids, ids)
            assert (new >= prev_next).all(), f"t = {t}: an id below the previous nextId was handed out"
            assert not (set(new.tolist()) & seen), f"t = {t}: a deleted id came back"
            injected += len(new)
            deleted += len(gone)
        seen |= set(ids.tolist())
        prev_next, prev_ids = next_id, ids
    # 0.2 s at 0.01 m/s through a 1 mm inlet at dx = 0.1 mm: 20 columns of 10 particles
    assert injected >= 150 and deleted >= 100, (injected, deleted)


def test_restart_equals_uninterrupted_with_fluctuating_inlet(tmp_path):
    """Inlet with random-Fourier fluctuations and an outlet: the restart from T/2 equals the run to T."""
    case = _channel(tmp_path, end=0.08, write_interval=0.04, profile="turbulent", fluctuations=True)
    run("sphSetParticles", case)
    run("sphFoam", case)
    restarted = case.parent / "restarted"
    shutil.copytree(case, restarted)
    shutil.rmtree(restarted / "0.08")
    run("sphFoam", restarted)
    a, b = read_particles(case / "0.08" / "particles.hdf"), read_particles(restarted / "0.08" / "particles.hdf")
    assert a["time"] == b["time"]
    assert np.array_equal(a["points"], b["points"])
    for k in a["point_data"]:
        assert np.array_equal(a["point_data"][k], b["point_data"][k]), k
    na, sa = _attrs(case / "0.08" / "particles.hdf")
    nb, sb = _attrs(restarted / "0.08" / "particles.hdf")
    assert na == nb and np.array_equal(sa, sb)
    # the run really injected and deleted particles, and the inlet really fluctuates
    kinds = a["point_data"]["kind"]
    assert (kinds == KIND_INLET).any() and (kinds == KIND_OUTLET).any()
    uy_inlet = a["point_data"]["U"][kinds == KIND_INLET, 1]
    assert np.std(uy_inlet) > 1e-5


def test_mass_bookkeeping_and_postProcess(tmp_path):
    """The balance column is round-off; -postProcess reproduces the in-run rates between written times."""
    case = _channel(tmp_path, end=0.1, write_interval=0.02, flux_control="writeTime")
    run("sphSetParticles", case)
    run("sphFoam", case)
    inrun = read_mass_flow(case)
    assert len(inrun["Time"]) == 5
    M = inrun["M_water"]
    assert np.max(np.abs(inrun["balance_water"])) < 1e-12 * M.max()
    # what the inlet delivers: the prescribed 0.01 kg/s per unit depth within a column of particles
    # per interval (10 particles of 1e-5 kg in 0.02 s: 0.005)
    assert np.allclose(inrun["in_inlet"], inrun["prescribed_inlet"], rtol=0.06)
    assert abs(np.mean(inrun["in_inlet"]) / 0.01 - 1) < 0.02
    assert (inrun["out_outlet_water"] > 0).all()
    saved = {k: v.copy() for k, v in inrun.items()}
    shutil.rmtree(case / "postProcessing")
    out = run("sphFoam", case, "-postProcess")
    assert "postProcess: 1 function objects on 6 written times" in out
    post = read_mass_flow(case)
    for k in ("Time", "in_inlet", "out_outlet_water", "M_water", "N_water"):
        assert np.allclose(post[k], saved[k], rtol=1e-9, atol=0), k


def _fatal(case, app="sphSetParticles"):
    out = run(app, case, check=False)
    assert "FOAM FATAL" in out, out[-2000:]
    return out


def test_open_boundary_errors(tmp_path):
    base = _channel(tmp_path, name="base")
    d0 = (base / "system/sphSetParticlesDict").read_text()

    def variant(name, old, new):
        case = copy_case(base, tmp_path / name)
        assert old in d0, old
        (case / "system/sphSetParticlesDict").write_text(d0.replace(old, new, 1))
        return case

    out = _fatal(variant("fewLayers", "layers      auto;", "layers      1;"))
    assert "layers 1 is fewer than the 3 lattice layers of the kernel support" in out
    out = _fatal(variant("outside", "min         (-0.0005 -0.0005 0);", "min         (-0.0001 -0.0005 0);"))
    assert "outside the domain" in out and "extend the domain" in out
    out = _fatal(variant("keyword", "pressure    extrapolated;", "presure     extrapolated;"))
    assert "presure" in out and "profile" in out          # the valid keywords are listed
    out = _fatal(variant("type", "type        inlet;", "type        inflow;"))
    assert "inlet" in out and "outlet" in out
    out = _fatal(variant("periodic", "max         (0.0055 0.0015 0);\n",
                         "max         (0.0055 0.0015 0);\n    periodic    (x);\n"))
    assert "periodic" in out


# ----------------------------------------------------------------------------- 3D coaxial inflow

COAXIAL = """FoamFile {{ version 2.0; format ascii; class dictionary; object sphSetParticlesDict; }}
dimension 3;
dx {dx};
origin (0 0 0);
domain {{ min (-{Rw:g} -{Rw:g} -{zin:g}); max ({Rw:g} {Rw:g} {zmax:g}); }}
walls
{{
    pipe {{ boundary noSlip; side outside; geometry {{ type cylinder; point1 (0 0 -1); point2 (0 0 1); radius {Ro}; }} }}
    lip  {{ boundary noSlip; geometry {{ type annulus; point1 (0 0 -1); point2 (0 0 {zlip}); innerRadius {Ri}; outerRadius {Rl}; }} }}
}}
openBoundaries
{{
    liquidIn
    {{
        type inlet; phase liquid;
        geometry {{ type disc; centre (0 0 0); normal (0 0 1); radius {Ri}; }}
        profile {{ type laminar; mean {Ul}; }}
    }}
    gasIn
    {{
        type inlet; phase gas;
        geometry {{ type annulus; centre (0 0 0); normal (0 0 1); innerRadius {Rl}; outerRadius {Ro}; }}
        profile {{ type laminar; mean {Ug}; }}
    }}
    out
    {{
        type outlet;
        geometry {{ type disc; centre (0 0 {zout}); normal (0 0 1); radius {Ro}; }}
        pressure 0;
    }}
}}
fluids
{{
    liquid {{ phase liquid; U (0 0 {Ul}); geometry {{ type cylinder; point1 (0 0 0); point2 (0 0 1); radius {Ri}; }} }}
    gas    {{ phase gas;    U (0 0 {Ug}); geometry {{ type cylinder; point1 (0 0 0); point2 (0 0 1); radius {Ro}; }} }}
}}
"""

PHASES = """FoamFile { version 2.0; format ascii; class dictionary; object phaseProperties; }
model multiphase;
phases (liquid gas);
liquid { rho0 1000; nu 1e-3; c 20; gamma 7; pBack 0; }
gas    { rho0 100;  nu 1e-3; c 20; gamma 7; pBack 0; }
viscosity cleary;
"""


def test_coaxial_3d_inflow(tmp_path):
    """A disc inlet inside an annular inlet, two phases, laminar profiles, one outlet (3D).

    A separator lip (3 dx thick) runs along the buffers and 2 dx past the marker, so that
    each stream leaves its inlet as the duct flow its profile describes."""
    case = copy_case(TUTORIALS / "channelInletOutlet" / "channel", tmp_path / "coaxial")
    dx = 1e-3
    Ri, Rl, Ro, Ul, Ug = 3 * dx, 6 * dx, 9 * dx, 0.5, 1.0
    L = 16 * dx
    write(case, "system/sphSetParticlesDict",
          COAXIAL.format(dx=dx, Rw=Ro + 3 * dx, zin=4 * dx, zmax=L + 4 * dx, Ro=Ro, Ri=Ri, Rl=Rl, zlip=2 * dx,
                         Ul=Ul, Ug=Ug, zout=L))
    write(case, "constant/phaseProperties", PHASES)
    (case / "system" / "parameters").unlink()
    # half a flow-through time of the gas, the rates written every 50 steps
    end = 0.5 * L / Ug
    c = (case / "system/controlDict").read_text()
    c = re.sub(r"writeControl    runTime;\n\s*writeInterval   0.01;", "writeControl    timeStep;\n        writeInterval   50;", c)
    (case / "system/controlDict").write_text(c)
    write(case, "system/controlDict.quick", f"endTime {end};\nwriteInterval {end/2};\n")
    out = run("sphSetParticles", case)
    assert "annulus" in out and "disc" in out
    run("sphFoam", case, threads=2)
    flow = read_mass_flow(case)
    t = flow["Time"]
    assert np.max(np.abs(flow["balance_liquid"])) < 1e-12 * flow["M_liquid"].max()
    assert np.max(np.abs(flow["balance_gas"])) < 1e-12 * flow["M_gas"].max()
    # the rates delivered over the run against rho0 Ubar A, within the granularity of whole particles
    dt = np.diff(np.concatenate([[0.0], t]))
    for patch, rho0, U, area in (("liquidIn", 1000, Ul, math.pi * Ri**2),
                                 ("gasIn", 100, Ug, math.pi * (Ro**2 - Rl**2))):
        delivered = np.sum(flow["in_" + patch] * dt)
        prescribed = rho0 * U * area * t[-1]
        assert flow["prescribed_" + patch][-1] == pytest.approx(rho0 * U * area, rel=1e-9)
        particle_mass = rho0 * dx**3
        # whole particles cross the marker: within one footprint's worth of particles
        columns = {"liquidIn": 32, "gasIn": 140}[patch]
        assert abs(delivered - prescribed) <= columns * particle_mass, (patch, delivered, prescribed)
    last = read_particles(time_series(case)[-1][1])
    ids = last["id"]
    assert len(np.unique(ids)) == len(ids)
    kinds, phase = last["point_data"]["kind"], last["point_data"]["phase"]
    r = np.hypot(last["points"][:, 0], last["points"][:, 1])
    # the buffers carry the laminar profiles, pipe (liquid) and annulus (gas), scaled by
    # the factor (logged) that makes the lattice columns deliver rho0 Ubar A exactly
    log = (case / "log.sphFoam").read_text()
    scale = float(re.search(r"Inlet liquidIn: profile scaled by (\S+)", log).group(1))
    assert abs(scale - 1) < 0.15            # 32 lattice columns for pi (3 dx)^2 = 28.3 dx^2
    inl = (kinds == KIND_INLET) & (phase == 0)
    uz = last["point_data"]["U"][:, 2]
    assert np.allclose(uz[inl], scale * 2 * Ul * (1 - (r[inl] / Ri) ** 2), rtol=1e-5, atol=1e-12)
    gas = (kinds == KIND_INLET) & (phase == 1)
    assert (r[gas] >= Rl - 1e-9).all() and (uz[gas] >= 0).all() and uz[gas].max() > Ug
    # the fluid within 1 dx downstream of the marker, still between the walls of its duct,
    # carries the prescribed profile: the mean of |u_z - U_profile(r)| over each phase's
    # particles there, relative to its Ubar. Measured: liquid 0.072, gas 0.070 at this
    # resolution (3 particles per radius of the liquid duct, 3 across the gas gap); a
    # uniform profile in place of the laminar one would give 0.56 (liquid).
    scale_g = float(re.search(r"Inlet gasIn: profile scaled by (\S+)", log).group(1))
    lam = math.log(Ro / Rl)
    annulus = lambda rr: 2 * Ug * (Ro**2 - rr**2 - (Ro**2 - Rl**2) * np.log(Ro / rr) / lam) / (
        Ro**2 + Rl**2 - (Ro**2 - Rl**2) / lam)
    z = last["points"][:, 2]
    near = (kinds == 0) & (z > 0) & (z < dx)
    liq, gs = near & (phase == 0) & (r < Ri), near & (phase == 1) & (r > Rl) & (r < Ro)
    err_l = np.mean(np.abs(uz[liq] - scale * 2 * Ul * (1 - (r[liq] / Ri) ** 2))) / Ul
    err_g = np.mean(np.abs(uz[gs] - scale_g * annulus(r[gs]))) / Ug
    print(f"coaxial: mean |u_z - U(r)|/Ubar within 1 dx of the marker: liquid {err_l:.4f}, gas {err_g:.4f} "
          f"({liq.sum()} and {gs.sum()} particles)")
    assert err_l < 0.15 and err_g < 0.15
    # nothing blew up: every fluid particle moves downstream at a sane speed
    fl = kinds == 0
    assert np.isfinite(last["point_data"]["U"][fl]).all()
    assert np.abs(last["point_data"]["U"][fl]).max() < 5 * Ug
