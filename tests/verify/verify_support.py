"""Run `aerolangc verify` on a program text and collect its verdicts by line."""

from aerolang.compiler import compile_source, run_with_deep_stack
from aerolang.verify import run


def outcomes(source: str, solver: str = "bitwuzla", timeout: float = 120, replay: bool = True):
    result = compile_source(source.encode(), "t.aero")
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    limits = run.make_limits(timeout, solver)
    check = run.replayer(result.module) if replay else None
    return [
        run_with_deep_stack(run.verify_component, result.module, comp, inst, params, limits, check)
        for comp, inst, params in run.subjects(result.module, None)
    ]


def verdicts(source: str, **kw) -> dict[int, str]:
    """{source line: proved | violated | unknown} for every obligation."""
    out = {}
    for o in outcomes(source, **kw):
        for v in o.verdicts:
            out[v.target.span.line] = v.status
    return out


def by_line(source: str, **kw):
    return {v.target.span.line: v for o in outcomes(source, **kw) for v in o.verdicts}
