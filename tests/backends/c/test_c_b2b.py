"""Back-to-back: every example and behaviour program, driven with the same 10,000 steps of
varied inputs, gives bit-identical OUTPUTs and STATEs (NaNs by class) in the Python backend with
--exact, in the cffi build at -O0 and -O2, natively on the host, and under QEMU on every Cortex-M
target of the bare-metal harness (M4F single-precision FPU, M3 soft float, M7 double-precision
FPU)."""

import pytest
from c_support import (
    B2B_PROGRAMS,
    HARNESS_STEPS,
    compile_c,
    harness_sources,
    program_id,
    python_exact,
    python_object,
    run_cortexm_harness,
    run_host_harness,
)

from aerolang.toolchain import cortexm, harness, loader

_reference: dict = {}
_sources: dict = {}


def _python_lines(loaded, path, chosen) -> list[str]:
    module = compile_c(path)
    lines = []
    for subject in chosen:
        lines += harness.run_python(
            python_object(loaded, module, subject), subject, HARNESS_STEPS
        ) + ["end"]
    return lines


def _canonical(text: str, chosen) -> list[str]:
    subjects = iter(chosen)
    current = next(subjects, None)
    lines = []
    for line in text.splitlines():
        if line == "end":
            lines.append(line)
            current = next(subjects, None)
        else:
            lines.append(harness.canonical(line, current))
    return lines


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    return tmp_path_factory.mktemp("b2b")


def reference(path, workspace):
    """The Python backend's --exact trace: what every C build must reproduce."""
    if path not in _reference:
        work = workspace / program_id(path).replace("/", "_")
        _sources[path] = harness_sources(path, work)
        _reference[path] = _python_lines(python_exact(path, work / "py"), path, _sources[path][1])
    return _reference[path]


@pytest.mark.parametrize("path", B2B_PROGRAMS, ids=program_id)
def test_every_subject_is_driven(path, workspace):
    expected = reference(path, workspace)
    chosen = _sources[path][1]
    assert chosen and len(expected) == len(chosen) * (HARNESS_STEPS + 1)
    assert len({line for line in expected if line != "end"}) > 1  # the inputs move something


@pytest.mark.parametrize("opt", ["-O0", "-O2"])
@pytest.mark.parametrize("path", B2B_PROGRAMS, ids=program_id)
def test_cffi_matches_python_exact(path, opt, workspace, cffi_cache, toolchain):
    expected = reference(path, workspace)
    loaded = loader.load_module(compile_c(path), opt, cffi_cache)
    assert _python_lines(loaded, path, _sources[path][1]) == expected


@pytest.mark.parametrize("target", ["host", *cortexm.TARGETS])
@pytest.mark.parametrize("path", B2B_PROGRAMS, ids=program_id)
def test_harness_matches_python_exact(path, target, workspace, toolchain):
    expected = reference(path, workspace)
    sources, chosen = _sources[path]
    work = sources[0].parent
    text = (
        run_host_harness(sources, work)
        if target == "host"
        else run_cortexm_harness(sources, work, target)
    )
    assert _canonical(text, chosen) == expected
