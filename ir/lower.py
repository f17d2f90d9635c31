"""AST -> typed IR for a whole module: declarations first (units, CONSTs, each component's fields
and PROC signatures), then every PROC and LOOP body, then module INSTANCEs."""

from fractions import Fraction

from aerolang.frontend import ast
from aerolang.frontend.spelling import type_text
from aerolang.ir import nodes
from aerolang.ir.context import ComponentInfo, FieldInfo, ModuleContext, ParamSig, ProcSig
from aerolang.ir.lowering import BodyLowerer, Symbol
from aerolang.ir.lowering.record import LoweringRecord
from aerolang.ir.lowering.tables import lower_table
from aerolang.ir.types import ERROR, Enum, Error, Float, List, Pool, Type

from aerolang.diagnostics import Diagnostics, help_, note
from aerolang.source import SourceFile

KNOWN_ANNOTATIONS = {"EMBEDDED"}


def lower_module(
    module: ast.Module,
    source: SourceFile,
    diags: Diagnostics,
    record: LoweringRecord | None = None,
) -> nodes.Module:
    m = ModuleContext(source, diags, _annotations(module.annotations, diags), record=record)
    try:
        return _lower(module, m)
    except Exception as err:  # a compiler bug: remember the statement it struck at, for the report
        setattr(err, "aerolang_position", m.position)  # noqa: B010 (any exception type)
        raise


def _lower(module: ast.Module, m: ModuleContext) -> nodes.Module:
    source, diags, embedded = m.source, m.diags, m.embedded
    m.module_name = module.name
    _check_module_names(module, diags)
    for item in module.items:
        if isinstance(item, ast.UnitDecl):
            m.units.declare(item, diags)
    for item in module.items:
        if isinstance(item, ast.EnumDecl):
            _enum(m, item)
    for item in module.items:
        if isinstance(item, ast.ConstDecl):
            _const(m, item)
    comps = [i for i in module.items if isinstance(i, ast.ComponentDecl)]
    for c in comps:
        m.components[c.name] = ComponentInfo(
            c.name, c, embedded or _annotations(c.annotations, diags)
        )
    for c in comps:
        _collect_members(m, m.components[c.name])
    lowered = tuple(_component(m, m.components[c.name]) for c in comps)
    instances = tuple(
        inst
        for item in module.items
        if isinstance(item, ast.InstanceDecl)
        for inst in [_instance(m, item)]
        if inst is not None
    )
    return nodes.Module(
        module.name,
        source.path,
        embedded,
        tuple(d for d, _ in m.consts.values()),
        lowered,
        instances,
        module.span,
        tuple(t for t, _ in m.enums.values()),
    )


def _annotations(annotations: tuple[ast.Annotation, ...], diags: Diagnostics) -> bool:
    for a in annotations:
        if a.name not in KNOWN_ANNOTATIONS:
            diags.error(
                "E0001",
                f"unknown annotation '@{a.name}'",
                a.span,
                help_("the annotation AeroLang knows is @EMBEDDED"),
            )
    return any(a.name == "EMBEDDED" for a in annotations)


def _check_module_names(module: ast.Module, diags: Diagnostics) -> None:
    seen: dict[str, ast.Span] = {}
    for item in module.items:
        if isinstance(item, ast.UnitDecl):
            continue
        if item.name in seen:
            diags.error(
                "E0201",
                f"'{item.name}' is already defined",
                item.name_span,
                note("first defined here", seen[item.name]),
            )
        else:
            seen[item.name] = item.name_span


def _enum(m: ModuleContext, decl: ast.EnumDecl) -> None:
    seen: dict[str, ast.Span] = {}
    for name, span in decl.members:
        if name in seen:
            m.diags.error(
                "E0201",
                f"'{name}' is already an enumerator of {decl.name}",
                span,
                note("first defined here", seen[name]),
            )
        seen.setdefault(name, span)
    if decl.name not in m.enums:
        m.enums[decl.name] = (Enum(m.module_name, decl.name, tuple(seen)), decl.name_span)


def _const(m: ModuleContext, decl: ast.ConstDecl) -> None:
    t = m.resolve_type(decl.type)
    if isinstance(t, (Pool, List)):
        m.diags.error("E0203", "a CONST must be a scalar (F32, F64, I32 or BOOL)", decl.type.span)
        return
    written = type_text(decl.type)
    value = _initial_value(m, decl.value, t, f"CONST '{decl.name}'", written, decl.type.span)
    if value is not None and decl.name not in m.consts:
        m.consts[decl.name] = (nodes.ConstDef(decl.name, t, value, decl.name_span), written)


def _initial_value(
    m: ModuleContext,
    e: ast.Expr,
    t: Type,
    what: str,
    written: str,
    type_span,
    component: ComponentInfo | None = None,
) -> nodes.Const | None:
    """A constant initial value of type t: evaluated, checked, rounded to nothing yet."""
    if isinstance(t, Error):
        return None
    value = m.evaluate(
        e,
        t,
        component=component,
        what=f"the value of {what}",
        why="initial values and PARAM defaults are fixed when the program is compiled",
    )
    if value is None:
        return None
    BodyLowerer(m, None, "const").check_assignable(
        value,
        e,
        t,
        e.span,
        "E0101",
        what,
        lambda: [note(f"{what} is declared {written}", type_span)],
        written,
    )
    if isinstance(value.type, Float) and isinstance(t, Float) and value.type != t:
        return None
    if type(value.type) is not type(t):
        return None
    return nodes.Const(value.value, t)


def _collect_members(m: ModuleContext, info: ComponentInfo) -> None:
    seen: dict[str, ast.Span] = {}
    for member in info.decl.members:
        if isinstance(member, ast.Clause):
            continue  # lowered with the component's bodies (_component)
        if member.name in seen:
            m.diags.error(
                "E0201",
                f"'{member.name}' is already defined in {info.name}",
                member.name_span,
                note("first defined here", seen[member.name]),
            )
            continue
        seen[member.name] = member.name_span
        match member:
            case ast.FieldDecl():
                t = m.resolve_type(member.type)
                written = type_text(member.type, t.size if isinstance(t, Pool) else None)
                operand = nodes.FieldRef((), member.name, member.kind, t)
                symbol = Symbol("field", operand, t, member.name_span, written)
                info.fields[member.name] = FieldInfo(member.kind, t, symbol, member)
            case ast.InstanceDecl():
                if member.component not in m.components:
                    m.diags.error(
                        "E0200", f"undefined component '{member.component}'", member.component_span
                    )
                else:
                    info.instances[member.name] = (member.component, member)
            case ast.ProcDecl():
                info.procs[member.name] = _signature(m, info, member)
            case ast.LoopDecl():
                info.loops[member.name] = member
            case ast.TableDecl():
                info.tables[member.name] = lower_table(m, member)


def _signature(m: ModuleContext, info: ComponentInfo, p: ast.ProcDecl) -> ProcSig:
    unit_vars = tuple(n for n, _ in p.unit_vars)
    for i, (name, span) in enumerate(p.unit_vars):
        if name in unit_vars[:i]:
            m.diags.error("E0201", f"unit variable '{name}' is declared twice", span)
    params: list[ParamSig] = []
    for param in p.params:
        if any(q.name == param.name for q in params):
            m.diags.error("E0201", f"parameter '{param.name}' is declared twice", param.span)
        t = m.resolve_type(param.type, frozenset(unit_vars))
        if isinstance(t, (Pool, List)):
            m.diags.error("E0203", "a PROC parameter must be a scalar", param.type.span)
            t = ERROR
        params.append(ParamSig(param.name, t, type_text(param.type)))
    result = m.resolve_type(p.result, frozenset(unit_vars)) if p.result is not None else None
    written = type_text(p.result) if p.result is not None else ""
    return ProcSig(p.name, info.name, tuple(params), result, written, unit_vars, p.name_span)


def _component(m: ModuleContext, info: ComponentInfo) -> nodes.Component:
    fields = tuple(f for f in (_field(m, fi, info) for fi in info.fields.values()) if f is not None)
    instances = tuple(
        i for i in (_instance(m, decl) for _, decl in info.instances.values()) if i is not None
    )
    procs = []
    for member in info.decl.members:
        if isinstance(member, ast.ProcDecl) and info.procs.get(member.name) is not None:
            procs.append(_proc(m, info, member))
    # in source order and not scheduled yet: the rates pass (ir/passes/rates.py) schedules them
    loops = [
        _loop(m, info, member) for member in info.decl.members if isinstance(member, ast.LoopDecl)
    ]
    return nodes.Component(
        info.name,
        info.embedded,
        fields,
        instances,
        tuple(procs),
        tuple(loop for loop in loops if loop is not None),
        None,
        info.decl.name_span,
        _component_clauses(m, info),
        tuple(t for t in info.tables.values() if t is not None),
    )


def _component_clauses(m: ModuleContext, info: ComponentInfo) -> tuple[nodes.Clause, ...]:
    clauses = []
    for member in info.decl.members:
        if isinstance(member, ast.Clause):
            if member.kind == "ASSERT":
                m.diags.error(
                    "E0500",
                    "ASSERT is a statement: it belongs in a PROC or LOOP body",
                    member.span,
                    help_("a condition that holds after every step is an ENSURE or INVARIANT"),
                )
                continue
            clause = BodyLowerer(m, info, "clause").clause(member, "component")
            if clause is not None:
                clauses.append(clause)
    return tuple(clauses)


def _field(m: ModuleContext, fi: FieldInfo, info: ComponentInfo) -> nodes.Field | None:
    decl = fi.decl
    t = fi.type
    written = fi.symbol.written
    if decl.init is None:
        return nodes.Field(decl.kind, decl.name, t, written, None, decl.span)
    if decl.kind == "INPUT":
        m.diags.error("E0001", "an INPUT has no initial value", decl.init.span)
        return nodes.Field(decl.kind, decl.name, t, written, None, decl.span)
    what = f"{decl.kind} '{decl.name}'"
    if isinstance(t, Pool):
        init = _initial_value(
            m, decl.init, t.element, f"the elements of {what}", written, decl.type.span, info
        )
        return nodes.Field(decl.kind, decl.name, t, written, init, decl.span)
    if isinstance(t, List):
        m.diags.error("E0203", "a LIST starts empty; it takes no initial value", decl.init.span)
        return nodes.Field(decl.kind, decl.name, t, written, None, decl.span)
    init = _initial_value(m, decl.init, t, what, written, decl.type.span, info)
    return nodes.Field(decl.kind, decl.name, t, written, init, decl.span)


def _proc(m: ModuleContext, info: ComponentInfo, p: ast.ProcDecl) -> nodes.Proc:
    sig = info.procs[p.name]
    lowerer = BodyLowerer(m, info, "proc", proc=sig)
    params = []
    for param_sig, param in zip(sig.params, p.params):
        local = nodes.Local(param.name, param_sig.type)
        params.append(local)
        lowerer.declare(
            param.name, Symbol("param", local, param_sig.type, param.span, param_sig.written)
        )
    contract: list[ast.Clause] = []  # the REQUIREs and ENSUREs before the first statement
    for stmt in p.body:
        if not (isinstance(stmt, ast.Clause) and stmt.kind in ("REQUIRE", "ENSURE")):
            break
        contract.append(stmt)
    clauses = tuple(c for c in (lowerer.clause(stmt, "proc") for stmt in contract) if c is not None)
    body = lowerer.block(p.body[len(contract) :])
    from aerolang.ir.lowering.returns import always_returns

    if sig.result is not None and not isinstance(sig.result, Error) and not always_returns(body):
        m.diags.error(
            "E0205",
            f"PROC '{p.name}' may end without RETURN, but it declares a result {sig.result_written}",
            p.name_span,
            help_("end every path through the PROC with RETURN <value>"),
        )
    return nodes.Proc(p.name, tuple(params), sig.result, sig.unit_vars, body, p.name_span, clauses)


def _loop(m: ModuleContext, info: ComponentInfo, loop: ast.LoopDecl) -> nodes.Loop | None:
    """A LOOP as lowered: its period evaluated, not yet scheduled (`every` 0 until the rates pass)."""
    period = m.evaluate(
        loop.period,
        None,
        component=info,
        needed="E0302",
        what="a LOOP period",
        why="the schedule (base tick and rate groups) is fixed at compile time",
    )
    # PERIOD in the body is the period's value; a period that is no float is refused by the
    # rates pass (E0302), and PERIOD then has the error type (no second diagnostic)
    usable = period is not None and isinstance(period.type, Float)
    lowerer = BodyLowerer(m, info, "loop", period=period if usable else nodes.Const(0, ERROR))
    body = lowerer.block(loop.body)
    if period is None:
        return None
    return nodes.Loop(loop.name, period, Fraction(0), 0, body, loop.name_span, loop.period.span)


def _instance(m: ModuleContext, decl: ast.InstanceDecl) -> nodes.Instance | None:
    comp = m.components.get(decl.component)
    if comp is None:
        m.diags.error("E0200", f"undefined component '{decl.component}'", decl.component_span)
        return None
    params = {name: fi for name, fi in comp.fields.items() if fi.kind == "PARAM"}
    given: dict[str, nodes.Const] = {}
    ok = True
    for arg in decl.args:
        if arg.name is None:
            m.diags.error(
                "E0204",
                "instance arguments are named PARAMs",
                arg.span,
                help_(f"write {decl.component}({next(iter(params), 'PARAM')} = ...)"),
            )
            ok = False
            continue
        if arg.name not in params:
            m.diags.error(
                "E0204",
                f"{decl.component} has no PARAM named '{arg.name}'",
                arg.span,
                note(f"its PARAMs are: {', '.join(params) or 'none'}", comp.decl.name_span),
            )
            ok = False
            continue
        if arg.name in given:
            m.diags.error("E0204", f"PARAM '{arg.name}' is given twice", arg.span)
            ok = False
            continue
        fi = params[arg.name]
        value = _initial_value(
            m, arg.value, fi.type, f"PARAM '{arg.name}'", fi.symbol.written, fi.decl.type.span
        )
        if value is None:
            ok = False
        else:
            given[arg.name] = value
    missing = [n for n, fi in params.items() if fi.decl.init is None and n not in given]
    if missing:
        m.diags.error(
            "E0204",
            f"PARAM{'s' * (len(missing) > 1)} {', '.join(missing)} of {decl.component} "
            "ha{} no default and must be given".format("ve" if len(missing) > 1 else "s"),
            decl.span,
        )
        ok = False
    if not ok:
        return None
    return nodes.Instance(
        decl.name, decl.component, tuple((n, given[n]) for n in params if n in given), decl.span
    )
