"""Front-end fuzzing with hypothesis: whatever the bytes, `aerolangc check` ends with exit 0 or 1, a
coded diagnostic on 1, never a traceback or an internal error, in bounded time and memory (each input
runs in a worker process with a 2 GB address-space limit and a time limit)."""

import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aerolang.fuzz.frontend import ATOMS, KEYWORDS, PUNCTUATION, Checker, corpus, mutate

ROOT = Path(__file__).resolve().parents[2]
FUZZ = settings(
    max_examples=700,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
PROGRAMS = corpus(ROOT)


@pytest.fixture(scope="module")
def checker():
    c = Checker(time_limit=5.0)
    yield c
    c.close()


def assert_clean(checker, data: bytes) -> None:
    verdict = checker.check(data)
    assert verdict.problem(checker.time_limit) is None, (
        verdict.problem(checker.time_limit),
        data[:500],
    )


@FUZZ
@given(data=st.binary(max_size=600))
def test_random_bytes(checker, data):
    assert_clean(checker, data)


@FUZZ
@given(tokens=st.lists(st.sampled_from(KEYWORDS + PUNCTUATION + ATOMS), max_size=150))
def test_token_soup(checker, tokens):
    assert_clean(checker, " ".join(tokens).encode())


@FUZZ
@given(program=st.sampled_from(PROGRAMS), seed=st.integers(0, 2**32 - 1), rounds=st.integers(1, 6))
def test_mutated_programs(checker, program, seed, rounds):
    assert_clean(checker, mutate(random.Random(seed), program, rounds))


def test_the_corpus_itself_is_clean(checker):
    for program in PROGRAMS:
        verdict = checker.check(program)
        assert verdict.exit_code == 0, verdict.output
