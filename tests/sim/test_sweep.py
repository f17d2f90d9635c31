"""Sweeps on Dask: the plan, values in units, controller PARAMs through their declared units,
failed flights reported beside finished ones, and the same rows whatever the number of workers."""

import math
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from aerolang.sim.scenario import Scenario
from aerolang.sim.sweep import (
    MEASURED_COLUMNS,
    SweepError,
    compile_controller,
    fly,
    param_value,
    parse_parameter,
    plan,
    run_sweep,
    scenario_for,
)

ROOT = Path(__file__).resolve().parents[2]
CONTROLLER = ROOT / "examples" / "morphing_wing.aero"
# Short flights with noise, so that the seed matters; the steps of the case study come later.
SHORT = """
[simulation]
duration = "1.0 s"
[flight]
steps = []
[sensors]
cl_noise = 0.01
"""


@pytest.fixture(scope="module")
def base(tmp_path_factory) -> Scenario:
    path = tmp_path_factory.mktemp("sweep") / "short.toml"
    path.write_text(SHORT)
    return Scenario.from_toml(path)


@pytest.fixture(scope="module")
def build():
    return compile_controller(CONTROLLER, None, "py-exact")


def test_plan_is_every_combination_times_the_seeds():
    params = [parse_parameter("flight.mass=1.2kg,1300g"), parse_parameter("controller.TAU=1,2,3")]
    flights = plan(params, 2)
    assert len(flights) == 12
    assert flights[0].settings == (("flight.mass", "1.2kg"), ("controller.TAU", "1"))
    assert [f.seed for f in flights[:2]] == [0, 1]
    assert [f.index for f in flights] == list(range(12))


@pytest.mark.parametrize(
    "text", ["flight.mass", "mass=1kg", "flight.mass=", "flight.mass=1kg,,2kg", "a.b.c=1"]
)
def test_bad_parameters_are_refused_by_name(text):
    with pytest.raises(SweepError, match="--param"):
        parse_parameter(text)


def test_scenario_values_keep_their_units(base):
    (flight,) = plan([parse_parameter("flight.mass=1300g")], None)
    assert scenario_for(base, flight).flight.mass == pytest.approx(1.3)
    (seeded,) = plan([], 1)
    assert scenario_for(base, seeded).sensors.seed == 0


def test_controller_params_convert_exactly_to_the_declared_unit(build):
    # the decimal as written times the exact factor, rounded once: exactly the nearest binary64
    assert param_value(build, "span_loop.KI", "0.6m/s") == 0.6
    assert param_value(build, "span_loop.KI", "600 mm/s") == 0.6
    assert param_value(build, "span_loop.KI", "36 m/min") == 0.6
    assert param_value(build, "span_loop.KI", "1 kt") == 1852 / 3600
    with pytest.raises(SweepError, match=r"unknown unit 'kts' \(did you mean 'kt'\?\)"):
        param_value(build, "span_loop.KI", "1 kts")
    with pytest.raises(
        SweepError, match=r"s is not a unit of m/s \(span_loop.KI is declared F32@m/s\)"
    ):
        param_value(build, "span_loop.KI", "2 s")
    with pytest.raises(SweepError, match="has no PARAM 'KIX'"):
        param_value(build, "KIX", "1")


def test_a_controller_param_changes_the_flight(base, build):
    slow, fast = plan([parse_parameter("controller.span_loop.KI=0.05m/s,2000mm/s")], None)
    a, b = fly(base, build, slow), fly(base, build, fast)
    assert a["status"] == b["status"] == "ok"
    assert a["mean_span_m"] != b["mean_span_m"]


def test_same_rows_whatever_the_number_of_workers(base, build):
    flights = plan(
        [
            parse_parameter("controller.span_loop.KI=0.1m/s,0.6m/s"),
            parse_parameter("flight.mass=1.25kg,-1kg"),
        ],
        2,
    )
    one = run_sweep(base, flights, build, workers=1)
    two = run_sweep(base, flights, build, workers=2)
    assert two.workers == 2

    def stable(rows):
        return pd.DataFrame(rows).drop(columns=list(MEASURED_COLUMNS), errors="ignore")

    pd.testing.assert_frame_equal(stable(one.rows), stable(two.rows))
    failed = [r for r in two.rows if r["status"] != "ok"]
    assert len(failed) == 4 and all("flight.mass" in r["error"] for r in failed)
    assert all(r["param:flight.mass"] == "-1kg" for r in failed)
    finished = [r for r in two.rows if r["status"] == "ok"]
    assert len(finished) == 4 and all(math.isfinite(r["mean_lift_to_drag"]) for r in finished)
    seeds = {
        r["seed"]: r["cl_rmse"] for r in finished if r["param:controller.span_loop.KI"] == "0.1m/s"
    }
    assert seeds[0] != seeds[1]  # the noise is seeded from the row


def test_command_line_writes_parquet_and_plots(tmp_path):
    scenario = tmp_path / "short.toml"
    scenario.write_text(SHORT)
    out = tmp_path / "out"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "aerolang.sim",
            "sweep",
            str(scenario),
            "--param",
            "controller.span_loop.KI=0.1m/s,0.6m/s",
            "--seeds",
            "2",
            "--controller",
            str(CONTROLLER),
            "--workers",
            "2",
            "-o",
            str(out),
            "--quiet",
        ],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
    )
    assert r.returncode == 0, r.stderr
    table = pd.read_parquet(out / "sweep.parquet")
    assert len(table) == 4 and set(table["status"]) == {"ok"}
    assert {
        "mean_lift_to_drag",
        "cl_rmse",
        "mean_span_m",
        "mean_camber",
        "settling_time_max_s",
    } <= set(table)
    assert (out / "metric_vs_parameter.png").stat().st_size > 10_000
    assert (out / "distribution_over_seeds.png").exists()


def test_command_line_refuses_a_bad_sweep_before_flying(tmp_path):
    scenario = tmp_path / "short.toml"
    scenario.write_text(SHORT)
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "aerolang.sim",
            "sweep",
            str(scenario),
            "--param",
            "flight.masss=1kg",
            "-o",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )
    assert r.returncode == 2 and "flight.masss" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "o" / "sweep.parquet").exists()
