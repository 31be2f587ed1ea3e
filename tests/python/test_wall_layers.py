"""Default wall thickness: the shell is the kernel support R deep, not R rounded up to whole layers.

Fluid stays in front of a wall surface, so a wall site deeper than R can never be within R of a
fluid particle: the layers beyond it cost list builds and memory and change nothing. With
wendlandC2 at hByDx 1.732 (R = 3.46 dx, as in 3D, on a lattice whose sites sit (k - 1/2) dx behind the
surface) the old default ceil(R/dx) = 4 layers put a fourth layer at 3.5 dx, never in reach; the
default is now the 3 layers within R. Checked here: the default gives exactly the 3-layer shell,
`layers 4` still gives 4, and the fluid particles' state after 40 steps is the same bit for bit
either way (the fourth layer had no fluid neighbour).
"""

import numpy as np

from sph4foam.particles import particle_series, read_particles
from sphcase import dambreak_case, run

FLUID, WALL = 0, 1


def _case(root, layers=None):
    case = dambreak_case(root)
    (case / "system" / "sphSchemes").write_text(
        (case / "system" / "sphSchemes").read_text().replace("kernel          quintic;", "kernel          wendlandC2;")
        .replace("hByDx           1;", "hByDx           1.732;"))
    d = case / "system" / "sphSetParticlesDict"
    # a domain with room for 4 layers at a/10 (the tutorial's holds 2 at that spacing)
    text = d.read_text().replace("min         (-0.01 -0.01 0);", "min         (-0.03 -0.03 0);").replace(
        "max         (0.29575 0.152875 0);", "max         (0.31575 0.172875 0);")
    if layers:
        text = text.replace("boundary    noSlip;", f"boundary    noSlip; layers {layers};", 1)
    d.write_text(text)
    return case


def _last(case):
    return read_particles(particle_series(case)[-1][1])


def test_default_shell_is_support_deep_and_changes_no_fluid_bit(tmp_path):
    cases = {}
    for name, layers in (("default", None), ("four", 4)):
        case = _case(tmp_path / name, layers)
        cd = case / "system" / "controlDict"
        text = cd.read_text()
        # 40 steps at a fixed step, written at the end only
        cd.write_text(text + "\nadjustTimeStep no;\ndeltaT 2e-5;\nendTime 8e-4;\nwriteControl timeStep;\n"
                        "writeInterval 40;\n")
        run("sphSetParticles", case)
        run("sphFoam", case)
        cases[name] = case

    dx = 0.005715
    walls = {}
    for name, case in cases.items():
        p = read_particles(particle_series(case)[0][1])
        w = p["points"][p["kind"] == WALL]
        # depth behind the tank's surface (the tank is [0, L] x [0, H])
        x, y = w[:, 0], w[:, 1]
        L, H = 5 * 0.05715, 2.5 * 0.05715               # system/damBreakGeometry: 5a x 2.5a
        depth = np.maximum.reduce([-x, x - L, -y, y - H])
        walls[name] = (len(w), depth.max())
    assert abs(walls["default"][1] - 2.5 * dx) < 1e-9       # 3 layers: sites at 0.5, 1.5, 2.5 dx
    assert abs(walls["four"][1] - 3.5 * dx) < 1e-9          # 4 layers
    assert walls["four"][0] > walls["default"][0]

    a, b = _last(cases["default"]), _last(cases["four"])
    assert a["time"] == b["time"] and a["time"] > 0
    fa, fb = a["kind"] == FLUID, b["kind"] == FLUID
    ia, ib = np.argsort(a["id"][fa]), np.argsort(b["id"][fb])
    assert fa.sum() == fb.sum() > 100
    for key in ("points", "U", "rho", "p"):
        x = (a["points"] if key == "points" else a[key])[fa][ia]
        y = (b["points"] if key == "points" else b[key])[fb][ib]
        assert np.array_equal(x, y), key
    # the fluid moved: the comparison is not of two initial states
    assert np.abs(a["U"][fa]).max() > 0
