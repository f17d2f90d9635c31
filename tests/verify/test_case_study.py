"""The case study's contracts (examples/morphing_wing.aero): span and camber commands inside their
travel and finite whatever the sensors say (NaN included), the rate limits between steps and the
fault-mode logic, all proved by `aerolangc verify` with no INVARIANT written on the filters or the
integrator (the inferred ones bound them)."""

from pathlib import Path

from verify_support import outcomes

ROOT = Path(__file__).resolve().parents[2]


def test_every_clause_of_the_case_study_is_proved():
    source = (ROOT / "examples" / "morphing_wing.aero").read_text()
    (outcome,) = outcomes(source, timeout=600, replay=False)
    kinds = [v.target.kind for v in outcome.verdicts]
    assert kinds.count("INVARIANT") == 7 and kinds.count("ENSURE") == 5
    not_proved = [(v.target.title, v.reason) for v in outcome.verdicts if v.status != "proved"]
    assert not not_proved
    assert {"is_finite(cl_filter.y)", "is_finite(span_loop.integral)"} <= set(outcome.lemmas)
