"""The simulator binds a controller by name and unit through its interface (docs/interface.md):
exact conversion of a scale, refusal of a dimension, a missing or unknown signal, or a base tick
other than the controller period, with one clear message and no CSV."""

from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from aerolang.ir.interface import Conversion, UnitMismatch, declared, read_unit, unit_record
from aerolang.sim.__main__ import main as sim_main
from aerolang.sim.controller_io import ControllerInterfaceError, bind
from aerolang.sim.reference_controller import ReferenceController

ROOT = Path(__file__).resolve().parents[2]
SI = ROOT / "examples" / "morphing_wing.aero"
KT_MM = Path(__file__).parent / "programs" / "morphing_wing_kt_mm.aero"
SCENARIO = """
[simulation]
duration = "5 s"
dt = "0.01 s"
controller_period = "{period}"

[flight]
airspeed = "{airspeed}"

[[flight.steps]]
time = "1.5 s"
airspeed = "13 m/s"

[[flight.steps]]
time = "3.5 s"
airspeed = "11.5 m/s"
"""


def _scenario(tmp_path: Path, period="10 ms", airspeed="23.3 kt", name="short") -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(SCENARIO.format(period=period, airspeed=airspeed))
    return path


def _fly(tmp_path, scenario, controller, backend, out):
    args = [str(scenario), "-o", str(tmp_path / out), "--quiet", "--no-plots"]
    return sim_main(args + ["--controller", str(controller), "--backend", backend])


def _column(path: Path, name: str) -> np.ndarray:
    table = np.genfromtxt(path, delimiter=",", names=True)
    return table[next(n for n in table.dtype.names if n.startswith(name + "_"))]


@pytest.mark.parametrize("backend", ["py", "c"])
def test_a_kt_mm_controller_flies_as_its_si_twin(tmp_path, backend, capsys):
    scenario = _scenario(tmp_path)
    assert _fly(tmp_path, scenario, SI, backend, "si") == 0
    assert _fly(tmp_path, scenario, KT_MM, backend, "kt") == 0
    si, kt = (_column(tmp_path / d / "short.csv", "span_cmd") for d in ("si", "kt"))
    assert len(si) == 500 and np.ptp(si) > 0.02  # the span loop moved
    assert np.max(np.abs(si - kt)) <= 1e-4  # m, over the whole run
    out = capsys.readouterr().out
    assert "invalid commands 0" in out
    assert (
        "controller MorphingWingController bound by name and unit: airspeed m/s -> kt (x 1.94384449)"
        in out
    )
    assert "span_meas m -> mm (x 1000), span_cmd mm -> m (x 0.001)" in out


MISMATCHED = KT_MM.read_text().replace("INPUT airspeed: F32@kt", "INPUT airspeed: F32@ft")
MISMATCHED = MISMATCHED.replace("airspeed TO m/s", "airspeed / 1[s] TO m/s")


@pytest.mark.parametrize(
    "edit, message",
    [
        (
            lambda s: MISMATCHED,
            "INPUT 'airspeed' is declared F32@ft (dimension m), but the simulator gives airspeed "
            "in m/s (dimension m/s): the dimensions differ",
        ),
        (
            lambda s: (
                s.replace("OUTPUT camber_cmd: F32 = 0.18", "OUTPUT camber_out: F32 = 0.18")
                .replace("camber_cmd =", "camber_out =")
                .replace("slew(camber_cmd,", "slew(camber_out,")
            ),
            "declares no OUTPUT 'camber_cmd'; the simulator reads camber_cmd in 1",
        ),
        (
            lambda s: s.replace(
                "  INPUT camber_meas: F32\n", "  INPUT camber_meas: F32\n  INPUT gust: F32@m/s\n"
            ),
            "INPUT 'gust' (F32@m/s (dimension m/s)) is not a signal the simulator gives",
        ),
        (
            lambda s: s.replace("PERIOD 10[ms]", "PERIOD 20[ms]"),
            "has a base tick of 0.02 s, but simulation.controller_period is 0.01 s",
        ),
    ],
    ids=["dimension", "missing", "unknown-input", "base-tick"],
)
def test_a_bad_binding_is_refused_by_name_with_no_result(tmp_path, capsys, edit, message):
    source = tmp_path / "ctrl.aero"
    source.write_text(edit(KT_MM.read_text()))
    assert _fly(tmp_path, _scenario(tmp_path), source, "py", "out") == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert err.count("\n") == 1  # one clear error
    assert not (tmp_path / "out").exists()


def test_bad_scenario_units_and_specs_are_one_error_each(tmp_path, capsys):
    cases = [
        (
            _scenario(tmp_path, airspeed="23.3 kts", name="a"),
            str(KT_MM),
            "unknown unit 'kts' (did you mean 'kt'?)",
        ),
        (_scenario(tmp_path, airspeed="23.3 kg", name="b"), str(KT_MM), "not a unit of m/s"),
        (_scenario(tmp_path), f"{KT_MM}:Nope", "has no component 'Nope'"),
        (_scenario(tmp_path), str(tmp_path / "missing.aero"), "cannot read"),
    ]
    for scenario, spec, message in cases:
        assert _fly(tmp_path, scenario, spec, "c", "out") == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "out").exists()
    spec = "aerolang.sim.reference_controller:ReferenceController"
    assert _fly(tmp_path, _scenario(tmp_path), spec, "c", "out") == 2
    assert "--backend applies to a controller given as FILE.aero" in capsys.readouterr().err


def test_a_controller_with_errors_shows_its_diagnostics(tmp_path, capsys):
    source = tmp_path / "broken.aero"
    source.write_text(KT_MM.read_text().replace("(airspeed TO m/s) / V_REF", "airspeed / V_REF"))
    assert _fly(tmp_path, _scenario(tmp_path), source, "py", "out") == 1
    err = capsys.readouterr().err
    assert "error[E01" in err and "the controller does not compile" in err
    assert not (tmp_path / "out").exists()


def test_the_component_is_chosen_by_name_or_by_its_loop(tmp_path):
    module_with_two = SI.read_text() + ("\nCOMPONENT Other\n  LOOP l PERIOD 10[ms]\n  END\nEND\n")
    source = tmp_path / "two.aero"
    source.write_text(module_with_two)
    with pytest.raises(ControllerInterfaceError, match="2 components with a LOOP"):
        from aerolang.sim.__main__ import controller_factory

        controller_factory(str(source), "py")
    make = controller_factory(f"{source}:MorphingWingController", "py-exact")
    assert bind(make(), 0.01).component == "MorphingWingController"


def test_the_reference_controller_declares_its_interface_the_same_way():
    binding = bind(ReferenceController(), 0.01)
    assert all(s.convert.identity for s in (*binding.inputs, *binding.outputs))
    assert (binding.fault, binding.mode) == ("fault", "mode")
    slow = ReferenceController(period=0.05)
    assert bind(slow, 0.05).component == "ReferenceController"
    with pytest.raises(ControllerInterfaceError, match="base tick of 0.05 s"):
        bind(slow, 0.01)


def test_a_hand_written_controller_in_knots_is_converted():
    class Knots:
        __interface__ = declared(
            "tests",
            "Knots",
            0.01,
            [
                ("INPUT", "cl_meas", "F64", "1", 0.0),
                ("INPUT", "airspeed", "F64", "kt", 0.0),
                ("INPUT", "span_meas", "F64", "cm", 0.0),
                ("INPUT", "camber_meas", "F64", "1", 0.0),
                ("OUTPUT", "span_cmd", "F64", "mm", 850.0),
                ("OUTPUT", "camber_cmd", "F64", "1", 0.18),
            ],
        )

    binding = bind(Knots(), 0.01)
    airspeed = next(s for s in binding.inputs if s.name == "airspeed")
    assert airspeed.convert.ratio == Fraction(3600, 1852)
    assert airspeed.convert(1852 / 3600) == 1.0
    span = next(s for s in binding.outputs if s.name == "span_cmd")
    assert span.convert(850.0) == 0.85 and (binding.fault, binding.mode) == (None, None)


def _record(text: str) -> dict:
    return unit_record(read_unit(text), text)


def test_conversions_are_exact_and_rounded_once():
    deg_rad = Conversion.between(_record("deg"), _record("rad"))
    assert deg_rad(180.0) == 3.141592653589793 and deg_rad(float("-inf")) == float("-inf")
    assert Conversion.between(_record("ft"), _record("m"))(1.0) == 0.3048
    assert Conversion.between(_record("km/h"), _record("m/s")).exact(Fraction(45)) == 12.5
    with pytest.raises(UnitMismatch, match="different dimensions"):
        Conversion.between(_record("m"), _record("s"))
    # To an F32 INPUT the exact result is rounded once, straight to binary32. 1 + 2^-24 lies
    # halfway between two binary32 neighbours; a shift of 2^-80 puts the exact value just above,
    # so it rounds up, where rounding to binary64 first would land on the tie and round to even.
    nudged = Conversion(Fraction(1), Fraction(1, 2**80))
    assert nudged(1 + 2**-24, 32) == 1 + 2**-23
    assert float(np.float32(nudged(1 + 2**-24))) == 1.0  # through binary64: rounded twice


def test_temperature_points_convert_with_their_offsets():
    """The offset arithmetic of section 13's points, on records as the interface carries them
    (the compiler does not yet accept degC: docs/interface.md)."""
    kelvin = _record("K")
    celsius = {**kelvin, "written": "degC", "offset": "5463/20", "point": True}
    fahrenheit = {
        **kelvin,
        "written": "degF",
        "factor": "5/9",
        "factor_value": 5 / 9,
        "offset": "45967/180",
        "point": True,
    }
    kelvin_point = {**kelvin, "point": True}
    assert Conversion.between(celsius, kelvin_point)(15.0) == 288.15
    assert Conversion.between(fahrenheit, celsius)(212.0) == 100.0
    assert Conversion.between(celsius, fahrenheit)(-40.0) == -40.0
    with pytest.raises(UnitMismatch, match="degC is a temperature point and K is not"):
        Conversion.between(celsius, kelvin)
