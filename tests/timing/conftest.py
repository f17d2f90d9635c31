"""Fixtures of the timing tests: the cross toolchain and QEMU come from `make toolchain`, and a
missing tool fails the test, never skips it."""

import shutil

import pytest

TOOLS = ("gcc", "arm-none-eabi-gcc", "arm-none-eabi-objdump", "arm-none-eabi-nm", "qemu-system-arm")


@pytest.fixture(scope="session")
def toolchain() -> None:
    missing = [t for t in TOOLS if shutil.which(t) is None]
    if missing:
        pytest.fail(f"missing {', '.join(missing)}: run `make toolchain`")
