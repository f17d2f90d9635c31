"""Issue 12's review findings other than the bounds proof (test_interval_soundness.py) and the
injection of text into generated code (test_injection.py): each reproducer, and its siblings."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest
from aerolang.backends.python.emit import ModuleEmitter, emit_module

from aerolang.compiler import compile_source
from aerolang.diagnostics import Diagnostic, note, render_text
from aerolang.fuzz.differential import InterpreterEngine, c_engine
from aerolang.source import SourceFile, Span


def cli(tmp_path: Path, source: str | bytes, *args: str, name: str = "t.aero"):
    path = tmp_path / name
    path.write_bytes(source.encode() if isinstance(source, str) else source)
    return subprocess.run(
        [sys.executable, "-m", "aerolang.cli", str(path), *args],
        capture_output=True,
        text=True,
        timeout=120,
    )


def errors(source: str, target: str | None = None) -> list[tuple[str, int]]:
    result = compile_source(source.encode(), "t.aero", target)
    return [(d.code, d.span.line) for d in result.diagnostics.sorted() if d.severity == "error"]


def python_object(module, tmp_path: Path, exact: bool, component: str = "C"):
    (path,) = emit_module(module, tmp_path / ("exact" if exact else "fast"), exact=exact)
    spec = importlib.util.spec_from_file_location(f"_rf_{exact}_{id(module)}", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    try:
        spec.loader.exec_module(mod)
    finally:
        del sys.modules[spec.name]
    return getattr(mod, ModuleEmitter(module, exact).module_scope[component])()


# --- finding 13: diagnostics never drive the terminal ---------------------------------------------


def test_control_characters_in_messages_notes_and_file_names_are_escaped():
    source = SourceFile("a\x1b[2Jb\x07.aero", "MODULE t\n")
    diag = Diagnostic(
        "E0001",
        "bad \x1b]0;title\x07 here\u202e",
        Span(1, 1, 1, 2),
        (note("see \x1b[31mred\x1b[0m", Span(1, 1, 1, 2)),),
    )
    text = render_text(diag, source)
    assert all(ch.isprintable() or ch == "\n" for ch in text), ascii(text)
    assert "\\x1b[2J" in text and "\\x07" in text and "\\u202e" in text


def test_a_bidirectional_override_in_the_source_line_is_not_shown_raw(tmp_path):
    (tmp_path / "t.aero").write_text("MODULE t\nCONST X: F64 = 1.0 \u202e\n")
    done = subprocess.run(
        [sys.executable, "-m", "aerolang.cli", "check", str(tmp_path / "t.aero")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 1 and "\u202e" not in done.stderr
    assert "U+202E RIGHT-TO-LEFT OVERRIDE" in done.stderr


# --- finding 17: look-alikes, the ohm sign, CR-only line ends -----------------------------------


def test_the_ohm_sign_means_ohm():
    source = "MODULE t\nCONST R: F64@ohm = (1.0[k\u2126] TO ohm) + 2.0[\u2126] + 2.0[\u03a9]\n"
    result = compile_source(source.encode(), "t.aero")
    assert result.ok, [d.message for d in result.diagnostics.items]
    assert result.module.consts[0].value.value == 1004


def test_a_look_alike_letter_shows_its_code_point():
    result = compile_source(
        "MODULE t\nCONST X: F64 = 1.0\nCONST \u0430: F64 = 1.0\n".encode(), "t.aero"
    )
    (d,) = result.diagnostics.items
    assert d.code == "E0001" and "U+0430 CYRILLIC SMALL LETTER A" in d.message
    assert "ASCII letter 'a'" in d.notes[0].message


# --- finding 5: a divisor that rounds to zero ---------------------------------------------------

DIVISIONS = """MODULE t
CONST TINY: F32 = 1e-50
CONST TINY64: F64 = 1e-400
COMPONENT C
  INPUT x: F32
  INPUT d: F64
  OUTPUT a: F32 = 0
  OUTPUT b: F64 = 0
  OUTPUT c: F32 = 0
  OUTPUT e: F64 = 0
  OUTPUT n: F64 = 0
  LOOP l PERIOD 1[s]
    a = x / 1e-50
    b = d / 1e-400
    c = x / TINY
    e = d / TINY64
    n = (d - d) / 1e-400
  END
END
"""


@pytest.mark.parametrize("engine", ["interpreter", "py", "py --exact", "c-O2"])
def test_a_divisor_that_rounds_to_zero_gives_inf_in_every_engine(tmp_path, engine):
    """Was ZeroDivisionError in Python (F32 --exact, F64 both modes) where C gives inf."""
    module = compile_source(DIVISIONS.encode(), "t.aero", "c").module
    inputs = {"x": 2.0, "d": -3.0}
    if engine.startswith("py"):
        obj = python_object(module, tmp_path, engine.endswith("--exact"))
        for k, v in inputs.items():
            setattr(obj, k, v)
        obj.step()
        read = lambda name: getattr(obj, name)  # noqa: E731
    else:
        runner = (
            InterpreterEngine(module)
            if engine == "interpreter"
            else c_engine(module, "-O2", tmp_path)
        )
        obj = runner.new("C")
        for k, v in inputs.items():
            runner.write(obj, k, v)
        runner.step(obj)
        read = lambda name: runner.read(obj, (name,))  # noqa: E731
    got = {name: read(name) for name in ("a", "b", "c", "e", "n")}
    expected_exact = {"a": float("inf"), "b": float("-inf"), "c": float("inf"), "e": float("-inf")}
    if engine == "py":  # F32 in binary64: 1e-50 is not zero there
        expected_exact |= {"a": 2e50, "c": 2e50}
    for name, value in expected_exact.items():
        assert got[name] == pytest.approx(value), (name, got)
    assert got["n"] != got["n"]  # 0 / 0 is NaN


# --- finding 6: valid input never ends in an internal error ---------------------------------------


@pytest.mark.parametrize(
    "source, line",
    [
        (
            "MODULE t\nCOMPONENT B\n  OUTPUT y: F32 = 0\n  LOOP init PERIOD 1[s]\n    y = y + 1.0\n"
            "  END\nEND\nCOMPONENT B_step\n  OUTPUT z: F32 = 0\nEND\n",
            8,
        ),
        (
            "MODULE t\nCOMPONENT A\n  OUTPUT z: F32 = 0\nEND\nCOMPONENT B\n  OUTPUT y: F32 = 0\n"
            "  LOOP init PERIOD 1[s]\n    y = y + 1.0\n  END\nEND\nINSTANCE B_step_init: A()\n",
            11,
        ),
        ("MODULE aero_x\nCOMPONENT B\n  OUTPUT y: F32 = 0\nEND\n", 1),
        ("MODULE AERO_RT\nCOMPONENT B\n  OUTPUT y: F32 = 0\nEND\n", 1),
        ("MODULE INT32\nCOMPONENT C\n  OUTPUT y: F32 = 0\nEND\nINSTANCE MAX: C()\n", 5),
        ("MODULE UINT8\nCOMPONENT C\n  OUTPUT y: F32 = 0\nEND\nINSTANCE MAX: C()\n", 5),
    ],
)
def test_c_name_clashes_are_diagnostics(tmp_path, source, line):
    assert errors(source, "c") == [("E0400", line)]
    done = cli(tmp_path, source, "--target", "c", "-o", str(tmp_path / "out"))
    assert done.returncode == 1 and "error[E0400]" in done.stderr, done.stderr
    assert errors(source, "py") == []  # Python has no such names


@pytest.mark.parametrize("name", ["math", "stdint", "float", "stdbool", "string", "Math", "Python"])
def test_a_module_named_like_a_standard_header_is_refused_for_c(name):
    """Was exit 0, then the generated <name>.h hid the system header and the build failed."""
    source = f"MODULE {name}\nCOMPONENT C\n  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n    y = y + 1.0\n  END\nEND\n"
    assert errors(source, "c") == [("E0400", 1)]


@pytest.mark.parametrize(
    "decls",
    [
        "COMPONENT C\n  OUTPUT H: F32 = 0\n  LOOP l PERIOD 1[s]\n    LET M_H: F32 = 1.0\n    H = M_H\n  END\nEND\nINSTANCE M_H_: C()\n",
        "COMPONENT C\n  OUTPUT M_H: F32 = 0\n  OUTPUT AERO_GEN_M_H: F32 = 0\nEND\nINSTANCE H: C()\n",
    ],
)
def test_names_like_the_header_guard_build(tmp_path, decls):
    """Was a broken build after exit 0: MODULE M with a name H or M_H met the guard M_H."""
    done = cli(tmp_path, "MODULE M\n" + decls, "--target", "c", "-o", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    built = subprocess.run(
        ["gcc", "-std=c99", "-Wall", "-Werror", "-c", "M.c", "-o", "M.o"],
        cwd=tmp_path / "out",
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert built.returncode == 0, built.stderr


HUGE_UNITS = """MODULE t
UNIT big = 1e300*m
CONST X: F64@m^{n} = 1.0[big^{n}] TO m^{n}
COMPONENT B
  INPUT x: F64@big^{n}
  OUTPUT y: F64@m^{n} = 0
  LOOP l PERIOD 1[s]
    y = x TO m^{n}
  END
END
"""


@pytest.mark.parametrize("target", ["py", "c"])
def test_a_unit_scale_beyond_10_to_the_1000_is_a_diagnostic(tmp_path, target):
    """Was OverflowError (exit 3): (1e300 m)^1000 has a scale of 300,001 digits."""
    source = HUGE_UNITS.format(n=1000)
    done = cli(tmp_path, source, "--target", target, "-o", str(tmp_path / "out"))
    assert done.returncode == 1 and "about 10^300000" in done.stderr, done.stderr
    assert errors(source, target) == [("E0107", 3), ("E0107", 5)]


@pytest.mark.parametrize("target", ["py", "c"])
def test_a_conversion_factor_beyond_binary64_is_infinite(tmp_path, target):
    """(1e300 m)^2 TO m^2 multiplies by 1e600, which rounds to inf (as IEEE rounds it)."""
    source = HUGE_UNITS.format(n=2)
    done = cli(tmp_path, source, "--target", target, "-o", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    module = compile_source(source.encode(), "t.aero", target).module
    ref = InterpreterEngine(module)
    obj = ref.new("B")
    ref.write(obj, "x", 2.0)
    ref.step(obj)
    assert ref.read(obj, ("y",)) == float("inf")


# --- finding 14: static memory ------------------------------------------------------------------


@pytest.mark.parametrize(
    "fields, ok",
    [
        ("  STATE a: POOL<F64, 2147483647>\n", False),
        ("  STATE a: POOL<F64, 2097152>\n", True),  # exactly 16 MiB
        ("  STATE a: POOL<F64, 2097152>\n  STATE b: BOOL = FALSE\n", False),
        ("  STATE a: POOL<F32, 4194304>\n  INSTANCE s: Small()\n", False),
    ],
)
def test_a_component_may_have_16_mib_of_static_memory(fields, ok):
    source = (
        f"@EMBEDDED\nMODULE t\nCOMPONENT Small\n  STATE x: I32 = 0\nEND\nCOMPONENT C\n{fields}END\n"
    )
    assert errors(source, "c") == ([] if ok else [("E0304", 6)])


# --- finding 16: @EMBEDDED reaches through sub-instances ------------------------------------------

REACHED = """MODULE t
COMPONENT Helper
  STATE buf: POOL<F32, 4>
  PROC spin(n: I32) -> F32
    LET i: I32 = 0
    WHILE i < n
      i = i + 1
    END
    RETURN deeper(n)
  END
  PROC deeper(n: I32) -> F32
    FOR j IN 0..n
    END
    RETURN buf[n] + again(n)
  END
  PROC again(n: I32) -> F32
    RETURN again(n - 1)
  END
  PROC unused(n: I32) -> F32
    LET i: I32 = 0
    WHILE i < n
      i = i + 1
    END
    RETURN 0.0
  END
END
COMPONENT Logs
  STATE log: LIST<F32>
END
COMPONENT Holder
  INSTANCE logs: Logs()
END
@EMBEDDED
COMPONENT Ctl
  INPUT k: I32
  OUTPUT y: F32 = 0
  INSTANCE h: Helper()
  INSTANCE held: Holder()
  LOOP l PERIOD 10[ms]
    y = h.spin(k)
  END
END
"""


def test_embedded_rules_reach_the_procs_of_sub_instances_it_calls():
    """Was accepted: an @EMBEDDED component called a sub-instance's PROC with WHILE and
    recursion. Everything reachable is checked; `unused`, which nothing embedded calls, is not."""
    found = errors(REACHED)
    assert found == [
        ("E0303", 6),  # WHILE in spin
        ("E0303", 12),  # FOR j IN 0..n in deeper
        ("E0304", 14),  # buf[n] in deeper
        ("E0301", 17),  # again calls itself
        ("E0300", 38),  # held contains a LIST, two levels down
    ], found
    message = next(
        d.message
        for d in compile_source(REACHED.encode(), "t.aero").diagnostics.items
        if d.span.line == 6
    )
    assert "PROC Helper.spin, called from @EMBEDDED Ctl" in message


# --- finding 10: passes linear in the program ---------------------------------------------------


def _chain_of_procs(n: int) -> str:
    lines = ["MODULE t", "COMPONENT C", "  OUTPUT y: F32 = 0"]
    for i in range(n):
        call = f"p{i + 1}(x) + 1.0" if i < n - 1 else "x"
        lines += [f"  PROC p{i}(x: F32) -> F32", f"    RETURN {call}", "  END"]
    return "\n".join([*lines, "  LOOP l PERIOD 1[s]", "    y = p0(y)", "  END", "END", ""])


def _nested_instances(n: int) -> str:
    lines = ["MODULE t", "COMPONENT A0", "  OUTPUT y: F32 = 0", "END"]
    for i in range(1, n):
        lines += [f"COMPONENT A{i}", f"  INSTANCE s: A{i - 1}()", "  OUTPUT y: F32 = 0", "END"]
    return "\n".join(lines) + "\n"


def _many_components(n: int) -> str:
    comp = "COMPONENT C{i}\n  INPUT x: F32\n  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n    y = x * 2.0\n  END\nEND\n"
    return "MODULE t\n" + "".join(comp.format(i=i) for i in range(n))


@pytest.mark.parametrize(
    "source",
    [_chain_of_procs(5000), _nested_instances(3000), _many_components(5000)],
    ids=["5000 chained PROC calls", "3000 nested sub-instances", "5000 components"],
)
def test_large_programs_compile_to_c_without_a_quadratic_pass(tmp_path, source):
    """Were over 60 s, 14 s and 40 s (recursion's cycle search from every PROC, containment from
    every component, the C backend's global names rebuilt for every body); a few seconds now
    (docs/robustness.md). A hang guard, not a timing: 300 s on a loaded machine."""
    path = tmp_path / "big.aero"
    path.write_text(source)
    done = subprocess.run(
        [sys.executable, "-m", "aerolang.cli", str(path), "--target", "c", "-o", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]


def test_cycles_are_still_found_with_tarjan():
    source = (
        "@EMBEDDED\nMODULE t\nCOMPONENT C\n"
        "  PROC f(n: I32) -> I32\n    RETURN g(n) + h(n)\n  END\n"
        "  PROC g(n: I32) -> I32\n    RETURN f(n)\n  END\n"
        "  PROC h(n: I32) -> I32\n    RETURN h(n) + k(n)\n  END\n"
        "  PROC k(n: I32) -> I32\n    RETURN n\n  END\nEND\n"
        "COMPONENT A\n  INSTANCE b: B()\nEND\nCOMPONENT B\n  INSTANCE a: A()\nEND\n"
    )
    result = compile_source(source.encode(), "t.aero")
    shown = sorted(d.message for d in result.diagnostics.items if d.code == "E0301")
    assert shown == [
        "component A contains itself: A -> B -> A",
        "component B contains itself: B -> A -> B",
        "recursion in @EMBEDDED code: C.f -> C.g -> C.f",
        "recursion in @EMBEDDED code: C.h -> C.h",
    ]


# --- finding 15: I32 and BOOL values at the Python boundary ---------------------------------------

BOUNDARY = """MODULE t
COMPONENT C
  PARAM n: I32 = 3
  INPUT k: I32
  INPUT go: BOOL
  OUTPUT y: I32 = 0
  LOOP l PERIOD 1[s]
    IF go
      y = y + k * n
    END
  END
END
"""


@pytest.mark.parametrize("engine", ["py", "py --exact", "c-O0"])
def test_i32_and_bool_inputs_refuse_what_c_cannot_hold(tmp_path, engine):
    """Was: the Python backend took 2**40, 1.5 or 5 into an I32 or BOOL INPUT; cffi refuses them.
    Both now accept the same values and refuse the others with the same exception."""
    module = compile_source(BOUNDARY.encode(), "t.aero", "c").module
    if engine == "c-O0":
        c = c_engine(module, "-O0", tmp_path)
        obj = c.new("C")
    else:
        obj = python_object(module, tmp_path, engine.endswith("--exact"))
    for name, value, error in [
        ("k", 2**40, OverflowError),
        ("k", 2**31, OverflowError),
        ("k", 1.5, TypeError),
        ("k", "1", TypeError),
        ("go", 5, OverflowError),
        ("go", 0.5, TypeError),
    ]:
        with pytest.raises(error):
            setattr(obj, name, value)
    for name, value in [("k", -(2**31)), ("k", 2**31 - 1), ("k", True), ("go", 1), ("go", True)]:
        setattr(obj, name, value)
        assert getattr(obj, name) == value
    obj.k, obj.go = 7, True
    obj.step()
    assert obj.y == 21 and obj.go is True


# --- finding 11: output written all or nothing, never through a link -----------------------------

SMALL = "MODULE t\nCOMPONENT C\n  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n    y = y + 1.0\n  END\nEND\n"


@pytest.mark.parametrize("target, name", [("c", "t.h"), ("py", "t.py")])
def test_a_symbolic_link_in_the_output_folder_is_not_followed(tmp_path, target, name):
    out = tmp_path / "out"
    out.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    (out / name).symlink_to(victim)
    done = cli(tmp_path, SMALL, "--target", target, "-o", str(out))
    assert done.returncode == 2 and "symbolic link" in done.stderr, done.stderr
    assert victim.read_text() == "precious"
    assert sorted(p.name for p in out.iterdir()) == [name]  # nothing else written either


def test_a_failure_while_writing_leaves_the_old_files(tmp_path, monkeypatch):
    """Was: a new .h beside a stale .c. Every file goes to a temporary first, then is renamed."""
    from aerolang.backends import generate, output

    out = tmp_path / "out"
    module = compile_source(SMALL.encode(), "t.aero", "c").module
    generate(module, "c", out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    real_fdopen, calls = output.os.fdopen, []

    def failing_fdopen(fd, mode):
        calls.append(fd)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        return real_fdopen(fd, mode)

    monkeypatch.setattr(output.os, "fdopen", failing_fdopen)
    changed = compile_source(SMALL.replace("1.0", "2.0").encode(), "t.aero", "c").module
    with pytest.raises(OSError, match="No space"):
        generate(changed, "c", out)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


# --- finding 9: the cffi loader -----------------------------------------------------------------

LOADED = """MODULE t
COMPONENT C
  INPUT _ptr: F32
  STATE _owner: F32 = 1.0
  OUTPUT _wrap: F32 = 0
  LOOP l PERIOD 1[s]
    _wrap = _wrap + _ptr + _owner
  END
END
INSTANCE lib: C()
INSTANCE ffi: C()
INSTANCE module: C()
INSTANCE _classes: C()
"""


def test_the_loaders_own_names_are_reserved(tmp_path):
    """Fields `_ptr`, `_owner`, `_wrap` and instances `lib`, `ffi`, `module`, `_classes` were
    shadowed by the loader's attributes; both backends now rename them the same way."""
    from aerolang.toolchain.loader import load_module

    module = compile_source(LOADED.encode(), "t.aero", "c").module
    loaded = load_module(module, "-O0", tmp_path / "cache")
    py = python_object(module, tmp_path, True)
    names = ModuleEmitter(module, True)
    for inst in ("lib", "ffi", "module", "_classes"):
        assert names.module_scope[inst] == inst + "_"
        obj = getattr(loaded, inst + "_")
        obj._ptr_ = 2.0
        obj.step()
        assert obj._wrap_ == 3.0
    assert loaded.lib is not loaded.lib_
    py._ptr_ = 2.0
    py.step()
    assert py._wrap_ == 3.0


def test_a_second_load_in_one_process_is_independent(tmp_path):
    from aerolang.toolchain.loader import load_module

    module = compile_source(LOADED.encode(), "t.aero", "c").module
    first = load_module(module, "-O0", tmp_path / "cache")
    first.lib_._ptr_ = 5.0
    first.lib_.step()
    second = load_module(module, "-O0", tmp_path / "cache")
    assert first.lib_._wrap_ == 6.0 and second.lib_._wrap_ == 0.0
    second.lib_.step()
    assert first.lib_._wrap_ == 6.0 and second.lib_._wrap_ == 1.0


SPOIL = """
import shutil, sys
from pathlib import Path
from aerolang.compiler import compile_source
from aerolang.toolchain.loader import load_module
cache = Path(sys.argv[1])
module = compile_source(open(sys.argv[2], 'rb').read(), 't.aero', 'c').module
if sys.argv[3] != 'build':
    (entry,) = [p for p in cache.iterdir() if not p.name.startswith('build-')]
    (so,) = entry.glob('*.so')
    if sys.argv[3] == 'truncate':
        so.write_bytes(so.read_bytes()[:100])
    elif sys.argv[3] == 'remove':
        so.unlink()
    elif sys.argv[3] == 'plant':
        so.write_bytes(b'\\x7fELF planted by someone else')
m = load_module(module, '-O0', cache)
obj = m.lib_
obj._ptr_ = 1.0
obj.step()
print(obj._wrap_)
"""


def test_a_spoiled_cache_entry_is_built_again(tmp_path):
    """A truncated .so failed forever with ImportError, a directory without one raised
    StopIteration, and a planted one was loaded unchecked: each entry's SHA-256 is recorded when
    it is built and checked before it is loaded."""
    source = tmp_path / "t.aero"
    source.write_text(LOADED)
    cache = tmp_path / "cache"
    for how in ("build", "truncate", "remove", "plant"):
        done = subprocess.run(
            [sys.executable, "-c", SPOIL, str(cache), str(source), how],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert done.returncode == 0 and done.stdout == "2.0\n", (how, done.stderr[-2000:])


def test_a_cache_others_may_write_to_is_refused(tmp_path):
    from aerolang.toolchain.loader import CLoadError, load_module

    cache = tmp_path / "shared"
    cache.mkdir()
    cache.chmod(0o777)
    module = compile_source(LOADED.encode(), "t.aero", "c").module
    with pytest.raises(CLoadError, match="chmod 700"):
        load_module(module, "-O0", cache)


@pytest.mark.parametrize("name", ["struct", "math", "typing", "operator"])
def test_a_module_named_like_the_standard_library_imports_in_python(tmp_path, name):
    """Sibling of finding 8 for Python: `MODULE struct` wrote struct.py, which hid the standard
    module the runtime imports (a circular import). The file is `struct_.py`, like a keyword."""
    source = SMALL.replace("MODULE t", f"MODULE {name}")
    done = cli(tmp_path, source, "--target", "py", "--exact", "-o", str(tmp_path / "out"))
    assert done.returncode == 0 and f"{name}_.py" in done.stderr, done.stderr
    ran = subprocess.run(
        [sys.executable, "-c", f"import {name}_ as m; c = m.C(); c.step(); print(c.y)"],
        cwd=tmp_path / "out",
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert ran.stdout == "1.0\n", ran.stderr
