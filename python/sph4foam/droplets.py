"""Reader for the droplets function object's tables (src/sph/functionObjects/droplets.H).

One HDF5 file per labelled step, ``postProcessing/<name>/<startTime>/droplets_<timeIndex>.h5``,
n droplets in rows sorted by their smallest particle id::

    time, timeIndex            [1]
    key                        (n) 32-byte strings: md5 hex of the sorted ids as little-endian int64
    nParticles                 (n) int64
    volume, diameter           (n) [m3, m; 2D: m2 per unit depth, m]
    centre, velocity           (n, 3) mass-weighted
    sphericity                 (n) volume fraction inside the equivalent sphere (circle) at the centre
    touches                    (n) uint8, 1: touches the intactLength patch or region
    wrapsPeriod                (n) uint8, bits 1 x, 2 y, 4 z: wraps that periodic direction (no
                               unique centre along it); absent in older tables (read as 0)
    offsets (n + 1), ids       CSR: droplet k's ids are ids[offsets[k]:offsets[k+1]]
    nDismissed, dismissedParticles, intactLength, phase, connectionDistance (in dx),
    minParticles, dimension, dx [1]

and ``droplets.dat`` (Time timeIndex nDroplets nDismissed dismissedParticles volume
intactLength), one row per labelled step.

    python -m sph4foam.droplets CASE [--name drops]     # a summary per labelled step
"""

from __future__ import annotations

import hashlib
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .common import cli
from .common.cli import InputError

__all__ = ["DropletTable", "read_droplet_table", "write_droplet_table", "droplet_tables", "read_droplet_series",
           "droplet_key", "main"]


@dataclass
class DropletTable:
    time: float
    time_index: int
    key: np.ndarray            # (n,) str
    n_particles: np.ndarray
    volume: np.ndarray
    diameter: np.ndarray
    centre: np.ndarray         # (n, 3)
    velocity: np.ndarray       # (n, 3)
    sphericity: np.ndarray
    touches: np.ndarray
    offsets: np.ndarray
    ids: np.ndarray
    n_dismissed: int
    dismissed_particles: int
    intact_length: float
    phase: str
    connection_distance: float
    min_particles: int
    dimension: int
    dx: float
    wraps_period: np.ndarray | None = None   # (n,) uint8 bit mask; zeros for tables without it

    def __post_init__(self):
        if self.wraps_period is None:
            self.wraps_period = np.zeros(len(self.key), np.uint8)

    def __len__(self) -> int:
        return len(self.key)

    def droplet_ids(self, k: int) -> np.ndarray:
        """The sorted particle ids of droplet k."""
        return self.ids[self.offsets[k]:self.offsets[k + 1]]


_DATASETS = ("time", "timeIndex", "key", "nParticles", "volume", "diameter", "centre", "velocity", "offsets", "ids")


def droplet_key(ids) -> str:
    """The key of a droplet: md5 of its sorted ids as little-endian int64, in hex."""
    return hashlib.md5(np.sort(np.asarray(ids, dtype=np.int64)).astype("<i8").tobytes()).hexdigest()


def read_droplet_table(path, *, ids: bool = True) -> DropletTable:
    """One droplets_<timeIndex>.h5 file; ``ids=False`` leaves the particle ids (the bulk of the
    file: 8 bytes per labelled particle) on disk and gives an empty ``ids`` array, for readers
    that keep many frames in memory and need only the per-droplet rows."""
    import h5py

    path = Path(path)
    if not path.is_file():
        raise InputError("no droplet table", path, "run sphFoam with a droplets function object")
    try:
        f = h5py.File(path, "r")
    except OSError:   # truncated, corrupt or not HDF5 at all: name the file, not h5py's words
        raise InputError("not a readable droplet table (truncated or corrupt HDF5)", path,
                         "rerun that labelled step (sphFoam -postProcess) or remove the file") from None
    with f:
        missing = [k for k in _DATASETS if k not in f]
        if missing:
            raise InputError(f"not a droplet table: no {', '.join(missing)}", path,
                             "give the droplets function object's droplets_<timeIndex>.h5")
        one = lambda k: f[k][()][0]   # noqa: E731
        try:
            return DropletTable(
                time=float(one("time")), time_index=int(one("timeIndex")),
                key=np.array([k.decode() for k in f["key"][()]], dtype=str),
                n_particles=f["nParticles"][()], volume=f["volume"][()], diameter=f["diameter"][()],
                centre=f["centre"][()].reshape(-1, 3), velocity=f["velocity"][()].reshape(-1, 3),
                sphericity=f["sphericity"][()], touches=f["touches"][()].astype(bool),
                offsets=f["offsets"][()], ids=f["ids"][()] if ids else np.zeros(0, np.int64),
                n_dismissed=int(one("nDismissed")), dismissed_particles=int(one("dismissedParticles")),
                intact_length=float(one("intactLength")), phase=one("phase").decode(),
                connection_distance=float(one("connectionDistance")), min_particles=int(one("minParticles")),
                dimension=int(one("dimension")), dx=float(one("dx")),
                wraps_period=f["wrapsPeriod"][()].astype(np.uint8) if "wrapsPeriod" in f else None)
        except (OSError, KeyError) as e:   # a dataset missing or damaged inside (truncated while written?)
            raise InputError(f"not a droplet table, or a truncated one ({type(e).__name__}: {e})", path,
                             "give a droplets_<timeIndex>.h5 written by the droplets function object") from None


def write_droplet_table(path, time: float, time_index: int, droplets, *, volume=None, centre=None, velocity=None,
                        sphericity=None, touches=None, n_dismissed: int = 0, dismissed_particles: int = 0,
                        intact_length: float = 0.0, phase: str = "water", connection_distance: float = 1.5,
                        min_particles: int = 5, dimension: int = 3, dx: float = 1.0) -> Path:
    """Write a table in the droplets function object's layout (synthetic inputs of the analysis tests).

    ``droplets``: one id array per droplet, in any order; rows come out sorted by their smallest id,
    as the function object writes them. Per-droplet arrays follow the order given. Defaults: volume
    nParticles dx^dimension, centre and velocity 0, sphericity 1, touches 0; the diameter is the
    equivalent sphere's (circle's in 2D)."""
    import h5py

    ids = [np.sort(np.asarray(d, dtype=np.int64)) for d in droplets]
    n = len(ids)
    order = np.argsort([d[0] for d in ids], kind="stable") if n else np.zeros(0, dtype=int)
    count = np.array([len(d) for d in ids], dtype=np.int64)
    per = lambda a, default, shape=(): (np.full((n, *shape), default, dtype=float) if a is None  # noqa: E731
                                        else np.asarray(a, dtype=float).reshape(n, *shape))
    vol = count * dx**dimension if volume is None else np.asarray(volume, dtype=float)
    diam = (4*vol/np.pi)**0.5 if dimension == 2 else (6*vol/np.pi)**(1/3)
    cols = {"nParticles": count, "volume": vol, "diameter": diam, "centre": per(centre, 0.0, (3,)),
            "velocity": per(velocity, 0.0, (3,)), "sphericity": per(sphericity, 1.0),
            "touches": np.zeros(n, np.uint8) if touches is None else np.asarray(touches, dtype=np.uint8),
            "wrapsPeriod": np.zeros(n, np.uint8)}
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")   # written aside, then renamed: as the function object does
    with h5py.File(tmp, "w") as f:
        f["time"], f["timeIndex"] = np.array([time], float), np.array([time_index], np.int64)
        f["key"] = np.array([droplet_key(ids[k]).encode() for k in order], dtype="S32")
        for name, a in cols.items():
            f[name] = a[order]
        f["offsets"] = np.concatenate([[0], np.cumsum(count[order])]).astype(np.int64)
        f["ids"] = np.concatenate([ids[k] for k in order]) if n else np.zeros(0, np.int64)
        for name, v, t in (("nDismissed", n_dismissed, np.int64), ("dismissedParticles", dismissed_particles, np.int64),
                           ("intactLength", intact_length, float), ("connectionDistance", connection_distance, float),
                           ("minParticles", min_particles, np.int64), ("dimension", dimension, np.int64),
                           ("dx", dx, float)):
            f[name] = np.array([v], dtype=t)
        f["phase"] = np.array([phase.encode()], dtype=f"S{max(len(phase), 1)}")
    tmp.replace(path)
    return path


def droplet_tables(directory) -> list[Path]:
    """The droplet tables of one postProcessing/<name>/<startTime>/ directory, by time index."""
    files = [p for p in Path(directory).glob("droplets_*.h5") if re.fullmatch(r"droplets_\d+\.h5", p.name)]
    return sorted(files, key=lambda p: int(p.stem.split("_")[1]))


def read_droplet_series(path) -> dict[str, np.ndarray]:
    """droplets.dat as columns by name."""
    path = Path(path)
    header = None
    for line in path.read_text().splitlines():
        if line.startswith("# Time"):
            header = line[1:].split()
    if header is None:
        raise InputError("no '# Time' header line", path, "is this a droplets.dat?")
    data = np.loadtxt(path, comments="#", ndmin=2)
    return {name: data[:, k] for k, name in enumerate(header)}


@cli.guard
def main(argv=None) -> int:
    ap = cli.parser("sph4foam.droplets", __doc__, "A summary of the droplets function object's tables.\n\n"
                    "    python -m sph4foam.droplets CASE [--name drops]")
    ap.add_argument("case", help="case directory (postProcessing/<name>/<startTime>/droplets_*.h5)")
    ap.add_argument("--name", default="droplets", help="name of the function object (default droplets)")
    a = ap.parse_args(argv)
    root = Path(a.case) / "postProcessing" / a.name
    starts = sorted(p for p in root.glob("*") if p.is_dir()) if root.is_dir() else []
    if not starts:
        raise InputError("no droplets output", root, "run sphFoam with a droplets function object of that name")
    for start in starts:
        for f in droplet_tables(start):
            t = read_droplet_table(f)
            big = f", largest d {t.diameter.max():.4g} m" if len(t) else ""
            print(f"{f.relative_to(a.case)}: t = {t.time:g}, {len(t)} droplets, {t.n_dismissed} dismissed "
                  f"({t.dismissed_particles} particles){big}, intact length {t.intact_length:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
