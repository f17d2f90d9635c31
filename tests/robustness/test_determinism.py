"""Compiling twice gives byte-identical files for both targets, whatever PYTHONHASHSEED and the
working directory: the same `aerolangc` command lines run in two processes with different hash
seeds and working directories, and every file written is compared byte for byte."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from aerolang.fuzz.generate import generate

ROOT = Path(__file__).resolve().parents[2]
DRIVER = """
import sys
from aerolang.cli import main
out, sources = sys.argv[1], sys.argv[2:]
for k, source in enumerate(sources):
    for mode in (["--target", "py"], ["--target", "py", "--exact"], ["--target", "c"]):
        code = main([source, *mode, "-o", f"{out}/{k}-{'-'.join(mode[1:])}"])
        assert code == 0, (source, mode, code)
"""


def compile_all(sources: list[Path], out: Path, cwd: Path, hashseed: str) -> dict[str, bytes]:
    cwd.mkdir(parents=True)
    env = dict(os.environ, PYTHONHASHSEED=hashseed)
    done = subprocess.run(
        [sys.executable, "-c", DRIVER, str(out), *map(str, sources)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}


def test_byte_identical_output_across_hash_seeds_and_directories(tmp_path):
    sources = sorted((ROOT / "examples").glob("*.aero"))
    for seed in (3, 4):
        path = tmp_path / f"generated{seed}.aero"
        path.write_text(generate(seed))
        sources.append(path)
    first = compile_all(sources, tmp_path / "out1", tmp_path / "cwd1", "0")
    second = compile_all(sources, tmp_path / "out2", tmp_path / "deeper" / "cwd2", "4242")
    assert len(first) >= 4 * len(sources)  # .py, .py (--exact), .h and .c per source at least
    assert first.keys() == second.keys()
    differing = [name for name in first if first[name] != second[name]]
    assert differing == []


@pytest.mark.parametrize("target", ["py", "c"])
def test_output_does_not_depend_on_the_directory_it_is_compiled_from(tmp_path, target):
    outputs = []
    for cwd, source in (
        (ROOT, "examples/pitch.aero"),
        (tmp_path, str(ROOT / "examples/pitch.aero")),
    ):
        out = tmp_path / f"out{len(outputs)}"
        done = subprocess.run(
            [sys.executable, "-m", "aerolang.cli", source, "--target", target, "-o", str(out)],
            cwd=cwd,
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, done.stderr
        outputs.append({p.name: p.read_bytes() for p in sorted(out.iterdir())})
    assert outputs[0] == outputs[1]
