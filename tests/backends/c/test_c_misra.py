"""cppcheck's MISRA C:2012 addon finds nothing in the generated code of any program, nor in the
runtime header it includes, beyond the deviations suppressed inline and listed in
docs/misra-deviations.md."""

import re

import pytest
from aerolang.backends.c import emit
from c_support import ALL_PROGRAMS, ROOT, compile_c, generate, program_id

from aerolang.toolchain import misra


@pytest.mark.parametrize("path", ALL_PROGRAMS, ids=program_id)
def test_generated_code_misra_clean(path, tmp_path, toolchain):
    generate(path, tmp_path / "gen")
    source = tmp_path / "gen" / f"{compile_c(path).name}.c"
    findings = misra.check([source], [tmp_path / "gen"], tmp_path / "work")
    assert findings == []


def test_misra_check_really_runs(tmp_path, toolchain):
    """A planted violation in a generated file is reported (cppcheck exits 0 and says nothing
    when it silently skips a file)."""
    path = ALL_PROGRAMS[0]
    generate(path, tmp_path / "gen")
    source = tmp_path / "gen" / f"{compile_c(path).name}.c"
    source.write_text(
        source.read_text() + "\nint32_t planted(int32_t x);\n"
        "int32_t planted(int32_t x) { if (x) { return 1; } return 0; }\n"
    )
    found = {f.check for f in misra.check([source], [tmp_path / "gen"], tmp_path / "work")}
    assert {"misra-c2012-14.4", "misra-c2012-15.5"} <= found


def test_every_c_backend_deviation_is_documented():
    doc = (ROOT / "docs" / "misra-deviations.md").read_text()
    texts = [(emit.runtime_dir() / "aero_rt.h").read_text()]
    texts += [p.read_text() for p in (ROOT / "backends" / "c").glob("*.py")]
    used = {dev for text in texts for dev in re.findall(r"(DEV-C\d+)", text)}
    assert used and all(f"| {dev} |" in doc for dev in used), used
