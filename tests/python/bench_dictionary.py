"""Parse-time figures of the dictionary reader (not a test: prints a table).

    python tests/python/bench_dictionary.py [--sizes 10000,20000,40000,80000] [--mb 10]

Writes dictionaries of N entries (flat scalars, vectors, sub-dictionaries, $macros) and a
dictionary of about --mb megabytes, and times `sphFoamDictionary -expand FILE > /dev/null`
on each (best of --repeat runs). Linear parsing shows as a constant time per entry.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sphcase import app, env  # noqa: E402

HEADER = "FoamFile { version 2.0; format ascii; class dictionary; object bench; }\n"


def entries_text(n: int) -> str:
    """n entries: one in four a sub-dictionary of 3 entries, one in eight a macro."""
    lines = [HEADER]
    for i in range(n):
        if i % 4 == 3:
            lines.append(f"d{i} {{ a {i}; b (1 2 {i}); c word{i}; }}\n")
        elif i % 8 == 5:
            lines.append(f"m{i} $s{i - 1};\n" if (i - 1) % 4 == 0 else f"m{i} {i};\n")
        elif i % 2 == 0:
            lines.append(f"s{i} {i}.5e-3;\n")
        else:
            lines.append(f"v{i} ({i} -9.81 0);\n")
    return "".join(lines)


def time_expand(path: Path, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([str(app("sphFoamDictionary")), "-expand", str(path)], check=True,
                       stdout=subprocess.DEVNULL, env=env(1))
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", default="10000,20000,40000,80000")
    p.add_argument("--mb", type=float, default=10)
    p.add_argument("--repeat", type=int, default=1)
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        cases = [(f"{int(n)} entries", int(n)) for n in args.sizes.split(",") if n]
        if args.mb > 0:
            per_entry = len(entries_text(1000)) / 1000
            cases.append((f"{args.mb:g} MB", int(args.mb * 1e6 / per_entry)))
        print(f"{'input':>14} {'entries':>9} {'bytes':>10} {'seconds':>8} {'us/entry':>9}")
        for name, n in cases:
            path = Path(tmp) / f"dict{n}"
            path.write_text(entries_text(n))
            t = time_expand(path, args.repeat)
            print(f"{name:>14} {n:>9} {path.stat().st_size:>10} {t:>8.2f} {1e6 * t / n:>9.1f}",
                  flush=True)


if __name__ == "__main__":
    main()
