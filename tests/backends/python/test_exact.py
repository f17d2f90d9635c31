"""--exact: every F32 literal, operation, conversion and function result is binary32, checked
against binary32 arithmetic done independently with numpy.float32, and bit for bit against the
C backend (built with the host gcc through its cffi loader)."""

import math
import shutil
import struct

import numpy as np
import pytest
from aerolang.backends.python.emit import ModuleEmitter
from aerolang.backends.python.runtime import Pool as PyPool
from aerolang.ir import portable_math
from aerolang.ir.types import Int, Pool
from pybackend_support import PROGRAMS, ROOT, compile_program, import_file

from aerolang.compiler import compile_source

f = np.float32
N_SAMPLES = 400


def binary32(x: float) -> bool:
    return math.isnan(x) or struct.unpack("<f", struct.pack("<f", x))[0] == x


def same_bits(a: float, b: float) -> bool:
    """Equal values, equal signs of zero; NaNs compare by class (docs/language.md, "Execution model")."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


def samples(seed: int = 7):
    """Inputs over many binades and both signs, mostly not binary32 values themselves."""
    rng = np.random.default_rng(seed)
    for _ in range(N_SAMPLES):
        x, y = (float(rng.choice([-1, 1]) * 10.0 ** rng.uniform(-6, 6)) for _ in range(2))
        yield x, y, int(rng.integers(-(2**31), 2**31)), float(rng.normal() * 1e3)


def test_pitch_pi_loop_matches_numpy_float32(build):
    loop = build("pitch", exact=True).PitchPI(KP=2.5)
    kp, ki, limit, dt = f(2.5), f(0.5), f(1.0), f(0.01)
    integral = f(0.0)
    for k, (ref, _, _, _) in enumerate(samples()):
        ref /= 1e6  # radians
        pitch = 0.3 * math.sin(k / 7)
        loop.pitch_ref, loop.pitch = ref, pitch
        loop.step()
        err = f(ref) - f(pitch)
        integral = integral + err * dt
        rate = min(max(kp * err + ki * integral, -limit), limit)
        assert loop.integral == float(integral) and loop.rate_cmd == float(rate), k


def test_arithmetic_conversions_and_casts_match_numpy_float32(build):
    filt = build("exact32", exact=True).Filter()
    gain, tenth, to_feet = f(0.3), f(0.1), f(1 / 0.3048)
    smooth = f(0.0)
    for k, (x, y, n, wide) in enumerate(samples()):
        filt.x, filt.y, filt.n, filt.wide = x, y, n, wide
        filt.step()
        fx, fy = f(x), f(y)
        with np.errstate(all="ignore"):
            smooth = smooth + gain * (fx - smooth)
            expected = {
                "total": fx + fy * tenth,
                "product": fx * fy - gain * fx * fx,
                "ratio": fx / fy,
                "feet": fx * to_feet,
                "narrowed": f(wide) + fx,
                "counted": f(n) * tenth,
                "root": np.sqrt(fx * fx + fy * fy),
                "smooth": smooth,
            }
        for name, value in expected.items():
            assert same_bits(getattr(filt, name), float(value)), (
                k,
                name,
                getattr(filt, name),
                value,
            )
        assert filt.widened == float(smooth) * 0.1  # F64 arithmetic on a widened F32


def test_function_results_are_the_portable_binary32_functions(build):
    filt = build("exact32", exact=True).Filter()
    for x, y, _, _ in samples(11):
        filt.x, filt.y = x, y
        filt.step()
        fx, fy = float(f(x)), float(f(y))
        for value in (filt.waves, filt.angle, filt.growth, filt.distance):
            assert binary32(value)
        assert filt.angle == portable_math.atan2f(fy, fx)
        assert filt.distance == portable_math.hypotf(fx, fy)
        waves = f(portable_math.sinf(fx)) + f(portable_math.cosf(fy))
        assert same_bits(filt.waves, float(waves))
        # within one binary32 ulp of the math module's binary64 result, rounded
        assert abs(filt.angle - math.atan2(fy, fx)) <= float(np.spacing(f(abs(math.atan2(fy, fx)))))


def test_default_mode_computes_f32_in_binary64(build):
    fast, exact = build("exact32").Filter(), build("exact32", exact=True).Filter()
    for filt in (fast, exact):
        filt.x, filt.y = 1.0, 3.0
        filt.step()
    assert fast.ratio == 1.0 / 3.0 and not binary32(fast.ratio)
    assert exact.ratio == float(f(1.0) / f(3.0)) and exact.ratio != fast.ratio
    assert build("pitch", exact=True).G0 == float(f(9.80665)) and build("pitch").G0 == 9.80665


def test_exact_mode_rounds_params_and_inputs_written_by_the_environment(build):
    loop = build("pitch", exact=True).PitchPI(KP=0.1)
    assert loop.KP == float(f(0.1))
    loop.pitch_ref = 0.1  # a binary64 value; C stores it as a float
    assert loop.pitch_ref == float(f(0.1))
    loop.step()
    assert loop.integral == float(f(0.1) * f(0.01))
    loop.KI = 1 / 3  # a PARAM written after construction, as a C caller may
    assert loop.KI == float(f(1 / 3))
    with pytest.raises(AttributeError):
        loop.pich = 0.1


C_PROGRAMS = [
    "examples/pitch.aero",
    "examples/multirate.aero",
    "examples/conversions.aero",
    "examples/morphing_wing.aero",
    "tests/programs/py/exact32.aero",
]


@pytest.mark.skipif(shutil.which("gcc") is None, reason="the C backend's loader needs gcc")
@pytest.mark.parametrize("program", C_PROGRAMS)
def test_bit_identical_to_the_c_backend(program, tmp_path):
    """Every component of the program, driven with the same inputs in Python --exact and in C:
    every field (INPUTs as stored, PARAMs, OUTPUTs, STATE) has the same bits after every step."""
    from aerolang.toolchain.loader import load

    source = ROOT / program
    module = compile_source(source.read_bytes(), program, "c").module
    py = import_file(compile_program(source, tmp_path, exact=True))
    c = load(source, cache_dir=tmp_path / "c-cache")
    emitter = ModuleEmitter(module, exact=True)
    for comp in (c for c in module.components if c.loops):
        names = emitter.names[comp.name]
        py_obj, c_obj = getattr(py, names.class_name)(), getattr(c, names.class_name)()
        inputs = [f for f in comp.fields if f.kind == "INPUT"]
        watched = [
            names[f.name] for f in comp.fields if not isinstance(f.type, Int) or f.kind != "INPUT"
        ]
        for k, sample in enumerate(samples(3)):
            for field, value in zip(inputs, sample * len(inputs)):
                if isinstance(field.type, Pool):
                    continue
                value = int(value) % 1000 if isinstance(field.type, Int) else value
                setattr(py_obj, names[field.name], value)
                setattr(c_obj, names[field.name], value)
            py_obj.step()
            c_obj.step()
            for name in watched:
                a, b = getattr(py_obj, name), getattr(c_obj, name)
                pairs = zip(a, b) if isinstance(a, (Pool, PyPool)) else [(a, b)]
                assert all(same_bits(u, v) for u, v in pairs), (program, comp.name, k, name, a, b)


def test_exact32_program_exists():
    assert (PROGRAMS / "exact32.aero").exists()


@pytest.mark.skipif(shutil.which("gcc") is None, reason="the C backend's loader needs gcc")
def test_morphing_wing_controller_bit_identical_to_c_in_flight(tmp_path):
    """The case study's controller through valid readings, a sensor dropout (NaN) long enough to
    latch the fault, and recovery: the same bits as C at every step."""
    from aerolang.toolchain.loader import load

    source = ROOT / "examples" / "morphing_wing.aero"
    py = import_file(compile_program(source, tmp_path, exact=True)).MorphingWingController()
    c = load(source, cache_dir=tmp_path / "c-cache").MorphingWingController()
    watched = ("span_cmd", "camber_cmd", "fault", "mode", "bad_ticks", "engaged")
    modes = set()
    for k in range(600):
        dropout = 200 <= k < 280
        inputs = {
            "cl_meas": math.nan if dropout else 0.8 + 0.3 * math.sin(k / 17),
            "airspeed": 12.0 + 4.0 * math.cos(k / 40),
            "span_meas": 0.85 + 0.1 * math.sin(k / 23),
            "camber_meas": 0.18,
        }
        for obj in (py, c):
            for name, value in inputs.items():
                setattr(obj, name, value)
            obj.step()
        for name in watched:
            assert same_bits(float(getattr(py, name)), float(getattr(c, name))), (k, name)
        modes.add(py.mode)
    assert modes == {1, 2, 3}  # normal flight, fault hold, fault latched to safe


@pytest.mark.skipif(shutil.which("gcc") is None, reason="the C backend's loader needs gcc")
def test_proc_methods_called_from_python_round_their_arguments_as_c_does(tmp_path):
    from aerolang.toolchain.loader import load

    source = ROOT / "examples" / "morphing_wing.aero"
    py = import_file(compile_program(source, tmp_path, exact=True))
    c = load(source, cache_dir=tmp_path / "c-cache")
    py_ctrl, c_ctrl = py.MorphingWingController(), c.MorphingWingController()
    py_filter, c_filter = py.LowPass(TAU=0.3), c.LowPass(TAU=0.3)
    for k, (x, y, _, _) in enumerate(samples(5)):
        a, b, limit = x / 1e5, y / 1e5, 0.1 + k * 1e-3  # mostly not binary32 values
        assert same_bits(py_ctrl.slew(a, b, limit), c_ctrl.slew(a, b, limit)), k
        assert same_bits(
            py_filter.update(a, 0.01 + k * 1e-4), c_filter.update(a, 0.01 + k * 1e-4)
        ), k
        assert same_bits(py_filter.y, c_filter.y), k
