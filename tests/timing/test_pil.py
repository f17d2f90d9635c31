"""Processor-in-the-loop: the case study's controller flown with its C on an emulated
Cortex-M7 (mps2-an500) gives the cffi build's flight bit for bit, and the instruction count of
every step stays within the static bound of step()."""

from pathlib import Path

import numpy as np
import pytest
from aerolang.sim.__main__ import controller_factory
from aerolang.sim.__main__ import main as sim_main
from aerolang.sim.run import COLUMNS, simulate
from aerolang.sim.scenario import Scenario

ROOT = Path(__file__).resolve().parents[2]
CONTROLLER = str(ROOT / "examples" / "morphing_wing.aero")


def _short(tmp_path: Path) -> Path:
    """The case study's scenario, 2 s long with both airspeed steps inside."""
    text = (ROOT / "scenarios" / "morphing.toml").read_text()
    text = text.replace('duration = "120 s"', 'duration = "2 s"')
    text = text.replace('time = "30 s"', 'time = "0.5 s"').replace(
        'time = "80 s"', 'time = "1.2 s"'
    )
    path = tmp_path / "short.toml"
    path.write_text(text)
    return path


def test_qemu_m7_flight_is_bit_identical_to_cffi(toolchain, tmp_path):
    scenario = Scenario.from_toml(_short(tmp_path))
    on_host = simulate(scenario, controller_factory(CONTROLLER, "c")(), None)
    pil = controller_factory(CONTROLLER, "qemu-m7")()
    try:
        on_m7 = simulate(scenario, pil, None)
    finally:
        pil.close()
    for name in COLUMNS:
        if name == "controller_instructions":
            continue
        a, b = on_host.series.data[name], on_m7.series.data[name]
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), name
    counts = on_m7.series.data["controller_instructions"]
    stepped = counts[counts >= 0]
    assert len(stepped) == on_m7.controller_calls > 0
    assert pil.step_bound_instructions is not None
    assert 0 < stepped.max() <= pil.step_bound_instructions
    assert np.all(on_host.series.data["controller_instructions"] == -1)


def test_cli_writes_instructions_and_their_plot(toolchain, tmp_path, capsys):
    out = tmp_path / "out"
    code = sim_main(
        [
            str(_short(tmp_path)),
            "--controller",
            CONTROLLER,
            "--backend",
            "qemu-m7",
            "-o",
            str(out),
            "--quiet",
        ]
    )
    assert code == 0, capsys.readouterr().err
    header = (out / "short.csv").read_text().splitlines()[0]
    assert header.endswith("controller_instructions [1]")
    assert (out / "short.instructions.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("spec", ["aerolang.sim.reference_controller:ReferenceController"])
def test_backend_needs_an_aero_file(spec, capsys):
    assert sim_main(["--controller", spec, "--backend", "qemu-m7", "--quiet", "--no-plots"]) == 2
    assert "--backend applies to a controller given as FILE.aero" in capsys.readouterr().err
