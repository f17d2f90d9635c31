"""Names: C keywords, header names and the runtime's prefix are mangled; a PROC whose C name
would equal a section-9 name is renamed; collisions that cannot be renamed are clear errors."""

from aerolang.backends.c import emit
from c_support import STRICT, gcc

from aerolang.compiler import compile_source


def _module(text: str):
    result = compile_source(text.encode(), "names.aero", "c")
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    return result.module


AWKWARD = """MODULE names
COMPONENT C
  PARAM double: F32 = 1.0
  INPUT NAN: F32
  INPUT aero_tick: I32
  OUTPUT t1: F32 = 0
  STATE int32_t: I32 = 0
  PROC step(x: F32) -> F32
    LET sqrt = x * double
    LET self = sqrt + 1.0
    LET t2 = self * 2.0
    RETURN t2
  END
  LOOP init PERIOD 1[ms]
    LET _hidden = NAN
    t1 = step(_hidden)
    int32_t = int32_t + aero_tick
  END
END
"""


def test_awkward_names_compile_strict(tmp_path, toolchain):
    module = _module(AWKWARD)
    header, source = emit.generate(module)
    assert (
        "float32_t double_;" in header
        and "float32_t NAN_;" in header
        and "int32_t int32_t_;" in header
    )
    assert "int32_t user_aero_tick;" in header and "float32_t t1;" in header
    assert "float32_t names_C_step_(" in header  # names_C_step is the section-9 step function
    assert "void names_C_step_init(" in header
    assert (
        "float32_t sqrt_ =" in source
        and "float32_t self_ =" in source
        and "float32_t t2_ =" in source
    )
    assert "float32_t user_hidden =" in source
    emit.emit_module(module, tmp_path)
    done = gcc("gcc", "host", [*STRICT, "-c", "names.c", "-o", "names.o"], cwd=tmp_path)
    assert done.returncode == 0 and done.stderr == "", done.stderr


def _c_errors(text: str) -> list[str]:
    result = compile_source(text.encode(), "names.aero", "c")
    return [f"{d.code} {d.message}" for d in result.diagnostics.sorted()]


def test_colliding_section9_names_are_an_error():
    """A diagnostic of --target c (E0400), never an exception out of the backend."""
    (error,) = _c_errors(
        "MODULE m\nCOMPONENT B_step\n  LOOP run PERIOD 1[ms]\n  END\nEND\n"
        "COMPONENT B\n  LOOP init PERIOD 1[ms]\n  END\nEND\n"
    )
    assert error.startswith("E0400") and "m_B_step_init" in error


def test_runtime_prefix_is_reserved_for_modules():
    (error,) = _c_errors("MODULE aero_math\nCOMPONENT C\n  LOOP run PERIOD 1[ms]\n  END\nEND\n")
    assert error.startswith("E0400") and "aero_" in error
