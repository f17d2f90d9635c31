"""Fixtures of the C backend tests. Golden files are rewritten with the shared
`pytest --update-golden` option (tests/conftest.py); the embedded tools come from
`make toolchain` and a missing one fails the test, never skips it."""

import shutil

import pytest

TOOLS = (
    "gcc",
    "arm-none-eabi-gcc",
    "arm-none-eabi-nm",
    "arm-none-eabi-size",
    "qemu-system-arm",
    "cppcheck",
)


@pytest.fixture(scope="session")
def toolchain() -> None:
    missing = [t for t in TOOLS if shutil.which(t) is None]
    if missing:
        pytest.fail(f"missing {', '.join(missing)}: run `make toolchain`")


@pytest.fixture(scope="session")
def cffi_cache(tmp_path_factory):
    """One cffi build cache per session, so a test run never depends on ~/.cache."""
    return tmp_path_factory.mktemp("aerolang-cffi-cache")
