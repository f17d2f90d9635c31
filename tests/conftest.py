"""Shared test plumbing: `pytest --update-golden` rewrites golden files instead of comparing."""

import difflib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

# No timing in the tests: on a loaded machine a property test must not fail for being slow (no
# per-example deadline, no "input generation is slow" health check). Speed goals are in make bench.
settings.register_profile("aerolang", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("aerolang")

ROOT = Path(__file__).resolve().parent.parent


def pytest_addoption(parser):
    parser.addoption(
        "--update-golden", action="store_true", help="rewrite golden files with the current output"
    )


class Golden:
    def __init__(self, update: bool):
        self.update = update

    def check(self, path: Path, actual: str) -> None:
        """Compare `actual` with the golden file at `path` (or write it under --update-golden)."""
        if self.update or not path.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(actual, encoding="utf-8")
            if not self.update:
                pytest.fail(f"golden file {path} did not exist; written now, check it in")
            return
        expected = path.read_text(encoding="utf-8")
        if expected != actual:
            diff = "".join(
                difflib.unified_diff(
                    expected.splitlines(True), actual.splitlines(True), str(path), "actual"
                )
            )
            pytest.fail(
                f"output differs from {path} (run pytest --update-golden to accept):\n{diff}"
            )


@pytest.fixture
def golden(request) -> Golden:
    return Golden(request.config.getoption("--update-golden"))
