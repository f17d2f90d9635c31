"""The bare-metal harness itself (aerolang/toolchain/arm + aerolang/toolchain/cortexm.py): exit codes, the
fault handler, semihosting output, timeouts, size reports and clear build errors."""

from pathlib import Path

import pytest

from aerolang.toolchain import cortexm

CPUS = ("cortex-m4", "cortex-m3", "cortex-m7")


def _build(tmp_path: Path, body: str, cpu: str) -> Path:
    tmp_path.mkdir(parents=True, exist_ok=True)
    src = tmp_path / "main.c"
    src.write_text('#include <stdint.h>\n#include "semihost.h"\n' + body)
    return cortexm.build_elf([src], [], tmp_path / cpu, cpu=cpu)


@pytest.mark.parametrize("cpu", CPUS)
def test_exit_code_and_output(tmp_path, cpu):
    elf = _build(
        tmp_path,
        """
int main(void)
{
    semihost_write("x=");
    semihost_write_hex32(0xCAFEF00DU);
    semihost_write(" ");
    semihost_write_hex64(0x0123456789ABCDEFULL);
    semihost_write(" ");
    semihost_write_dec(-2147483647 - 1);
    semihost_write(" ");
    semihost_write_dec(42);
    semihost_write("\\n");
    return 7;
}
""",
        cpu,
    )
    assert cortexm.run_qemu(elf, timeout_s=20) == (
        7,
        "x=cafef00d 0123456789abcdef -2147483648 42\n",
    )
    assert cortexm.machine_for(elf) == cortexm.TARGETS[cpu].machine


@pytest.mark.parametrize("cpu", CPUS)
def test_data_and_bss_are_initialised(tmp_path, cpu):
    elf = _build(
        tmp_path,
        """
static uint32_t counter = 41U;
static uint32_t zeroed[64];
static volatile double scale = 1.5;
int main(void)
{
    uint32_t i;
    uint32_t sum = 0U;
    for (i = 0U; i < 64U; i++) {
        sum += zeroed[i];
    }
    counter++;
    return (int)(counter + sum) + (int)(scale * 2.0);
}
""",
        cpu,
    )
    assert cortexm.run_qemu(elf, timeout_s=20)[0] == 45


@pytest.mark.parametrize("cpu", CPUS)
def test_fault_exits_with_code_250(tmp_path, cpu):
    elf = _build(
        tmp_path,
        """
int main(void)
{
    __asm__ volatile("udf #0");
    return 0;
}
""",
        cpu,
    )
    assert cortexm.run_qemu(elf, timeout_s=20) == (250, "FAULT\n")


def test_spinning_guest_times_out(tmp_path):
    elf = _build(
        tmp_path,
        """
int main(void)
{
    semihost_write("spinning\\n");
    for (;;) {
    }
}
""",
        "cortex-m4",
    )
    with pytest.raises(cortexm.QemuTimeout) as err:
        cortexm.run_qemu(elf, timeout_s=1.5)
    assert err.value.output == "spinning\n"


def test_size_report_and_stack_usage_files(tmp_path):
    elf = _build(tmp_path, "int main(void)\n{\n    return 0;\n}\n", "cortex-m4")
    (sizes,) = cortexm.size_report(elf)
    assert sizes.path == elf and 0 < sizes.text < 4096 and sizes.data == 0
    assert sizes.bss >= 0x2000  # the stack lives in a NOLOAD section
    objects = sorted((tmp_path / "cortex-m4").glob("*.o"))
    assert [s.path for s in cortexm.size_report(objects)] == objects
    assert any(p.suffix == ".su" for p in (tmp_path / "cortex-m4").iterdir())


def test_clear_errors(tmp_path):
    bad = tmp_path / "bad.c"
    bad.write_text("int main(void) { return undeclared; }\n")
    with pytest.raises(cortexm.CortexMError, match="compiling bad.c for cortex-m4 failed"):
        cortexm.build_elf([bad], [], tmp_path / "out")
    with pytest.raises(cortexm.CortexMError, match="unknown cpu"):
        cortexm.build_elf([bad], [], tmp_path / "out", cpu="cortex-m0")
    with pytest.raises(cortexm.CortexMError, match="source file not found"):
        cortexm.build_elf([tmp_path / "missing.c"], [], tmp_path / "out")
    with pytest.raises(cortexm.CortexMError, match="ELF not found"):
        cortexm.run_qemu(tmp_path / "missing.elf", timeout_s=1)


def test_instruction_counts_are_deterministic_and_scale(tmp_path):
    plugin = cortexm.build_insn_plugin(tmp_path / "plugin")
    counts = []
    for n in (100, 200):
        elf = _build(
            tmp_path / str(n),
            f"""
static volatile uint32_t sink;
int main(void)
{{
    uint32_t i;
    for (i = 0U; i < {n}U; i++) {{
        sink = i;
    }}
    return 0;
}}
""",
            "cortex-m3",
        )
        first = cortexm.count_instructions(elf, plugin, timeout_s=20)
        assert first == cortexm.count_instructions(elf, plugin, timeout_s=20)
        assert first.returncode == 0 and first.in_range == first.total
        counts.append(first.total)
    per_iteration = (counts[1] - counts[0]) / 100
    assert per_iteration == int(per_iteration) and 3 <= per_iteration <= 8
