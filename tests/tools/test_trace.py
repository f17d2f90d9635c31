"""Trace comments: each generated statement, in Python and C, names the source file (as given on
the command line, escaped for the target) and line it comes from; `--emit trace` is the line map
read back from them."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def run(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "aerolang.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


@pytest.mark.parametrize("target, generated", [("py", "pitch.py"), ("c", "pitch.c")])
def test_every_loop_statement_is_traced(tmp_path, target, generated):
    assert run("examples/pitch.aero", "--target", target, "-o", str(tmp_path)).returncode == 0
    text = (tmp_path / generated).read_text().splitlines()
    trace = json.loads(run("examples/pitch.aero", "--emit", "trace", "--target", target).stdout)
    assert trace["source"] == "examples/pitch.aero" and trace["target"] == target
    sources = {int(line) for line in trace["by_source_line"]}
    assert {19, 23, 24, 25} <= sources  # the PROC's RETURN and the LOOP's three statements
    ((file, line),) = trace["by_source_line"]["23"]
    assert file == generated and "pitch_ref - self" in text[line - 1].replace("->", ".")
    marker = "# pitch.aero:23" if target == "py" else "/* pitch.aero:23 */"
    assert text[line - 1].endswith(marker)


def test_trace_paths_are_escaped_for_each_target(tmp_path):
    """A file name that would end a C comment or a Python line is spelled harmlessly."""
    hostile = tmp_path / "dir" / "b\n*\\c.aero"
    hostile.parent.mkdir(parents=True, exist_ok=True)
    hostile.write_text((ROOT / "examples" / "pitch.aero").read_text())
    for target in ("py", "c"):
        out = tmp_path / f"out-{target}"
        r = run(
            str(hostile.relative_to(tmp_path)), "--target", target, "-o", str(out), cwd=tmp_path
        )
        assert r.returncode == 0, r.stderr
    c_text = (tmp_path / "out-c" / "pitch.c").read_text()
    assert "/* b\\x0a*\\x5cc.aero:23 */" in c_text
    py_text = (tmp_path / "out-py" / "pitch.py").read_text()
    assert "# b\\x0a*\\\\c.aero:23" in py_text
    compile(py_text, "pitch.py", "exec")


def test_output_is_identical_across_working_directories(tmp_path):
    outputs = []
    for where in ("one", "two"):
        checkout = tmp_path / where
        (checkout / "examples").mkdir(parents=True)
        (checkout / "examples" / "pitch.aero").write_bytes(
            (ROOT / "examples" / "pitch.aero").read_bytes()
        )
        for target in ("py", "c"):
            assert (
                run("examples/pitch.aero", "--target", target, "-o", "out", cwd=checkout).returncode
                == 0
            )
        outputs.append({p.name: p.read_bytes() for p in sorted((checkout / "out").iterdir())})
    assert outputs[0] == outputs[1]


def test_emit_trace_needs_a_code_target():
    r = run("examples/pitch.aero", "--emit", "trace")
    assert r.returncode == 2 and "--emit trace needs --target py or c" in r.stderr
