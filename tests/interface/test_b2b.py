"""`aerolangc b2b`: the back-to-back run as a user command, on the harness the tests use."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from aerolang import b2b
from aerolang.compiler import compile_source
from aerolang.toolchain import harness

ROOT = Path(__file__).resolve().parents[2]
PROGRAM = b"""MODULE mixed
COMPONENT Filter
  PARAM K: F32 = 0.25
  INPUT u: F32@m
  INPUT n: I32
  OUTPUT y: F32@m = 0
  OUTPUT big: BOOL = FALSE
  STATE count: I32 = 0
  STATE hist: POOL<F64@m, 3>
  LOOP fast PERIOD 10[ms]
    y = y + K * (u - y)
    big = y > 1.0[m]
    count = count + n
  END
  LOOP slow PERIOD 30[ms]
    hist[count % 3] = F64(y)
  END
END
"""


def _run(tmp_path, *args: str) -> subprocess.CompletedProcess:
    source = tmp_path / "mixed.aero"
    source.write_bytes(PROGRAM)
    return subprocess.run(
        [sys.executable, "-m", "aerolang.cli", "b2b", str(source), *args],
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_host_targets_agree_and_say_what_was_compared(tmp_path):
    done = _run(tmp_path, "--steps", "300")
    assert done.returncode == 0, done.stdout + done.stderr
    out = done.stdout
    assert "1 subject(s) (Filter()), 300 steps each (240 moderate, then adversarial" in out
    assert "py      bit-identical to interp" in out and "c       bit-identical to interp" in out
    assert out.rstrip().endswith("b2b: all 3 targets agree")


@pytest.mark.skipif(
    not (shutil.which("arm-none-eabi-gcc") and shutil.which("qemu-system-arm")),
    reason="the Cortex-M toolchain is not installed (make toolchain)",
)
def test_cortexm_targets_agree(tmp_path):
    done = _run(tmp_path, "--steps", "200", "--targets", "py,m3,m4f,m7")
    assert done.returncode == 0, done.stdout + done.stderr
    for target in ("m3", "m4f", "m7"):
        assert f"{target:7s} bit-identical to py" in done.stdout


def test_a_difference_is_found_and_named(monkeypatch, capsys):
    """A target whose trace differs in one bit of one value is reported with the subject, the
    step, the value's name and both numbers, and the command fails."""
    module = compile_source(PROGRAM, "mixed.aero", "c").module
    real = b2b.trace

    def perturbed(target, module, chosen, steps, work):
        lines = real(target, module, chosen, steps, work)
        if target == "py":
            tokens = lines[41].split()
            tokens[0] = format(int(tokens[0], 16) ^ 1, "08x")  # y, one ulp off at step 42
            lines[41] = " ".join(tokens)
        return lines

    monkeypatch.setattr(b2b, "trace", perturbed)
    assert b2b.run(module, ("interp", "py"), 100) == 1
    out = capsys.readouterr().out
    assert "py      DIFFERS from interp: Filter() after step 42, y: interp " in out
    assert "DIFFERENCES FOUND" in out


def test_first_difference_decodes_values():
    module = compile_source(PROGRAM, "mixed.aero", "c").module
    (s,) = harness.subjects(module)
    line = "3f800000 0 00000005 " + " ".join(["0000000000000000"] * 3)
    other = line.replace(" 00000005 ", " fffffffb ")
    diff = b2b.first_difference("c", [s], [line, "end"], [other, "end"])
    assert (diff.step, diff.value, diff.expected, diff.actual) == (0, "count", "5", "-5")
    assert b2b.first_difference("c", [s], [line, "end"], [line, "end"]) is None
    short = b2b.first_difference("c", [s], [line, line, "end"], [line, "end"])
    assert short.value == "<trace length>"


def test_bad_use_and_bad_programs(tmp_path):
    done = _run(tmp_path, "--targets", "py,z80")
    assert done.returncode == 2 and "unknown target z80" in done.stderr
    bad = tmp_path / "bad.aero"
    bad.write_bytes(
        b"MODULE b\nCOMPONENT C\n  INPUT x: F32@m\n  OUTPUT y: F32@s = 0\n  LOOP l PERIOD 1[s]\n    y = x\n  END\nEND\n"
    )
    failed = subprocess.run(
        [sys.executable, "-m", "aerolang.cli", "b2b", str(bad)], capture_output=True, text=True
    )
    assert failed.returncode == 1 and "E0101" in failed.stderr and "Traceback" not in failed.stderr


FAULTY = b"""MODULE faulty
COMPONENT Buffer
  INPUT at: I32
  OUTPUT last: F32 = 0
  STATE cells: POOL<F32, 4>
  STATE n: I32 = 0
  LOOP l PERIOD 10[ms]
    n = n + 1
    IF n > 5
      cells[at] = 1.0
    END
    last = F32(n)
  END
END
"""


def test_a_run_time_error_is_where_the_targets_must_stop_together(tmp_path, monkeypatch, capsys):
    """An out-of-range POOL index outside @EMBEDDED is a run-time error in every engine: the
    targets agree up to it and stop in the same step; one that carried on would differ."""
    module = compile_source(FAULTY, "faulty.aero", "c").module
    assert b2b.run(module, ("interp", "py", "c"), 50) == 0
    out = capsys.readouterr().out
    assert "Buffer() stopped in step 6: line 10: index" in out and "all 3 targets agree" in out
    real = b2b.trace

    def carries_on(target, module, chosen, steps, work):
        lines = real(target, module, chosen, steps, work)
        return [ln for ln in lines if not ln.startswith(b2b.STOPPED)] if target == "py" else lines

    monkeypatch.setattr(b2b, "trace", carries_on)
    assert b2b.run(module, ("interp", "py"), 50) == 1
    assert "py      DIFFERS from interp: Buffer() after step 6, <stopped at run time>" in (
        capsys.readouterr().out
    )


def test_another_seed_is_another_input_stream_that_still_agrees(tmp_path, capsys):
    module = compile_source(PROGRAM, "mixed.aero", "c").module
    assert b2b.run(module, ("py", "c"), 200, seed=7) == 0
    assert "seed 7" in capsys.readouterr().out
    chosen = harness.subjects(module)
    moved = b2b.reseeded(chosen, 7)
    assert b2b.trace("py", module, chosen, 50, tmp_path) != b2b.trace(
        "py", module, moved, 50, tmp_path
    )
