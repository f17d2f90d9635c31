"""Every C name of a module, decided once: structs, fields, functions, module instances.

Section 9 fixes the public names (`<module>_<Name>_t`, `_init`, `_step`, `_step_<loop>`,
`<module>_init`); a PROC is `<module>_<Name>_<proc>` unless that collides with one of them, and
fields and locals are mangled by names.py. A PROC that never touches its component takes no
`self`; one that only reads it takes a pointer to const (MISRA C:2012 rule 8.13).
"""

from dataclasses import dataclass, field
from math import lcm

from aerolang.backends.c.literals import c_type as c_type_of
from aerolang.backends.c.literals import enum_constant
from aerolang.backends.c.names import is_reserved, mangle_all
from aerolang.backends.c.operands import operands
from aerolang.ir import nodes
from aerolang.ir.walk import instructions

from aerolang.diagnostics import Diagnostics, help_
from aerolang.source import Span

TICK_FIELD = "aero_tick"
FAULT_FIELD = "aero_fault"
EMPTY_FIELD = "aero_empty"  # the member of a component without fields: C has no empty struct


class CNameError(ValueError):
    """A generated C name that cannot be used: two would be equal (the message names both
    sources), or C or the runtime already means something by it. `span` is the declaration."""

    def __init__(self, message: str, span: Span | None = None):
        super().__init__(message)
        self.span = span


# The C99 standard headers and the headers a cffi build includes: `<module>.h` in the output
# directory, which is on the include path, would hide one of them (matched ignoring case, for
# file systems that do).
STANDARD_HEADERS = frozenset(
    "assert complex ctype errno fenv float inttypes iso646 limits locale math setjmp signal "
    "stdarg stdbool stddef stdint stdio stdlib string tgmath time wchar wctype "
    "python pyconfig pyport patchlevel".split()
)


def check(module: nodes.Module, diags: Diagnostics) -> None:
    """The C backend's restriction on names (E0400), reported before anything is written."""
    try:
        build(module)
    except CNameError as err:
        diags.error(
            "E0400",
            f"--target c: {err}",
            err.span or module.span,
            help_("rename it (docs/language.md, Generated code: the C interface keeps the names)"),
        )


@dataclass(frozen=True, slots=True)
class ProcSymbol:
    c_name: str
    takes_self: bool
    const_self: bool


@dataclass(frozen=True, slots=True)
class InstanceSymbol:
    c_name: str
    component: str


@dataclass(frozen=True, slots=True)
class ComponentSymbols:
    name: str
    c_type: str
    init: str
    step: str
    loops: dict[str, str]  # loop name -> function name
    procs: dict[str, ProcSymbol]
    fields: dict[str, str]  # source name -> struct member
    instances: dict[str, InstanceSymbol]
    checked: bool  # POOL indices checked at run time: the struct has an aero_fault member
    tick_period: int  # 0: no scheduler counter (one loop period); else wrap modulo this
    tables: dict[str, str] = field(default_factory=dict)  # TABLE name -> its static function

    @property
    def empty(self) -> bool:
        return not (self.fields or self.instances or self.tick_period or self.checked)


@dataclass(frozen=True, slots=True)
class ModuleSymbols:
    name: str
    header: str
    guard: str
    init: str
    consts: dict[str, nodes.Const]
    components: dict[str, ComponentSymbols]
    instances: dict[str, InstanceSymbol]  # module-level INSTANCEs
    global_names: frozenset[str]  # every C name above with external linkage or file scope
    source_path: str  # as given on the command line (trace comments)


def has_checked_access(comp: nodes.Component, body: nodes.Block) -> bool:
    """Outside @EMBEDDED every non-constant POOL index is checked at run time."""
    return not comp.embedded and any(
        isinstance(i, (nodes.Load, nodes.Store)) and not isinstance(i.index, nodes.Const)
        for i in instructions(body)
    )


def build(module: nodes.Module) -> ModuleSymbols:
    prefix = module.name
    owners: dict[str, str] = {}

    def claim(c_name: str, what: str, span: Span) -> str:
        if c_name in owners:
            raise CNameError(
                f"the C name '{c_name}' of {what} is also the C name of {owners[c_name]}", span
            )
        if is_reserved(c_name):
            raise CNameError(
                f"the C name '{c_name}' of {what} is a name C, its standard headers or the "
                "AeroLang runtime already define",
                span,
            )
        owners[c_name] = what
        return c_name

    if prefix.lower() == "aero" or prefix.lower().startswith("aero_"):
        raise CNameError(
            f"MODULE {module.name}: names starting with 'aero_' (any case) belong to the C "
            "runtime (aero_rt.h, aero_math.h, their guards AERO_RT_H, ...)",
            module.span,
        )
    if prefix.lower() in STANDARD_HEADERS:
        raise CNameError(
            f"MODULE {module.name}: its header {prefix}.h would hide the standard header "
            f"<{prefix.lower()}.h> that the generated code includes",
            module.span,
        )
    claim(prefix, f"MODULE {module.name}", module.span)
    # The header guard: the runtime's prefix keeps every source name off it (names.py mangles a
    # field or local starting with AERO_, and a module name may not start with it), and GEN_ off
    # the runtime's own guards (AERO_RT_H, AERO_MATH_H, ...).
    guard = f"AERO_GEN_{module.name}_H"
    module_init = claim(f"{prefix}_init", "the module's init function", module.span)
    for t in module.enums:
        claim(c_type_of(t), f"the type of ENUM {t.name}", module.span)
        for k, member in enumerate(t.members):
            claim(enum_constant(t, k), f"the enumerator {t.name}.{member}", module.span)
    spec_names = {}
    for comp in module.components:
        base = f"{prefix}_{comp.name}"
        spec_names[comp.name] = (
            claim(f"{base}_t", f"the type of COMPONENT {comp.name}", comp.span),
            claim(f"{base}_init", f"the init function of COMPONENT {comp.name}", comp.span),
            claim(f"{base}_step", f"the step function of COMPONENT {comp.name}", comp.span),
            {
                loop.name: claim(
                    f"{base}_step_{loop.name}", f"LOOP {comp.name}.{loop.name}", loop.span
                )
                for loop in comp.loops
            },
        )
    instances = {
        inst.name: InstanceSymbol(
            claim(f"{prefix}_{inst.name}", f"INSTANCE {inst.name}", inst.span), inst.component
        )
        for inst in module.instances
    }
    proc_names = {}
    for comp in module.components:
        for proc in comp.procs:
            c_name = f"{prefix}_{comp.name}_{proc.name}"
            while c_name in owners or is_reserved(c_name):
                c_name += "_"
            proc_names[(comp.name, proc.name)] = claim(
                c_name, f"PROC {comp.name}.{proc.name}", proc.span
            )
    table_names = {}
    for comp in module.components:
        for table in comp.tables:
            c_name = f"{prefix}_{comp.name}_{table.name}"
            while c_name in owners:
                c_name += "_"
            table_names[(comp.name, table.name)] = claim(
                c_name, f"TABLE {comp.name}.{table.name}", table.span
            )
    effects = _Effects(module)
    components = {}
    for comp in module.components:
        c_type, init, step, loops = spec_names[comp.name]
        members = mangle_all(
            [f.name for f in comp.fields] + [i.name for i in comp.instances], member=True
        )
        procs = {}
        for proc in comp.procs:
            uses, writes = effects.of(comp.name, proc.name)
            procs[proc.name] = ProcSymbol(proc_names[(comp.name, proc.name)], uses, not writes)
        everys = {loop.every for loop in comp.loops}
        tick = lcm(*everys) if everys and everys != {1} else 0
        if tick >= 2**32:
            raise CNameError(
                f"the loop periods of COMPONENT {comp.name} repeat only after {tick} base ticks, "
                "more than a 32-bit scheduler counter holds",
                comp.span,
            )
        components[comp.name] = ComponentSymbols(
            comp.name,
            c_type,
            init,
            step,
            loops,
            procs,
            {f.name: members[f.name] for f in comp.fields},
            {i.name: InstanceSymbol(members[i.name], i.component) for i in comp.instances},
            any(has_checked_access(comp, body) for body in _bodies(comp)),
            tick,
            {t.name: table_names[(comp.name, t.name)] for t in comp.tables},
        )
    return ModuleSymbols(
        module.name,
        f"{module.name}.h",
        guard,
        module_init,
        {c.name: c.value for c in module.consts},
        components,
        instances,
        frozenset(owners),
        module.source_path,
    )


def _bodies(comp: nodes.Component):
    return [p.body for p in comp.procs] + [loop.body for loop in comp.loops]


class _Effects:
    """Whether a PROC uses its component at all, and whether it may change it (directly, or
    through the PROCs it calls, or by recording an index fault)."""

    def __init__(self, module: nodes.Module):
        self.comps = {c.name: c for c in module.components}
        self.procs = {(c.name, p.name): p for c in module.components for p in c.procs}
        self.memo: dict[tuple[str, str], tuple[bool, bool]] = {}

    def of(self, comp_name: str, proc_name: str) -> tuple[bool, bool]:
        key = (comp_name, proc_name)
        if key in self.memo:
            return self.memo[key]
        self.memo[key] = (True, True)  # a cycle (rejected for C by the checker) stays conservative
        comp = self.comps[comp_name]
        proc = self.procs[key]
        uses = writes = has_checked_access(comp, proc.body)
        for i in instructions(proc.body):
            uses |= any(isinstance(op, nodes.FieldRef) for op in operands(i))
            match i:
                case nodes.Copy(dest=nodes.FieldRef()) | nodes.Store(pool=nodes.FieldRef()):
                    uses = writes = True
                case nodes.Load(pool=nodes.FieldRef()):
                    uses = True
                case nodes.ProcCall(component=c, proc=p):
                    callee_uses, callee_writes = self.of(c, p)
                    uses |= callee_uses
                    writes |= callee_writes
        self.memo[key] = (uses, writes)
        return uses, writes
