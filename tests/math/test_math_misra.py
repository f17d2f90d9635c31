"""Static checks of the C runtime and the bare-metal harness: cppcheck's MISRA C:2012 addon
finds no violation beyond the deviations of docs/misra-deviations.md (suppressed inline),
and gcc's strict warnings are clean on the host and for both Cortex-M targets."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from math_support import RUNTIME_DIR, STRICT_CFLAGS

from aerolang.toolchain import cortexm

REPO = RUNTIME_DIR.parent
ADDONS = Path("/usr/lib/x86_64-linux-gnu/cppcheck/addons")
CHECKED = (
    RUNTIME_DIR / "aero_math.c",
    cortexm.ARM_DIR / "startup.c",
    cortexm.ARM_DIR / "semihost.c",
)


def _rule_ids_file(tmp: Path) -> Path:
    """An ids-only rule-texts file built from the addon's own rule list (no MISRA text):
    without one, cppcheck merges several violations on one line into one message."""
    if not (ADDONS / "misra.py").is_file():
        pytest.fail(f"cppcheck's MISRA addon not found in {ADDONS}; run `make toolchain`")
    script = (
        f"import sys; sys.path.insert(0, {str(ADDONS)!r}); import misra; "
        "print(' '.join(list(misra.getAddonRules()) + list(misra.getCppcheckRules())))"
    )
    rules = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True
    ).stdout.split()
    lines = ["Appendix A Summary of guidelines"]
    for rule in sorted(set(rules), key=lambda r: tuple(int(p) for p in r.split("."))):
        lines += [f"Rule {rule}", f"MISRA C 2012 rule {rule}"]
    path = tmp / "rule-ids.txt"
    path.write_text("\n".join(lines) + "\n")
    return path


def _cppcheck(tmp: Path, sources: list[Path]) -> subprocess.CompletedProcess[str]:
    if shutil.which("cppcheck") is None:
        pytest.fail("cppcheck not installed; run `make toolchain`")
    config = tmp / "misra.json"
    config.write_text(
        json.dumps({"script": "misra.py", "args": [f"--rule-texts={_rule_ids_file(tmp)}"]})
    )
    build = tmp / "cppcheck-build"
    build.mkdir(exist_ok=True)
    cmd = [
        "cppcheck",
        "-q",
        "--inline-suppr",
        "--error-exitcode=1",
        f"--addon={config}",
        "--std=c99",
        "--platform=arm32-wchar_t2",
        f"--cppcheck-build-dir={build}",
        f"-I{RUNTIME_DIR}",
        f"-I{cortexm.ARM_DIR}",
        *map(str, sources),
    ]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=tmp, check=False)


def test_misra_clean_except_listed_deviations(tmp_path):
    done = _cppcheck(tmp_path, list(CHECKED))
    assert done.returncode == 0 and "misra" not in done.stderr, done.stderr


def test_misra_check_really_runs(tmp_path):
    """A planted violation must be reported: cppcheck silently skips a file whose default
    configuration hits an #error, and then exits 0."""
    planted = tmp_path / "aero_math_planted.c"
    planted.write_text(
        (RUNTIME_DIR / "aero_math.c").read_text() + "\nint32_t planted_violation(int32_t x);\n"
        "int32_t planted_violation(int32_t x) { if (x) { return 1; } return 0; }\n"
    )
    done = _cppcheck(tmp_path, [planted])
    assert done.returncode == 1
    assert set(re.findall(r"misra-c2012-(\d+\.\d+)", done.stderr)) == {"14.4", "15.5"}


def test_every_deviation_is_documented():
    doc = (REPO / "docs" / "misra-deviations.md").read_text()
    used = set()
    for path in [*RUNTIME_DIR.glob("aero_*.[ch]"), *cortexm.ARM_DIR.glob("*.[ch]")]:
        used |= set(re.findall(r"cppcheck-suppress[^;]*; (DEV-[A-Z0-9-]+)", path.read_text()))
    assert used and all(f"| {dev} |" in doc for dev in used), used


@pytest.mark.parametrize(
    "compiler", ["gcc", "arm-none-eabi-gcc m4", "arm-none-eabi-gcc m3", "arm-none-eabi-gcc m7"]
)
def test_strict_warnings_clean(tmp_path, compiler):
    cmd = ["gcc"] if compiler == "gcc" else ["arm-none-eabi-gcc"]
    if compiler.endswith("m4"):
        cmd += list(cortexm.TARGETS["cortex-m4"].arch_flags)
    elif compiler.endswith("m3"):
        cmd += list(cortexm.TARGETS["cortex-m3"].arch_flags)
    elif compiler.endswith("m7"):
        cmd += list(cortexm.TARGETS["cortex-m7"].arch_flags)
    done = subprocess.run(
        [*cmd, *STRICT_CFLAGS, "-c", str(RUNTIME_DIR / "aero_math.c"), "-o", str(tmp_path / "m.o")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0 and done.stderr == "", done.stderr


def test_no_libm_transcendentals_and_no_heap(tmp_path):
    """The objects call nothing from libm but sqrt, and nothing that allocates."""
    obj = tmp_path / "m.o"
    subprocess.run(
        [
            "arm-none-eabi-gcc",
            *cortexm.TARGETS["cortex-m4"].arch_flags,
            *STRICT_CFLAGS,
            "-c",
            str(RUNTIME_DIR / "aero_math.c"),
            "-o",
            str(obj),
        ],
        check=True,
    )
    undefined = subprocess.run(
        ["arm-none-eabi-nm", "-u", str(obj)], capture_output=True, text=True, check=True
    ).stdout.split()
    called = {s for s in undefined if s != "U"}
    assert called - {"sqrt"} <= {s for s in called if s.startswith("__aeabi_")}, called
