"""Scenario files and the Python API: defaults, units, and errors that name the field."""

import tomllib
from pathlib import Path

import pytest
from aerolang.ir.interface import read_unit
from aerolang.sim.scenario import (
    FlightConfig,
    Scenario,
    ScenarioError,
    SimulationConfig,
    WingConfig,
    field_reference,
)

ROOT = Path(__file__).resolve().parents[2]


def test_defaults_are_the_case_study():
    s = Scenario()
    assert s.simulation.duration == 120.0 and s.simulation.dt == 0.01 and s.n_steps == 12000
    assert s.flight.mass == 1.25 and s.flight.airspeed == 12.0
    assert [(x.time, x.airspeed) for x in s.flight.steps] == [(30.0, 13.0), (80.0, 11.5)]
    assert (s.wing.span_min, s.wing.span_max, s.wing.camber_min, s.wing.camber_max) == (
        0.7,
        1.0,
        0.12,
        0.24,
    )


@pytest.mark.parametrize(
    "text, value",
    [
        ("airspeed = 12.5", 12.5),
        ('airspeed = "12.5 m/s"', 12.5),
        ('airspeed = "45 km/h"', 12.5),
        ('airspeed = "1250 cm*s^-1"', 12.5),
        ('airspeed = "23.3 kt"', 23.3 * 1852 / 3600),
        ('airspeed = "0.75 km/min"', 12.5),
    ],
)
def test_quantities_convert_to_the_documented_unit(tmp_path, text, value):
    path = tmp_path / "s.toml"
    path.write_text(f"[flight]\n{text}\n")
    assert Scenario.from_toml(path).flight.airspeed == pytest.approx(value)


def test_quantities_are_read_with_the_compilers_unit_table():
    """One unit system: a scenario knows exactly the units a program does, converts them exactly
    (the decimal as written times the exact factor, rounded once) and refuses with its words."""
    from fractions import Fraction

    assert FlightConfig(airspeed="23.3 kt").airspeed == float(
        Fraction("23.3") * Fraction(1852, 3600)
    )
    assert WingConfig(initial_span="2.75 ft", span_max="1 m").initial_span == 0.8382
    with pytest.raises(
        ScenarioError, match=r"'flight.airspeed': unknown unit 'kts' \(did you mean 'kt'\?\)"
    ):
        FlightConfig(airspeed="23.3 kts")
    with pytest.raises(ScenarioError, match="'flight.airspeed': unknown unit 'furlong'"):
        FlightConfig(airspeed="3 furlong/s")
    with pytest.raises(ScenarioError, match="'flight.mass': .*not a unit expression"):
        FlightConfig(mass="1 kg = 2")


def test_compound_units():
    assert read_unit("kg/m^3").dims == (1, -3, 0, 0, 0, 0, 0)
    assert read_unit("N*m^2").dims == (1, 3, -2, 0, 0, 0, 0)
    assert (
        Scenario.from_dict(
            {"flight": {"air_density": "1.225 kg/m^3", "mass": "1250 g"}}
        ).flight.mass
        == 1.25
    )
    assert Scenario.from_dict(
        {"structure": {"bending_stiffness": "17e6 N*mm^2"}}
    ).structure.bending_stiffness == pytest.approx(17.0)


BAD = [
    ({"simulation": {"dt": 0.0}}, "simulation.dt"),
    ({"simulation": {"dt": -0.01}}, "simulation.dt"),
    ({"simulation": {"dt": "10 m"}}, "simulation.dt"),
    ({"simulation": {"duration": "two minutes"}}, "simulation.duration"),
    ({"simulation": {"controller_period": 0.015}}, "simulation.controller_period"),
    ({"simulation": {"duration": 1.005}}, "simulation.duration"),
    ({"simulation": {"aero_model": "cfd"}}, "simulation.aero_model"),
    ({"simulation": {"step": 0.01}}, "simulation.step"),
    ({"simulaton": {}}, "simulaton"),
    ({"flight": {"airspeed": "12 km"}}, "flight.airspeed"),
    ({"flight": {"airspeed": -3.0}}, "flight.airspeed"),
    ({"flight": {"mass": True}}, "flight.mass"),
    ({"flight": {"mass": [1.25]}}, "flight.mass"),
    ({"flight": {"air_density": "1.225 kg/m^2"}}, "flight.air_density"),
    (
        {"flight": {"steps": [{"time": 30.0, "airspeed": 13.0}, {"time": 20.0, "airspeed": 11.0}]}},
        "flight.steps[1].time",
    ),
    ({"flight": {"steps": [{"time": 30.0, "airspeed": "13 s"}]}}, "flight.steps[0].airspeed"),
    ({"flight": {"steps": [{"time": 30.0, "speed": 13.0}]}}, "flight.steps[0].speed"),
    ({"flight": {"steps": [{"time": 500.0, "airspeed": 13.0}]}}, "flight.steps[0].time"),
    ({"flight": {"steps": "30 s"}}, "flight.steps"),
    ({"wing": {"initial_span": 1.2}}, "wing.initial_span"),
    ({"wing": {"initial_span": "650 mm"}}, "wing.initial_span"),
    ({"wing": {"initial_camber": 0.3}}, "wing.initial_camber"),
    ({"wing": {"span_min": 1.1}}, "wing.span_max"),
    ({"wing": {"taper": 1.5}}, "wing.taper"),
    ({"structure": {"rigid": "yes"}}, "structure.rigid"),
    ({"structure": {"bending_stiffness": "17 N*m"}}, "structure.bending_stiffness"),
    ({"structure": {"n_elements": 3}}, "structure.n_elements"),
    ({"lattice": {"n_span": 21}}, "lattice.n_span"),
    ({"lattice": {"n_span": 20.0}}, "lattice.n_span"),
    ({"lattice": {"chord_spacing": "log"}}, "lattice.chord_spacing"),
    ({"aeroelastic": {"relaxation": 1.5}}, "aeroelastic.relaxation"),
    ({"actuators": {"span_rate_limit": "0.1 m"}}, "actuators.span_rate_limit"),
    ({"metrics": {"settling_band": 0.0}}, "metrics.settling_band"),
    ({"control": {"enabled": 1}}, "control.enabled"),
    ({"flight": 3}, "flight"),
]


@pytest.mark.parametrize("data, path", BAD, ids=[p for _, p in BAD])
def test_bad_values_name_the_field(data, path):
    with pytest.raises(ScenarioError) as raised:
        Scenario.from_dict(data)
    assert raised.value.field == path
    assert f"'{path}'" in str(raised.value)


def test_python_api_validates_the_same_way():
    with pytest.raises(ScenarioError, match="'simulation.dt'"):
        SimulationConfig(dt=0.0)
    with pytest.raises(ScenarioError, match="'wing.initial_span'"):
        WingConfig(initial_span=0.5)
    with pytest.raises(ScenarioError, match="'flight.airspeed'.*not a unit of m/s"):
        FlightConfig(airspeed="12 kg")
    assert FlightConfig(mass="1300 g").mass == pytest.approx(1.3)
    changed = Scenario().with_changes(
        simulation={"duration": "10 s"}, wing={"initial_span": 0.9}, flight={"steps": []}
    )
    assert changed.simulation.duration == 10.0 and changed.wing.initial_span == 0.9
    with pytest.raises(ScenarioError, match="'simulation.durration'"):
        Scenario().with_changes(simulation={"durration": 10.0})


def test_file_errors_are_reported_not_raised_as_tracebacks(tmp_path):
    with pytest.raises(ScenarioError, match="cannot read"):
        Scenario.from_toml(tmp_path / "missing.toml")
    broken = tmp_path / "broken.toml"
    broken.write_text("[flight\nmass = 1\n")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        Scenario.from_toml(broken)


def test_to_toml_round_trips_constant_airspeed():
    s = Scenario().with_changes(flight={"steps": []}, simulation={"duration": 5.0})
    assert Scenario.from_dict(tomllib.loads(s.to_toml())) == s


def test_to_toml_round_trips():
    s = Scenario().with_changes(
        flight={"steps": [{"time": 5.0, "airspeed": 12.5}]},
        wing={"initial_span": 0.85},
        simulation={"duration": 20.0},
    )
    assert Scenario.from_dict(tomllib.loads(s.to_toml())) == s


def test_shipped_scenarios_load():
    rigid = Scenario.from_toml(ROOT / "scenarios" / "rigid.toml")
    morphing = Scenario.from_toml(ROOT / "scenarios" / "morphing.toml")
    assert rigid.structure.rigid and not rigid.control.enabled
    assert rigid.wing.initial_span == 0.8 and rigid.wing.initial_camber == 0.18
    assert morphing.control.enabled and not morphing.structure.rigid
    for extra in sorted((ROOT / "scenarios").glob("*.toml")):
        Scenario.from_toml(extra)


def test_every_field_is_documented_with_its_unit():
    text = (ROOT / "docs" / "scenario.md").read_text()
    for path, unit, _default, doc in field_reference():
        assert doc, f"{path} has no description"
        row = next((line for line in text.splitlines() if line.startswith(f"| `{path}`")), None)
        assert row is not None, f"docs/scenario.md does not document {path}"
        if unit:
            assert f"| {unit} |" in row, f"docs/scenario.md gives no unit {unit} for {path}"
