"""cppcheck's MISRA C:2012 addon on generated code (Debian's cppcheck 2.10, about 130 rules).

The addon runs with an ids-only rule-texts file made from its own rule list (no MISRA text is
stored anywhere): without one, cppcheck merges several violations on one line into a single
message. Deviations are suppressed inline, one by one (docs/misra-deviations.md).
"""

import json
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ADDONS = Path("/usr/lib/x86_64-linux-gnu/cppcheck/addons")
FINDING = re.compile(
    r"^(?P<file>[^:\n]+):(?P<line>\d+):\d+: \w+: .*?\[(?P<id>[\w.-]+)\]$", re.MULTILINE
)


class MisraToolError(RuntimeError):
    """cppcheck or its MISRA addon is missing or failed to run."""


@dataclass(frozen=True, slots=True)
class Finding:
    file: str
    line: int
    check: str  # e.g. misra-c2012-10.4, or a cppcheck core check


def _rule_ids_file(work: Path) -> Path:
    script = (
        f"import sys; sys.path.insert(0, {str(ADDONS)!r}); import misra; "
        "print(' '.join(list(misra.getAddonRules()) + list(misra.getCppcheckRules())))"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    if done.returncode != 0:
        raise MisraToolError(
            f"cannot read the MISRA addon's rule list from {ADDONS}: {done.stderr.strip()}"
        )
    lines = ["Appendix A Summary of guidelines"]
    for rule in sorted(set(done.stdout.split()), key=lambda r: tuple(int(p) for p in r.split("."))):
        lines += [f"Rule {rule}", f"MISRA C 2012 rule {rule}"]
    path = work / "rule-ids.txt"
    path.write_text("\n".join(lines) + "\n")
    return path


def check(sources: list[Path], include_dirs: list[Path], work: Path) -> list[Finding]:
    """Every unsuppressed finding in `sources` (and the project headers they include)."""
    if shutil.which("cppcheck") is None:
        raise MisraToolError("cppcheck not found; install it with `make toolchain`")
    work.mkdir(parents=True, exist_ok=True)
    config = work / "misra.json"
    config.write_text(
        json.dumps({"script": "misra.py", "args": [f"--rule-texts={_rule_ids_file(work)}"]})
    )
    build = work / "cppcheck-build"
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
        *(f"-I{d}" for d in include_dirs),
        *map(str, sources),
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=work)
    findings = [Finding(m["file"], int(m["line"]), m["id"]) for m in FINDING.finditer(done.stderr)]
    if done.returncode != 0 and not findings:
        raise MisraToolError(f"cppcheck failed (exit {done.returncode}): {done.stderr.strip()}")
    return findings
