"""The command line of verification: `aerolangc verify` (exit 0/1/4, text and JSON verdicts, test
vectors), `aerolangc replay` and `aerolangc FILE --emit smt2`."""

import json

import pytest

from aerolang.cli import main
from aerolang.verify import solvers

PROVED = """MODULE mr
COMPONENT Counter
  OUTPUT a: I32 = 0
  INVARIANT a >= 0 AND a <= 1
  LOOP fast PERIOD 10[ms]
    a = a + 1
  END
  LOOP slow PERIOD 20[ms]
    a = 0
  END
END
"""
VIOLATED = PROVED.replace("INVARIANT a >= 0 AND a <= 1", "INVARIANT a == 0")
UNDECIDED = """MODULE w
COMPONENT C
  OUTPUT y: I32 = 0
  INVARIANT y >= 0
  LOOP l PERIOD 1[s]
    WHILE y < 3
      y = y + 1
    END
  END
END
"""
LIBRARY = """MODULE lib
COMPONENT Blocks
  PROC halve(x: F32@m) -> F32@m
    REQUIRE is_finite(x)
    ENSURE abs(RESULT) <= abs(x)
    RETURN x / 2.0
  END
  PROC twice(x: F32@m) -> F32@m
    ENSURE abs(RESULT) >= abs(x)
    RETURN x * 2.0
  END
END
"""


def write(tmp_path, text, name="p.aero"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_all_proved_exits_0_and_says_how(tmp_path, capsys):
    assert main(["verify", write(tmp_path, PROVED)]) == 0
    out = capsys.readouterr().out
    assert "p.aero:4:3: proved: INVARIANT a >= 0 AND a <= 1 in Counter (k-induction, k = 2" in out


def test_a_violation_exits_1_writes_a_vector_that_replays(tmp_path, capsys):
    path = write(tmp_path, VIOLATED)
    assert main(["verify", path, "--counterexamples", str(tmp_path / "cex")]) == 1
    out = capsys.readouterr().out
    assert "error[E0501]: INVARIANT a == 0 is violated in Counter" in out
    # a is 0 after the first tick (both loops ran) and 1 after the second
    assert "= note: counterexample: 2 steps from the initial state" in out
    (vector,) = (tmp_path / "cex").glob("*.json")
    data = json.loads(vector.read_text())
    assert data["clause"] == "INVARIANT a == 0" and len(data["steps"]) == 2
    assert main(["replay", path, str(vector)]) == 0
    out = capsys.readouterr().out
    assert (
        "step 1: (no INPUTs)\n  a = 0\nstep 2: (no INPUTs)\n  a = 1\n  fails: INVARIANT a == 0"
        in out
    )
    assert "Python --exact and C reach the same state" in out


def test_undecided_exits_4_with_the_reason(tmp_path, capsys):
    assert main(["verify", write(tmp_path, UNDECIDED)]) == 4
    assert "warning[W0501]" in capsys.readouterr().out


def test_json_verdicts(tmp_path, capsys):
    assert main(["verify", write(tmp_path, VIOLATED), "--diagnostics", "json"]) == 1
    (d,) = json.loads(capsys.readouterr().out)
    assert (d["code"], d["line"], d["col"]) == ("E0501", 4, 3)
    assert any(n["message"].startswith("step 1") for n in d["notes"])


def test_proc_on_its_own(tmp_path, capsys):
    path = write(tmp_path, LIBRARY)
    assert main(["verify", path, "--proc", "Blocks.halve"]) == 0
    assert "proved: ENSURE abs(RESULT) <= abs(x)" in capsys.readouterr().out
    # twice overflows to inf for large x, which still has abs >= abs(x); but NaN fails it
    assert main(["verify", path, "--proc", "Blocks.twice"]) == 1
    assert "argument x = nan" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args",
    [["--proc", "Blocks.nothing"], ["--component", "Nope"], ["--timeout", "-1"]],
)
def test_bad_command_line_exits_2(tmp_path, args):
    assert main(["verify", write(tmp_path, LIBRARY), *args]) == 2


def test_emit_smt2_scripts_are_read_by_another_solver(tmp_path, capsys):
    assert main([write(tmp_path, PROVED), "--emit", "smt2"]) == 0
    text = capsys.readouterr().out
    scripts = [s for s in text.split("(reset)\n") if "(check-sat)" in s]
    assert len(scripts) == 2  # base case and step case of the one INVARIANT
    body = lambda s: "\n".join(line for line in s.splitlines() if not line.startswith(";"))  # noqa: E731
    answers = [solvers._external("bitwuzla", body(s), 30, False)[0] for s in scripts]
    # the base case holds; the step case alone does not (it needs k = 2): sat
    assert answers == ["unsat", "sat"]
