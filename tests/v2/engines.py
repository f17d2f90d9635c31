"""One program run three ways: the reference interpreter (ir/interpreter.py), the generated Python
with --exact, and the generated C loaded through cffi. Each engine is driven with the same
`Run` calls, so a test states a behaviour once and checks it in every engine."""

import itertools
import math
import struct
from pathlib import Path

from aerolang.backends.python.emit import ModuleEmitter, emit_module
from aerolang.ir.interpreter import Interpreter

from aerolang.compiler import compile_source
from aerolang.toolchain import generated, loader

_unique = itertools.count()


def compiled(text: str, target: str | None = None, path: str = "v2.aero"):
    result = compile_source(text.encode(), path, target)
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    return result.module


class Run:
    """One component instance in one engine: write INPUTs/PARAMs, step, read fields."""

    def __init__(self, engine: str, write, read, step, call):
        self.engine, self._write, self._read, self._step, self._call = (
            engine,
            write,
            read,
            step,
            call,
        )

    def __setitem__(self, name: str, value) -> None:
        self._write(name, value)

    def __getitem__(self, name: str):
        return self._read(name)

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self._step()

    def call(self, proc: str, *args):
        return self._call(proc, *args)


def _interpreter(module, component: str, params: dict) -> Run:
    it = Interpreter(module)
    inst = it.instantiate(component, **params)
    return Run(
        "interpreter",
        lambda n, v: it.write(inst, n, v),
        lambda n: inst.fields[n],
        lambda: it.step(inst),
        lambda p, *a: it.call(inst, p, *a),
    )


def _object_run(engine: str, obj, names) -> Run:
    return Run(
        engine,
        lambda n, v: setattr(obj, names[n], v),
        lambda n: getattr(obj, names[n]),
        obj.step,
        lambda p, *a: getattr(obj, names[p])(*a),
    )


def _python(module, component: str, params: dict, work: Path) -> Run:
    out = work / f"py{next(_unique)}"
    out.mkdir(parents=True)
    (written,) = emit_module(module, out, exact=True)
    name = f"aero_v2_{module.name}_{next(_unique)}"
    loaded = generated.import_file(written, name)
    py = ModuleEmitter(module, exact=True)
    names = py.names[component]
    obj = getattr(loaded, py.module_scope[component])(**{names[k]: v for k, v in params.items()})
    return _object_run("python", obj, names)


def _c(module, component: str, params: dict, work: Path) -> Run:
    loaded = loader.load_module(module, "-O2", work / "cffi")
    py = ModuleEmitter(module, exact=True)
    names = py.names[component]
    obj = getattr(loaded, py.module_scope[component])(**{names[k]: v for k, v in params.items()})
    return _object_run("c", obj, names)


def runs(text: str, component: str, work: Path, **params) -> list[Run]:
    """The component in every engine (the C engine from the C-checked module)."""
    return [
        _interpreter(compiled(text), component, params),
        _python(compiled(text, "py"), component, params, work),
        _c(compiled(text, "c"), component, params, work),
    ]


def bits(x) -> object:
    """A value compared bit for bit (NaNs by class, as docs/language.md, "Execution model", says)."""
    if isinstance(x, float):
        return "nan" if math.isnan(x) else struct.pack("<d", x)
    return int(x) if not isinstance(x, bool) else x


def same_everywhere(engines: list[Run], name: str):
    """The field's value, after checking every engine has the same bits."""
    values = [bits(e[name]) for e in engines]
    assert all(v == values[0] for v in values), {e.engine: e[name] for e in engines}
    return engines[0][name]
