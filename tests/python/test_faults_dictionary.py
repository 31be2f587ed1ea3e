"""Fault injection into the dictionary reader (issue 11, classes 5 and 9).

Every bad dictionary must stop sphSetParticles and sphFoamDictionary with a FOAM FATAL
error naming the file and the entry or line, with no signal and no earlier file changed:

  - unbounded recursion: 10 000 nested braces or brackets, deep ${${...}}, an #include
    chain longer than the limit, files that include each other, a macro naming its own
    entry, dictionaries copied by macros into ever deeper ones
  - numbers that do not fit their type (1e999, -1e999, nan, inf, 1e30 or 3.5 as an int)
    in the entries of the hydrostatic test case, reported at the entry that holds them
  - broken text: unterminated { " /*, a missing ';', a NUL byte, invalid UTF-8, an empty
    file, a directory or a broken symbolic link where a file should be

Parse time is linear (tests/python/bench_dictionary.py prints the figures); here a 100 000
entry dictionary is only checked for being read right, with a generous timeout.
"""

from __future__ import annotations

import os

import pytest

from faults import assert_unchanged, expect_fatal, expect_ok, run_app, run_cmd, snapshot
from sphcase import CASES, app, copy_case

HEADER = "FoamFile { version 2.0; format ascii; class dictionary; object test; }\n"
DEEP = 10000
SETUP = "system/sphSetParticlesDict"


@pytest.fixture
def case(tmp_path):
    return copy_case(CASES / "hydrostatic", tmp_path / "hydrostatic")


def run_tool(tool: str, case, rel: str = SETUP):
    """sphSetParticles on the case, or sphFoamDictionary -expand on its file 'rel'."""
    if tool == "sphSetParticles":
        return run_app("sphSetParticles", case, timeout=60)
    return run_cmd([app("sphFoamDictionary"), "-expand", case / rel], timeout=60)


def check_fatal(tool, case, *needles, rel=SETUP):
    """The fault's run: FOAM FATAL naming the needles, no crash, no file changed."""
    before = snapshot(case)
    res = expect_fatal(run_tool(tool, case, rel), *needles)
    assert_unchanged(case, before)
    return res


# * * * * * * * * * * * * * * * * Unbounded recursion * * * * * * * * * * * * * * * * //

def deep_braces(system):
    (system / "sphSetParticlesDict.test").write_text(
        "".join(f"k{i} {{ " for i in range(DEEP)) + "x 1;" + " }" * DEEP + "\n")
    return ["sphSetParticlesDict.test", "nested more than 128 levels", "(opened at line 1)"]


def deep_brackets(system):
    (system / "sphSetParticlesDict.test").write_text("a " + "(" * DEEP + "1" + ")" * DEEP + ";\n")
    return ["sphSetParticlesDict.test", "nested more than 128 levels", "entry 'a'", "line 1"]


def deep_macro_braces(system):
    (system / "sphSetParticlesDict.test").write_text("a " + "${" * DEEP + "x" + "}" * DEEP + ";\n")
    return ["sphSetParticlesDict.test", "nested more than 128 levels", "line 1"]


def include_chain(system):
    n = 100
    (system / "sphSetParticlesDict.test").write_text('#include "chain0"\n')
    for i in range(n):
        (system / f"chain{i}").write_text(HEADER + f'#include "chain{i + 1}"\n')
    (system / f"chain{n}").write_text("x 1;\n")
    return ["#include nested more than 64 levels", "chain63", "line 2"]


def mutual_includes(system):
    (system / "sphSetParticlesDict.test").write_text('#include "ping"\n')
    (system / "ping").write_text(HEADER + '#include "pong"\n')
    (system / "pong").write_text(HEADER + '#include "ping"\n')
    return ["a file includes itself", "ping", "pong", "line 2"]


def self_include_in_dict(system):
    (system / "sphSetParticlesDict.test").write_text('again { #include "sphSetParticlesDict.test" }\n')
    return ["a file includes itself", "sphSetParticlesDict.test", "line 1"]


def self_macro(system):
    (system / "sphSetParticlesDict.test").write_text("loop $loop;\n")
    return ["sphSetParticlesDict.test", "undefined macro $loop", "line 1"]


def self_macro_dict(system):
    (system / "sphSetParticlesDict.test").write_text("loop { $loop; }\n")
    return ["sphSetParticlesDict.test", "undefined variable $loop", "line 1"]


def deepening_copies(system):
    lines = ["d0 { x 1; }"] + [f"d{i} {{ y $d{i - 1}; }}" for i in range(1, 200)]
    (system / "sphSetParticlesDict.test").write_text("\n".join(lines) + "\n")
    return ["sphSetParticlesDict.test", "nested more than 128 levels", "Dictionary copied by $d"]


RECURSION = [deep_braces, deep_brackets, deep_macro_braces, include_chain, mutual_includes,
             self_include_in_dict, self_macro, self_macro_dict, deepening_copies]


@pytest.mark.parametrize("tool", ["sphSetParticles", "sphFoamDictionary"])
@pytest.mark.parametrize("fault", RECURSION, ids=lambda f: f.__name__)
def test_unbounded_recursion_is_fatal(case, tool, fault):
    needles = fault(case / "system")
    check_fatal(tool, case, *needles)


# * * * * * * * * * * * * * * * Numbers out of range  * * * * * * * * * * * * * * * * //

# (file, text in the file, replacement, the entry's scoped name in the message, cause)
OUT_OF_RANGE = [
    (SETUP, "dx              0.005;", "dx 1e999;", "sphSetParticlesDict.dx", "out of range"),
    (SETUP, "dx              0.005;", "dx -1e999;", "sphSetParticlesDict.dx", "out of range"),
    (SETUP, "dx              0.005;", "dx nan;", "sphSetParticlesDict.dx", "expected scalar"),
    (SETUP, "dx              0.005;", "dx inf;", "sphSetParticlesDict.dx", "expected scalar"),
    (SETUP, "origin          (0 0 0);", "origin (0 1e999 0);", "sphSetParticlesDict.origin",
     "out of range"),
    (SETUP, "min         (-0.03 -0.03 0);", "min (-0.03 -1e400 0);",
     "sphSetParticlesDict.domain.min", "out of range"),
    (SETUP, "surfaceLevel    0.2;", "surfaceLevel 2e308;", "fluids.water.surfaceLevel",
     "out of range"),
    (SETUP, "boundary    noSlip;", "boundary noSlip; layers 1e30;", "walls.tank.layers",
     "expected int"),
    (SETUP, "boundary    noSlip;", "boundary noSlip; layers 3.5;", "walls.tank.layers",
     "expected int"),
    (SETUP, "boundary    noSlip;", "boundary noSlip; layers 99999999999999999999;",
     "walls.tank.layers", "expected int"),
    ("constant/phaseProperties", "rho0        1000;", "rho0 1e999;", "phaseProperties.water.rho0",
     "out of range"),
    ("constant/phaseProperties", "c           20;", "c -1e999;", "phaseProperties.water.c",
     "out of range"),
    ("constant/phaseProperties", "nu          1e-6;", "nu nan;", "phaseProperties.water.nu",
     "expected scalar"),
    ("constant/g", "value           (0 -9.81 0);", "value (0 -1e999 0);", "g.value", "out of range"),
    ("system/controlDict", "endTime         0.5;", "endTime 1e999;", "controlDict.endTime",
     "out of range"),
    ("system/controlDict", "writeInterval   0.1;", "writeInterval 1e999;",
     "controlDict.writeInterval", "out of range"),
    ("system/controlDict", "deltaT          1e-3;", "deltaT -1e999;", "controlDict.deltaT",
     "out of range"),
    ("system/sphSchemes", "hByDx           1;", "hByDx 1e999;", "sphSchemes.hByDx", "out of range"),
]


@pytest.mark.parametrize("rel,old,new,entry,cause", OUT_OF_RANGE,
                         ids=[r[3] + "=" + r[2].rsplit("; ", 1)[-1].split(None, 1)[1].rstrip(";")
                              .replace(" ", "_") for r in OUT_OF_RANGE])
def test_number_out_of_range_names_its_entry(case, rel, old, new, entry, cause):
    path = case / rel
    text = path.read_text()
    assert old in text, f"{old!r} not in {rel}"
    path.write_text(text.replace(old, new, 1))
    line = text[:text.index(old)].count("\n") + 1
    res = check_fatal("sphSetParticles", case, path.name, entry, f"at line {line}", cause)
    if "layers" not in entry:
        assert "layers" not in res.out, f"the message names another entry\n{res.tail()}"


def test_derived_wall_thickness_names_what_it_comes_from(case):
    """The default 'layers' comes from dx and hByDx: when R/dx is no usable number (h = hByDx*dx
    overflows), the message names hByDx and dx, not a walls.tank.layers the case does not have
    (the model stops on the infinite support before the fill derives a layer count)."""
    for rel, old, new in [(SETUP, "dx              0.005;", "dx              1e300;"),
                          ("system/sphSchemes", "hByDx           1;", "hByDx           1e300;")]:
        path = case / rel
        path.write_text(path.read_text().replace(old, new, 1))
    res = check_fatal("sphSetParticles", case, "sphSchemes.hByDx", "kernel support of inf", "dx in system/")
    assert "layers" not in res.out, res.tail()


def test_number_of_subdomains_must_be_an_integer(case):
    (case / "system" / "decomposeParDict").write_text(
        HEADER + "numberOfSubdomains 3.5;\nmethod simple;\ncoeffs { n (3 1 1); }\n")
    expect_ok(run_app("sphSetParticles", case, timeout=60))
    before = snapshot(case)
    expect_fatal(run_app("sphDecomposePar", case, timeout=60), "decomposeParDict.numberOfSubdomains",
                 "line 2", "expected int")
    assert_unchanged(case, before)


# * * * * * * * * * * * * * * * * * Broken text * * * * * * * * * * * * * * * * * * //

def edit(old, new, rel=SETUP):
    def apply(case):
        path = case / rel
        text = path.read_bytes()
        assert old in text
        path.write_bytes(text.replace(old, new, 1))
    return apply


def replace_by(kind, rel=SETUP):
    def apply(case):
        path = case / rel
        path.unlink()
        if kind == "directory":
            path.mkdir()
        else:
            os.symlink(case / "nowhere", path)
    return apply


def include_of(kind):
    def apply(case):
        (case / "system" / "sphSetParticlesDict.test").write_text('#include "part"\n')
        if kind == "directory":
            (case / "system" / "part").mkdir()
        else:
            os.symlink(case / "nowhere", case / "system" / "part")
    return apply


def empty_file(case):
    (case / SETUP).write_text("")


# Faults of syntax are fatal for any reader (sphFoamDictionary -expand); faults of content
# only where a value is converted (sphFoamDictionary -entry dx -type scalar)
CONVERT_DX = ["-entry", "dx", "-type", "scalar"]

# (id, fault, needles, sphFoamDictionary's options)
BROKEN = [
    ("unclosed-brace", edit(b"max (0.1 0.2 0); }\n    }\n", b"max (0.1 0.2 0); }\n"),
     ["sphSetParticlesDict", "is not closed", "line 36"], ["-expand"]),
    ("stray-brace", edit(b"dimension       2;", b"dimension       2; }"),
     ["sphSetParticlesDict", "Unexpected '}'", "line 15"], ["-expand"]),
    ("unclosed-string", edit(b'location    "system";', b'location    "system;'),
     ["sphSetParticlesDict", "while reading string", "line 9"], ["-expand"]),
    ("unclosed-comment", edit(b"// 20 x 40 particles", b"/* 20 x 40 particles"),
     ["sphSetParticlesDict", "Unterminated comment", "line 14"], ["-expand"]),
    ("unclosed-verbatim", edit(b"dimension       2;", b"code #{ x = 1;"),
     ["sphSetParticlesDict", "Unterminated verbatim", "line 15"], ["-expand"]),
    ("imbalanced-brackets", edit(b"origin          (0 0 0);", b"origin          (0 0 0};"),
     ["sphSetParticlesDict.origin", "Imbalanced brackets", "line 17"], ["-expand"]),
    ("bad-number", edit(b"dx              0.005;", b"dx              0.0.5;"),
     ["sphSetParticlesDict", "Bad number '0.0.5'", "line 16"], ["-expand"]),
    ("nul-byte", edit(b"dx              0.005;", b"dx              0.0\x0005;"),
     ["sphSetParticlesDict", "NUL byte", "line 16"], ["-expand"]),
    ("nul-in-comment", edit(b"// 20 x 40", b"// 20 \x00x 40"),
     ["sphSetParticlesDict", "NUL byte", "line 14"], ["-expand"]),
    ("invalid-utf8-keyword", edit(b"dimension       2;", b"dimensi\xffn       2;"),
     ["sphSetParticlesDict", "Invalid UTF-8 byte 0xff", "line 15"], ["-expand"]),
    ("invalid-utf8-string", edit(b'location    "system";', b'location    "sys\xc3tem";'),
     ["sphSetParticlesDict", "Invalid UTF-8 byte 0xc3", "line 9"], ["-expand"]),
    ("directory-as-file", replace_by("directory"), ["sphSetParticlesDict", "is a directory"],
     ["-expand"]),
    ("broken-symlink", replace_by("symlink"), ["sphSetParticlesDict", "broken symbolic link"],
     ["-expand"]),
    ("include-a-directory", include_of("directory"), ["part", "is a directory", "line 1"],
     ["-expand"]),
    ("include-a-broken-symlink", include_of("symlink"), ["part", "broken symbolic link", "line 1"],
     ["-expand"]),
    ("missing-semicolon", edit(b"dx              0.005;", b"dx              0.005"),
     ["sphSetParticlesDict.dx", "excess tokens", "line 16"], CONVERT_DX),
    ("empty-file", empty_file, ["sphSetParticlesDict", "not found", "line 1"], CONVERT_DX),
]


@pytest.mark.parametrize("tool", ["sphSetParticles", "sphFoamDictionary"])
@pytest.mark.parametrize("fault,needles,options", [b[1:] for b in BROKEN], ids=[b[0] for b in BROKEN])
def test_broken_dictionary_is_fatal(case, tool, fault, needles, options):
    fault(case)
    before = snapshot(case)
    if tool == "sphSetParticles":
        res = run_app("sphSetParticles", case, timeout=60)
    else:
        res = run_cmd([app("sphFoamDictionary"), *options, case / SETUP], timeout=60)
    expect_fatal(res, *needles)
    assert_unchanged(case, before)


def test_latin1_comment_is_still_read(case):
    """Invalid UTF-8 only in a comment is not an error (comments are skipped, as OpenFOAM)."""
    path = case / SETUP
    path.write_bytes(path.read_bytes().replace(b"// 20 x 40", b"// 20 \xb0 x 40"))
    res = expect_ok(run_cmd([app("sphFoamDictionary"), "-entry", "dx", "-value", path]))
    assert res.out.strip() == "0.005"


# * * * * * * * * * * * * * * * * * Large input * * * * * * * * * * * * * * * * * * //

def test_100k_entries_are_read_right(tmp_path):
    n = 100_000
    lines = [HEADER]
    for i in range(n):
        lines.append(f"d{i} {{ a {i}; }}\n" if i % 4 == 3 else f"s{i} {i}.5;\n")
    lines.append(f"m $s{n - 2};\ns0 -1;\n")   # a macro of a late entry; a duplicate replaces
    path = tmp_path / "big"
    path.write_text("".join(lines))
    last = expect_ok(run_cmd([app("sphFoamDictionary"), "-entry", f"d{n - 1}.a", "-value", path],
                             timeout=120))
    assert last.out.strip() == str(n - 1)
    macro = expect_ok(run_cmd([app("sphFoamDictionary"), "-entry", "m", "-value", path], timeout=120))
    assert macro.out.strip() == f"{n - 2}.5"
    keys = expect_ok(run_cmd([app("sphFoamDictionary"), "-keywords", path], timeout=120)).out.split()
    assert len(keys) == n + 2 and keys[1] == "s0" and keys[-1] == "m"
    first = expect_ok(run_cmd([app("sphFoamDictionary"), "-entry", "s0", "-value", path], timeout=120))
    assert first.out.strip() == "-1"


def test_nesting_at_the_limit_is_read(tmp_path):
    """128 levels of braces and of brackets (the limit) are read: the bound rejects only deeper."""
    depth = 128
    path = tmp_path / "deep"
    path.write_text(HEADER + "".join(f"k{i} {{ " for i in range(depth)) + "x 1;" + " }" * depth
                    + "\nb " + "(" * 128 + "1" + ")" * 128 + ";\n")
    key = ".".join(f"k{i}" for i in range(depth)) + ".x"
    res = expect_ok(run_cmd([app("sphFoamDictionary"), "-entry", key, "-value", path]))
    assert res.out.strip() == "1"
