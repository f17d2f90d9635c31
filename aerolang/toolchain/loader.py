"""Load a program's generated C into Python through cffi (API mode), behind the same interface as
the Python backend's classes, so the simulator and the tests can swap one for the other.

`load("prog.aero")` compiles the program for C, builds the generated files with the host gcc
(ISO C99, -ffp-contract=off: the flags under which the C results are bit-identical to the
Python backend's --exact mode) into an extension module, and returns a `CModule`: one class per
COMPONENT (constructor taking the PARAMs as keyword arguments, attributes for every PARAM, INPUT,
OUTPUT and STATE, POOLs as fixed-length views, `step()`, `step_<loop>()`, PROC methods) and the
module-level INSTANCEs as attributes. Names are the Python backend's (keywords get a trailing
underscore). Builds are cached by a hash of everything that goes into them.

An out-of-range POOL index outside @EMBEDDED records its source line in the C struct (the C
code stays inside the pool, docs/c-backend.md); the wrapper turns that into the Python backend's
PoolIndexError after the call.
"""

from __future__ import annotations

import os
import subprocess
from functools import cache
from pathlib import Path

from aerolang.backends.c import emit
from aerolang.backends.c import symbols as sym
from aerolang.backends.c.literals import c_type, enum_storage
from aerolang.backends.python.emit import ModuleEmitter
from aerolang.backends.python.runtime import PoolIndexError
from aerolang.compiler import compile_source
from aerolang.diagnostics import render_text
from aerolang.ir import interface, nodes
from aerolang.ir.types import Pool
from aerolang.ir.walk import instructions
from aerolang.toolchain.cffi_build import BuildError, Extension, build_cached

OPT_LEVELS = ("-O0", "-O1", "-O2", "-O3", "-Os")
CFLAGS = ("-std=c99", "-ffp-contract=off", "-fno-fast-math", "-Wno-unused-function")
CDEF_TYPES = "typedef float float32_t;\ntypedef double float64_t;\n"


class CLoadError(RuntimeError):
    """The program has errors, or the C build failed; the message says which and why."""


def default_cache_dir() -> Path:
    """$AEROLANG_CACHE, else $XDG_CACHE_HOME/aerolang/c, else ~/.cache/aerolang/c."""
    if os.environ.get("AEROLANG_CACHE"):
        return Path(os.environ["AEROLANG_CACHE"])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "aerolang" / "c"


def load(path: str | Path, opt: str = "-O2", cache_dir: str | Path | None = None) -> CModule:
    """Compile the AeroLang file at `path` for C and load it (see the module docstring)."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as err:
        raise CLoadError(f"cannot read {path}: {err.strerror}") from None
    result = compile_source(data, str(path), "c")
    if not result.ok:
        text = "\n".join(
            render_text(d, result.source)
            for d in result.diagnostics.sorted()
            if d.severity == "error"
        )
        raise CLoadError(f"{path} has errors:\n{text}")
    return load_module(result.module, opt, cache_dir)


def load_module(
    module: nodes.Module, opt: str = "-O2", cache_dir: str | Path | None = None
) -> CModule:
    if opt not in OPT_LEVELS:
        raise CLoadError(
            f"unknown optimisation level {opt!r}; choose one of {', '.join(OPT_LEVELS)}"
        )
    header, source = emit.generate(module)
    files = {name: (emit.runtime_dir() / name).read_bytes() for name in emit.RUNTIME_FILES}
    files[f"{module.name}.h"] = header.encode()
    files[f"{module.name}.c"] = source.encode()
    extension = Extension(
        stem=f"_aero_{module.name}",
        cdef=_cdef(module),
        preamble=f'#include "{module.name}.h"',
        files=files,
        sources=(f"{module.name}.c", "aero_math.c"),
        compile_args=(*CFLAGS, opt),
        libraries=("m",),
        key=(_gcc_version(),),
    )
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    # The module-level INSTANCEs are C globals, one copy per loaded shared object: a second load
    # of the same program gets a build of its own, so initialising it leaves the first alone.
    digest = extension.digest()
    fresh = bool(module.instances) and digest in _LOADED
    try:
        built = build_cached(extension, cache, fresh=fresh)
    except BuildError as err:
        raise CLoadError(f"building the C code of module {module.name} failed: {err}") from None
    _LOADED.add(digest)
    return CModule(module, built)


_LOADED: set[str] = set()  # the digests loaded in this process


@cache
def _gcc_version() -> str:
    try:
        return subprocess.run(
            ["gcc", "--version"], capture_output=True, text=True, check=True
        ).stdout
    except (OSError, subprocess.CalledProcessError) as err:
        raise CLoadError(f"the host C compiler gcc is not usable: {err}") from None


def _cdef(module: nodes.Module) -> str:
    """The declarations cffi needs: the structs (exact layout, checked by cffi against the
    compiler's), the functions and the module-level objects."""
    symbols = sym.build(module)
    comps = {c.name: c for c in module.components}
    lines = [CDEF_TYPES]
    lines += [f"typedef {enum_storage(t)} {c_type(t)};" for t in module.enums]
    for name in emit.dependency_order(module):
        struct = emit.component_struct(comps[name], symbols, comps)  # the header's own layout
        lines += [
            "typedef struct {",
            *(f"    {m.decl.rstrip()}" for m in struct.members),
            f"}} {struct.name};",
        ]
    for name in emit.dependency_order(module):
        comp, cs = comps[name], symbols.components[name]
        lines.append(f"void {cs.init}({cs.c_type} *self);")
        if comp.loops:
            lines.append(f"void {cs.step}({cs.c_type} *self);")
        lines += [f"void {cs.loops[loop.name]}({cs.c_type} *self);" for loop in comp.loops]
        for proc in comp.procs:
            lines.append(emit.proc_signature(comp, proc, symbols) + ";")
    for inst in module.instances:
        lines.append(
            f"extern {symbols.components[inst.component].c_type} {symbols.instances[inst.name].c_name};"
        )
    if module.instances:
        lines.append(f"void {symbols.init}(void);")
    return "\n".join(lines) + "\n"


class PoolView:
    """A POOL field of a loaded C object: fixed length, indices 0..N-1 (a negative index never
    counts from the end), the Python backend's PoolIndexError outside."""

    __slots__ = ("_array", "_name", "_size")

    def __init__(self, array, name: str, size: int):
        self._array, self._name, self._size = array, name, size

    def _check(self, index) -> int:
        if index.__class__ is not int or not 0 <= index < self._size:
            raise PoolIndexError(
                f"index {index!r} is outside POOL '{self._name}' "
                f"(valid indices 0..{self._size - 1}, length {self._size})"
            )
        return index

    def __len__(self) -> int:
        return self._size

    def __getitem__(self, index: int):
        return self._array[self._check(index)]

    def __setitem__(self, index: int, value) -> None:
        self._array[self._check(index)] = value

    def __iter__(self):
        return iter([self._array[k] for k in range(self._size)])

    def __repr__(self) -> str:
        return f"PoolView({self._name!r}, {list(self)!r})"


class CModule:
    """A loaded program: a class per COMPONENT and the module-level INSTANCEs, under the Python
    backend's names."""

    def __init__(self, module: nodes.Module, extension):
        self.ffi, self.lib = extension.ffi, extension.lib
        self.module = module
        symbols = sym.build(module)
        py = ModuleEmitter(module, exact=True)
        self._classes: dict[str, type] = {}
        comps = {c.name: c for c in module.components}
        faults = _fault_sites(module)
        # the interface (docs/interface.md) under the names this wrapper gives the fields
        document = {**py.interface(), "target": "c-cffi"}
        for comp in module.components:
            cls = _component_class(comp, comps, symbols, py, self, faults)
            cls.__interface__ = interface.component_document(document, comp.name)
            self._classes[comp.name] = cls
            setattr(self, py.module_scope[comp.name], cls)
        if module.instances:
            getattr(self.lib, symbols.init)()
        for inst in module.instances:
            pointer = self.ffi.addressof(self.lib, symbols.instances[inst.name].c_name)
            setattr(self, py.module_scope[inst.name], self._classes[inst.component]._wrap(pointer))


def _fault_sites(module: nodes.Module) -> dict[tuple[str, int], list[str]]:
    """(component, source line) -> the POOLs indexed at run time on that line."""
    sites: dict[tuple[str, int], list[str]] = {}
    for comp in module.components:
        if comp.embedded:
            continue
        for body in [p.body for p in comp.procs] + [loop.body for loop in comp.loops]:
            for i in instructions(body):
                if isinstance(i, (nodes.Load, nodes.Store)) and not isinstance(
                    i.index, nodes.Const
                ):
                    names = sites.setdefault((comp.name, i.span.line), [])
                    pool = (
                        ".".join((*i.pool.path, i.pool.name))
                        if isinstance(i.pool, nodes.FieldRef)
                        else i.pool.name
                    )
                    if pool not in names:
                        names.append(pool)
    return sites


def _component_class(comp, comps, symbols, py, loaded: CModule, faults) -> type:
    """A Python class over `<module>_<Name>_t`: properties for the fields, methods for the
    functions, each call followed by the fault check of the component and its sub-instances."""
    ffi, lib = loaded.ffi, loaded.lib
    cs = symbols.components[comp.name]
    names = py.names[comp.name]
    checked_paths = _checked_paths(comp, comps, symbols)
    source = Path(loaded.module.source_path).name

    def raise_faults(pointer) -> None:
        for path, comp_name in checked_paths:
            target = pointer
            for member in path:
                target = ffi.addressof(target[0], member)
            line = target.aero_fault
            if line:
                target.aero_fault = 0
                pools = " or ".join(f"'{p}'" for p in faults.get((comp_name, line), ["?"]))
                raise PoolIndexError(
                    f"{source}:{line}: index outside POOL {pools} (the C code used the "
                    "nearest element)"
                )

    def make_init():
        params = [f for f in comp.fields if f.kind == "PARAM"]

        def __init__(self, **kwargs):
            unknown = set(kwargs) - {names[f.name] for f in params}
            if unknown:
                raise TypeError(
                    f"{names.class_name}() got unexpected keyword arguments {sorted(unknown)}"
                )
            object.__setattr__(self, "_owner", ffi.new(f"{cs.c_type} *"))
            object.__setattr__(self, "_ptr", self._owner)
            getattr(lib, cs.init)(self._ptr)
            for f in params:
                if names[f.name] in kwargs:
                    setattr(self, names[f.name], kwargs[names[f.name]])
                elif f.init is None:
                    raise TypeError(
                        f"{names.class_name}() missing keyword argument {names[f.name]!r} (a PARAM "
                        "without default)"
                    )

        return __init__

    namespace: dict = {
        "__slots__": ("_owner", "_ptr"),
        "__init__": make_init(),
        "__doc__": f"COMPONENT {comp.name} of {loaded.module.name}, compiled C loaded through cffi.",
    }

    @classmethod
    def _wrap(cls, pointer):
        obj = object.__new__(cls)
        object.__setattr__(obj, "_owner", None)
        object.__setattr__(obj, "_ptr", pointer)
        return obj

    namespace["_wrap"] = _wrap
    for f in comp.fields:
        namespace[names[f.name]] = _field_property(f, cs.fields[f.name])
    for inst in comp.instances:
        namespace[names[inst.name]] = _instance_property(
            inst, cs.instances[inst.name].c_name, loaded
        )
    check = raise_faults if checked_paths else None  # @EMBEDDED code records no faults
    for loop in comp.loops:
        namespace[names.loops[loop.name]] = _method(getattr(lib, cs.loops[loop.name]), check)
    if comp.loops:
        namespace["step"] = _method(getattr(lib, cs.step), check)
    for proc in comp.procs:
        namespace[names[proc.name]] = _proc_method(
            getattr(lib, cs.procs[proc.name].c_name), cs.procs[proc.name].takes_self, check
        )
    return type(names.class_name, (), namespace)


def _checked_paths(comp, comps, symbols, prefix=()) -> list[tuple[tuple[str, ...], str]]:
    """Member paths from a component to itself and every sub-instance that records faults."""
    cs = symbols.components[comp.name]
    found = [(prefix, comp.name)] if cs.checked else []
    for inst in comp.instances:
        found += _checked_paths(
            comps[inst.component], comps, symbols, prefix + (cs.instances[inst.name].c_name,)
        )
    return found


def _instance_property(inst: nodes.Instance, member: str, loaded: CModule) -> property:
    def get(self):
        return loaded._classes[inst.component]._wrap(loaded.ffi.addressof(self._ptr[0], member))

    return property(get, doc=f"INSTANCE {inst.name}: {inst.component}")


def _field_property(f: nodes.Field, member: str) -> property:
    if isinstance(f.type, Pool):
        size = f.type.size

        def get_pool(self):
            return PoolView(getattr(self._ptr, member), f.name, size)

        def set_pool(self, values):
            values = list(values)
            if len(values) != size:
                raise ValueError(
                    f"POOL '{f.name}' holds {size} elements, but {len(values)} values were given"
                )
            array = getattr(self._ptr, member)
            for k, v in enumerate(values):
                array[k] = v

        return property(get_pool, set_pool, doc=f"{f.kind} {f.written}")

    def get(self):
        return getattr(self._ptr, member)

    def set_(self, value):
        setattr(self._ptr, member, value)

    return property(get, set_, doc=f"{f.kind} {f.written}")


def _method(function, raise_faults):
    if raise_faults is None:

        def method(self):
            function(self._ptr)

        return method

    def checked_method(self):
        function(self._ptr)
        raise_faults(self._ptr)

    return checked_method


def _proc_method(function, takes_self: bool, raise_faults):
    def method(self, *args):
        result = function(self._ptr, *args) if takes_self else function(*args)
        if raise_faults is not None:
            raise_faults(self._ptr)
        return result

    return method
