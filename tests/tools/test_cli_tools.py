"""`aerolangc units`, `check -` (standard input) and `check -v`."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def run(*args: str, stdin: bytes | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "aerolang.cli", *args],
        capture_output=True,
        input=stdin,
        cwd=ROOT,
        timeout=120,
    )


def test_units_lists_every_atom_with_exact_scales():
    r = run("units")
    assert r.returncode == 0
    rows = {line.split()[0]: line.split()[1:] for line in r.stdout.decode().splitlines()[1:]}
    assert rows["kt"] == ["m/s", "463/900", "no"]
    assert rows["deg"] == ["1", "pi/180", "no"]
    assert rows["N"] == ["kg*m/s^2", "1", "yes"]


def test_units_reads_prefixes_and_dimensions():
    r = run("units", "kN")
    assert r.returncode == 0 and r.stdout.decode().splitlines()[1].split()[:3] == [
        "kN",
        "kg*m/s^2",
        "1000",
    ]
    by_dimension = run("units", "m/s").stdout.decode().splitlines()[1:]
    assert [line.split()[0] for line in by_dimension] == ["kt"]


def test_units_unknown_exits_1_with_a_reason():
    r = run("units", "furlong")
    assert r.returncode == 1 and b"unknown unit 'furlong'" in r.stderr


def test_check_reads_standard_input():
    good = (ROOT / "examples" / "pitch.aero").read_bytes()
    assert run("check", "-", stdin=good).returncode == 0
    bad = (ROOT / "tests" / "core" / "diagnostics" / "E0102.aero").read_bytes()
    r = run("check", "-", stdin=bad)
    assert r.returncode == 1 and r.stderr.decode().startswith("<stdin>:7:11: error[E0102]")


def test_check_verbose_says_what_was_checked():
    r = run("check", "-v", "examples/multirate.aero")
    assert r.returncode == 0
    said = r.stderr.decode()
    assert "examples/multirate.aero: module" in said and "no errors" in said
    assert run("check", "examples/multirate.aero").stderr == b""
