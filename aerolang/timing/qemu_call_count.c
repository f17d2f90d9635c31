/*
 * qemu_call_count.c - a QEMU TCG plugin that counts the guest instructions of each call of one
 * function: from the execution of its entry instruction to the execution of the instruction a
 * call returns to, callees included (the project's qemu_insn_count.c counts an address range,
 * which leaves out the callees).
 *
 * Debian's qemu-system-arm 7.2 ships no qemu-plugin.h, so the few API-v1 declarations used are
 * repeated here, as in aerolang/toolchain/arm/qemu_insn_count.c.
 * Use:   qemu-system-arm ... -plugin ./libqemu_call_count.so,entry=0x...,ret=0x...[,ret=0x...] -d plugin
 * Prints "call_count: calls=N max=M min=K" on stderr at exit, and with each=1 also
 * "call_count: n=N" as each call returns. Instructions, not cycles.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
typedef struct {
    const char *target_name;
    struct {
        int min;
        int cur;
    } version;
    int system_emulation;
} qemu_info_t;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);

extern void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
extern size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
extern struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
extern uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
extern void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn, enum qemu_plugin_op op,
                                                       void *ptr, uint64_t imm);
extern void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn, qemu_plugin_vcpu_udata_cb_t cb,
                                                   enum qemu_plugin_cb_flags flags, void *userdata);
extern void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);
extern void qemu_plugin_outs(const char *string);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

#define MAX_RET 16
static uint64_t count;
static uint64_t entry_addr = UINT64_MAX;
static uint64_t ret_addr[MAX_RET];
static int n_ret;
static int inside;
static uint64_t started;
static uint64_t calls;
static uint64_t most;
static uint64_t least = UINT64_MAX;
static int each;  /* each=1: print every call's count as it ends (processor-in-the-loop) */

static void on_entry(unsigned int vcpu, void *userdata)
{
    (void)vcpu;
    (void)userdata;
    if (!inside) {
        inside = 1;
        started = count;
    }
}

static void on_return(unsigned int vcpu, void *userdata)
{
    (void)vcpu;
    (void)userdata;
    if (inside) {
        const uint64_t n = count - started;
        inside = 0;
        calls++;
        if (n > most) {
            most = n;
        }
        if (n < least) {
            least = n;
        }
        if (each) {
            char line[64];
            snprintf(line, sizeof line, "call_count: n=%llu\n", (unsigned long long)n);
            qemu_plugin_outs(line);
        }
    }
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    size_t i;
    int k;
    (void)id;
    for (i = 0; i < qemu_plugin_tb_n_insns(tb); i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        const uint64_t pc = qemu_plugin_insn_vaddr(insn);
        /* the callbacks first, then the count: both markers see the count before their own
         * instruction, so a call's figure is its entry through its last instruction */
        if (pc == entry_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_entry, QEMU_PLUGIN_CB_NO_REGS, NULL);
        }
        for (k = 0; k < n_ret; k++) {
            if (pc == ret_addr[k]) {
                qemu_plugin_register_vcpu_insn_exec_cb(insn, on_return, QEMU_PLUGIN_CB_NO_REGS, NULL);
            }
        }
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &count, 1);
    }
}

static void report_at_exit(qemu_plugin_id_t id, void *userdata)
{
    char line[160];
    (void)id;
    (void)userdata;
    snprintf(line, sizeof line, "call_count: calls=%llu max=%llu min=%llu\n", (unsigned long long)calls,
             (unsigned long long)most, (unsigned long long)(calls ? least : 0));
    qemu_plugin_outs(line);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                                               int argc, char **argv);

int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv)
{
    int i;
    (void)info;
    for (i = 0; i < argc; i++) {
        if (strncmp(argv[i], "entry=", 6) == 0) {
            entry_addr = strtoull(argv[i] + 6, NULL, 0);
        } else if (strcmp(argv[i], "each=1") == 0) {
            each = 1;
        } else if (strncmp(argv[i], "ret=", 4) == 0 && n_ret < MAX_RET) {
            ret_addr[n_ret++] = strtoull(argv[i] + 4, NULL, 0);
        } else {
            fprintf(stderr, "call_count: unknown argument %s\n", argv[i]);
            return -1;
        }
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    qemu_plugin_register_atexit_cb(id, report_at_exit, NULL);
    return 0;
}
