"""The generated C of every example and behaviour program, character for character."""

import pytest
from aerolang.backends.c import emit
from c_support import ALL_PROGRAMS, GOLDEN, compile_c, program_id


@pytest.mark.parametrize("path", ALL_PROGRAMS, ids=program_id)
def test_generated_c_matches_golden(path, golden):
    header, source = emit.generate(compile_c(path))
    stem = f"{path.parent.name}_{path.stem}"
    golden.check(GOLDEN / f"{stem}.h", header)
    golden.check(GOLDEN / f"{stem}.c", source)


def test_emit_writes_the_runtime_next_to_the_generated_files(tmp_path):
    written = emit.emit_module(compile_c(ALL_PROGRAMS[0]), tmp_path)
    assert sorted(p.name for p in written) == sorted(
        [
            f"{compile_c(ALL_PROGRAMS[0]).name}.h",
            f"{compile_c(ALL_PROGRAMS[0]).name}.c",
            f"{compile_c(ALL_PROGRAMS[0]).name}.interface.json",
            *emit.RUNTIME_FILES,
        ]
    )
    for name in emit.RUNTIME_FILES:
        assert (tmp_path / name).read_bytes() == (emit.runtime_dir() / name).read_bytes()
