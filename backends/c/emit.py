"""The C backend (docs/language.md, "Generated code"): `<module>.h`, `<module>.c` and the runtime headers.

Every decision is made here and in body.py/symbols.py; the templates only lay the pieces out.
"""

import re
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path

from aerolang.backends.c import symbols as sym
from aerolang.backends.c import text
from aerolang.backends.c.body import INDENT, BodyWriter
from aerolang.backends.c.literals import (
    c_type,
    const_literal,
    enum_constant,
    enum_storage,
    float_literal,
    zero_literal,
)
from aerolang.backends.c.names import mangle_all
from aerolang.backends.c.operands import operands
from aerolang.backends.output import write_files
from aerolang.backends.templating import render
from aerolang.ir import contracts, interface, nodes
from aerolang.ir.types import Enum, Pool
from aerolang.ir.walk import instructions

from aerolang import __version__

# Copied next to the generated files: everything the generated code includes or links.
RUNTIME_FILES = ("aero_types.h", "aero_math.h", "aero_math.c", "aero_rt.h")


# Each `comment` below is the text of a `/* */` comment, escaped when the value is made (text.py):
# it may hold names, units as written and the source file's name.
@dataclass(frozen=True, slots=True)
class Member:
    decl: str
    comment: str

    def __post_init__(self) -> None:
        object.__setattr__(self, "comment", text.comment(self.comment))


@dataclass(frozen=True, slots=True)
class Struct:
    comment: str
    name: str
    members: tuple[Member, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "comment", text.comment(self.comment))


@dataclass(frozen=True, slots=True)
class Function:
    comment: str
    signature: str
    body: tuple[str, ...]
    suppress: str | None = None  # a MISRA deviation of the definition, as a cppcheck comment

    def __post_init__(self) -> None:
        object.__setattr__(self, "comment", text.comment(self.comment))


# MISRA C:2012 rule 8.7 wants an external object or function that one translation unit uses
# to be static; these are the application's interface (docs/misra-deviations.md).
PUBLIC_API = (
    "/* cppcheck-suppress misra-c2012-8.7 ; DEV-C001 public interface of the generated code */"
)


def runtime_dir() -> Path:
    return Path(str(files("aerolang.runtime_c")))


def runtime_version() -> str:
    text = (runtime_dir() / "aero_types.h").read_text()
    found = re.search(r"#define\s+AERO_RUNTIME_VERSION\s+(\w+)", text)
    if found is None:
        raise RuntimeError("runtime_c/aero_types.h defines no AERO_RUNTIME_VERSION")
    return found.group(1)


def emit_module(module: nodes.Module, out_dir: Path, check_contracts: bool = False) -> list[Path]:
    """Write <module>.h, <module>.c, <module>.interface.json and the runtime files into out_dir;
    return their paths. `check_contracts`: --contracts check (ir/contracts.py)."""
    header, source = generate(module, check_contracts)
    files = {
        f"{module.name}.h": header.encode(),
        f"{module.name}.c": source.encode(),
        f"{module.name}.interface.json": interface.to_json(interface_document(module)).encode(),
    }
    files |= {name: (runtime_dir() / name).read_bytes() for name in RUNTIME_FILES}
    return write_files(out_dir, files)


def interface_document(module: nodes.Module) -> dict:
    """The interface (LANGUAGE.md section 14) spelled with the C struct members and functions."""
    symbols = sym.build(module)

    def access(comp: nodes.Component) -> dict[str, str]:
        s = symbols.components[comp.name]
        loops = {f"loop {name}": function for name, function in s.loops.items()}
        return {
            "header": symbols.header,
            "struct": s.c_type,
            "init": s.init,
            "step": s.step,
            **loops,
        }

    return interface.document(
        module, "c", lambda c, f: symbols.components[c.name].fields[f.name], access
    )


def generate(module: nodes.Module, check_contracts: bool = False) -> tuple[str, str]:
    """The text of <module>.h and <module>.c."""
    clauses = _clauses(module) if check_contracts else []
    if check_contracts:
        module = contracts.check_contracts(module)
    symbols = sym.build(module)
    comps = {c.name: c for c in module.components}
    ordered = dependency_order(module)
    common = dict(
        version=__version__, source=text.comment(Path(module.source_path).name), module=module.name
    )
    structs = [component_struct(comps[name], symbols, comps) for name in ordered]
    prototypes, functions = [], []
    called = {
        (i.component, i.proc)
        for c in module.components
        for body in (*(p.body for p in c.procs), *(loop.body for loop in c.loops))
        for i in instructions(body)
        if isinstance(i, nodes.ProcCall)
    }
    instantiated = {i.component for c in module.components for i in c.instances} | {
        i.component for i in module.instances
    }
    for name in ordered:
        for function in _component_functions(comps[name], symbols, called, instantiated):
            prototypes.append((function.comment, function.signature))
            functions.append(function)
    instance_decls = [
        (
            f"{symbols.components[i.component].c_type} {symbols.instances[i.name].c_name}",
            text.comment(_instance_comment(i, comps[i.component])),
        )
        for i in module.instances
    ]
    if module.instances:
        functions.append(_module_init(module, symbols))
    # TABLEs are static functions of the .c file, before the code that calls them; one that is
    # never called is left out (an unused static function is an error under -Werror)
    looked_up = {
        (c.name, i.table)
        for c in module.components
        for body in (*(p.body for p in c.procs), *(loop.body for loop in c.loops))
        for i in instructions(body)
        if isinstance(i, nodes.Lookup)
    }
    functions = [
        _table(t, symbols.components[c.name].tables[t.name])
        for c in module.components
        for t in c.tables
        if (c.name, t.name) in looked_up
    ] + functions
    header = render(
        "c/templates/module.h.j2",
        **common,
        enums=[enum_definition(t) for t in module.enums],
        guard=symbols.guard,
        runtime_version=runtime_version(),
        structs=structs,
        prototypes=prototypes,
        instances=instance_decls,
        module_init=symbols.init if module.instances else None,
        contracts=[
            text.comment(
                f"{c.id}: {c.kind} at {Path(module.source_path).name}:{c.span.line}: {c.text}"
            )
            for c in clauses
        ],
        checked=check_contracts,
    )
    source = render(
        "c/templates/module.c.j2",
        **common,
        header=symbols.header,
        instances=instance_decls,
        functions=functions,
        public_api=PUBLIC_API,
        checked=check_contracts,
    )
    return header, source


def _clauses(module: nodes.Module) -> list[nodes.Clause]:
    """Every clause of the module in id order, for the list in the header."""
    found: list[nodes.Clause] = []
    for comp in module.components:
        found += comp.clauses
        for body in [*(p.body for p in comp.procs), *(lp.body for lp in comp.loops)]:
            found += [i.clause for i in instructions(body) if isinstance(i, nodes.Assert)]
        for p in comp.procs:
            found += p.clauses
    return sorted(found, key=lambda c: c.id)


ENUM_CONSTANTS = "DEV-C004 an ENUM's type and every enumerator are named for the integrator"


def enum_definition(t: Enum) -> dict:
    """An ENUM as a fixed-width unsigned type and one named constant per enumerator (not a C
    enum, whose size the compiler chooses)."""
    name = c_type(t)
    return {
        "comment": f"ENUM {t.name} = {' | '.join(t.members)}",
        "typedef": f"typedef {enum_storage(t)} {name};",
        "suppress_type": f"/* cppcheck-suppress misra-c2012-2.3 ; {ENUM_CONSTANTS} */",
        "suppress": f"/* cppcheck-suppress misra-c2012-2.5 ; {ENUM_CONSTANTS} */",
        "constants": [
            f"#define {enum_constant(t, k)} (({name}){k}U)" for k in range(len(t.members))
        ],
    }


def dependency_order(module: nodes.Module) -> list[str]:
    """Components with every sub-instance's type before the struct that contains it."""
    comps = {c.name: c for c in module.components}
    done: dict[str, None] = {}  # ordered, and a set for the test below

    def visit(name: str) -> None:
        if name in done:
            return
        for inst in comps[name].instances:
            visit(inst.component)
        done[name] = None

    for c in module.components:
        visit(c.name)
    return list(done)


def component_struct(
    comp: nodes.Component, symbols: sym.ModuleSymbols, comps: dict[str, nodes.Component]
) -> Struct:
    """The component's struct, each member with its comment (the cffi loader declares the same)."""
    cs = symbols.components[comp.name]
    members: list[tuple[str, str]] = []  # (declaration, comment)
    for f in comp.fields:
        size = f"[{f.type.size}]" if isinstance(f.type, Pool) else ""
        members.append((f"{c_type(f.type)} {cs.fields[f.name]}{size};", f"{f.kind} {f.written}"))
    for inst in comp.instances:
        members.append(
            (
                f"{symbols.components[inst.component].c_type} {cs.instances[inst.name].c_name};",
                f"INSTANCE {inst.component}{_args_text(inst, comps[inst.component])}",
            )
        )
    if cs.tick_period:
        members.append(
            (
                f"uint32_t {sym.TICK_FIELD};",
                f"base ticks elapsed, modulo {cs.tick_period} (the loop schedule repeats)",
            )
        )
    if cs.checked:
        members.append(
            (
                f"int32_t {sym.FAULT_FIELD};",
                "0, or the source line of the first out-of-range POOL index",
            )
        )
    if cs.empty:
        members.append((f"uint8_t {sym.EMPTY_FIELD};", "C has no empty struct"))
    flags = ["@EMBEDDED"] if comp.embedded else []
    if comp.base_tick_seconds is not None:
        flags.append(f"base tick {_seconds(comp.base_tick_seconds)}")
    comment = f"COMPONENT {comp.name}" + (f" ({'; '.join(flags)})" if flags else "")
    width = max(len(decl) for decl, _ in members)  # the comments in one column
    return Struct(
        comment, cs.c_type, tuple(Member(decl.ljust(width), note) for decl, note in members)
    )


def _component_functions(
    comp: nodes.Component,
    symbols: sym.ModuleSymbols,
    called: set[tuple[str, str]],
    instantiated: set[str],
) -> list[Function]:
    cs = symbols.components[comp.name]
    out = [_init(comp, symbols, instantiated)]
    for proc in comp.procs:
        out.append(_proc(comp, proc, symbols, called))
    for loop in comp.loops:
        out.append(_loop(comp, loop, symbols))
    if comp.loops:
        out.append(_step(comp, cs))
    return out


def _table(t: nodes.TableDef, name: str) -> Function:
    """The TABLE rule of ir/semantics.py (table_lookup), operation for operation: NaN in gives
    NaN, the end values held, else y_i + ((x - x_i) / dx_i) * dy_i with i found by a scan of
    every breakpoint (constant time, one exit)."""
    ct = c_type(t.arg_type)
    bits = t.arg_type.bits
    last = len(t.xs) - 1

    def array(label: str, values: tuple[float, ...]) -> str:
        items = ", ".join(float_literal(v, bits) for v in values)
        return f"static const {ct} {label}[{len(values)}] = {{{items}}};"

    body = [
        array("xs", t.xs),
        array("dxs", t.dxs),
        array("ys", t.ys),
        array("dys", t.dys),
        f"{ct} y;",
        f"if (aero_is_nan_f{bits}(x)) {{",
        f"{INDENT}y = x;",
        "} else if (x <= xs[0]) {",
        f"{INDENT}y = ys[0];",
        f"}} else if (x >= xs[{last}]) {{",
        f"{INDENT}y = ys[{last}];",
        "} else {",
    ]
    if last == 1:
        body.append(f"{INDENT}const int32_t i = 0;")
    else:
        body += [
            f"{INDENT}int32_t i = 0;",
            f"{INDENT}for (int32_t k = 1; k < {last}; k++) {{",
            f"{INDENT * 2}if (x >= xs[k]) {{",
            f"{INDENT * 3}i = k;",
            f"{INDENT * 2}}}",
            f"{INDENT}}}",
        ]
    body += [
        f"{INDENT}const {ct} t = (x - xs[i]) / dxs[i];",
        f"{INDENT}y = ys[i] + (t * dys[i]);",
        "}",
        "return y;",
    ]
    return Function(t.written, f"static {ct} {name}({ct} x)", tuple(INDENT + line for line in body))


def _init(comp: nodes.Component, symbols: sym.ModuleSymbols, instantiated: set[str]) -> Function:
    cs = symbols.components[comp.name]
    body = []
    for f in comp.fields:
        value = const_literal(f.init) if f.init is not None else zero_literal(f.type)
        member = cs.fields[f.name]
        if isinstance(f.type, Pool):
            body += [
                f"for (int32_t k = 0; k < {f.type.size}; k++) {{",
                f"{INDENT}self->{member}[k] = {value};",
                "}",
            ]
        else:
            body.append(f"self->{member} = {value};")
    for inst in comp.instances:
        sub = cs.instances[inst.name]
        sub_symbols = symbols.components[inst.component]
        body.append(f"{sub_symbols.init}(&self->{sub.c_name});")
        body += [
            f"self->{sub.c_name}.{sub_symbols.fields[n]} = {const_literal(v)};"
            for n, v in inst.args
        ]
    if cs.tick_period:
        body.append(f"self->{sym.TICK_FIELD} = 0U;")
    if cs.checked:
        body.append(f"self->{sym.FAULT_FIELD} = 0;")
    if cs.empty:
        body.append(f"self->{sym.EMPTY_FIELD} = 0U;")
    if any(p.name == contracts.INVARIANT for p in comp.procs):  # --contracts check
        body.append(f"{cs.procs[contracts.INVARIANT].c_name}(self);")
    return Function(
        "PARAMs to their defaults, STATE and OUTPUT to their initial values",
        f"void {cs.init}({cs.c_type} *self)",
        tuple(INDENT + line for line in body),
        PUBLIC_API if comp.name in instantiated else None,
    )


def _locals(
    body: nodes.Block, params: tuple[nodes.Local, ...], symbols: sym.ModuleSymbols
) -> dict[str, str]:
    names = [p.name for p in params]
    for i in instructions(body):
        if isinstance(i, nodes.Declare):
            names.append(i.local.name)
        elif isinstance(i, nodes.For):
            names.append(i.var.name)
    return mangle_all(names, symbols.global_names)


def proc_signature(comp: nodes.Component, proc: nodes.Proc, symbols: sym.ModuleSymbols) -> str:
    cs = symbols.components[comp.name]
    ps = cs.procs[proc.name]
    local_names = _locals(proc.body, proc.params, symbols)
    params = [f"{c_type(p.type)} {local_names[p.name]}" for p in proc.params]
    if ps.takes_self:
        params.insert(0, f"{'const ' if ps.const_self else ''}{cs.c_type} *self")
    result = c_type(proc.result) if proc.result is not None else "void"
    return f"{result} {ps.c_name}({', '.join(params) or 'void'})"


def _proc(
    comp: nodes.Component,
    proc: nodes.Proc,
    symbols: sym.ModuleSymbols,
    called: set[tuple[str, str]],
) -> Function:
    cs = symbols.components[comp.name]
    local_names = _locals(proc.body, proc.params, symbols)
    writer = BodyWriter(
        symbols,
        cs,
        local_names,
        proc.body,
        cs.checked and not comp.embedded,
        proc.params,
        trace=text.comment(Path(symbols.source_path).name),
    )
    body = proc.body.body
    if proc.result is None and body and isinstance(body[-1], nodes.Return):
        body = body[:-1]  # the closing brace returns
    writer.block(nodes.Block(body))
    writer.flush()
    lines = writer.finish()
    generic = f"<{', '.join(proc.unit_vars)}>" if proc.unit_vars else ""
    shown = ", ".join(f"{p.name}: {p.type}" for p in proc.params)
    arrow = f" -> {proc.result}" if proc.result is not None else ""
    return Function(
        f"PROC {proc.name}{generic}({shown}){arrow}",
        proc_signature(comp, proc, symbols),
        tuple(lines),
        # the --contracts check PROCs are called from step() and init, and by an integrator who
        # wants to check the INVARIANTs (ir/contracts.py)
        PUBLIC_API
        if (comp.name, proc.name) in called or proc.name in contracts.SYNTHESIZED
        else None,
    )


def _uses_self(
    body: nodes.Block, cs: sym.ComponentSymbols, symbols: sym.ModuleSymbols, comp: nodes.Component
) -> bool:
    if sym.has_checked_access(comp, body):
        return True
    for i in instructions(body):
        if any(isinstance(op, nodes.FieldRef) for op in operands(i)):
            return True
        match i:
            case (
                nodes.Copy(dest=nodes.FieldRef())
                | nodes.Store(pool=nodes.FieldRef())
                | nodes.Load(pool=nodes.FieldRef())
            ):
                return True
            case nodes.ProcCall(component=c, proc=p) if symbols.components[c].procs[p].takes_self:
                return True
    return False


def _loop(comp: nodes.Component, loop: nodes.Loop, symbols: sym.ModuleSymbols) -> Function:
    cs = symbols.components[comp.name]
    local_names = _locals(loop.body, (), symbols)
    writer = BodyWriter(
        symbols,
        cs,
        local_names,
        loop.body,
        cs.checked and not comp.embedded,
        trace=text.comment(Path(symbols.source_path).name),
    )
    if not _uses_self(loop.body, cs, symbols, comp):
        writer.line("(void)self;")
    writer.block(loop.body)
    writer.flush()
    lines = writer.finish()
    every = f", every {loop.every} base ticks" if loop.every > 1 else ", every base tick"
    every = every if cs.tick_period else ""
    return Function(
        f"LOOP {loop.name} PERIOD {_seconds(loop.period_seconds)}{every}",
        f"void {cs.loops[loop.name]}({cs.c_type} *self)",
        tuple(lines),
        PUBLIC_API,
    )


def _step(comp: nodes.Component, cs: sym.ComponentSymbols) -> Function:
    body = []
    procs = {p.name: p for p in comp.procs}  # --contracts check: REQUIRE() before, ENSURE() after
    if contracts.REQUIRE in procs:
        body.append(f"{cs.procs[contracts.REQUIRE].c_name}(self);")
    ensure = procs.get(contracts.ENSURE)
    olds = [f"old_{k}" for k in range(len(ensure.params))] if ensure is not None else []
    for local, param in zip(olds, ensure.params if ensure is not None else ()):
        body.append(
            f"const {c_type(param.type)} {local} = self->{cs.fields[param.name]}; /* OLD({text.comment(param.name)}) */"
        )
    for loop in comp.loops:
        call = f"{cs.loops[loop.name]}(self);"
        if loop.every == 1:
            body.append(call)
        else:
            body += [f"if ((self->{sym.TICK_FIELD} % {loop.every}U) == 0U) {{", INDENT + call, "}"]
    if cs.tick_period:
        body.append(f"self->{sym.TICK_FIELD} = (self->{sym.TICK_FIELD} + 1U) % {cs.tick_period}U;")
    if ensure is not None:
        body.append(f"{cs.procs[contracts.ENSURE].c_name}({', '.join(['self', *olds])});")
    return Function(
        "one base tick: every loop due at this tick, in order of increasing period",
        f"void {cs.step}({cs.c_type} *self)",
        tuple(INDENT + line for line in body),
    )


def _module_init(module: nodes.Module, symbols: sym.ModuleSymbols) -> Function:
    body = []
    for inst in module.instances:
        c_name = symbols.instances[inst.name].c_name
        cs = symbols.components[inst.component]
        body.append(f"{cs.init}(&{c_name});")
        body += [f"{c_name}.{cs.fields[n]} = {const_literal(v)};" for n, v in inst.args]
    return Function(
        "the module-level INSTANCEs, with their PARAM arguments",
        f"void {symbols.init}(void)",
        tuple(INDENT + line for line in body),
    )


def _instance_comment(inst: nodes.Instance, component: nodes.Component) -> str:
    return f"INSTANCE {inst.name}: {inst.component}{_args_text(inst, component)}"


def _args_text(inst: nodes.Instance, component: nodes.Component) -> str:
    """The PARAM arguments as AeroLang literals in the PARAMs' declared units: `(KP = 2.5[1/s])`."""
    written = {f.name: f.written for f in component.fields}
    args = []
    for name, value in inst.args:
        _, at, unit = written[name].partition("@")
        args.append(f"{name} = {_value_text(value)}" + (f"[{unit.strip()}]" if at else ""))
    return "(" + ", ".join(args) + ")"


def _value_text(c: nodes.Const) -> str:
    if isinstance(c.value, bool):
        return "TRUE" if c.value else "FALSE"
    return str(c.value) if isinstance(c.value, int) else repr(float(c.value))


def _seconds(x) -> str:
    return f"{float(x):g} s"
