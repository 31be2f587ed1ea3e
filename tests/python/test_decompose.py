"""sphDecomposePar / sphReconstructPar on the coarse dam break (serial tools).

Every method puts each particle in exactly one processor, inside that processor's
box, with the weights balanced to one lattice plane; reconstruction gives back the
case's particles exactly (every field, in id order), nextId included; the errors
name the fix.
"""

import shutil

import h5py
import numpy as np
import pytest

from sph4foam.particles import read_particles, time_series
from sphcase import dambreak_case, run, write


def _dambreak(tmp_path):
    case = dambreak_case(tmp_path / "damBreak")
    write(case, "system/controlDict.quick", "endTime 0.02; writeInterval 0.01;\n")
    run("sphSetParticles", case)
    return case


def _decomposeDict(n, method, coeffs):
    return ("FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
            f"numberOfSubdomains {n};\nmethod {method};\n{coeffs}\n")


def _by_id(d):
    order = np.argsort(d["id"], kind="stable")
    out = {"points": d["points"][order]}
    out.update({k: v[order] for k, v in d["point_data"].items()})
    return out


def _attrs(path):
    with h5py.File(path, "r") as f:
        g = f["sph4foam"]
        return {k: g.attrs[k] for k in g.attrs}


@pytest.mark.parametrize("n,method,coeffs", [
    (2, "simple", "simpleCoeffs { n (2 1 1); delta 0.001; }"),
    (4, "hierarchical", "hierarchicalCoeffs { n (2 2 1); delta 0.001; order yxz; }"),
    (3, "rcb", ""),
])
def test_decompose_and_reconstruct(tmp_path, n, method, coeffs):
    case = _dambreak(tmp_path)
    run("sphFoam", case)
    write(case, "system/decomposeParDict", _decomposeDict(n, method, coeffs))
    out = run("sphDecomposePar", case, "-time", "0:0.02")
    assert f"Decomposing into {n} processors by {method}, 3 time(s)" in out
    for t, path in time_series(case):
        whole = read_particles(path)
        ids, counts = [], []
        for p in range(n):
            f = case / f"processor{p}" / path.parent.name / "particles.hdf"
            d = read_particles(f)
            a = _attrs(f)
            assert int(a["processor"]) == p and int(a["nProcessors"]) == n
            lo, hi = np.asarray(a["subdomain"])[:3], np.asarray(a["subdomain"])[3:]
            pts = d["points"]
            if t == 0:      # the cuts come from the first time: every particle inside its box
                inside = np.all((pts[:, :2] >= lo[:2] - 1e-12) & (pts[:, :2] <= hi[:2] + 1e-12), axis=1)
                assert inside.all(), (p, lo, hi)
            ids.append(d["id"])
            w = np.where(d["point_data"]["kind"] == 1, 0.25, 1.0).sum()
            counts.append(w)
        ids = np.concatenate(ids)
        assert len(ids) == len(whole["id"]) and len(np.unique(ids)) == len(ids)
        if t == 0:
            # balanced to a lattice plane: at most one column (or row) of weight above the mean
            mean = np.mean(counts)
            assert max(counts) / mean < 1.15, counts
    # reconstruct into a fresh copy: the same particles, every field
    rec = case.parent / "reconstructed"
    shutil.copytree(case, rec)
    for tdir in [p for p in rec.iterdir() if p.name[0].isdigit()]:
        shutil.rmtree(tdir)
    out = run("sphReconstructPar", rec)
    assert "Reconstructing 3 time(s)" in out
    for t, path in time_series(case):
        a = _by_id(read_particles(path))
        b = _by_id(read_particles(rec / path.parent.name / "particles.hdf"))
        assert a.keys() == b.keys()
        for k in a:
            assert np.array_equal(a[k], b[k]), (t, k)
        assert _attrs(path)["nextId"] == _attrs(rec / path.parent.name / "particles.hdf")["nextId"]
    # -latestTime and -newTimes
    out = run("sphReconstructPar", rec, "-latestTime")
    assert "Reconstructing 1 time(s)" in out


def test_decompose_errors(tmp_path):
    case = _dambreak(tmp_path)
    write(case, "system/decomposeParDict", _decomposeDict(3, "simple", "simpleCoeffs { n (2 1 1); delta 0.001; }"))
    out = run("sphDecomposePar", case, check=False)
    assert "FOAM FATAL" in out and "makes 2 subdomains but numberOfSubdomains is 3" in out
    write(case, "system/decomposeParDict", _decomposeDict(2, "scotch", ""))
    out = run("sphDecomposePar", case, check=False)
    assert "FOAM FATAL" in out and "rcb" in out
    write(case, "system/decomposeParDict", _decomposeDict(2, "simple", "simpleCoeffs { n (1 1 2); delta 0.001; }"))
    out = run("sphDecomposePar", case, check=False)
    assert "the case is 2D" in out
    write(case, "system/decomposeParDict", _decomposeDict(2, "rcb", ""))
    run("sphDecomposePar", case)
    out = run("sphDecomposePar", case, check=False)
    assert "already decomposed" in out and "-force" in out
    run("sphDecomposePar", case, "-force")
    out = run("sphDecomposePar", case, "-force", "-time", "0.5x", check=False)
    assert "neither a time nor a range" in out
    plain = case.parent / "plain"
    shutil.copytree(case, plain, ignore=shutil.ignore_patterns("processor*"))
    out = run("sphReconstructPar", plain, check=False)
    assert "no processor directories" in out
