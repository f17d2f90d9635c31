"""`aerolangc --target py`: the typed IR of a module -> DIR/<module>.py (docs/language.md, "Generated code").

Every decision is made here and in body.py/operators.py; templates/module.j2 only lays the
pieces out. The output depends on the IR and the mode alone (no clock, no hash order), so it is
byte-identical from run to run.
"""

import re
import sys
from fractions import Fraction
from math import lcm
from pathlib import Path

from aerolang.backends.output import write_files
from aerolang.backends.python import runtime
from aerolang.backends.python.body import BodyEmitter, instr_operands, temp_uses
from aerolang.backends.python.names import PYTHON_KEYWORDS, Scope, python_name
from aerolang.backends.python.operators import Printer, enum_member
from aerolang.backends.python.text import comment, string
from aerolang.backends.templating import render
from aerolang.ir import contracts, interface, nodes, portable_math
from aerolang.ir.passes.bounds import IndexRanges as Ranges
from aerolang.ir.types import Bool, Enum, Float, Int, List, Pool
from aerolang.ir.walk import instructions

RUNTIME_MODULE = "aerolang.backends.python.runtime"
PORTABLE_MODULE = "aerolang.ir.portable_math"
# The cffi loader (aerolang/toolchain/loader.py) presents the same names on its wrappers and
# keeps its own state beside them: a module attribute or member named like one is renamed in
# both (`lib` becomes `lib_`), so neither hides the other.
LOADER_MODULE_NAMES = frozenset({"ffi", "lib", "module", "_classes"})
LOADER_MEMBER_NAMES = frozenset({"_owner", "_ptr", "_wrap", "__interface__"})
GENERATED_NAMES = (
    frozenset(runtime.__all__)
    | frozenset(portable_math.__all__)
    | frozenset({"ClassVar"})
    | LOADER_MODULE_NAMES
)
TICK = "_tick"


def emit_module(
    module: nodes.Module, out_dir: Path, exact: bool = False, check_contracts: bool = False
) -> list[Path]:
    """`check_contracts`: --contracts check (ir/contracts.py); off, clauses generate no code."""
    text = module_text(contracts.check_contracts(module) if check_contracts else module, exact)
    return write_files(Path(out_dir), {f"{module_file_stem(module.name)}.py": text.encode("utf-8")})


def module_file_stem(name: str) -> str:
    """The import name of the generated module: a keyword cannot be imported, and a module named
    `aerolang` or like a module of Python's standard library (`struct`, `math`, `typing`) would
    hide the one its own imports, or the runtime's, come from (issue 12)."""
    hides = name == "aerolang" or name in sys.stdlib_module_names
    return name + "_" if name in PYTHON_KEYWORDS or hides else name


def module_text(module: nodes.Module, exact: bool = False) -> str:
    return ModuleEmitter(module, exact).text()


class ComponentNames:
    """Python names of one component's class and members."""

    def __init__(self, comp: nodes.Component, class_name: str, module_names: set[str]):
        self.class_name = class_name
        self.loops = {loop.name: f"step_{loop.name}" for loop in comp.loops}
        reserved = {"self", "step", TICK, *self.loops.values(), *LOADER_MEMBER_NAMES}
        self.scope = Scope(reserved)
        for f in comp.fields:
            # A PARAM is also a constructor argument, so it must not hide a module-level name
            # that __init__ uses (Pool, f32, a sub-component's class).
            if f.kind == "PARAM":
                self.scope.names[f.name] = python_name(f.name, self.scope._taken() | module_names)
            else:
                self.scope.add(f.name)
        for inst in comp.instances:
            self.scope.add(inst.name)
        for proc in comp.procs:
            self.scope.add(proc.name)
        for table in comp.tables:
            self.scope.add(table.name)

    def __getitem__(self, source_name: str) -> str:
        return self.scope[source_name]


class ModuleEmitter:
    def __init__(self, module: nodes.Module, exact: bool):
        self.m = module
        self.exact = exact
        # The file name only: the output must not depend on the directory it was compiled from.
        self.source_name = Path(module.source_path).name
        self.used: set[str] = set()
        self.module_scope = Scope(GENERATED_NAMES | {"IntEnum"})
        for t in module.enums:
            self.module_scope.add(t.name)
        for c in module.consts:
            self.module_scope.add(c.name)
        for comp in module.components:
            self.module_scope.add(comp.name)
        for inst in module.instances:
            self.module_scope.add(inst.name)
        module_names = set(self.module_scope.names.values()) | GENERATED_NAMES
        self.components = {c.name: c for c in module.components}
        self._ranges: dict[str, Ranges] = {}
        self._stored: dict[str, dict[str, str]] = {}
        self._interface: dict | None = None
        self.const_values = {c.name: c.value.value for c in module.consts}
        self.names = {
            c.name: ComponentNames(c, self.module_scope[c.name], module_names)
            for c in module.components
        }

    # --- the whole file -----------------------------------------------------------------------
    def text(self) -> str:
        enums = [self.enum_class(t) for t in self.m.enums]
        consts = [self.const_line(c) for c in self.m.consts]
        classes = [self.component(c) for c in self.m.components]
        instances = [
            f"{self.module_scope[i.name]} = {self.construct(i)}  # "
            + comment(f"INSTANCE {i.name}: {i.component}")
            for i in self.m.instances
        ]
        return render(
            "python/templates/module.j2",
            source=comment(self.source_name),
            module=comment(self.m.name),
            exact=self.exact,
            imports=self.imports(),
            enums=enums,
            consts=consts,
            classes=classes,
            instances=instances,
        )

    def imports(self) -> list[str]:
        portable = sorted(n for n in self.used if self.exact and n in portable_math.__all__)
        local = sorted(n for n in self.used if n not in portable)
        generated = [
            _import_line(mod, names)
            for mod, names in sorted(((PORTABLE_MODULE, portable), (RUNTIME_MODULE, local)))
            if names
        ]
        standard = ["from enum import IntEnum"] if self.m.enums else []
        if self.m.components:
            standard.append("from typing import ClassVar")
        if not standard:
            return generated
        # the standard library in a group of its own, as isort orders them
        return [*standard, *([""] if generated else []), *generated]

    def printer(self, comp: nodes.Component, local_name, ranges) -> Printer:
        return Printer(
            self.exact,
            self.used,
            local_name=local_name,
            field_path=lambda ref: self.field_path(comp, ref),
            const_name=lambda n: self.module_scope[n],
            enum_class=lambda n: self.module_scope[n],
            table_method=lambda n: self.names[comp.name][n],
            proc_method=lambda call: self.proc_path(comp, call),
            const_value=lambda name: self.const_values[name],
            fits_i32=lambda instr: ranges.of_instr(instr, 0) is not None,
            in_range=lambda index, size: _unchecked_index(ranges, index, size, comp.embedded),
        )

    def enum_class(self, t: Enum) -> dict:
        """An ENUM as an IntEnum: its values are 0, 1, ... as in C and the interpreter."""
        return {
            "name": self.module_scope[t.name],
            "doc": f"ENUM {t.name} = {' | '.join(t.members)}",
            "members": [(enum_member(t, m), k) for k, m in enumerate(t.members)],
        }

    def const_line(self, c: nodes.ConstDef) -> str:
        value = self.scratch().literal(c.value).text
        return f"{self.module_scope[c.name]} = {value}  # " + comment(f"CONST {c.type}")

    # --- names across components ----------------------------------------------------------------
    def field_path(self, comp: nodes.Component, ref: nodes.FieldRef) -> str:
        owner = comp
        parts = ["self"]
        for sub in ref.path:
            parts.append(self.names[owner.name][sub])
            owner = self.components[next(i.component for i in owner.instances if i.name == sub)]
        # An I32 or BOOL behind a boundary property is read and written through its slot: what
        # the generated code stores is always in range, and the step pays no property call.
        direct = self.boundary_properties(owner).get(ref.name) in ("i32_field", "bool_field")
        parts.append(
            self.stored_binary32(owner)[ref.name] if direct else self.names[owner.name][ref.name]
        )
        return ".".join(parts)

    def proc_path(self, comp: nodes.Component, call: nodes.ProcCall) -> str:
        parts = ["self"] + [self.names[comp.name][sub] for sub in call.path]
        return ".".join(parts + [self.names[call.component][call.proc]])

    def construct(self, inst: nodes.Instance) -> str:
        names = self.names[inst.component]
        literal = self.scratch()
        args = ", ".join(f"{names[n]}={literal.literal(v).text}" for n, v in inst.args)
        return f"{names.class_name}({args})"

    # --- one class ----------------------------------------------------------------------------
    def component(self, comp: nodes.Component) -> dict:
        names = self.names[comp.name]
        stored = self.stored_binary32(comp)
        kinds = self.boundary_properties(comp)
        members = [stored.get(f.name, names[f.name]) for f in comp.fields] + [
            names[i.name] for i in comp.instances
        ]
        if len(comp.loops) > 1:
            members.append(TICK)
        return {
            "name": names.class_name,
            "doc": comment(self.class_doc(comp)),
            "interface": self.interface_lines(comp),
            "slots": _slots(members),
            "properties": [
                f'{names[f.name]} = {self.need(kinds[f.name])}("{stored[f.name]}")  # '
                + comment(f"{f.kind} {f.written}")
                for f in comp.fields
                if f.name in stored
            ],
            "signature": self.signature(comp),
            "init": self.init_lines(comp),
            "methods": [self.table(comp, t) for t in comp.tables]
            + [self.proc(comp, p) for p in comp.procs]
            + [self.loop(comp, loop) for loop in comp.loops],
            "step": self.step(comp),
        }

    def interface_lines(self, comp: nodes.Component) -> list[str]:
        """`__interface__` (LANGUAGE.md section 14): the module's interface document restricted to
        this class, spelled with its Python attribute names."""
        doc = interface.component_document(self.interface(), comp.name)
        return f"__interface__: ClassVar[dict] = {python_literal(doc)}".split("\n")

    def interface(self) -> dict:
        """The module's interface document, spelled with the Python names."""
        if self._interface is None:
            self._interface = interface.document(
                self.m,
                "py-exact" if self.exact else "py",
                lambda c, f: self.names[c.name][f.name],
                self.access,
            )
        return self._interface

    def access(self, comp: nodes.Component) -> dict[str, str]:
        names = self.names[comp.name]
        loops = {f"loop {name}": method for name, method in names.loops.items()}
        return {"class": names.class_name, "step": "step", **loops}

    def boundary_properties(self, comp: nodes.Component) -> dict[str, str]:
        """The PARAMs and INPUTs the environment writes that are properties, with the runtime's
        property for each: under --exact an F32 one stores the value rounded to binary32 (as C
        stores a float); in both modes an I32 or BOOL one refuses what C's field cannot hold,
        as the cffi loader does (docs/python-backend.md)."""
        kinds = {}
        for f in comp.fields:
            if f.kind not in ("PARAM", "INPUT"):
                continue
            if isinstance(f.type, Float) and f.type.bits == 32 and self.exact:
                kinds[f.name] = "binary32_field"
            elif isinstance(f.type, Int):
                kinds[f.name] = "i32_field"
            elif isinstance(f.type, Bool):
                kinds[f.name] = "bool_field"
        return kinds

    def stored_binary32(self, comp: nodes.Component) -> dict[str, str]:
        """Each field behind a property (`boundary_properties`) and the slot that holds it."""
        if comp.name not in self._stored:
            names = self.names[comp.name]
            self._stored[comp.name] = {
                name: names.scope.fresh(f"_{names[name]}")
                for name in self.boundary_properties(comp)
            }
        return self._stored[comp.name]

    def class_doc(self, comp: nodes.Component) -> str:
        where = f"{self.source_name}:{comp.span.line}"
        embedded = ", @EMBEDDED" if comp.embedded else ""
        if not comp.loops:
            return f"COMPONENT {comp.name} ({where}{embedded}): no LOOP."
        groups = "one rate group" if len(comp.loops) == 1 else f"{len(comp.loops)} rate groups"
        assert comp.base_tick_seconds is not None  # a component with LOOPs has a base tick
        return f"COMPONENT {comp.name} ({where}{embedded}): {groups}, base tick {_seconds(comp.base_tick_seconds)}."

    def signature(self, comp: nodes.Component) -> str:
        names = self.names[comp.name]
        literal = self.scratch()
        params = []
        for f in comp.fields:
            if f.kind != "PARAM":
                continue
            name = names[f.name]
            if isinstance(f.type, Pool):
                params.append(f"{name}: list | None = None")
            elif f.init is None:
                params.append(f"{name}: {_annotation(f.type)}")
            else:
                params.append(f"{name}: {_annotation(f.type)} = {literal.literal(f.init).text}")
        return "self, *, " + ", ".join(params) if params else "self"

    def scratch(self) -> Printer:
        """A Printer for constants outside any body (defaults, CONSTs, instance arguments)."""
        return Printer(self.exact, self.used, enum_class=lambda n: self.module_scope[n])

    def init_lines(self, comp: nodes.Component) -> list[str]:
        names = self.names[comp.name]
        literal = self.scratch()
        lines = []
        for f in comp.fields:
            name = names[f.name]
            note = "  # " + comment(f"{f.kind} {f.written}")
            if isinstance(f.type, (Pool, List)):
                lines.append(f"self.{name} = {self.container(comp, f, name)}{note}")
            elif f.kind == "PARAM":
                lines.append(f"self.{name} = {name}{note}")
            else:
                init = (
                    f.init
                    if f.init is not None or not isinstance(f.type, Enum)
                    else nodes.Const(0, f.type)
                )
                value = literal.literal(init).text if init is not None else _zero(f.type)
                lines.append(f"self.{name} = {value}{note}")
        for inst in comp.instances:
            lines.append(
                f"self.{names[inst.name]} = {self.construct(inst)}  # "
                + comment(f"INSTANCE {inst.component}")
            )
        if len(comp.loops) > 1:
            lines.append(f"self.{TICK} = 0  # base ticks elapsed, modulo {_period_lcm(comp)}")
        if any(p.name == contracts.INVARIANT for p in comp.procs):  # --contracts check
            lines.append(f"self.{names[contracts.INVARIANT]}()")
        return lines

    def container(self, comp: nodes.Component, f: nodes.Field, name: str) -> str:
        assert isinstance(f.type, (Pool, List))
        element = f.type.element
        rounding = self.exact and isinstance(element, Float) and element.bits == 32
        convert = [self.need("f32")] if rounding else []
        label = string(f"{comp.name}.{f.name}")
        source = string(self.source_name)
        if isinstance(f.type, List):
            return f"{self.need('List')}({', '.join([label, source, *convert])})"
        init = self.scratch().literal(f.init).text if f.init is not None else _zero(element)
        args = [label, source, str(f.type.size), init, *convert]
        if f.kind == "PARAM":
            args.append(f"values={name}")
        return f"{self.need('Pool')}({', '.join(args)})"

    def need(self, name: str) -> str:
        self.used.add(name)
        return name

    # --- methods --------------------------------------------------------------------------------
    def body_emitter(self, comp: nodes.Component, body: nodes.Block, params=()) -> BodyEmitter:
        uses = temp_uses(body)
        temps = {
            f"_t{dest.id}"
            for i in instructions(body)
            if isinstance(dest := getattr(i, "dest", None), nodes.Temp)
        }
        scope = Scope({"self"} | temps, parent=self.module_scope)
        for p in params:
            scope.add(p.name)
        ranges = self.ranges(comp)
        ranges.enter(body)
        emitter = BodyEmitter(
            self.printer(comp, scope.add, ranges),
            uses,
            scope.add,
            ranges,
            self.source_name,
            comment(self.source_name),
        )
        read = {
            op.name
            for i in instructions(body)
            for op in instr_operands(i)
            if isinstance(op, nodes.Local)
        }
        emitter.unread_locals = {
            i.local.name
            for i in instructions(body)
            if isinstance(i, nodes.Declare) and i.local.name not in read
        }
        return emitter

    def ranges(self, comp: nodes.Component) -> Ranges:
        """The bounds proof's interval facts (ir/passes/bounds.py), reused to drop wrap_i32 where
        an I32 + - * provably stays in range."""
        if comp.name not in self._ranges:
            self._ranges[comp.name] = Ranges(comp, {c.name: c.value for c in self.m.consts})
        return self._ranges[comp.name]

    def table(self, comp: nodes.Component, t: nodes.TableDef) -> dict:
        """A TABLE: the shared lookup rule (ir/semantics.py) on its constant entries."""
        literal = self.scratch()
        arg = python_name(t.arg, {"self"})

        def floats(values: tuple[float, ...]) -> str:
            items = [literal.float_literal(v).text for v in values]
            return f"({items[0]},)" if len(items) == 1 else f"({', '.join(items)})"

        entries = ", ".join(floats(v) for v in (t.xs, t.dxs, t.ys, t.dys))
        rounding = f", {self.need('f32')}" if self.exact and t.result_type.bits == 32 else ""
        return {
            "head": f"def {self.names[comp.name][t.name]}(self, {arg}: float) -> float:",
            "doc": t.written,
            "body": [f"return {self.need('table_lookup')}({arg}, {entries}{rounding})"],
        }

    def proc(self, comp: nodes.Component, proc: nodes.Proc) -> dict:
        emitter = self.body_emitter(comp, proc.body, proc.params)
        params = "".join(
            f", {emitter.local_name(p.name)}: {_annotation(p.type)}" for p in proc.params
        )
        result = _annotation(proc.result) if proc.result is not None else "None"
        generic = f"<{', '.join(proc.unit_vars)}>" if proc.unit_vars else ""
        written = ", ".join(f"{p.name}: {p.type}" for p in proc.params)
        arrow = f" -> {proc.result}" if proc.result is not None else ""
        # The interval facts key locals by name across the component's bodies and know nothing of
        # PROC parameters, so a parameter named like a LET elsewhere would borrow that LET's range:
        # mark the parameters unknown (the entry the FOR variables use) while this body is emitted.
        ranges = self.ranges(comp)
        saved = {
            p.name: ranges.loop_vars[p.name] for p in proc.params if p.name in ranges.loop_vars
        }
        ranges.loop_vars.update({p.name: None for p in proc.params})
        try:
            body = emitter.block(proc.body, 0)
        finally:
            for p in proc.params:
                del ranges.loop_vars[p.name]
            ranges.loop_vars.update(saved)
        return {
            "head": f"def {self.names[comp.name][proc.name]}(self{params}) -> {result}:",
            "doc": comment(f"PROC {proc.name}{generic}({written}){arrow}"),
            "body": self.binary32_arguments(proc, emitter) + body,
        }

    def binary32_arguments(self, proc: nodes.Proc, emitter: BodyEmitter) -> list[str]:
        """Under --exact, F32 arguments are rounded on entry, as a C function taking a float
        receives them: a caller in Python may pass any float (generated callers pass binary32)."""
        names = [
            emitter.local_name(p.name)
            for p in proc.params
            if self.exact and isinstance(p.type, Float) and p.type.bits == 32
        ]
        if not names:
            return []
        values = ", ".join(f"{self.need('f32')}({n})" for n in names)
        return [f"{', '.join(names)} = {values}  # as C receives them: binary32"]

    def loop(self, comp: nodes.Component, loop: nodes.Loop) -> dict:
        emitter = self.body_emitter(comp, loop.body)
        every = "every base tick" if loop.every == 1 else f"every {loop.every} base ticks"
        return {
            "head": f"def {self.names[comp.name].loops[loop.name]}(self) -> None:",
            "doc": comment(f"LOOP {loop.name}, PERIOD {_seconds(loop.period_seconds)} ({every})."),
            "body": emitter.block(loop.body, 0),
        }

    def step(self, comp: nodes.Component) -> dict:
        loops = self.names[comp.name].loops
        procs = {p.name: p for p in comp.procs}
        checked = contracts.REQUIRE in procs or contracts.ENSURE in procs  # --contracts check
        if not comp.loops:
            return {"alias": None, "doc": "No LOOP: a step does nothing.", "body": []}
        if (
            len(comp.loops) == 1 and not checked
        ):  # one rate group: the loop itself, no scheduler cost
            return {"alias": loops[comp.loops[0].name], "doc": "", "body": []}
        body = ["tick = self._tick"] if len(comp.loops) > 1 else []
        names = self.names[comp.name]
        if contracts.REQUIRE in procs:
            body.append(f"self.{names[contracts.REQUIRE]}()")
        ensure = procs.get(contracts.ENSURE)
        olds = [f"old_{k}" for k in range(len(ensure.params))] if ensure is not None else []
        for local, param in zip(olds, ensure.params if ensure is not None else ()):
            body.append(f"{local} = self.{names[param.name]}  # OLD({param.name})")
        for loop in comp.loops:
            run = f"self.{loops[loop.name]}()"
            body += [run] if loop.every == 1 else [f"if tick % {loop.every} == 0:", f"    {run}"]
        if len(comp.loops) > 1:
            body.append(f"self.{TICK} = (tick + 1) % {_period_lcm(comp)}")
        if ensure is not None:
            body.append(f"self.{names[contracts.ENSURE]}({', '.join(olds)})")
        order = ", ".join(f"{loop.name} every {_nth(loop.every)}" for loop in comp.loops)
        assert comp.base_tick_seconds is not None  # a component with LOOPs has a base tick
        return {
            "alias": None,
            "doc": comment(f"One base tick ({_seconds(comp.base_tick_seconds)}): {order}."),
            "body": body,
        }


def python_literal(value, indent: int = 0) -> str:
    """A JSON value as a Python literal (strings by text.string, the one escaping of text into
    Python): on one line when it fits in 88 columns after `indent` (and the class body's 4), else one member per line."""
    if isinstance(value, bool) or value is None:
        return repr(value)
    if isinstance(value, str):
        return string(value)
    if isinstance(value, (int, float)):
        return repr(value)
    pairs = isinstance(value, dict)
    members = (
        [f"{string(k)}: {python_literal(v, indent + 4)}" for k, v in value.items()]
        if pairs
        else [python_literal(v, indent + 4) for v in value]
    )
    opening, closing = "{}" if pairs else "[]"
    flat = opening + ", ".join(members) + closing
    if indent + len(flat) <= 88 and "\n" not in flat:
        return flat
    pad = " " * (indent + 4)
    return opening + "\n" + "".join(f"{pad}{m},\n" for m in members) + " " * indent + closing


def _slots(members: list[str]) -> str:
    """The __slots__ tuple in the natural order ruff (RUF023) expects: digit runs compare as numbers."""
    if not members:
        return ""
    ordered = sorted(
        members,
        key=lambda n: [
            (0, int(p), "") if p.isdigit() else (1, 0, p) for p in re.split(r"(\d+)", n) if p
        ],
    )
    quoted = ", ".join(f'"{n}"' for n in ordered)
    return f"({quoted},)" if len(ordered) == 1 else f"({quoted})"


def _unchecked_index(ranges: Ranges, index, size: int, embedded: bool) -> bool:
    """Whether an access may skip the run-time check. In @EMBEDDED code: when the interval facts
    place the index inside the pool (the checker's own proof; re-derived here, with PROC parameters
    unknown, so a hole in it cannot become an access outside the list). Elsewhere only a constant,
    or a FOR variable whose constant range lies inside the pool (as in the C backend): values no
    write from the environment can spoil."""
    if isinstance(index, nodes.Const):
        return 0 <= index.value < size
    if embedded:
        interval = ranges.of(index)
    elif isinstance(index, nodes.Local) and ranges.loop_vars.get(index.name) is not None:
        interval = ranges.loop_vars[index.name]
    else:
        return False
    return interval is not None and 0 <= interval.lo and interval.hi < size


def _period_lcm(comp: nodes.Component) -> int:
    return lcm(*(loop.every for loop in comp.loops))


def _nth(every: int) -> str:
    if every == 1:
        return "tick"
    suffix = "th" if 10 <= every % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(every % 10, "th")
    return f"{every}{suffix} tick"


def _seconds(value: Fraction) -> str:
    """Exact seconds: `0.01 s`, or `1/3 s` when the decimal does not terminate."""
    d = value.denominator
    for p in (2, 5):
        while d % p == 0:
            d //= p
    if d != 1:
        return f"{value} s"
    digits = 0
    scaled = value
    while scaled.denominator != 1:
        scaled *= 10
        digits += 1
    text = str(abs(scaled.numerator)).rjust(digits + 1, "0")
    number = f"{text[:-digits]}.{text[-digits:]}" if digits else text
    return f"{'-' if value < 0 else ''}{number} s"


def _annotation(t) -> str:
    if isinstance(t, Float):
        return "float"
    if isinstance(t, Int):
        return "int"
    if isinstance(t, Bool):
        return "bool"
    if isinstance(t, Enum):
        return "int"  # an IntEnum value, or the plain int of one
    return "object"


def _zero(t) -> str:
    return "0.0" if isinstance(t, Float) else "False" if isinstance(t, Bool) else "0"


def _import_line(module: str, names: list[str]) -> str:
    line = f"from {module} import {', '.join(names)}"
    if len(line) <= 88:  # the line length of ruff's import sorting (I001)
        return line
    return f"from {module} import (\n" + "".join(f"    {n},\n" for n in names) + ")"
