"""FMI 3.0 co-simulation export (`--target fmu`), checked by FMPy, an independent importer:
validate_fmu finds no problem, and simulating the FMU gives the Python --exact backend's outputs
bit for bit, for inputs held constant (fmpy.simulate_fmu) and for the harness's random and
adversarial inputs (FMPy's low-level FMU3Slave)."""

import math
import struct
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

fmpy = pytest.importorskip("fmpy")
from aerolang.backends.fmu.emit import emit_module  # noqa: E402
from aerolang.backends.python.emit import ModuleEmitter, module_text  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi3 import FMU3Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from aerolang.compiler import compile_source  # noqa: E402
from aerolang.toolchain import harness  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = [
    ROOT / "examples" / n
    for n in ("pitch.aero", "morphing_wing.aero", "multirate.aero", "conversions.aero")
]
MIXED = b"""MODULE mixed
COMPONENT Mixer
  PARAM GAIN: F64@1/s = 0.5[1/s]
  INPUT airspeed: F32@kt
  INPUT heading: F64@deg
  INPUT count_in: I32
  INPUT armed: BOOL
  OUTPUT y: F32@kt = 1.5[kt]
  OUTPUT turns: F64@rev = 0
  OUTPUT total: I32 = 0
  OUTPUT on: BOOL = FALSE
  STATE history: POOL<F32@mm, 3> = 2[mm]
  STATE k: I32 = 0
  REQUIRE count_in >= -100 AND count_in <= 100
  REQUIRE airspeed > 1[kt]
  LOOP fast PERIOD 20[ms]
    y = y + F32(GAIN * (PERIOD TO s)) * (airspeed - y)
    total = total + count_in
    on = armed AND y > 10[kt]
  END
  LOOP slow PERIOD 60[ms]
    turns = heading TO rev
    history[k % 3] = (y TO mm/s) * 1[s]
    k = k + 1
  END
END
"""


def _module(source: bytes | Path):
    data = source.read_bytes() if isinstance(source, Path) else source
    name = source.name if isinstance(source, Path) else "mixed.aero"
    result = compile_source(data, name, "c")
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    return result.module


def _python(module, component: str):
    namespace: dict = {}
    exec(compile(module_text(module, exact=True), module.name, "exec"), namespace)
    return namespace[ModuleEmitter(module, True).module_scope[component]]


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmu")
    built = {}
    for source in [*EXAMPLES, MIXED]:
        module = _module(source)
        for path in emit_module(module, out / module.name):
            built[path.stem] = (module, path)
    return built


def test_one_fmu_per_component_with_loops_and_fmpy_finds_no_problem(fmus):
    assert {"pitch_PitchPI", "morphing_wing_MorphingWingController", "mixed_Mixer"} <= set(fmus)
    assert "morphing_wing_LowPass" not in fmus  # no LOOP: nothing to co-simulate
    for name, (_, path) in fmus.items():
        assert validate_fmu(str(path)) == [], name
        with zipfile.ZipFile(path) as archive:
            names = set(archive.namelist())
        assert {
            "modelDescription.xml",
            f"binaries/x86_64-linux/{name}.so",
            "sources/buildDescription.xml",
            f"sources/fmu_{name}.c",
            "resources/interface.json",
        } <= names


def test_units_variables_and_the_communication_step(fmus):
    md = read_model_description(str(fmus["mixed_Mixer"][1]))
    units = {u.name: u.baseUnit for u in md.unitDefinitions}
    assert (units["kt"].m, units["kt"].s, units["kt"].factor) == (1, -1, 1852 / 3600)
    assert units["deg"].factor == math.pi / 180 and units["rev"].factor == 2 * math.pi
    assert (units["mm"].m, units["mm"].factor) == (1, 0.001)
    v = {x.name: x for x in md.modelVariables}
    assert (v["GAIN"].causality, v["GAIN"].variability, v["GAIN"].start) == (
        "parameter",
        "fixed",
        "0.5",
    )
    assert (v["airspeed"].causality, v["airspeed"].type, v["airspeed"].unit) == (
        "input",
        "Float32",
        "kt",
    )
    assert (v["y"].causality, v["y"].initial, v["y"].start) == ("output", "exact", "1.5")
    assert (v["history"].causality, v["history"].dimensions[0].start) == ("local", 3)
    assert v["time"].causality == "independent"
    assert (v["count_in"].min, v["count_in"].max) == ("-100", "100")  # REQUIRE bounds
    assert v["airspeed"].min is None  # REQUIRE airspeed > 1[kt], but it starts at 0
    assert (
        md.coSimulation.fixedInternalStepSize == "0.02" and md.defaultExperiment.stepSize == "0.02"
    )


def _bits(value, precision: str):
    if precision == "F32":
        return struct.pack("<f", value)
    if precision == "F64":
        return struct.pack("<d", value)
    return int(value)


@pytest.mark.parametrize(
    "name", ["morphing_wing_MorphingWingController", "mixed_Mixer", "pitch_PitchPI"]
)
def test_fmpy_simulation_equals_python_exact(fmus, name):
    """fmpy.simulate_fmu with the INPUTs held at start values, against the Python --exact build
    stepped once per base tick: every output, at every communication point, bit for bit."""
    module, path = fmus[name]
    md = read_model_description(str(path))
    comp = next(c for c in module.components if f"{module.name}_{c.name}" == name)
    tick = float(comp.base_tick_seconds)
    inputs = {
        "cl_meas": 0.95,
        "airspeed": 12.5,
        "span_meas": 0.85,
        "camber_meas": 0.2,
        "heading": 725.0,
        "count_in": 7,
        "armed": True,
        "pitch_ref": 0.1,
        "pitch": -0.05,
    }
    given = {f.name: inputs[f.name] for f in comp.fields if f.kind == "INPUT"}
    outputs = [f for f in comp.fields if f.kind == "OUTPUT"]
    steps = 150
    result = simulate_fmu(
        str(path), stop_time=steps * tick, output_interval=tick, start_values=given,
        output=[f.name for f in outputs], model_description=md,
    )  # fmt: skip
    assert len(result) == steps + 1
    obj = _python(module, comp.name)()
    for name_, value in given.items():
        setattr(obj, ModuleEmitter(module, True).names[comp.name][name_], value)
    precision = {f.name: (f"F{f.type.bits}" if hasattr(f.type, "bits") else "I") for f in outputs}
    moved = set()
    for k in range(steps + 1):
        assert result["time"][k] == pytest.approx(k * tick, abs=1e-12)
        for f in outputs:
            want = getattr(obj, ModuleEmitter(module, True).names[comp.name][f.name])
            got = result[f.name][k].item()
            assert _bits(got, precision[f.name]) == _bits(want, precision[f.name]), (f.name, k)
            if k and got != result[f.name][0]:
                moved.add(f.name)
        obj.step()
    assert moved  # the outputs moved: the comparison compared something


def _instance(path: Path, md):
    slave = FMU3Slave(
        guid=md.instantiationToken,
        unzipDirectory=fmpy.extract(str(path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="b2b",
    )
    slave.instantiate()
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return slave


@pytest.mark.parametrize("name", ["morphing_wing_MorphingWingController", "mixed_Mixer"])
def test_random_and_adversarial_inputs_through_fmu3slave(fmus, name):
    """The harness's inputs (moderate, then NaN, inf, huge and tiny) set through fmi3Set*, one
    fmi3DoStep per base tick: every OUTPUT and STATE read through fmi3Get* equals Python --exact."""
    module, path = fmus[name]
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    comp = next(c for c in module.components if f"{module.name}_{c.name}" == name)
    subject = next(
        s for s in harness.subjects(module) if s.component == comp.name and s.instance is None
    )
    slave = _instance(path, md)
    getters = {
        "F32": slave.getFloat32,
        "F64": slave.getFloat64,
        "I32": slave.getInt32,
        "BOOL": slave.getBoolean,
    }
    setters = {
        "F32": slave.setFloat32,
        "F64": slave.setFloat64,
        "I32": slave.setInt32,
        "BOOL": slave.setBoolean,
    }
    fields = [f for f in comp.fields if f.kind in ("OUTPUT", "STATE")]
    names = ModuleEmitter(module, True).names[comp.name]

    def precision(t):
        t = getattr(t, "element", t)
        return f"F{t.bits}" if hasattr(t, "bits") else "I32" if str(t) == "I32" else "BOOL"

    class Recorder:
        """Writes the harness's inputs to the FMU as it writes them to the Python object."""

        def __init__(self, obj):
            object.__setattr__(self, "obj", obj)

        def __getattr__(self, attr):
            return getattr(self.obj, attr)

        def __setattr__(self, attr, value):
            setattr(self.obj, attr, value)
            field = next(f for f in comp.fields if names[f.name] == attr)
            setters[precision(field.type)]([vr[field.name]], [value])

    rng = harness.Xorshift32(subject.seed)
    obj = Recorder(_python(module, comp.name)())
    steps = 600
    for k in range(steps):
        for v in subject.inputs:
            setattr(obj, v.py_path[0], rng.value(v.type, k >= 0.8 * steps, v.small))
        obj.step()
        slave.doStep(k * float(comp.base_tick_seconds), float(comp.base_tick_seconds))
        for f in fields:
            p = precision(f.type)
            size = getattr(f.type, "size", 1)
            got = getters[p]([vr[f.name]], nValues=size) if size > 1 else getters[p]([vr[f.name]])
            want = getattr(obj, names[f.name])
            want = list(want) if size > 1 else [want]
            for a, b in zip(got, want):
                if p.startswith("F") and math.isnan(b):
                    assert math.isnan(a), (f.name, k)
                else:
                    assert _bits(a, p) == _bits(b, p), (f.name, k, a, b)
    slave.terminate()
    slave.freeInstance()


def test_do_step_runs_h_over_the_base_tick_and_refuses_other_steps(fmus):
    module, path = fmus["mixed_Mixer"]
    md = read_model_description(str(path))
    slave = _instance(path, md)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    assert slave.getFloat32([vr["y"]]) == [1.5]  # initialisation ran no step
    slave.setFloat32([vr["airspeed"]], [20.0])
    slave.doStep(0.0, 0.06)  # three base ticks
    obj = _python(module, "Mixer")()
    obj.airspeed = 20.0
    for _ in range(3):
        obj.step()
    assert slave.getFloat32([vr["y"]]) == [obj.y] and slave.getInt32([vr["k"]]) == [obj.k] == [1]
    assert slave.getFloat64([vr["time"]]) == [0.06]
    from fmpy.fmi1 import FMICallException

    with pytest.raises(FMICallException):
        slave.doStep(0.06, 0.03)  # 1.5 base ticks
    with pytest.raises(FMICallException):
        slave.setFloat64([vr["GAIN"]], [1.0])  # a PARAM is fixed after initialisation
    slave.freeInstance()


def test_a_field_named_time_keeps_its_name(tmp_path):
    source = b"MODULE t\nCOMPONENT Clock\n  OUTPUT time: F64@s = 0\n  LOOP l PERIOD 1[s]\n    time = time + 1[s]\n  END\nEND\n"
    (path,) = emit_module(_module(source), tmp_path)
    assert validate_fmu(str(path)) == []
    names = {v.name: v.causality for v in read_model_description(str(path)).modelVariables}
    assert names == {"aero_time": "independent", "time": "output"}


def test_the_export_is_deterministic_and_refuses_what_it_cannot_export(tmp_path):
    source = tmp_path / "mixed.aero"
    source.write_bytes(MIXED)
    run = [sys.executable, "-m", "aerolang.cli", str(source), "--target", "fmu", "-o"]
    for out in ("a", "b"):
        done = subprocess.run([*run, str(tmp_path / out)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
    a, b = ((tmp_path / d / "mixed_Mixer.fmu").read_bytes() for d in ("a", "b"))
    assert a == b
    source.write_bytes(MIXED.replace(b"PARAM GAIN: F64@1/s = 0.5[1/s]", b"PARAM GAIN: F64@1/s"))
    done = subprocess.run([*run, str(tmp_path / "c")], capture_output=True, text=True)
    assert done.returncode == 1 and "PARAM GAIN has no default" in done.stderr
    assert "Traceback" not in done.stderr
