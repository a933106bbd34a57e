// SPDX-License-Identifier: MIT
// A QEMU TCG plugin that counts the guest instructions executed inside given address ranges.
//   qemu-system-arm ... -plugin libbdd_qemu_icount.so,arg=range=0x100:0x180,arg=range=...[,arg=entry=0x100]
// At exit it prints one line per range: "icount range=0x100:0x180 insns=N". Counts are exact and
// repeatable: TCG executes every guest instruction, and an inline add per instruction counts it.
//
// Per call: with entry=ADDR (a function's first instruction), every execution of ADDR starts a new
// call, and the instructions executed in any range until the next one are that call's (callees in
// the ranges included; code outside them, such as the caller's loop, is not counted: the program must
// run nothing in the ranges between two calls but the calls). At exit it
// prints "icount calls=N total=T max=M", "icount longest_call index=K" (the first call with M, from 0)
// and the distribution, one "icount calls_with insns=I count=C"
// line per distinct count, in increasing order.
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
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS = 0 };
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void* userdata);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn* insn, qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void* userdata);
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

// Per-call statistics (entry=): the instructions of the call in progress, and how many calls had each
// count, in an open-addressed table of distinct counts (fixed storage, as above).
std::uint64_t entry_address = 0;
bool have_entry = false, call_open = false;
std::uint64_t in_call = 0, calls = 0, total = 0, longest = 0, longest_at = 0;
struct bucket {
  std::uint64_t insns, count;
  bool used;
};
constexpr std::size_t max_distinct = 1u << 16;
bucket distribution[max_distinct];
bool distribution_full = false;

void close_call() {
  ++calls;
  total += in_call;
  if (in_call > longest) {
    longest = in_call;
    longest_at = calls - 1;  // (the first of the longest calls, counted from 0)
  }
  std::size_t h = static_cast<std::size_t>(in_call * 0x9E3779B97F4A7C15ull) & (max_distinct - 1);
  for (std::size_t probe = 0; probe < max_distinct; ++probe, h = (h + 1) & (max_distinct - 1)) {
    bucket& b = distribution[h];
    if (!b.used) {
      b = {in_call, 1, true};
      break;
    }
    if (b.insns == in_call) {
      ++b.count;
      break;
    }
    if (probe + 1 == max_distinct) distribution_full = true;
  }
  in_call = 0;
}

// Instructions in the ranges before the first call (configuration, say) belong to no call; so the
// program must run nothing in the ranges between calls but the calls themselves.
void on_entry(unsigned int, void*) {
  if (call_open) {
    close_call();
  } else {
    in_call = 0;
  }
  call_open = true;
}

void on_translate(qemu_plugin_id_t, struct qemu_plugin_tb* tb) {
  const size_t n = qemu_plugin_tb_n_insns(tb);
  for (size_t i = 0; i < n; ++i) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    const std::uint64_t pc = qemu_plugin_insn_vaddr(insn);
    // the entry's callback first: the call it opens then counts its own first instruction
    if (have_entry && pc == entry_address) {
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_entry, QEMU_PLUGIN_CB_NO_REGS, nullptr);
    }
    bool counted = false;
    for (int k = 0; k < range_count; ++k) {
      range& r = ranges[k];
      if (pc >= r.lo && pc < r.hi) {
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &r.count, 1);
        counted = true;
      }
    }
    if (counted && have_entry)
      qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &in_call, 1);
  }
}

void on_exit(qemu_plugin_id_t, void*) {
  if (have_entry) {
    if (call_open) close_call();
    char line[160];
    std::snprintf(line, sizeof line, "icount calls=%llu total=%llu max=%llu%s\n",
                  static_cast<unsigned long long>(calls), static_cast<unsigned long long>(total),
                  static_cast<unsigned long long>(longest), distribution_full ? " distribution=incomplete" : "");
    qemu_plugin_outs(line);
    std::snprintf(line, sizeof line, "icount longest_call index=%llu\n", static_cast<unsigned long long>(longest_at));
    qemu_plugin_outs(line);
    // the distinct counts in increasing order (a selection each time: few distinct counts)
    std::uint64_t after = 0;
    bool first = true;
    for (;;) {
      const bucket* next = nullptr;
      for (const bucket& b : distribution) {
        if (b.used && (first || b.insns > after) && (next == nullptr || b.insns < next->insns)) next = &b;
      }
      if (next == nullptr) break;
      std::snprintf(line, sizeof line, "icount calls_with insns=%llu count=%llu\n",
                    static_cast<unsigned long long>(next->insns), static_cast<unsigned long long>(next->count));
      qemu_plugin_outs(line);
      after = next->insns;
      first = false;
    }
  }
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
    if (std::strncmp(a, "entry=", 6) == 0) {
      char* end = nullptr;
      entry_address = std::strtoull(a + 6, &end, 0);
      if (*end != 0 || have_entry) return -1;
      have_entry = true;
      continue;
    }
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
