"""The aerolangc command line: exit codes, diagnostic formats, no traceback for any input."""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DIAG = Path(__file__).parent / "diagnostics"


def run(*args, input_file: Path | None = None):
    return subprocess.run(
        [sys.executable, "-m", "aerolang.cli", *args], capture_output=True, text=True, cwd=ROOT
    )


def test_check_ok_exits_0():
    r = run("check", "examples/pitch.aero")
    assert r.returncode == 0 and r.stderr == ""


def test_errors_exit_1_with_rustc_style_text():
    r = run("check", str(DIAG / "E0100.aero"))
    assert r.returncode == 1
    first = r.stderr.splitlines()[0]
    assert first.endswith(
        "E0100.aero:8:18: error[E0100]: unit mismatch: kg is not compatible with m/s^2"
    )
    assert (
        " |     FORCE = MASS + ACCEL" in r.stderr
        and "= note: 'MASS' is declared F32@kg" in r.stderr
    )
    assert "Traceback" not in r.stderr


def test_json_diagnostics():
    r = run("check", str(DIAG / "E0102.aero"), "--diagnostics", "json")
    assert r.returncode == 1
    (d,) = json.loads(r.stdout)
    assert d["code"] == "E0102" and (d["line"], d["col"]) == (7, 11)
    assert d["end"] == {"line": 7, "col": 18}
    assert any(n["kind"] == "help" and "TO" in n["message"] for n in d["notes"])


def test_text_output_stops_after_the_first_hundred(tmp_path):
    from aerolang.cli import MAX_SHOWN

    src = tmp_path / "many.aero"
    src.write_text(
        "MODULE m\nCOMPONENT C\n INPUT x: F32@m\n OUTPUT y: F32@s = 0\n LOOP l PERIOD 1[s]\n"
        + "  y = x\n" * (MAX_SHOWN + 5)
        + " END\nEND\n"
    )
    r = run("check", str(src))
    assert r.returncode == 1 and r.stderr.count("error[E0101]") == MAX_SHOWN
    assert "... 5 more not shown" in r.stderr and r.stderr.rstrip().endswith(
        f"{MAX_SHOWN + 5} errors in {src}"
    )
    assert len(json.loads(run("check", str(src), "--diagnostics", "json").stdout)) == MAX_SHOWN + 5


def test_bad_usage_exits_2():
    assert run().returncode == 2
    assert run("examples/pitch.aero").returncode == 2  # neither --target nor --emit
    assert run("--target", "py", "examples/pitch.aero").returncode == 2  # no -o
    assert run("check", "does/not/exist.aero").returncode == 2


def test_version_and_help():
    assert run("--version").stdout.startswith("aerolangc ")
    helptext = run("--help").stdout
    assert "examples:" in helptext and "--target" in helptext


def test_emit_ir_is_deterministic():
    a = run("examples/conversions.aero", "--emit", "ir")
    b = run("examples/conversions.aero", "--emit", "ir")
    assert a.returncode == 0 and a.stdout == b.stdout and a.stdout.startswith("module conversions")


def test_binary_garbage_gets_a_diagnostic(tmp_path):
    bad = tmp_path / "bad.aero"
    bad.write_bytes(bytes(range(256)) * 4)
    r = run("check", str(bad))
    assert r.returncode == 1 and "error[E0002]" in r.stderr and "Traceback" not in r.stderr


def test_internal_error_is_reported_at_the_statement_with_exit_3(tmp_path):
    """A compiler bug (simulated by breaking a built-in's typing rule) gives exit 3 and the place."""
    script = tmp_path / "broken.py"
    script.write_text(
        "import sys\n"
        "import aerolang.ir.builtins as b\n"
        "def broken(*args, **kwargs):\n"
        "    raise KeyError('simulated bug')\n"
        "b.result_type = broken\n"
        "from aerolang.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n"
    )
    r = subprocess.run(
        [sys.executable, str(script), "check", str(ROOT / "examples" / "pitch.aero")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 3
    assert (
        "pitch.aero:19:5: internal compiler error: KeyError" in r.stderr
        and "Traceback" not in r.stderr
    )


def test_unwritable_output_directory_is_bad_usage(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    r = run("examples/pitch.aero", "--target", "py", "-o", str(blocker / "out"))
    assert r.returncode == 2 and "cannot write to" in r.stderr and "Traceback" not in r.stderr
