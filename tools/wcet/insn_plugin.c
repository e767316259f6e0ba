/* A qemu TCG plugin (plugin API v1, qemu 7.2) that counts the guest instructions executed between
 * pairs of marker addresses: marks=B0:E0:B1:E1:... (hex). Every translated block adds its
 * instruction count to a counter when it starts executing (inline, exact for blocks that run to
 * their end: in user mode a block ends at every branch and system call); the first instruction of
 * a marker records the counter. Interval i = counter(E_i) - counter(B_i): the instructions from
 * the end of B_i's block to the end of E_i's block (the markers are one-block functions, so the
 * offset is the same few instructions for every interval). At exit it prints, per pair,
 * "insn pair I n N min A max B total T" through qemu_plugin_outs (-d plugin).
 * These are INSTRUCTIONS, NOT CYCLES.
 *
 * Debian ships qemu's plugin support but not its header: the declarations below are the
 * documented plugin API v1 (qemu/include/qemu/qemu-plugin.h of qemu 7.2), only what is used. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
typedef struct {
  const char* target_name;
  struct {
    int min;
    int cur;
  } version;
  bool system_emulation;
  union {
    struct {
      int smp_vcpus;
      int max_vcpus;
    } system;
  };
} qemu_info_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void* userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb* tb, enum qemu_plugin_op op,
                                              void* ptr, uint64_t imm);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn* insn,
                                            qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void* userdata);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn* insn);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);
void qemu_plugin_outs(const char* string);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

#define MAX_MARKS 32
static uint64_t g_marks[MAX_MARKS];
static int g_n_marks;
static uint64_t g_count; /* single vCPU (qemu-aarch64 runs one thread here) */
static uint64_t g_begin[MAX_MARKS / 2];
static bool g_open[MAX_MARKS / 2];
static uint64_t g_n[MAX_MARKS / 2], g_min[MAX_MARKS / 2], g_max[MAX_MARKS / 2],
    g_total[MAX_MARKS / 2];

static void onMark(unsigned int vcpu, void* ud) {
  (void)vcpu;
  const int m = (int)(intptr_t)ud;
  const int pair = m / 2;
  if (m % 2 == 0) {
    g_begin[pair] = g_count;
    g_open[pair] = true;
  } else if (g_open[pair]) {
    const uint64_t d = g_count - g_begin[pair];
    g_open[pair] = false;
    if (g_n[pair] == 0 || d < g_min[pair]) g_min[pair] = d;
    if (d > g_max[pair]) g_max[pair] = d;
    g_total[pair] += d;
    ++g_n[pair];
  }
}

static void onTrans(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &g_count, n);
  for (size_t i = 0; i < n; ++i) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    const uint64_t a = qemu_plugin_insn_vaddr(insn);
    for (int m = 0; m < g_n_marks; ++m) {
      if (g_marks[m] == a) {
        qemu_plugin_register_vcpu_insn_exec_cb(insn, onMark, QEMU_PLUGIN_CB_NO_REGS,
                                               (void*)(intptr_t)m);
      }
    }
  }
}

static void onExit(qemu_plugin_id_t id, void* ud) {
  (void)id;
  (void)ud;
  char line[160];
  for (int p = 0; p < g_n_marks / 2; ++p) {
    snprintf(line, sizeof line, "insn pair %d n %llu min %llu max %llu total %llu\n", p,
             (unsigned long long)g_n[p], (unsigned long long)g_min[p], (unsigned long long)g_max[p],
             (unsigned long long)g_total[p]);
    qemu_plugin_outs(line);
  }
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id,
                                                               const qemu_info_t* info, int argc,
                                                               char** argv) {
  (void)info;
  for (int i = 0; i < argc; ++i) {
    if (strncmp(argv[i], "marks=", 6) != 0) continue;
    char* s = argv[i] + 6;
    while (*s != '\0' && g_n_marks < MAX_MARKS) {
      g_marks[g_n_marks++] = strtoull(s, &s, 16);
      if (*s == ':') ++s;
    }
  }
  if (g_n_marks < 2 || g_n_marks % 2 != 0) {
    fprintf(stderr, "insn_plugin: marks=B0:E0[:B1:E1...] (hex addresses, in pairs)\n");
    return -1;
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, onTrans);
  qemu_plugin_register_atexit_cb(id, onExit, NULL);
  return 0;
}
