"""The shared command-line layer (sph4foam/common/cli.py): -case, -time, -latestTime."""
import math

import pytest

from sph4foam.common import cli


def _args(argv):
    ap = cli.parser("sph4foam.test", "test")
    cli.add_case_options(ap)
    cli.add_time_options(ap)
    return ap.parse_args(argv)


TIMES = [(0.0, "0"), (0.1, "0.1"), (0.2, "0.2"), (0.30000000000000004, "0.3")]


@pytest.mark.parametrize("argv, names", [
    ([], ["0", "0.1", "0.2", "0.3"]),
    (["-latestTime"], ["0.3"]),
    (["-time", "0.1"], ["0.1"]),
    (["-time", "0.1:0.2"], ["0.1", "0.2"]),
    (["-time", ":0.1,0.3"], ["0", "0.1", "0.3"]),   # 0.3 matches 0.30000000000000004
    (["-time", "0.2:"], ["0.2", "0.3"]),
])
def test_select_times(argv, names):
    assert [n for _, n in cli.select_times(TIMES, _args(argv))] == names


def test_case_default_and_bad_time():
    assert str(_args([]).case) == "."
    assert cli.parse_time_ranges(":1") == [(-math.inf, 1.0)]
    with pytest.raises(cli.InputError, match="not a time"):
        cli.select_times(TIMES, _args(["-time", "soon"]))
    with pytest.raises(cli.InputError, match="no times selected.*0, 0.1"):
        cli.select_times(TIMES, _args(["-time", "5"]), where="case")
    with pytest.raises(SystemExit):                       # -time and -latestTime exclude each other
        _args(["-time", "0.1", "-latestTime"])


def test_progress_passes_items_through():
    assert list(cli.progress(iter([1, 2, 3]), "x")) == [1, 2, 3]


@pytest.mark.parametrize("text, v", [("(0 0 1)", (0.0, 0.0, 1.0)), ("1,0,0", (1.0, 0.0, 0.0)), (" ( 1 2.5 -3 ) ", (1.0, 2.5, -3.0))])
def test_vector_option(text, v):
    assert cli.vector(text) == v


@pytest.mark.parametrize("text", ["(0 0)", "1,0", "(a b c)", ""])
def test_bad_vector_option(text):
    with pytest.raises(Exception, match="3 numbers"):
        cli.vector(text)
