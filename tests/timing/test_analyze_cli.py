"""`aerolangc analyze` end to end: the report, JSON, E0510 in both readings, E0511, bad command
lines and programs that do not compile for C."""

import json
from fractions import Fraction
from pathlib import Path

import pytest

from aerolang.cli import main
from aerolang.compiler import compile_source
from aerolang.timing import analyze

ROOT = Path(__file__).resolve().parents[2]
PROGRAMS = Path(__file__).resolve().parent / "programs"
LOOP_KEYS = {
    "name",
    "period_s",
    "wcet_cycles",
    "wcet_instructions",
    "wcet_s",
    "stack_bytes",
    "response_time_s",
    "utilisation",
}
COMPONENT_KEYS = {
    "component",
    "base_tick_s",
    "utilisation",
    "liu_layland_bound",
    "schedulable",
    "busiest_tick",
    "loops",
}


def run(capsys, *argv):
    code = main(["analyze", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def test_text_report(toolchain, capsys):
    code, out, err = run(
        capsys, ROOT / "examples" / "multirate.aero", "--cpu", "cortex-m4f", "--clock", "168MHz"
    )
    assert code == 0, err
    assert "cost model:" in out and "upper end of every range" in out
    assert "(a) generated executive: busiest tick 0 runs inner, outer" in out
    assert "Liu-Layland" in out and "warning:" in out and "do not carry over" in out


def test_json_has_every_figure(toolchain, capsys):
    code, out, err = run(
        capsys,
        ROOT / "examples" / "multirate.aero",
        "--cpu",
        "cortex-m7",
        "--clock",
        "480MHz",
        "--json",
        "--measure",
    )
    assert code == 0, err
    report = json.loads(out)
    assert report["cpu"] == "cortex-m7" and report["clock_hz"] == 480e6 and report["model"]
    (comp,) = report["components"]
    assert COMPONENT_KEYS <= set(comp)
    assert comp["base_tick_s"] == pytest.approx(0.01)
    assert comp["busiest_tick"]["tick"] == 0 and comp["busiest_tick"]["loops"] == ["inner", "outer"]
    for loop in comp["loops"]:
        assert LOOP_KEYS | {"measured_instructions"} <= set(loop)
        assert loop["wcet_instructions"] >= loop["measured_instructions"] > 0
        assert loop["wcet_s"] == pytest.approx(loop["wcet_cycles"] / 480e6)
        assert loop["utilisation"] == pytest.approx(loop["wcet_s"] / loop["period_s"])
    assert comp["utilisation"] == pytest.approx(sum(lp["utilisation"] for lp in comp["loops"]))
    assert comp["liu_layland_bound"] == pytest.approx(2 * (2**0.5 - 1))


def _bounds(cpu):
    result = compile_source((PROGRAMS / "two_rates.aero").read_bytes(), "two_rates.aero", "c")
    timing = analyze.analyze_module(result.module, cpu, Fraction(10**9))
    (comp,) = timing.components
    return comp


def test_overloaded_executive_is_E0510_rms_reading_passes(toolchain, capsys):
    comp = _bounds("cortex-m4f")
    busiest = analyze.figures(comp, Fraction(10**9)).busiest.cycles
    # a clock at which the busiest tick needs 1.25 base ticks of 1 ms; the 10 ms loop alone
    # still fits, so one RMS task per loop would meet every deadline
    clock = int(busiest * 1000 / 1.25)
    code, out, err = run(
        capsys, PROGRAMS / "two_rates.aero", "--cpu", "cortex-m4f", "--clock", f"{clock}Hz"
    )
    assert code == 1
    assert "error[E0510]" in err and "overloads the processor: at tick 0 it runs fast, slow" in err
    assert "two_rates.aero:6:11" in err  # the component
    assert "OVERLOADS" in out
    code, out, err = run(
        capsys,
        PROGRAMS / "two_rates.aero",
        "--cpu",
        "cortex-m4f",
        "--clock",
        f"{clock}Hz",
        "--schedule",
        "rms",
        "--json",
    )
    assert code == 0, err
    (c,) = json.loads(out)["components"]
    assert (
        c["schedulable"] is True
        and c["rms_schedulable"] is True
        and c["executive_schedulable"] is False
    )


def test_rms_overload_is_E0510_with_schedule_rms(toolchain, capsys):
    comp = _bounds("cortex-m3")
    fast, _slow = comp.loops
    # the fast loop alone takes 1.5 of its period: no reading can meet it
    clock = int(fast.bound.cycles * 1000 / 1.5)
    code, _out, err = run(
        capsys,
        PROGRAMS / "two_rates.aero",
        "--cpu",
        "cortex-m3",
        "--clock",
        f"{clock}Hz",
        "--schedule",
        "rms",
    )
    assert code == 1
    assert "LOOP fast misses its deadline under rate-monotonic scheduling" in err
    assert "two_rates.aero:13:8" in err


@pytest.mark.parametrize(
    "program, line, what",
    [
        ("while_loop.aero", 11, "a WHILE has no bound"),
        ("input_for.aero", 10, "the bounds of this FOR are not known"),
    ],
)
def test_unbounded_loop_is_E0511(toolchain, capsys, program, line, what):
    code, _out, err = run(capsys, PROGRAMS / program, "--cpu", "cortex-m4f", "--clock", "168MHz")
    assert code == 1
    assert f"{program}:{line}:5: error[E0511]" in err and what in err
    assert "machine loop at 0x" in err


def test_unbounded_loop_json_diagnostics(toolchain, capsys):
    code, _out, err = run(
        capsys,
        PROGRAMS / "while_loop.aero",
        "--cpu",
        "cortex-m7",
        "--clock",
        "480MHz",
        "--diagnostics",
        "json",
    )
    assert code == 1
    (diag,) = json.loads(err)
    assert diag["code"] == "E0511" and diag["line"] == 11


def test_clamped_for_is_bounded_by_the_interval(toolchain, capsys):
    code, out, err = run(
        capsys,
        PROGRAMS / "clamped_for.aero",
        "--cpu",
        "cortex-m4f",
        "--clock",
        "168MHz",
        "--json",
        "--measure",
    )
    assert code == 0, err
    (loop,) = json.loads(out)["components"][0]["loops"]
    assert loop["wcet_instructions"] >= loop["measured_instructions"]


def test_not_c_is_reported(capsys):
    code, _out, err = run(
        capsys, PROGRAMS / "uses_list.aero", "--cpu", "cortex-m4f", "--clock", "168MHz"
    )
    assert code == 1 and "error[E0400]" in err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--cpu", "cortex-m9", "--clock", "1MHz"], "invalid choice: 'cortex-m9'"),
        (["--cpu", "cortex-m4f", "--clock", "fast"], "--clock: bad clock 'fast'"),
        (["--cpu", "cortex-m4f", "--clock", "0MHz"], "must be positive"),
        (["--cpu", "cortex-m4f", "--clock", "1MHz", "--wait-states", "-1"], "--wait-states"),
        (["--cpu", "cortex-m7", "--clock", "1MHz", "--wait-states", "2"], "TCM"),
        (["--clock", "1MHz"], "--cpu"),
    ],
)
def test_bad_command_line_is_exit_2(capsys, argv, message):
    code = main(["analyze", str(ROOT / "examples" / "pitch.aero"), *argv])
    assert code == 2
    assert message in capsys.readouterr().err


def test_missing_file_is_exit_2(capsys):
    code, _out, err = run(capsys, "no/such/file.aero", "--cpu", "cortex-m4f", "--clock", "1MHz")
    assert code == 2 and "cannot read" in err


def test_plot_writes_a_png(toolchain, capsys, tmp_path):
    png = tmp_path / "gantt.png"
    code, _out, err = run(
        capsys,
        PROGRAMS / "two_rates.aero",
        "--cpu",
        "cortex-m4f",
        "--clock",
        "168MHz",
        "--plot",
        png,
    )
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_wait_states_only_add(toolchain):
    result = compile_source((ROOT / "examples" / "pitch.aero").read_bytes(), "pitch.aero", "c")
    by_ws = [
        analyze.analyze_module(result.module, "cortex-m4f", Fraction(10**8), ws)
        .components[0]
        .loops[0]
        .bound
        for ws in (0, 1, 5)
    ]
    assert by_ws[0].cycles < by_ws[1].cycles < by_ws[2].cycles
    assert len({b.instructions for b in by_ws}) == 1
