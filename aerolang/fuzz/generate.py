"""A seedable generator of well-typed AeroLang programs (in the spirit of Csmith).

Every expression is generated top-down for a wanted type (precision and unit), so the program is
well typed by construction under the generator's own unit model (unitmodel.py): components with
PARAM/INPUT/OUTPUT/STATE, several loops with commensurate periods, PROCs (unit-generic ones too),
sub-instances, POOLs indexed in ways `@EMBEDDED` accepts (docs/language.md), IF/FOR (and WHILE outside @EMBEDDED) with BREAK,
TO between scaled units, rational powers, every built-in function, F32, F64 and I32 arithmetic,
ENUMs (compared with == and !=) and TABLEs (lookups of increasing breakpoints).
"""

import random
from dataclasses import dataclass, field
from fractions import Fraction

from aerolang.fuzz.unitmodel import BUILTIN_ATOMS, ONE, RESCALE_GROUPS, GUnit, Meaning


@dataclass(frozen=True, slots=True)
class Ty:
    kind: str  # "F", "I", "B" or "E" (an ENUM)
    bits: int = 0
    unit: GUnit = ONE
    members: tuple[str, ...] = ()  # an ENUM's name, then its enumerators

    def spell(self) -> str:
        if self.kind == "E":
            return self.members[0]
        if self.kind == "I":
            return "I32"
        if self.kind == "B":
            return "BOOL"
        return f"F{self.bits}" if self.unit.bare else f"F{self.bits}@{self.unit.spell()}"


I32 = Ty("I")
BOOL = Ty("B")


@dataclass(frozen=True, slots=True)
class Expr:
    text: str
    open: bool  # literal-only: its precision (and a zero's unit) come from the context


@dataclass(slots=True)
class Var:
    name: str
    ty: Ty
    writable: bool
    has_default: bool = True


@dataclass(frozen=True, slots=True)
class Mutation:
    """One injectable unit error: the assignment `original` becomes `mutant`, which must be
    rejected with `code` at that line."""

    key: int
    original: str
    mutant: str
    code: str
    kind: str


@dataclass(slots=True)
class PoolVar:
    name: str
    elem: Ty
    size: int


@dataclass(slots=True)
class ProcSig:
    name: str
    params: list[tuple[str, Ty]]
    result: Ty | None
    generic: str | None = None  # the template name for unit-generic PROCs
    bits: int = 0


@dataclass(slots=True)
class CompInfo:
    name: str
    params: list[Var] = field(default_factory=list)
    inputs: list[Var] = field(default_factory=list)
    outputs: list[Var] = field(default_factory=list)
    states: list[Var] = field(default_factory=list)
    pools: list[PoolVar] = field(default_factory=list)
    rings: list[tuple[str, int]] = field(default_factory=list)  # I32 STATE kept in 0..N-1
    procs: list[ProcSig] = field(default_factory=list)
    subs: list[tuple[str, "CompInfo"]] = field(default_factory=list)
    embedded: bool = False
    tables: list[tuple[str, Ty, Ty]] = field(default_factory=list)  # (name, argument, result)


LITERALS = (
    "0.5",
    "1.5",
    "2.0",
    "0.25",
    "3.0",
    "10.0",
    "0.1",
    "100.0",
    "1e-3",
    "7.25",
    "2.5E+2",
    "0.75",
    "1.0",
)
INT_LITERALS = ("0", "1", "2", "3", "7", "10", "100", "1000", "65536", "2147483647")
PERIOD_BASES = (
    Fraction(1, 100),
    Fraction(1, 200),
    Fraction(1, 400),
    Fraction(1, 50),
    Fraction(3, 1000),
)
GENERIC_TEMPLATES = ("sat", "lerp", "scale", "square", "norm", "root")


class ProgramGenerator:
    def __init__(
        self, seed: int, embedded: bool | None = None, size: int = 1, mutations: bool = False
    ):
        self.rng = random.Random(seed)
        self.seed = seed
        self.embedded = self.rng.random() < 0.5 if embedded is None else embedded
        self.size = size
        self.atoms: dict[str, Meaning] = dict(BUILTIN_ATOMS)
        self.groups = [list(g) for g in RESCALE_GROUPS]
        self.counter = 0
        self.lines: list[str] = []
        self.consts: list[Var] = []
        self.enums: list[Ty] = []
        self.const_names: set[str] = set()
        self.meanings: dict[GUnit, Meaning] = {}
        self.mutations: list[Mutation] | None = (
            [] if mutations else None
        )  # atoms are only added before the first lookup

    # --- helpers ------------------------------------------------------------------------------
    def fresh(self, prefix: str) -> str:
        self.counter += 1
        return f"{prefix}{self.counter}"

    def chance(self, p: float) -> bool:
        return self.rng.random() < p

    def meaning(self, u: GUnit) -> Meaning:
        m = self.meanings.get(u)
        if m is None:
            m = self.meanings[u] = u.meaning(self.atoms)
        return m

    def same(self, a: Ty, b: Ty) -> bool:
        if a.kind != b.kind or a.bits != b.bits or a.members != b.members:
            return False
        return a.kind != "F" or self.meaning(a.unit) == self.meaning(b.unit)

    def palette_unit(self) -> GUnit:
        return self.rng.choice(self.palette)

    def float_ty(self, unit: GUnit | None = None, bits: int | None = None) -> Ty:
        return Ty(
            "F",
            bits or self.rng.choice((32, 32, 64)),
            self.palette_unit() if unit is None else unit,
        )

    def scalar_ty(self) -> Ty:
        r = self.rng.random()
        if self.enums and r < 0.06:
            return self.rng.choice(self.enums)
        return I32 if r < 0.2 else BOOL if r < 0.27 else self.float_ty()

    def literal(self, ty: Ty) -> Expr:
        if ty.kind == "E":
            return Expr(f"{ty.members[0]}.{self.rng.choice(ty.members[1:])}", False)
        if ty.kind == "I":
            text = self.rng.choice(INT_LITERALS)
            return Expr(f"(-{text})" if self.chance(0.2) else text, True)
        if ty.kind == "B":
            return Expr(self.rng.choice(("TRUE", "FALSE")), False)
        text = self.rng.choice(LITERALS)
        if self.chance(0.15):
            text = "-" + text
        if ty.unit.bare:
            return Expr(text, True)
        return Expr(f"{text}[{ty.unit.spell()}]", True)

    def rescaled(self, u: GUnit) -> GUnit | None:
        """The same dimension with one atom swapped for another of its group."""
        choices = []
        for a, e in u.atoms:
            for g in self.groups:
                if a in g:
                    choices += [(a, b, e) for b in g if b != a]
        if u.bare:
            choices = [(None, b, Fraction(1)) for b in ("deg", "rev")]
        if not choices:
            return None
        a, b, e = self.rng.choice(choices)
        exps = dict(u.atoms)
        if a is not None:
            del exps[a]
        exps[b] = exps.get(b, Fraction(0)) + e
        return GUnit._make(exps)

    # --- program ------------------------------------------------------------------------------
    def program(self) -> str:
        rng = self.rng
        out = self.lines
        if self.embedded:
            out.append("@EMBEDDED")
        out.append(f"MODULE fz{self.seed}")
        self.unit_declarations()
        self.palette = self.make_palette()
        if self.chance(0.4):
            self.enum_declarations()
        for _ in range(rng.randint(0, 3)):
            self.const_decl()
        comps: list[CompInfo] = []
        for k in range(rng.randint(0, 2)):
            comps.append(self.component(f"Helper{k}", comps, loops=rng.random() < 0.5))
        main = self.component("Main", comps, loops=True)
        out.append(f"INSTANCE main_inst: Main({', '.join(self.instance_args(main))})")
        return "\n".join(out) + "\n"

    def instance_args(self, comp: CompInfo) -> list[str]:
        """Every PARAM without a default, and some with one."""
        return [
            f"{p.name} = {self.literal(p.ty).text}"
            for p in comp.params
            if not p.has_default or self.chance(0.5)
        ]

    def unit_declarations(self) -> None:
        if self.chance(0.5):
            self.lines.append("UNIT Nm = N*m")
            self.atoms["Nm"] = self.atoms["N"] * self.atoms["m"]
        if self.chance(0.5):
            self.lines.append("UNIT mil = 0.0000254 * m")
            self.atoms["mil"] = Meaning.of({"L": 1}, Fraction("0.0000254"))
            self.groups[0].append("mil")
        if self.chance(0.3):
            self.lines.append("UNIT fps = ft/s")
            self.atoms["fps"] = self.atoms["ft"] * self.atoms["s"] ** Fraction(-1)

    def enum_declarations(self) -> None:
        words = ("IDLE", "ARMED", "RUN", "HOLD", "TRIP", "DONE")
        for _ in range(self.rng.randint(1, 2)):
            name = self.fresh("Mode")
            members = tuple(self.rng.sample(words, k=self.rng.randint(2, len(words))))
            self.lines.append(f"ENUM {name} = {' | '.join(members)}")
            self.enums.append(Ty("E", members=(name, *members)))

    def make_palette(self) -> list[GUnit]:
        g = GUnit.of
        base = [
            ONE,
            g(("m", 1)),
            g(("s", 1)),
            g(("m", 1), ("s", -1)),
            g(("m", 1), ("s", -2)),
            g(("rad", 1)),
            g(("rad", 1), ("s", -1)),
            g(("kg", 1)),
            g(("N", 1)),
            g(("N", 1), ("m", 1)),
            g(("km", 1)),
            g(("ft", 1)),
            g(("deg", 1)),
            g(("deg", 1), ("s", -1)),
            g(("kt", 1)),
            g(("Hz", 1)),
            g(("J", 1)),
            g(("ms", 1)),
            g(("Pa", 1)),
            g(("m", 2)),
            g(("m", Fraction(1, 2))),
            g(("W", 1)),
            g(("rpm", 1)),
        ]
        base += [g((a, 1)) for a in ("Nm", "mil", "fps") if a in self.atoms]
        return self.rng.sample(base, k=min(len(base), 7)) + [ONE]

    def const_decl(self) -> None:
        ty = self.scalar_ty() if self.chance(0.8) else I32
        if ty.kind == "B":
            ty = I32
        name = self.fresh("K")
        value = self.literal(ty).text if ty.kind != "I" else self.rng.choice(("3", "4", "8", "100"))
        self.lines.append(f"CONST {name}: {ty.spell()} = {value}")
        self.consts.append(Var(name, ty, False))
        self.const_names.add(name)

    def component(self, name: str, earlier: list[CompInfo], loops: bool) -> CompInfo:
        rng = self.rng
        info = CompInfo(name, embedded=self.embedded or self.chance(0.2))
        out = self.lines
        if info.embedded and not self.embedded:
            out.append("@EMBEDDED")
        out.append(f"COMPONENT {name}")
        for kind, bucket, n in (
            ("PARAM", info.params, rng.randint(0, 3)),
            ("INPUT", info.inputs, rng.randint(1, 4)),
            ("OUTPUT", info.outputs, rng.randint(1, 4)),
            ("STATE", info.states, rng.randint(0, 4)),
        ):
            for _ in range(n):
                ty = self.scalar_ty()
                v = Var(self.fresh(kind[0].lower() + "_"), ty, kind in ("OUTPUT", "STATE"))
                bucket.append(v)
                if kind == "INPUT":
                    out.append(f"  INPUT {v.name}: {ty.spell()}")
                elif kind == "OUTPUT" or self.chance(0.7):
                    out.append(f"  {kind} {v.name}: {ty.spell()} = {self.literal(ty).text}")
                else:
                    v.has_default = False
                    out.append(f"  {kind} {v.name}: {ty.spell()}")
        for _ in range(rng.randint(0, 2)):
            pool = PoolVar(
                self.fresh("buf"),
                self.float_ty() if self.chance(0.8) else I32,
                rng.choice((2, 3, 4, 8)),
            )
            info.pools.append(pool)
            init = f" = {self.literal(pool.elem).text}" if self.chance(0.5) else ""
            out.append(f"  STATE {pool.name}: POOL<{pool.elem.spell()}, {pool.size}>{init}")
            if self.chance(0.6):
                ring = self.fresh("head")
                info.rings.append((ring, pool.size))
                out.append(f"  STATE {ring}: I32 = {rng.randrange(pool.size)}")
        if self.chance(0.35):
            self.table_decl(info)
        for sub in earlier:
            # The @EMBEDDED rules reach the PROCs an embedded component calls (docs/language.md):
            # a component that is not embedded may loop without bounds, so it is not a sub here.
            if self.chance(0.6) and (sub.embedded or not info.embedded):
                sub_name = self.fresh("sub")
                args = self.instance_args(sub)
                out.append(f"  INSTANCE {sub_name}: {sub.name}({', '.join(args)})")
                info.subs.append((sub_name, sub))
        for template in rng.sample(GENERIC_TEMPLATES, k=rng.randint(0, 3)):
            self.generic_proc(info, template, rng.choice((32, 64)))
        for _ in range(rng.randint(0, 3)):
            self.proc(info)
        if loops:
            base = rng.choice(PERIOD_BASES)
            for _ in range(rng.randint(1, 4)):
                self.loop(info, base * rng.choice((1, 1, 2, 3, 4, 5, 10)))
        out.append("END")
        return info

    def table_decl(self, info: CompInfo) -> None:
        """A TABLE of 2 to 5 points: increasing breakpoints, any values, each list in its unit."""
        rng = self.rng
        arg = self.float_ty()
        result = Ty("F", arg.bits, self.palette_unit())
        n = rng.randint(2, 5)
        xs = sorted(rng.sample((-50, -10, -1, 0, 0.5, 1, 2, 5, 10, 100, 1000), n))
        ys = [("-" if self.chance(0.2) else "") + rng.choice(LITERALS) for _ in range(n)]

        def points(values, ty: Ty) -> str:
            suffix = "" if ty.unit.bare else f"[{ty.unit.spell()}]"
            return f"[{', '.join(str(v) for v in values)}]{suffix}"

        name = self.fresh("tbl")
        info.tables.append((name, arg, result))
        self.lines.append(
            f"  TABLE {name}(x: {arg.spell()}) -> {result.spell()} = "
            f"{points(xs, arg)} -> {points(ys, result)}"
        )

    def generic_proc(self, info: CompInfo, template: str, bits: int) -> None:
        f = f"F{bits}"
        name = self.fresh(f"g{template}_")
        head, body, params, _result = {
            "sat": (
                f"<u>(x: {f}@u, lim: {f}@u) -> {f}@u",
                ["RETURN clamp(x, -lim, lim)"],
                ["x", "lim"],
                "u",
            ),
            "lerp": (
                f"<u>(a: {f}@u, b: {f}@u, t: {f}) -> {f}@u",
                ["RETURN a + (b - a) * t"],
                ["a", "b", "t"],
                "u",
            ),
            "scale": (
                f"<u, v>(x: {f}@u, k: {f}@v/u) -> {f}@v",
                ["LET y = x * k", "RETURN y"],
                ["x", "k"],
                "v",
            ),
            "square": (f"<u>(x: {f}@u) -> {f}@u^2", ["RETURN x * x"], ["x"], "u^2"),
            "norm": (
                f"<u>(a: {f}@u, b: {f}@u) -> {f}@u",
                ["IF a > b", "  RETURN hypot(a, b)", "END", "RETURN hypot(b, a) + (a - a)"],
                ["a", "b"],
                "u",
            ),
            "root": (f"<u>(x: {f}@u^2) -> {f}@u", ["RETURN sqrt(abs(x))"], ["x"], "u"),
        }[template]
        self.lines.append(f"  PROC {name}{head}")
        self.lines += [f"    {line}" for line in body]
        self.lines.append("  END")
        info.procs.append(
            ProcSig(name, [(p, Ty("F", bits)) for p in params], Ty("F", bits), template, bits)
        )

    def proc(self, info: CompInfo) -> None:
        name = self.fresh("proc")
        params = [(self.fresh("a"), self.scalar_ty()) for _ in range(self.rng.randint(0, 3))]
        result = self.scalar_ty() if self.chance(0.75) else None
        body = Body(
            self, info, [Var(n, t, False) for n, t in params], period=None, proc_result=result
        )
        lines = body.statements(self.rng.randint(1, 2 + 2 * self.size), 0)
        if result is not None:
            lines.append(f"RETURN {body.expr(result, 0).text}")
        sig = ", ".join(f"{n}: {t.spell()}" for n, t in params)
        self.lines.append(
            f"  PROC {name}({sig})" + (f" -> {result.spell()}" if result is not None else "")
        )
        self.lines += [f"    {line}" for line in lines]
        self.lines.append("  END")
        info.procs.append(ProcSig(name, params, result))

    def loop(self, info: CompInfo, seconds: Fraction) -> None:
        unit, scale = self.rng.choice(
            (("ms", Fraction(1, 1000)), ("s", Fraction(1)), ("us", Fraction(1, 10**6)))
        )
        value = seconds / scale
        text = str(value.numerator) if value.denominator == 1 else _decimal(value)
        body = Body(self, info, [], period=GUnit.of((unit, 1)), proc_result=None)
        lines = body.statements(self.rng.randint(2, 3 + 3 * self.size), 0)
        self.lines.append(f"  LOOP {self.fresh('loop')} PERIOD {text}[{unit}]")
        self.lines += [f"    {line}" for line in lines]
        self.lines.append("  END")


def _atomic(text: str) -> str:
    """`text` as the base of `^`: a name stays bare, anything else is parenthesised."""
    return text if text.replace("_", "").replace(".", "").isalnum() else f"({text})"


def _decimal(value: Fraction) -> str:
    text = f"{float(value):.10f}".rstrip("0")
    assert Fraction(text) == value
    return text + "0" if text.endswith(".") else text


class Body:
    """Statements and expressions of one PROC or LOOP body."""

    def __init__(
        self,
        gen: ProgramGenerator,
        info: CompInfo,
        params: list[Var],
        period: GUnit | None,
        proc_result: Ty | None,
    ):
        self.g = gen
        self.rng = gen.rng
        self.info = info
        self.embedded = gen.embedded or info.embedded
        self.period = period
        self.proc_result = proc_result
        self.scopes: list[list[Var]] = [list(params)]
        self.loop_vars: list[tuple[str, int]] = []  # (name, stop): the variable runs over 0..stop-1
        self.callable = list(info.procs)  # a PROC body may call only earlier PROCs (no recursion)
        self.loop_depth = 0  # FOR and WHILE bodies around the statement being made (for BREAK)

    # --- names in scope ---------------------------------------------------------------------
    def readable(self) -> list[Var]:
        info = self.info
        names = info.params + info.inputs + info.outputs + info.states + self.g.consts
        names = names + [Var(r, I32, False) for r, _ in info.rings]
        names = names + [Var(n, I32, False) for n, _ in self.loop_vars]
        for sub_name, sub in info.subs:
            names = names + [
                Var(f"{sub_name}.{v.name}", v.ty, False) for v in sub.outputs + sub.params
            ]
        return names + [v for scope in self.scopes for v in scope]

    def writable(self) -> list[Var]:
        info = self.info
        own = [v for v in info.outputs + info.states]
        subs = [Var(f"{s}.{v.name}", v.ty, True) for s, sub in info.subs for v in sub.inputs]
        return own + subs + [v for scope in self.scopes for v in scope if v.writable]

    def matching(self, ty: Ty) -> list[Var]:
        return [v for v in self.readable() if self.g.same(v.ty, ty)]

    # --- statements --------------------------------------------------------------------------
    def statements(self, n: int, depth: int) -> list[str]:
        lines: list[str] = []
        for _ in range(n):
            lines += self.statement(depth)
        return lines

    def nested(self, n: int, depth: int, reuse: tuple[str, Ty] | None = None) -> list[str]:
        self.scopes.append([])
        lines = []
        if reuse is not None:  # sibling blocks reuse one LET name with different types
            name, ty = reuse
            lines.append(f"LET {name}: {ty.spell()} = {self.expr(ty, depth + 1).text}")
            self.scopes[-1].append(Var(name, ty, True))
        lines += self.statements(n, depth + 1)
        self.scopes.pop()
        return ["  " + line for line in lines]

    def statement(self, depth: int) -> list[str]:
        rng = self.rng
        if self.loop_depth and rng.random() < 0.06:
            return [f"IF {self.expr(BOOL, 1).text}", "  BREAK", "END"]
        r = rng.random()
        if depth >= 3:
            r = r * 0.5
        if r < 0.2:
            ty = self.g.scalar_ty()
            name = self.g.fresh("v")
            typed = self.g.chance(0.4)
            value = self.expr(ty, 0)
            self.scopes[-1].append(Var(name, ty, True))
            typed = typed or (
                value.open and ty.kind == "F" and ty.bits == 64
            )  # a bare literal would be F32
            return [f"LET {name}{': ' + ty.spell() if typed else ''} = {value.text}"]
        if r < 0.45:
            targets = self.writable()
            if not targets:
                return []
            target = rng.choice(targets)
            if target.ty.kind == "F" and self.g.mutations is not None and self.g.chance(0.3):
                site = self.mutation_site(target)
                if site is not None:
                    return [site]
            if target.ty.kind == "F" and self.g.chance(0.05):
                return [f"{target.name} = 0"]
            return [f"{target.name} = {self.expr(target.ty, 0).text}"]
        if r < 0.53 and self.info.pools:
            pool = rng.choice(self.info.pools)
            return [f"{pool.name}[{self.index(pool)}] = {self.expr(pool.elem, 1).text}"]
        if r < 0.56 and self.info.rings:
            ring, size = rng.choice(self.info.rings)
            step = rng.choice(("1", str(size - 1), "3"))
            return [f"{ring} = ({ring} + {step}) % {size}"]
        if r < 0.62 and self.callable:
            sig = rng.choice(self.callable)
            call = self.call_text(sig, sig.result or Ty("F", sig.bits or 32), 1)
            return [call] if call is not None else []
        if r < 0.64 and self.info.subs:
            sub_name, sub = rng.choice(self.info.subs)
            sig = rng.choice(sub.procs) if sub.procs else None
            if sig is not None:
                call = self.call_text(
                    sig, sig.result or Ty("F", sig.bits or 32), 1, prefix=f"{sub_name}."
                )
                return [call] if call is not None else []
            return []
        if r < 0.78:
            lines = [f"IF {self.expr(BOOL, 1).text}"]
            shared = self.g.fresh("shadow") if self.g.chance(0.3) else None
            reuse = lambda: (shared, self.g.scalar_ty()) if shared else None  # noqa: E731
            lines += self.nested(rng.randint(1, 3), depth, reuse())
            for _ in range(rng.randint(0, 2)):
                lines.append(f"ELIF {self.expr(BOOL, 1).text}")
                lines += self.nested(rng.randint(1, 2), depth, reuse())
            if self.g.chance(0.5):
                lines.append("ELSE")
                lines += self.nested(rng.randint(1, 2), depth, reuse())
            if self.proc_result is not None and self.g.chance(0.2):
                lines.insert(1, f"  RETURN {self.expr(self.proc_result, 1).text}")
            return lines + ["END"]
        if r < 0.9:
            var = self.g.fresh("i")
            stop = rng.choice([2, 3, 4] + [p.size for p in self.info.pools])
            start = rng.choice((0, 0, 1))
            bound = str(stop)
            if self.info.pools and self.g.chance(0.3):
                pool = rng.choice(self.info.pools)
                stop, bound = pool.size, f"len({pool.name})"
            elif not self.embedded and self.g.chance(0.3):
                bound = f"clamp({self.closed(I32, 2)}, 0, {stop})"
            self.loop_vars.append((var, stop))
            self.loop_depth += 1
            lines = [f"FOR {var} IN {start}..{bound}"] + self.nested(rng.randint(1, 3), depth)
            self.loop_depth -= 1
            self.loop_vars.pop()
            return lines + ["END"]
        if not self.embedded and r < 0.95:
            counter = self.g.fresh("w")
            lines = [
                f"LET {counter}: I32 = 0",
                f"WHILE {counter} < {rng.randint(1, 4)} AND {self.expr(BOOL, 2).text}",
            ]
            self.loop_depth += 1
            lines += self.nested(rng.randint(1, 2), depth)
            self.loop_depth -= 1
            return lines + [f"  {counter} = {counter} + 1", "END"]
        return []

    def mutation_site(self, target: Var) -> str | None:
        """A well-typed assignment with one unit error ready to inject (see mutate.py): the line
        carries a marker comment; the mutant and the diagnostic code it must produce are recorded."""
        g, ty, rng = self.g, target.ty, self.rng
        u, m = ty.unit, g.meaning(ty.unit)
        F = lambda unit: Ty("F", ty.bits, unit)  # noqa: E731
        other = [v for v in g.palette if g.meaning(v).dims != m.dims and not v.bare]
        w = g.rescaled(u)
        kinds = (["swap-unit", "operand"] if other else []) + (
            ["rescale-unit", "drop-to"] if w is not None else []
        )
        kinds += ["to-dimension"] if other and w is not None else []
        kinds += ["exponent"] if any(m.dims) else []
        kinds += ["function"] if m.is_one else []
        if not kinds:
            return None
        kind = rng.choice(kinds)
        lit = rng.choice(LITERALS)
        here = f"{lit}[{u.spell()}]" if not u.bare else lit
        if kind == "swap-unit":
            orig, mutant, code = here, f"{lit}[{rng.choice(other).spell()}]", "E0101"
        elif kind == "rescale-unit":
            orig, mutant, code = here, f"{lit}[{w.spell()}]", "E0102"
        elif kind == "drop-to":
            y = self.closed(F(w), 1)
            orig, mutant, code = f"({y} TO {u.spell()})", y, "E0102"
        elif kind == "to-dimension":
            y = self.closed(F(w), 1)
            orig, mutant, code = (
                f"({y} TO {u.spell()})",
                f"({y} TO {rng.choice(other).spell()})",
                "E0103",
            )
        elif kind == "exponent":
            z = _atomic(self.closed(F(u ** Fraction(1, 2)), 1))
            orig, mutant, code = f"({z} ^ 2)", f"({z} ^ 3)", "E0101"
        elif kind == "operand":
            a = self.closed(ty, 1)
            orig, mutant, code = (
                f"({a} + {self.expr(ty, 1).text})",
                f"({a} + {lit}[{rng.choice(other).spell()}])",
                "E0100",
            )
        else:
            d = self.closed(ty, 1)
            orig, mutant, code = f"sin({d})", f"sin({lit}[m])", "E0104"
        k = len(g.mutations)
        g.mutations.append(
            Mutation(k, f"{target.name} = {orig}", f"{target.name} = {mutant}", code, kind)
        )
        return f"{target.name} = {orig}  # @mutant{k}"

    def index(self, pool: PoolVar) -> str:
        rng = self.rng
        options = ["const", "mod", "clamp"]
        fitting = [n for n, stop in self.loop_vars if stop <= pool.size]
        if fitting:
            options += ["loopvar"] * 3
        rings = [r for r, size in self.info.rings if size <= pool.size]
        if rings:
            options += ["ring"] * 2
        counters = [v for v in self.readable() if v.ty == I32 and v.name not in self.g.const_names]
        if (
            not self.embedded and counters and self.g.chance(0.05)
        ):  # checked at run time; may fault alike everywhere
            return f"({self.rng.choice(counters).name} + {self.expr(I32, 2).text})"
        choice = rng.choice(options)
        if choice == "const":
            return str(rng.randrange(pool.size))
        if choice == "loopvar":
            return rng.choice(fitting)
        if choice == "ring":
            return rng.choice(rings)
        if choice == "mod":
            return f"({self.expr(I32, 2).text}) % {rng.randint(1, pool.size)}"
        return f"clamp({self.closed(I32, 2)}, 0, {pool.size - 1})"

    # --- expressions -------------------------------------------------------------------------
    def expr(self, ty: Ty, depth: int) -> Expr:
        limit = 3 + self.g.size
        if depth >= limit or self.g.chance(0.25 + 0.1 * depth):
            return self.leaf(ty)
        if ty.kind == "F":
            return self.float_expr(ty, depth + 1)
        if ty.kind == "I":
            return self.int_expr(depth + 1)
        if ty.kind == "E":  # only == != and assignment apply to an ENUM
            return self.leaf(ty)
        return self.bool_expr(depth + 1)

    def leaf(self, ty: Ty) -> Expr:
        options = self.matching(ty)
        if (
            ty.kind == "F"
            and self.period is not None
            and self.g.meaning(ty.unit).dims == self.g.meaning(self.period).dims
        ):
            options = options + [Var("PERIOD", ty, False)]
        pools = [p for p in self.info.pools if self.g.same(p.elem, ty)]
        if pools and self.g.chance(0.3):
            pool = self.rng.choice(pools)
            return Expr(f"{pool.name}[{self.index(pool)}]", False)
        if options and self.g.chance(0.75):
            v = self.rng.choice(options)
            if v.name == "PERIOD":
                if self.g.meaning(ty.unit) == self.g.meaning(self.period) and self.g.chance(0.5):
                    return Expr("PERIOD", True)
                return Expr(f"(PERIOD TO {ty.unit.spell()})", True)
            return Expr(v.name, False)
        return self.g.literal(ty)

    def sub(self, ty: Ty, depth: int, closed: bool = False) -> Expr:
        e = self.expr(ty, depth)
        return self.anchor(e, ty) if closed else e

    @staticmethod
    def anchor(e: Expr, ty: Ty) -> Expr:
        """Fix the precision of a literal-only expression where the compiler passes no context
        (function arguments, the first operand of min/max/clamp, generic PROC arguments)."""
        if not e.open:
            return e
        return Expr(f"I32({e.text})" if ty.kind == "I" else f"F{ty.bits}({e.text})", False)

    def closed(self, ty: Ty, depth: int) -> str:
        return self.sub(ty, depth, True).text

    def float_expr(self, ty: Ty, depth: int) -> Expr:
        g, rng = self.g, self.rng
        u, bits = ty.unit, ty.bits
        m = g.meaning(u)
        F = lambda unit: Ty("F", bits, unit)  # noqa: E731
        tables = [t for t in self.info.tables if g.same(t[2], ty)] if self.info.tables else []
        if tables and g.chance(0.3):
            name, arg, _ = rng.choice(tables)
            return Expr(f"{name}({self.expr(arg, depth).text})", False)
        choice = rng.choice(
            (
                "add",
                "sub",
                "mul",
                "div",
                "neg",
                "to",
                "abs",
                "floor",
                "minmax",
                "clamp",
                "sqrt",
                "pow",
                "prec",
                "call",
                "dimless",
                "dimless",
                "sub_read",
            )
        )
        if choice in ("add", "sub"):
            a, b = self.expr(ty, depth), self.expr(ty, depth)
            return Expr(f"({a.text} {'+' if choice == 'add' else '-'} {b.text})", a.open and b.open)
        if choice == "mul":
            v = g.palette_unit()
            a, b = self.expr(F(v), depth), self.expr(F(u / v), depth)
            return Expr(f"({a.text} * {b.text})", a.open and b.open)
        if choice == "div":
            v = g.palette_unit()
            a, b = self.expr(F(u * v), depth), self.expr(F(v), depth)
            return Expr(f"({a.text} / {b.text})", a.open and b.open)
        if choice == "neg":
            a = self.expr(ty, depth)
            return Expr(f"(-{a.text})", a.open)
        if choice == "to":
            w = g.rescaled(u)
            if w is not None:
                a = self.expr(F(w), depth)
                return Expr(f"({a.text} TO {u.spell()})", a.open)
        if choice in ("abs", "floor"):
            return Expr(f"{choice}({self.closed(ty, depth)})", False)
        if choice == "minmax":
            return Expr(
                f"{rng.choice(('min', 'max'))}({self.closed(ty, depth)}, {self.expr(ty, depth).text})",
                False,
            )
        if choice == "clamp":
            return Expr(
                f"clamp({self.closed(ty, depth)}, {self.expr(ty, depth).text}, {self.expr(ty, depth).text})",
                False,
            )
        if choice == "sqrt":
            return Expr(f"sqrt({self.closed(F(u**2), depth)})", False)
        if choice == "pow":
            r = rng.choice(
                (
                    Fraction(2),
                    Fraction(3),
                    Fraction(-1),
                    Fraction(1, 2),
                    Fraction(3, 2),
                    Fraction(-2),
                    Fraction(1, 3),
                    Fraction(2, 3),
                )
            )
            if r.denominator not in (1, 2) and not m.dimensionless:
                r = Fraction(2)
            a = self.expr(F(u ** (1 / r)), depth)
            exponent = (
                str(r)
                if r.denominator == 1 and r > 0
                else f"-{-r.numerator}"
                if r.denominator == 1
                else f"({r})"
            )
            return Expr(f"({_atomic(a.text)} ^ {exponent})", a.open)
        if choice == "prec":
            other = Ty("F", 96 - bits, u)
            return Expr(f"F{bits}({self.expr(other, depth).text})", False)
        if choice == "call":
            call = self.value_call(ty, depth)
            if call is not None:
                return call
        if choice == "sub_read" and self.info.subs:
            return self.leaf(ty)
        if choice == "dimless" and m.is_one:
            return self.dimensionless(ty, depth)
        a, b = self.expr(ty, depth), self.expr(ty, depth)
        return Expr(f"({a.text} + {b.text})", a.open and b.open)

    def dimensionless(self, ty: Ty, depth: int) -> Expr:
        g, rng = self.g, self.rng
        bits = ty.bits
        f = rng.choice(
            (
                "sin",
                "cos",
                "tan",
                "asin",
                "acos",
                "atan",
                "exp",
                "log",
                "atan2",
                "cast",
                "hypot_ratio",
            )
        )
        if f == "atan2":
            w = Ty("F", bits, g.palette_unit())
            return Expr(f"atan2({self.closed(w, depth)}, {self.expr(w, depth).text})", False)
        if f == "cast":
            return Expr(f"F{bits}({self.closed(I32, depth)})", False)
        if f == "hypot_ratio":
            w = Ty("F", bits, g.palette_unit())
            return Expr(
                f"(hypot({self.closed(w, depth)}, {self.expr(w, depth).text}) / {self.expr(w, depth).text})",
                False,
            )
        return Expr(f"{f}({self.closed(ty, depth)})", False)

    def value_call(self, ty: Ty, depth: int) -> Expr | None:
        candidates = [("", s) for s in self.callable] + [
            (f"{n}.", s) for n, sub in self.info.subs for s in sub.procs
        ]
        matches = [
            (p, s)
            for p, s in candidates
            if (s.generic and s.bits == ty.bits and ty.kind == "F")
            or (s.result is not None and not s.generic and self.g.same(s.result, ty))
        ]
        if not matches:
            return None
        prefix, sig = self.rng.choice(matches)
        text = self.call_text(sig, ty, depth, prefix)
        return Expr(text, False) if text is not None else None

    def call_text(self, sig: ProcSig, ty: Ty, depth: int, prefix: str = "") -> str | None:
        """A call whose result has type ty (for generic PROCs, whose unit variables follow ty)."""
        if sig.generic is None:
            args = [self.sub(t, depth + 1).text for _, t in sig.params]
            if self.g.chance(0.3) and sig.params:  # named arguments, in another order
                pairs = [f"{n} = {a}" for (n, _), a in zip(sig.params, args)]
                self.rng.shuffle(pairs)
                return f"{prefix}{sig.name}({', '.join(pairs)})"
            return f"{prefix}{sig.name}({', '.join(args)})"
        if ty.kind != "F" or ty.bits != sig.bits:
            ty = Ty("F", sig.bits, self.g.palette_unit())
        u, F = ty.unit, (lambda unit: Ty("F", sig.bits, unit))
        match sig.generic:
            case "sat" | "norm":
                args = [self.sub(F(u), depth + 1, True), self.sub(F(u), depth + 1, True)]
            case "lerp":
                args = [
                    self.sub(F(u), depth + 1, True),
                    self.sub(F(u), depth + 1, True),
                    self.sub(F(ONE), depth + 1),
                ]
            case "scale":
                w = self.g.palette_unit()
                args = [self.sub(F(w), depth + 1, True), self.sub(F(u / w), depth + 1, True)]
            case "square":
                args = [self.sub(F(u ** Fraction(1, 2)), depth + 1, True)]
            case "root":
                args = [self.sub(F(u**2), depth + 1, True)]
            case _:
                raise AssertionError(sig.generic)
        return f"{prefix}{sig.name}({', '.join(a.text for a in args)})"

    def int_expr(self, depth: int) -> Expr:
        rng = self.rng
        choice = rng.choice(
            ("arith", "arith", "neg", "abs", "minmax", "clamp", "trunc", "len", "pow", "call")
        )
        if choice == "arith":
            a, b = self.expr(I32, depth), self.expr(I32, depth)
            return Expr(f"({a.text} {rng.choice('+-*/%')} {b.text})", a.open and b.open)
        if choice == "neg":
            a = self.expr(I32, depth)
            return Expr(f"(-{a.text})", a.open)
        if choice == "abs":
            return Expr(f"abs({self.closed(I32, depth)})", False)
        if choice == "minmax":
            return Expr(
                f"{rng.choice(('min', 'max'))}({self.closed(I32, depth)}, {self.expr(I32, depth).text})",
                False,
            )
        if choice == "clamp":
            return Expr(
                f"clamp({self.closed(I32, depth)}, {self.expr(I32, depth).text}, {self.expr(I32, depth).text})",
                False,
            )
        if choice == "trunc":
            return Expr(f"I32({self.expr(Ty('F', rng.choice((32, 64))), depth).text})", False)
        if choice == "len" and self.info.pools:
            return Expr(f"len({rng.choice(self.info.pools).name})", False)
        if choice == "pow":
            a = self.expr(I32, depth)
            return Expr(f"({_atomic(a.text)} ^ {rng.choice((2, 3))})", a.open)
        if choice == "call":
            call = self.value_call(I32, depth)
            if call is not None:
                return call
        return self.leaf(I32)

    def bool_expr(self, depth: int) -> Expr:
        rng = self.rng
        choice = rng.choice(
            ("cmp", "cmp", "cmp", "and", "or", "not", "nan", "finite", "call", "eq")
        )
        if choice == "cmp":
            ty = self.g.scalar_ty() if self.g.chance(0.8) else I32
            if ty.kind == "B":
                ty = I32
            a, b = self.expr(ty, depth), self.expr(ty, depth)
            ops = ("==", "!=") if ty.kind == "E" else ("<", "<=", ">", ">=", "==", "!=")
            return Expr(f"({a.text} {rng.choice(ops)} {b.text})", False)
        if choice in ("and", "or"):
            return Expr(
                f"({self.expr(BOOL, depth).text} {choice.upper()} {self.expr(BOOL, depth).text})",
                False,
            )
        if choice == "not":
            return Expr(f"(NOT {self.expr(BOOL, depth).text})", False)
        if choice in ("nan", "finite"):
            return Expr(f"is_{choice}({self.expr(self.g.float_ty(), depth).text})", False)
        if choice == "eq":
            return Expr(
                f"({self.expr(BOOL, depth).text} {rng.choice(('==', '!='))} {self.expr(BOOL, depth).text})",
                False,
            )
        call = self.value_call(BOOL, depth)
        return call if call is not None else self.leaf(BOOL)


def generate(seed: int, embedded: bool | None = None, size: int = 1) -> str:
    """The source text of the program for `seed` (the same seed always gives the same text)."""
    return ProgramGenerator(seed, embedded, size).program()
