"""AeroLang autopilots in JSBSim: property units read from their names, the binding refusing what
does not fit by name, the c172p climb-and-turn held, the C build bit-identical to Python --exact,
a diverging flight stopped with what happened and when."""

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("jsbsim")

from aerolang.sim.__main__ import controller_factory
from aerolang.sim.sixdof import (
    JSBSimError,
    JSBSimScenario,
    fly,
    property_unit,
)

ROOT = Path(__file__).resolve().parents[2]
AUTOPILOT = ROOT / "examples" / "c172_autopilot.aero"
SCENARIO = ROOT / "scenarios" / "jsbsim" / "c172_climb_turn.toml"


def scenario(**changes) -> JSBSimScenario:
    import dataclasses

    return dataclasses.replace(JSBSimScenario.from_toml(SCENARIO), **changes)


@pytest.mark.parametrize(
    "prop, unit",
    [
        ("position/h-sl-ft", "ft"),
        ("velocities/q-rad_sec", "rad/s"),
        ("velocities/vc-kts", "kt"),
        ("velocities/h-dot-fps", "ft/s"),
        ("fcs/elevator-cmd-norm", "1"),
        ("velocities/mach [1]", "1"),
    ],
)
def test_property_units_come_from_the_names(prop, unit):
    assert property_unit(prop)[1] == unit


def test_a_property_without_a_unit_suffix_is_refused():
    with pytest.raises(
        JSBSimError, match=r"velocities/mach.*no unit suffix.*'velocities/mach \[1\]'"
    ):
        property_unit("velocities/mach")


def test_climb_and_turn_are_held():
    result = fly(controller_factory(str(AUTOPILOT), "py")(), scenario())
    assert result.stopped is None
    t = result.column("t")
    altitude = result.column("position/h-sl-ft")
    heading = result.column("attitude/psi-deg")
    steady = [i for i, ti in enumerate(t) if ti >= 100.0]
    assert max(abs(altitude[i] - 3500.0) for i in steady) < 20.0
    assert max(abs((heading[i] - 90.0 + 180.0) % 360.0 - 180.0) for i in steady) < 2.0


def test_c_build_flies_bit_identically_to_python_exact():
    short = scenario(duration_s=20.0)
    exact = fly(controller_factory(str(AUTOPILOT), "py-exact")(), short)
    c = fly(controller_factory(str(AUTOPILOT), "c")(), short)
    assert exact.columns == c.columns and len(exact.rows) == len(c.rows) == 1000
    assert exact.rows == c.rows


def test_dimension_mismatch_is_refused_by_name():
    bad = scenario(inputs={**scenario().inputs, "altitude": "attitude/theta-rad"})
    with pytest.raises(JSBSimError) as info:
        fly(controller_factory(str(AUTOPILOT), "py")(), bad)
    message = str(info.value)
    assert "INPUT 'altitude'" in message and "F32@ft" in message and "rad" in message
    assert "dimensions differ" in message


def test_unknown_property_aircraft_and_signal_are_refused_before_flying():
    make = controller_factory(str(AUTOPILOT), "py")
    with pytest.raises(JSBSimError, match="no property 'position/h-sea-ft'"):
        fly(make(), scenario(inputs={**scenario().inputs, "altitude": "position/h-sea-ft"}))
    with pytest.raises(JSBSimError, match="no aircraft 'c173p'.*c172p"):
        fly(make(), scenario(aircraft="c173p"))
    with pytest.raises(JSBSimError, match="declares no OUTPUT 'rudder'"):
        fly(make(), scenario(outputs={**scenario().outputs, "rudder": "fcs/rudder-cmd-norm"}))
    unbound = dict(scenario().inputs)
    del unbound["pitch_rate"]
    with pytest.raises(
        JSBSimError, match="INPUT 'pitch_rate'.*bound to no property and no command"
    ):
        fly(make(), scenario(inputs=unbound))


def test_a_diverging_flight_stops_with_what_and_when(tmp_path):
    dive = tmp_path / "dive.aero"
    dive.write_text(
        "MODULE dive\nCOMPONENT Dive\n  INPUT altitude: F32@ft\n  OUTPUT elevator: F32 = 0\n"
        "  LOOP push PERIOD 20[ms]\n    elevator = 1.0\n  END\nEND\n"
    )
    short = scenario(
        inputs={"altitude": "position/h-sl-ft"},
        outputs={"elevator": "fcs/elevator-cmd-norm"},
        commands=(),
        altitude_ft=1500.0,
        duration_s=120.0,
    )
    result = fly(controller_factory(str(dive), "py")(), short)
    assert result.stopped is not None and "reached the ground" in result.stopped
    assert result.rows and result.rows[-1][0] < 120.0


def test_command_line_writes_csv_and_plot(tmp_path):
    short = tmp_path / "c172_climb_turn.toml"
    short.write_text(SCENARIO.read_text().replace('duration = "180 s"', 'duration = "20 s"'))
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "aerolang.sim",
            "jsbsim",
            str(short),
            "--controller",
            str(AUTOPILOT),
            "--backend",
            "c",
            "-o",
            str(tmp_path / "out"),
            "--quiet",
        ],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
    )
    assert r.returncode == 0, r.stderr
    lines = (tmp_path / "out" / "c172_climb_turn.csv").read_text().splitlines()
    assert (
        lines[0].startswith("t [s],altitude [ft],climb_rate [ft/s]") and "elevator [1]" in lines[0]
    )
    assert len(lines) == 1 + 1000
    assert (tmp_path / "out" / "c172_climb_turn.png").stat().st_size > 20_000
    bad = subprocess.run(
        [
            sys.executable,
            "-m",
            "aerolang.sim",
            "jsbsim",
            str(short),
            "--controller",
            str(tmp_path / "none.aero"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and "none.aero" in bad.stderr
