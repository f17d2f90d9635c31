"""The Cortex-M size and stack report: figures for every generated function, worst-case depth
along the call graph, and a call cycle is an error."""

import pytest
from c_support import EXAMPLES, ROOT, compile_c

from aerolang.toolchain import report


def test_report_covers_every_entry_point(toolchain):
    module = compile_c(ROOT / "tests" / "programs" / "c" / "structure.aero")
    figures = report.build_report(module, "cortex-m3", "-O2")
    names = {f.name for f in figures.functions}
    assert {
        "structure_Machine_step",
        "structure_Machine_step_control",
        "structure_Filter_bump",
    } <= names
    assert {"structure_Machine_step", "structure_init"} <= set(figures.entry_points)
    for f in figures.functions:
        assert f.code_bytes > 0 and f.worst_stack >= f.frame_bytes
    init = next(f for f in figures.functions if f.name == "structure_init")
    assert init.path[:2] == ("structure_init", "structure_Machine_init")
    assert init.worst_stack > init.frame_bytes
    assert figures.generated.text > 0 and figures.math.text > figures.generated.text
    text = report.format_report(figures, "structure.aero")
    assert "structure_Machine_step_control" in text and "__aeabi_fadd" in text


def test_call_cycle_is_reported():
    graph = {"a": ["b"], "b": ["a"]}
    with pytest.raises(report.ReportError, match="a -> b -> a"):
        report._worst("a", graph, {"a": 8, "b": 8}, {}, ())


def test_command_line(capsys, toolchain):
    assert report.main([str(ROOT / "examples" / "pitch.aero"), "--cpu", "cortex-m4"]) == 0
    assert "pitch_PitchPI_step_control" in capsys.readouterr().out
    assert report.main([str(ROOT / "missing.aero")]) == 2


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_every_example_has_figures_and_no_call_cycle(path, toolchain):
    figures = report.build_report(compile_c(path), "cortex-m4", "-O2")  # raises on a call cycle
    steps = [f for f in figures.functions if f.name.endswith("_step")]
    assert steps and all(f.code_bytes > 0 for f in steps)
