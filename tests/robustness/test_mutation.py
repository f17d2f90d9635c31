"""Mutation mode: one unit error injected into a well-typed program must be rejected with the right
E01xx code at the mutated line (and at no other line)."""

from collections import Counter

from aerolang.fuzz.mutate import check_mutants

KINDS = {
    "swap-unit": "E0101",
    "rescale-unit": "E0102",
    "drop-to": "E0102",
    "to-dimension": "E0103",
    "exponent": "E0101",
    "operand": "E0100",
    "function": "E0104",
}


def test_every_mutant_gets_the_right_code_at_its_line():
    kinds = Counter()
    wrong = []
    for seed in range(25):
        compiled, results = check_mutants(seed, size=0)
        assert compiled, f"seed {seed}: the unmutated program was rejected"
        for r in results:
            assert KINDS[r.mutation.kind] == r.mutation.code
            kinds[r.mutation.kind] += 1
            if not r.ok:
                wrong.append(r.describe())
    assert wrong == []
    assert set(kinds) == set(KINDS) and sum(kinds.values()) >= 45, kinds
