"""sphReport on a synthetic case (no solver run): the figures and numbers it must list, the
self-contained HTML, the Markdown links, and the page as a real browser (headless Chromium)
renders it: not blank, and the figure's known colour on screen."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from faults import expect_ok, run_python
from sph4foam.common.plotting import pyplot

LOG = """Create particles
    kernel          quinticSpline (hByDx 1.0)
Particles: fluid 3196
Time = 0.001
ExecutionTime = 12.5 s  ClockTime = 13 s
functionObject droplets: 17 calls, 16 rows, 0.012 s
Run summary: 1562 steps, 4.99e+06 particle-steps, 2.5 us per particle-step per core (1 threads)
End
"""
DROPLETS = ("# droplets liquid\n# Time\ttimeIndex\tnDroplets\tnDismissed\tdismissedParticles\tvolume\tintactLength\n"
            "0\t0\t1\t0\t0\t1e-6\t0.004\n0.0005\t800\t3\t2\t4\t1e-6\t0.003\n")
RED = (0.85, 0.05, 0.05)


def _figure(path: Path, title: str, colour=RED) -> None:
    """A figure that is one block of a known colour (the browser test looks for it)."""
    plt = pyplot()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 4), dpi=80)
    ax.add_patch(plt.Rectangle((0, 0), 1, 1, color=colour))
    ax.set_title(title)
    fig.savefig(path, metadata={"Title": title})
    plt.close(fig)


def make_case(root: Path) -> Path:
    case = root / "case"
    (case / "postProcessing" / "droplets" / "0").mkdir(parents=True)
    (case / "postProcessing" / "droplets" / "0" / "droplets.dat").write_text(DROPLETS)
    (case / "log.sphFoam").write_text(LOG)
    (case / "postProcessing" / "notes.txt").write_text("a stray file is neither an object nor a utility\n")
    _figure(case / "postProcessing" / "sphSpectrum" / "spectrum.png", "Probe spectrum")
    _figure(case / "postProcessing" / "fragmentationTree" / "tree.png", "Fragmentation tree", (0.1, 0.3, 0.8))
    (case / "postProcessing" / "sphSpectrum" / "peaks.csv").write_text("# peaks\nprobe,f,amplitude\n0,1200.5,0.25\n")
    long = "t,n\n" + "".join(f"{0.1 * k:g},{k * k}\n" for k in range(20))
    (case / "postProcessing" / "fragmentationTree" / "events.csv").write_text(long)
    return case


@pytest.fixture(scope="module")
def reported(tmp_path_factory):
    case = make_case(tmp_path_factory.mktemp("report"))
    res = expect_ok(run_python("report", "-case", str(case), "-title", "Synthetic spray"))
    return case, res


def test_lists_figures_and_numbers(reported):
    case, res = reported
    page = (case / "postProcessing" / "sphReport" / "report.html").read_text()
    assert "2 figures, 2 tables" in res.out and "1 file; in-run" in page, res.tail()
    for rel in ("postProcessing/fragmentationTree/tree.png", "postProcessing/sphSpectrum/spectrum.png"):
        assert rel in page
    # the chain's order: the tree before the spectrum, whatever the alphabet says
    assert page.index("<h2>sphFragmentationTree") < page.index("<h2>sphSpectrum")
    assert "Probe spectrum" in page and "Fragmentation tree" in page           # captions from the PNG titles
    for number in ("1562", "12.5", "3196", "quinticSpline"):                   # the log
        assert f"<td>{number}</td>" in page, number
    # droplets.dat: 2 steps, 3 droplets and 2 dismissed at the last, intact length 0.003 and mean 0.0035
    for number in ("<td>2</td>", "<td>3</td>", "<td>0.003</td>", "<td>0.0035</td>", "17 calls, 16 rows"):
        assert number in page, number
    # the short table whole, the long one summarised: n from 0 to 361, last 361
    assert "<td>1200</td>" in page or "<td>1201</td>" in page
    assert "<tr><td>n</td><td>0</td><td>361</td><td>361</td></tr>" in page
    assert page.count("<figure") == 2


def test_self_contained(reported):
    case, _ = reported
    page = (case / "postProcessing" / "sphReport" / "report.html").read_text()
    srcs = re.findall(r'(?:src|href)="([^"]*)"', page)
    assert srcs and all(s.startswith(("data:image/png;base64,", "#")) for s in srcs), srcs
    assert not re.search(r"https?://", page)


def test_markdown_links_resolve(reported):
    case, _ = reported
    out = case / "postProcessing" / "sphReport"
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", (out / "report.md").read_text())
    assert len(links) == 2
    assert all((out / link).resolve().is_file() and not Path(link).is_absolute() for link in links), links


def test_renders_in_chromium(reported, tmp_path):
    """Headless Chromium (bin/setup installs it) draws the page offline: not blank, the red block shown."""
    case, _ = reported
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    assert browser, "chromium missing: bin/setup installs it"
    shot = tmp_path / "shot.png"
    page = case / "postProcessing" / "sphReport" / "report.html"
    proc = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                           "--disable-dev-shm-usage", "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}",
                           f"--screenshot={shot}", "--window-size=1200,2000", page.resolve().as_uri()],
                          capture_output=True, text=True, timeout=120)
    assert shot.is_file(), proc.stdout + proc.stderr
    from PIL import Image
    img = np.asarray(Image.open(shot).convert("RGB"), dtype=float) / 255
    assert img.shape[:2] == (2000, 1200)
    assert img.std() > 0.05, "a blank screenshot"
    red = (img[..., 0] > 0.7) & (img[..., 1] < 0.2) & (img[..., 2] < 0.2)
    assert red.sum() > 5000, f"the red figure is not on screen ({red.sum()} red pixels)"
