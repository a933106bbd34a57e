// SPDX-License-Identifier: MIT
// A QEMU TCG plugin that counts the guest instructions executed inside given address ranges.
//   qemu-system-arm ... -plugin libbdd_qemu_icount.so,arg=range=0x100:0x180,arg=range=...
// At exit it prints one line per range: "icount range=0x100:0x180 insns=N". Counts are exact and
// repeatable: TCG executes every guest instruction, and an inline add per instruction counts it.
//
// Debian's QEMU 7.2 is built with plugin support but ships no plugin header, so the few API entry
// points used here are declared below, as the plugin ABI (QEMU_PLUGIN_VERSION 1) defines them.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" {
typedef std::uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
struct qemu_info_t;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 = 0 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
std::uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn* insn);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn* insn, enum qemu_plugin_op op, void* ptr,
                                                std::uint64_t imm);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);
void qemu_plugin_outs(const char* string);

__attribute__((visibility("default"))) extern const int qemu_plugin_version;
__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc,
                                                               char** argv);
}

const int qemu_plugin_version = 1;

namespace {

struct range {
  std::uint64_t lo, hi;
  std::uint64_t count;
};
// A plain array, not a std::vector: QEMU calls the atexit callback after the plugin's static
// destructors have run, so the counters must live in storage that is never destroyed.
constexpr int max_ranges = 256;
range ranges[max_ranges];
int range_count = 0;

void on_translate(qemu_plugin_id_t, struct qemu_plugin_tb* tb) {
  const size_t n = qemu_plugin_tb_n_insns(tb);
  for (size_t i = 0; i < n; ++i) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    const std::uint64_t pc = qemu_plugin_insn_vaddr(insn);
    for (int k = 0; k < range_count; ++k) {
      range& r = ranges[k];
      if (pc >= r.lo && pc < r.hi)
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &r.count, 1);
    }
  }
}

void on_exit(qemu_plugin_id_t, void*) {
  for (int k = 0; k < range_count; ++k) {
    const range& r = ranges[k];
    char line[128];
    std::snprintf(line, sizeof line, "icount range=0x%llx:0x%llx insns=%llu\n", static_cast<unsigned long long>(r.lo),
                  static_cast<unsigned long long>(r.hi), static_cast<unsigned long long>(r.count));
    qemu_plugin_outs(line);
  }
}

}  // namespace

int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t*, int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strncmp(a, "range=", 6) != 0) return -1;
    char* end = nullptr;
    const std::uint64_t lo = std::strtoull(a + 6, &end, 0);
    if (*end != ':') return -1;
    const std::uint64_t hi = std::strtoull(end + 1, &end, 0);
    if (*end != 0 || hi <= lo) return -1;
    if (range_count == max_ranges) return -1;
    ranges[range_count++] = {lo, hi, 0};
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
  qemu_plugin_register_atexit_cb(id, on_exit, nullptr);
  return 0;
}
