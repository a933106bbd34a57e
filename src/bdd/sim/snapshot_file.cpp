// SPDX-License-Identifier: MIT
#include "bdd/sim/snapshot_file.hpp"

#include <bdd/snapshot.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "bdd/sim/io.hpp"

namespace bdd::sim {

bool read_binary_file(const std::string& path, std::size_t limit, std::vector<std::uint8_t>& out, std::string& error) {
  std::string bytes;
  if (!read_regular_file(path, limit, bytes, error)) return false;
  out.assign(bytes.begin(), bytes.end());
  return true;
}

namespace {

// The body, read field by field in the order bdd/snapshot_format.hpp documents.
struct body_reader {
  const std::uint8_t* at;
  unsigned value_type, value_bytes, frac_bits;

  std::uint64_t uint(unsigned bytes) {
    std::uint64_t v = 0;
    for (unsigned k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(at[k]) << (8 * k);
    at += bytes;
    return v;
  }
  double value() {
    const std::uint64_t bits = uint(value_bytes);
    if (value_type == 1) {
      float f;
      const auto b = static_cast<std::uint32_t>(bits);
      std::memcpy(&f, &b, sizeof f);
      return f;
    }
    if (value_type == 2) {
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
    // fixed point: sign-extend the raw integer of value_bytes bytes
    const unsigned shift = 64 - 8 * value_bytes;
    const auto raw = static_cast<std::int64_t>(bits << shift) >> shift;
    return std::ldexp(static_cast<double>(raw), -static_cast<int>(frac_bits));
  }
  double deviation() {  // a cell's D
    if (value_type == 1) {
      const double sum = value(), compensation = value();
      return sum - compensation;
    }
    if (value_type == 2) return value();
    return std::ldexp(static_cast<double>(static_cast<std::int64_t>(uint(8))), -static_cast<int>(frac_bits));
  }
};

std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

void describe_bank(body_reader& r, const std::string& prefix, std::size_t states, std::size_t actions,
                   std::string& text) {
  text += prefix + "samples=" + std::to_string(r.uint(8)) + "\n";
  const bool raised = r.uint(1) == 1;
  const std::uint64_t sample = r.uint(8);
  const std::uint64_t x = r.uint(4), u = r.uint(4);
  const auto sign = bdd::detail::snapshot_reader::signed_byte(static_cast<std::uint8_t>(r.uint(1)));
  const double statistic = r.value(), threshold = r.value();
  text += prefix + "alarm=" + (raised ? "1" : "0") + "\n";
  if (raised) {
    text += prefix + "alarm_sample=" + std::to_string(sample) + "\n" + prefix + "alarm_x=" + std::to_string(x) + "\n" +
            prefix + "alarm_u=" + std::to_string(u) + "\n" + prefix + "alarm_sign=" + std::to_string(sign) + "\n" +
            prefix + "alarm_statistic=" + number(statistic) + "\n" + prefix + "alarm_threshold=" + number(threshold) +
            "\n";
  }
  std::size_t visited = 0;
  std::string cells;
  for (std::size_t i = 0; i < states * actions; ++i) {
    const std::uint64_t visits = r.uint(4);
    const double d = r.deviation();
    if (visits == 0) continue;
    ++visited;
    cells += prefix + "cell=" + std::to_string(i / actions) + "," + std::to_string(i % actions) +
             " visits=" + std::to_string(visits) + " sum=" + number(d) +
             " mean=" + number(d / static_cast<double>(visits)) + "\n";
  }
  text += prefix + "cells_visited=" + std::to_string(visited) + "\n" + cells;
}

}  // namespace

bool describe_snapshot(const std::vector<std::uint8_t>& bytes, const std::string& name, std::string& text,
                       std::string& error) {
  bdd::snapshot_header h;
  const bdd::snapshot_status s = bdd::read_snapshot_header(bytes.data(), bytes.size(), h);
  if (s != bdd::snapshot_status::ok) {
    error = name + ": not a snapshot this version can read (" + bdd::to_string(s) + ")";
    return false;
  }
  const bool known_value =
      (h.value_type == 1 && h.value_bytes == 4 && h.frac_bits == 0) ||
      (h.value_type == 2 && h.value_bytes == 8 && h.frac_bits == 0) ||
      (h.value_type == 3 && h.value_bytes >= 1 && h.value_bytes <= 8 && h.frac_bits < 8u * h.value_bytes);
  if (!known_value || (h.kind != 1 && h.kind != 2) || h.mode > 1 || (h.kind == 2 && h.mode != 1) || h.states == 0 ||
      h.actions == 0) {
    error = name + ": the header names no monitor this version knows";
    return false;
  }
  const std::uint64_t cells = static_cast<std::uint64_t>(h.states) * h.actions;
  if (cells > h.length / 12) {  // each cell takes 12 bytes: this also keeps the sums below from wrapping
    error = name + ": " + std::to_string(h.length) + " bytes cannot hold " + std::to_string(h.states) + "x" +
            std::to_string(h.actions) + " cells";
    return false;
  }
  // t_c, the alarm record, then per cell T (4) and D (8 bytes, whatever the type)
  const std::uint64_t bank = 8 + (1 + 8 + 4 + 4 + 1 + 2ull * h.value_bytes) + cells * (4 + 8);
  const std::uint64_t counters = 4ull * h.counters;
  const std::uint64_t body =
      h.kind == 1 ? bank + counters : 2 * bank + counters + 8 + (1 + 8 + 8 + 1 + 4 + 4 + 1 + 2ull * h.value_bytes);
  if (bdd::snapshot_header_size + body + 4 != h.length) {
    error = name + ": " + std::to_string(h.length) + " bytes do not fit a " + std::to_string(h.states) + "x" +
            std::to_string(h.actions) + " monitor of this kind";
    return false;
  }
  const char* value_name = h.value_type == 1 ? "float" : (h.value_type == 2 ? "double" : "fixed");
  char fingerprint[16];
  std::snprintf(fingerprint, sizeof fingerprint, "0x%08x", h.fingerprint);
  text = "format=bdd-snapshot\nversion=" + std::to_string(h.version) +
         "\nkind=" + (h.kind == 1 ? "detector" : "epoch_detector") +
         "\nmode=" + (h.mode == 0 ? "paper" : "sequential") + "\nvalue=" + value_name +
         "\nvalue_bytes=" + std::to_string(h.value_bytes) + "\nfrac_bits=" + std::to_string(h.frac_bits) +
         "\nstates=" + std::to_string(h.states) + "\nactions=" + std::to_string(h.actions) +
         "\nlength=" + std::to_string(h.length) + "\nfingerprint=" + fingerprint + "\n";
  body_reader r{bytes.data() + bdd::snapshot_header_size, h.value_type, h.value_bytes, h.frac_bits};
  describe_bank(r, h.kind == 1 ? "" : "bank0_", h.states, h.actions, text);
  if (h.kind == 2) describe_bank(r, "bank1_", h.states, h.actions, text);
  for (unsigned k = 0; k < h.counters; ++k) {
    const std::uint64_t n = r.uint(4);
    const char* reason = k < bdd::status_count ? bdd::to_string(static_cast<bdd::status>(k)) : "unknown";
    if (n != 0) text += std::string("rejected_") + reason + "=" + std::to_string(n) + "\n";
  }
  if (h.kind == 2) {
    text += "samples=" + std::to_string(r.uint(8)) + "\n";
    const bool raised = r.uint(1) == 1;
    const std::uint64_t sample = r.uint(8), window = r.uint(8), which = r.uint(1), x = r.uint(4), u = r.uint(4);
    const auto sign = bdd::detail::snapshot_reader::signed_byte(static_cast<std::uint8_t>(r.uint(1)));
    const double statistic = r.value(), threshold = r.value();
    text += std::string("alarm=") + (raised ? "1" : "0") + "\n";
    if (raised) {
      text += "alarm_sample=" + std::to_string(sample) + "\nalarm_window=" + std::to_string(window) +
              "\nalarm_bank=" + std::to_string(which) + "\nalarm_x=" + std::to_string(x) +
              "\nalarm_u=" + std::to_string(u) + "\nalarm_sign=" + std::to_string(sign) +
              "\nalarm_statistic=" + number(statistic) + "\nalarm_threshold=" + number(threshold) + "\n";
    }
  }
  return true;
}

}  // namespace bdd::sim
