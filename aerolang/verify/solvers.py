"""The SMT solvers from PyPI behind one call: is this set of assertions satisfiable?

Z3 is used through its API (the encoding builds Z3 terms); cvc5 and Bitwuzla read the same query as
SMT-LIB 2 text (Z3's printer), so what they decide is exactly what `--emit smt2` writes. A solver
that crashes, runs out of time or rejects the text answers "unknown" with the reason, never sat or
unsat, so it can only cost a verdict, never make a wrong one.
"""

import time
from dataclasses import dataclass

import z3

SOLVERS = ("z3", "bitwuzla", "cvc5")
Z3_TACTIC = True


@dataclass(slots=True)
class Answer:
    status: str  # sat unsat unknown
    model: "z3.ModelRef | ValueModel | None"
    seconds: float
    reason: str = ""


class ValueModel:
    """Another solver's model as values of the declared constants, evaluated by Z3 substitution
    (used only when the query declares nothing but scalar constants)."""

    def __init__(self, values: list[tuple[z3.ExprRef, z3.ExprRef]]):
        self.values = values

    def eval(self, term, model_completion: bool = True):
        return z3.simplify(z3.substitute(term, *self.values)) if self.values else z3.simplify(term)


def smt2_text(assertions: list[z3.BoolRef]) -> str:
    s = z3.Solver()
    s.add(*assertions)  # unsimplified: Z3's simplifier writes internal operators (bvsmod_i)
    return "(set-logic ALL)\n" + s.sexpr() + "(check-sat)\n"


def check(assertions: list[z3.BoolRef], solver: str, timeout: float, want_model: bool) -> Answer:
    """Decide the conjunction; with `want_model` a sat answer carries Z3's model of it."""
    start = time.perf_counter()
    timeout = max(timeout, 0.01)
    if solver == "z3":
        assertions = [z3.simplify(a) for a in assertions]
    if solver == "z3":
        answer = _z3(assertions, timeout, want_model)
    else:
        try:
            status, model = _external(solver, smt2_text(assertions), timeout, want_model)
        except Exception as err:  # a crash of the solver's library is a reason, not a verdict
            return Answer("unknown", None, time.perf_counter() - start, f"{solver} failed: {err}")
        answer = Answer(status, model, 0.0, "" if status != "unknown" else f"{solver}: unknown")
        if status == "sat" and want_model and model is None:
            confirm = _z3(assertions, max(timeout, 30.0), True)
            if confirm.status != "sat":
                answer = Answer("unknown", None, 0.0, f"{solver} says sat, z3 {confirm.status}")
            else:
                answer.model = confirm.model
    answer.seconds = time.perf_counter() - start
    return answer


def _z3(assertions, timeout: float, want_model: bool) -> Answer:
    start = time.perf_counter()
    answer = _z3_once(assertions, timeout, want_model, Z3_TACTIC)
    if answer.status == "unknown" and Z3_TACTIC:  # the bit-blaster gave up (arrays, functions)
        answer = _z3_once(assertions, timeout - (time.perf_counter() - start), want_model, False)
    return answer


def _z3_once(assertions, timeout: float, want_model: bool, tactic: bool) -> Answer:
    # bit-blasting tactics for FloatingPoint; the general solver is several times slower on these
    # (arrays and uninterpreted functions make the bit-blaster give up: the general solver then)
    s = _z3_tactic().solver() if tactic else z3.Solver()
    s.set("timeout", max(int(timeout * 1000), 10))
    s.add(*assertions)
    result = s.check()
    if result == z3.sat:
        return Answer("sat", s.model() if want_model else None, 0.0)
    if result == z3.unsat:
        return Answer("unsat", None, 0.0)
    return Answer("unknown", None, 0.0, f"z3: {s.reason_unknown()}")


def _z3_tactic():
    return z3.Then("simplify", "fpa2bv", "simplify", "bit-blast", "sat")


def _external(solver: str, text: str, timeout: float, want_model: bool) -> tuple[str, object]:
    if solver == "cvc5":
        import cvc5

        tm = cvc5.TermManager()
        slv = cvc5.Solver(tm)
        slv.setOption("tlimit-per", str(int(timeout * 1000)))
        slv.setOption("produce-models", "false")
        parser = cvc5.InputParser(slv)
        parser.setStringInput(cvc5.InputLanguage.SMT_LIB_2_6, text, "query")
        sm = parser.getSymbolManager()
        result = None
        while True:
            cmd = parser.nextCommand()
            if cmd.isNull():
                break
            out = cmd.invoke(slv, sm)
            if out.strip():
                result = out.strip()
        return (result if result in ("sat", "unsat") else "unknown"), None
    if solver == "bitwuzla":
        import bitwuzla

        tm = bitwuzla.TermManager()
        options = bitwuzla.Options()
        options.set(bitwuzla.Option.TIME_LIMIT_PER, int(timeout * 1000))
        options.set(bitwuzla.Option.PRODUCE_MODELS, want_model)
        parser = bitwuzla.Parser(tm, options)
        parser.parse(text, True, False)
        bzla = parser.bitwuzla()
        status = {"sat": "sat", "unsat": "unsat"}.get(str(bzla.check_sat()), "unknown")
        model = _bitwuzla_model(parser, bzla) if status == "sat" and want_model else None
        return status, model
    raise ValueError(f"unknown solver {solver}")


def _bitwuzla_model(parser, bzla) -> ValueModel | None:
    values = []
    for f in parser.get_declared_funs():
        sort = f.sort()
        if sort.is_fp():
            e, m = sort.fp_exp_size(), sort.fp_sig_size()
            sign, exponent, significand = bzla.get_value(f).value()
            bits = int(sign + exponent + significand, 2)
            z3_sort = z3.FPSort(e, m)
            value = z3.fpBVToFP(z3.BitVecVal(bits, e + m), z3_sort)
        elif sort.is_bv():
            z3_sort = z3.BitVecSort(sort.bv_size())
            value = z3.BitVecVal(int(bzla.get_value(f).value(2), 2), sort.bv_size())
        elif sort.is_bool():
            z3_sort = z3.BoolSort()
            value = z3.BoolVal(bool(bzla.get_value(f).value()))
        else:  # functions, arrays: Z3 makes the model
            return None
        values.append((z3.Const(f.symbol(), z3_sort), value))
    return ValueModel(values)
