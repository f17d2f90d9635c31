"""The cffi loader: the Python backend's interface over the compiled C, its cache, its errors,
and the defined behaviour of an out-of-range POOL index outside @EMBEDDED."""

import pytest
from aerolang.backends.python.runtime import PoolIndexError
from c_support import EXAMPLES, ROOT, compile_c, python_exact

from aerolang.toolchain import loader

FAULTS = ROOT / "tests" / "programs" / "c" / "faults.aero"
STRUCTURE = ROOT / "tests" / "programs" / "c" / "structure.aero"
PITCH = ROOT / "examples" / "pitch.aero"


def test_interface_matches_the_python_backend(cffi_cache, tmp_path):
    c = loader.load(PITCH, "-O2", cffi_cache)
    py = python_exact(PITCH, tmp_path)
    for name in ("KP", "KI", "RATE_MAX", "pitch_ref", "pitch", "rate_cmd", "integral"):
        assert getattr(c.pitch_loop, name) == getattr(py.pitch_loop, name)
    assert c.pitch_loop.KP == 2.5  # the INSTANCE's PARAM argument
    a, b = c.PitchPI(KI=0.25), py.PitchPI(KI=0.25)
    for obj in (a, b):
        obj.pitch_ref = 0.2
        for _ in range(5):
            obj.step_control()
    assert (a.rate_cmd, a.integral) == (b.rate_cmd, b.integral)
    assert a.saturate(3.0, 1.5) == b.saturate(3.0, 1.5) == 1.5


def test_sub_instances_pools_and_keyword_names(cffi_cache):
    m = loader.load(STRUCTURE, "-O2", cffi_cache)
    machine = m.Machine(int_=0.5, for_=2)  # PARAMs named like C/Python keywords
    assert (machine.int_, machine.for_) == (0.5, 2)
    assert len(machine.buf) == 8 and list(machine.buf) == [0.5] * 8
    machine.buf[3] = 2.0
    assert machine.buf[3] == 2.0
    with pytest.raises(PoolIndexError):
        machine.buf[8]
    with pytest.raises(PoolIndexError):
        machine.buf[-1]  # never counts from the end
    machine.lp.in_ = 1.0  # a sub-instance's INPUT through the parent
    machine.lp.step()
    assert machine.lp.out == 0.125
    assert m.machine.int_ == 2.5 and m.machine.for_ == 5


def test_missing_and_unknown_params_are_clear_errors(cffi_cache):
    m = loader.load(FAULTS, "-O0", cffi_cache)
    with pytest.raises(TypeError, match="gain"):
        m.Buffer()
    with pytest.raises(TypeError, match="nonsense"):
        m.Buffer(gain=1.0, nonsense=2)


def test_out_of_range_index_raises_like_python_and_stays_inside_the_pool(cffi_cache, tmp_path):
    m = loader.load(FAULTS, "-O2", cffi_cache)
    py = python_exact(FAULTS, tmp_path)
    c, p = m.Buffer(gain=2.0), py.Buffer(gain=2.0)
    for obj in (c, p):
        obj.at, obj.value = 2, 1.5
        obj.step()
    assert list(c.cells) == list(p.cells) == [0.0, 0.0, 3.0, 0.0]
    for obj in (c, p):
        obj.at = 9
        with pytest.raises(PoolIndexError, match=r"faults\.aero:18"):
            obj.step()
    # C wrote the nearest element, never the STATE after the pool, and the fault is cleared
    assert list(c.cells) == [0.0, 0.0, 3.0, 3.0] and c.guard == 7.0
    c.at = 1
    c.step()
    with pytest.raises(PoolIndexError, match=r"faults\.aero:14"):
        c.read(-3)
    assert c.read(2) == 3.0


def test_cache_reuses_the_build(cffi_cache):
    module = compile_c(EXAMPLES[0])
    loader.load_module(module, "-O1", cffi_cache)
    built = sorted(p.name for p in cffi_cache.iterdir())
    again = loader.load_module(module, "-O1", cffi_cache)
    assert sorted(p.name for p in cffi_cache.iterdir()) == built
    assert again.lib is not None


def test_a_relative_cache_directory(tmp_path, monkeypatch):
    """cffi compiles from inside the build directory; a relative cache path once broke the build."""
    monkeypatch.chdir(tmp_path)
    loaded = loader.load(PITCH, "-O0", "relative-cache")
    assert loaded.PitchPI is not None and (tmp_path / "relative-cache").is_dir()


def test_bad_program_and_bad_options(tmp_path, cffi_cache):
    bad = tmp_path / "bad.aero"
    bad.write_text("MODULE bad\nCOMPONENT C\n  STATE log: LIST<F32>\nEND\n")
    with pytest.raises(loader.CLoadError, match="E0400"):
        loader.load(bad, "-O2", cffi_cache)
    with pytest.raises(loader.CLoadError, match="cannot read"):
        loader.load(tmp_path / "missing.aero", "-O2", cffi_cache)
    with pytest.raises(loader.CLoadError, match="optimisation level"):
        loader.load(PITCH, "-Ofast", cffi_cache)
