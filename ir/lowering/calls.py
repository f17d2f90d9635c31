"""Lowering of calls: built-in functions (typed by ir/builtins.py) and PROC calls, with argument
binding (E0204) and the unit variables of a generic PROC solved per call (ir/unify.py)."""

from aerolang.frontend import ast
from aerolang.ir import builtins, nodes
from aerolang.ir.context import ParamSig, ProcSig
from aerolang.ir.lowering.host import LoweringHost
from aerolang.ir.lowering.literals import precision_only
from aerolang.ir.types import ERROR, I32, Enum, Error, Float, Int, List, Pool, Type
from aerolang.ir.unify import solve_unit_variables
from aerolang.ir.units import Unit

from aerolang.diagnostics import Note, help_, note


class CallLowering(LoweringHost):
    """Mixed into BodyLowerer."""

    def call(self, e: ast.Call, hint: Type | None, want_value: bool) -> nodes.Operand | None:
        if e.receiver is None and e.func in builtins.ARITY:
            if not want_value:
                self.error(
                    "E0203",
                    f"the result of {e.func}() is not used",
                    e.span,
                    help_("a call on its own line must be a PROC call"),
                )
            return self.builtin(e, hint)
        if self.mode == "const":
            if self.component is not None and e.func in self.component.procs:
                self.error(
                    self.constant_code,
                    f"'{e.func}' is a PROC, but {self.constant_what} must be a constant",
                    e.func_span,
                    help_("constant expressions may call built-in functions only"),
                )
            else:
                self.error(
                    "E0200",
                    f"'{e.func}' is not a built-in function; constant expressions cannot call "
                    "PROCs",
                    e.func_span,
                )
            return None
        if e.receiver is None and self.component is not None and e.func in self.component.tables:
            return self.table_call(e, want_value)
        sig, path = self.find_proc(e)
        if sig is None:
            for a in e.args:
                self.expr(a.value, None)
            return None
        args = self.bind_arguments(e, sig)
        if args is None:
            return None
        result = self.proc_args(e, sig, args)
        if result is None:
            return None
        operands, result_type = result
        if want_value and sig.result is None:
            self.error(
                "E0205",
                f"PROC '{sig.name}' returns nothing, but a value is needed here",
                e.span,
                note(f"'{sig.name}' is declared here", sig.span),
            )
            return None
        dest = self.temp(result_type) if sig.result is not None else None
        self.emit(nodes.ProcCall(dest, path, sig.component, sig.name, tuple(operands), e.span))
        self.calls.append((path, sig.component, sig.name, e.span))
        return dest

    def table_call(self, e: ast.Call, want_value: bool) -> nodes.Operand:
        """`name(x)` of a TABLE of this component: one argument of its declared type."""
        assert self.component is not None  # TABLEs are found among the component's names
        table = self.component.tables[e.func]
        if not want_value:
            self.error(
                "E0203",
                f"the result of TABLE {e.func}() is not used",
                e.span,
                help_("a call on its own line must be a PROC call"),
            )
        if len(e.args) != 1 or e.args[0].name is not None:
            self.error(
                "E0204",
                f"TABLE {e.func}() takes 1 positional argument, but {len(e.args)} "
                f"{'was' if len(e.args) == 1 else 'were'} given",
                e.span,
            )
            for a in e.args:
                self.expr(a.value, None)
            return nodes.Const(0, ERROR)
        arg = e.args[0].value
        if table is None:  # the declaration had errors, already reported
            self.expr(arg, None)
            return nodes.Const(0, ERROR)
        value = self.expr(arg, table.arg_type)
        if not self.check_assignable(
            value,
            arg,
            table.arg_type,
            arg.span,
            "E0101",
            f"the argument of TABLE '{table.name}'",
            lambda: [note(f"declared {table.written}", table.span)],
            str(table.arg_type),
        ):
            return nodes.Const(0, ERROR)
        dest = self.temp(table.result_type)
        self.emit(nodes.Lookup(dest, table.name, value, e.span))
        return dest

    def find_proc(self, e: ast.Call) -> tuple[ProcSig | None, tuple[str, ...]]:
        if e.receiver is None:
            sig = self.component.procs.get(e.func) if self.component else None
            if sig is None:
                self._undefined(
                    e.func, e.func_span, " (not a PROC of this component or a built-in function)"
                )
            return sig, ()
        sym = self.lookup(e.receiver.name)
        if sym is None or sym.kind != "instance":
            self._not_an_instance(e.receiver, sym)
            return None, ()
        sub = self.m.components.get(sym.component) if sym.component is not None else None
        sig = sub.procs.get(e.func) if sub else None
        if sig is None and sub is not None:
            self._undefined(
                f"{e.receiver.name}.{e.func}",
                e.func_span,
                f" ({sym.component} has no PROC '{e.func}')",
            )
        return sig, (e.receiver.name,)

    def bind_arguments(self, e: ast.Call, sig: ProcSig) -> list[ast.Argument] | None:
        """Arguments in parameter order (positional first, then by name), or None after E0204."""
        names = [p.name for p in sig.params]
        bound: dict[str, ast.Argument] = {}
        ok = True
        for i, a in enumerate(e.args):
            if a.name is None:
                if bound and any(x.name is not None for x in e.args[:i]):
                    self.error("E0204", "a positional argument cannot follow a named one", a.span)
                    ok = False
                elif i >= len(names):
                    self.error(
                        "E0204",
                        f"'{sig.name}' takes {len(names)} argument{'s' * (len(names) != 1)} but "
                        f"{len(e.args)} were given",
                        a.span,
                        note(f"'{sig.name}' is declared here", sig.span),
                    )
                    return None
                else:
                    bound[names[i]] = a
            elif a.name not in names:
                self.error(
                    "E0204",
                    f"'{sig.name}' has no parameter named '{a.name}'",
                    a.span,
                    note(f"its parameters are: {', '.join(names) or 'none'}", sig.span),
                )
                ok = False
            elif a.name in bound:
                self.error("E0204", f"argument '{a.name}' is given twice", a.span)
                ok = False
            else:
                bound[a.name] = a
        missing = [n for n in names if n not in bound]
        if missing and ok:
            self.error(
                "E0204",
                f"missing argument{'s' * (len(missing) > 1)} {', '.join(repr(m) for m in missing)} "
                f"in the call to '{sig.name}'",
                e.span,
                note(f"'{sig.name}' is declared here", sig.span),
            )
            return None
        return [bound[n] for n in names] if ok else None

    def proc_args(self, e: ast.Call, sig: ProcSig, args: list[ast.Argument]):
        values: list[nodes.Operand | None] = [None] * len(args)
        # Typed arguments first: they fix the unit variables; literals then follow the solution.
        order = sorted(range(len(args)), key=lambda i: self.is_open(args[i].value))
        binding: dict[str, Unit] = {}
        for i in order:
            param = sig.params[i]
            expect = _substitute(param.type, binding)
            values[i] = self.expr(
                args[i].value, expect if not _has_vars(expect) else precision_only(expect)
            )
            if sig.unit_vars:  # literals only reach here once the typed arguments have spoken
                binding = solve_unit_variables(
                    [
                        (p.type, v.type if v is not None else None)
                        for p, v in zip(sig.params, values)
                    ]
                )
        ok = True
        lowered = [v for v in values if v is not None]
        assert len(lowered) == len(values)  # every argument was lowered above
        for i, (param, value) in enumerate(zip(sig.params, lowered)):
            expect = _substitute(param.type, binding)
            assert expect is not None  # a parameter has a type
            if _has_vars(expect):
                if isinstance(value.type, Float) and isinstance(expect, Float):
                    self.error(
                        "E0101",
                        f"cannot infer the unit variables of '{sig.name}' from this argument",
                        args[i].span,
                        note(f"parameter '{param.name}' is declared {param.written}", sig.span),
                    )
                    ok = False
                continue

            def param_notes(param: ParamSig = param, expect: Type = expect) -> list[Note]:
                return [
                    note(
                        f"parameter '{param.name}' of '{sig.name}' is declared "
                        f"{param.written}" + (f" = {expect}" if sig.unit_vars else ""),
                        sig.span,
                    )
                ]

            if not self.check_assignable(
                value,
                args[i].value,
                expect,
                args[i].span,
                "E0101",
                f"argument '{param.name}'",
                param_notes,
                None if sig.unit_vars else param.written,
            ):
                ok = False
        if not ok:
            return None
        result = _substitute(sig.result, binding) if sig.result is not None else None
        return values, result

    def builtin(self, e: ast.Call, hint: Type | None) -> nodes.Operand:
        func = builtins.Builtin(e.func)
        arity = builtins.ARITY[func]
        if len(e.args) != arity or any(a.name is not None for a in e.args):
            self.error(
                "E0204",
                f"{e.func}() takes {arity} positional argument{'s' * (arity != 1)}, "
                f"but {len(e.args)} {'was' if len(e.args) == 1 else 'were'} given",
                e.span,
            )
            for a in e.args:
                self.expr(a.value, None)
            return nodes.Const(0, ERROR)
        if func is builtins.Builtin.LEN:
            return self.length(e.args[0].value)
        exprs = [a.value for a in e.args]
        values: list[nodes.Operand | None] = [None] * arity
        same = func in builtins.SAME_UNIT
        first_typed = next((i for i, x in enumerate(exprs) if not self.is_open(x)), None)
        if same and first_typed is not None:
            first = values[first_typed] = self.expr(exprs[first_typed], hint)
            partner = first.type
            for i, x in enumerate(exprs):
                if values[i] is None:
                    values[i] = self.expr(x, partner)
        else:
            arg_hint = precision_only(hint) if builtins.BUILTINS[func].open else None
            if isinstance(arg_hint, Int) and func in builtins.FLOAT_ONLY:
                arg_hint = Float(
                    32
                )  # an I32 context cannot make sqrt(4) integral: that is a type error later
            for i, x in enumerate(exprs):
                values[i] = self.expr(x, arg_hint)
        lowered = [v for v in values if v is not None]
        assert len(lowered) == arity  # every argument was lowered above
        enum_arg = next((v.type for v in lowered if isinstance(v.type, Enum)), None)
        if enum_arg is not None:
            return self.enum_misuse(f"{e.func}() of", enum_arg, e.span)
        args = [builtins.Arg(v.type, x.span, self.text(x.span)) for v, x in zip(lowered, exprs)]

        def unit_check(code, a, b, what):
            ia, ib = (next(i for i, x in enumerate(args) if x is arg) for arg in (a, b))
            if (
                isinstance(a.type, Float)
                and isinstance(b.type, Float)
                and a.type.bits != b.type.bits
            ):
                self.error("E0203", f"{what} mix F{a.type.bits} and F{b.type.bits}", b.span)
                return
            if isinstance(a.type, Float) and isinstance(b.type, Float):
                self.require_same_unit(
                    code, (values[ia], exprs[ia]), (values[ib], exprs[ib]), b.span, what
                )
            elif type(a.type) is not type(b.type):
                self.error("E0203", f"{what} mix {a.type} and {b.type}", b.span)

        def report(code, message, span, *notes):
            """Add where the offending argument's unit was declared."""
            declared = [
                n for v, x in zip(values, exprs) if x.span == span for n in self.operand_notes(x, v)
            ]
            self.error(code, message, span, *declared, *notes)

        result = builtins.result_type(func, args, e.span, report, unit_check)
        if isinstance(result, Error):
            return nodes.Const(0, ERROR)
        dest = self.temp(result)
        self.emit(nodes.Call(dest, func, tuple(lowered), e.span))
        return dest

    def length(self, e: ast.Expr) -> nodes.Operand:
        pool, _ = self.variable(e) if isinstance(e, (ast.Name, ast.Member)) else (None, None)
        if pool is not None and isinstance(pool.type, Pool):
            return nodes.Const(pool.type.size, I32)
        if pool is not None and isinstance(pool.type, List):
            dest = self.temp(I32)
            self.emit(nodes.Call(dest, builtins.Builtin.LEN, (pool,), e.span))
            return dest
        if pool is not None or not isinstance(e, (ast.Name, ast.Member)):
            self.error("E0203", "len() takes a POOL", e.span)
        return nodes.Const(0, ERROR)


def _has_vars(t: Type | None) -> bool:
    return isinstance(t, Float) and t.unit.has_variables


def _substitute(t: Type | None, binding: dict[str, Unit]) -> Type | None:
    if isinstance(t, Float) and t.unit.has_variables:
        return Float(t.bits, t.unit.substitute(binding))
    return t
