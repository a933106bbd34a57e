// SPDX-License-Identifier: MIT
#include "bdd/sim/io.hpp"

#include <algorithm>
#include <bdd/fixed.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "bdd/sim/text_fields.hpp"

namespace bdd::sim {
namespace {

// What separates words: the blanks of isspace(), so that a line the word split finds empty counts as
// blank everywhere (a lone vertical tab once made a row of no columns: a 1x0 Q-table).
constexpr const char* blanks = " \t\r\v\f";

// A line with a comma is split on commas (each field trimmed; an empty field stays, to be refused);
// a line without one is split on blanks. visit(k, field) sees each field in turn and may stop the
// walk by returning false; `count` is the number of fields visited. The fields are views into the
// text: nothing is copied, so a file's parse holds the file once and what is read from it.
template <typename Visit>
bool for_each_field(std::string_view line, std::size_t& count, Visit visit) {
  count = 0;
  auto trim = [](std::string_view f) {
    const auto a = f.find_first_not_of(blanks), b = f.find_last_not_of(blanks);
    return a == std::string_view::npos ? std::string_view() : f.substr(a, b - a + 1);
  };
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    for (;;) {
      const auto at = line.find(',', start);
      if (!visit(count++,
                 trim(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start)))) {
        return false;
      }
      if (at == std::string_view::npos) return true;
      start = at + 1;
    }
  }
  for (std::size_t at = line.find_first_not_of(blanks); at != std::string_view::npos;
       at = line.find_first_not_of(blanks, at)) {
    const std::size_t end = std::min(line.find_first_of(blanks, at), line.size());
    if (!visit(count++, line.substr(at, end - at))) return false;
    at = end;
  }
  return true;
}

// The lines of a text, without their '\n' (and a '\r' before it), numbered from 1.
template <typename Visit>
bool for_each_line(const std::string& text, Visit visit) {
  std::size_t number = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t at = text.find('\n', pos);
    std::string_view line(text.data() + pos, (at == std::string::npos ? text.size() : at) - pos);
    pos = at == std::string::npos ? text.size() : at + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!visit(++number, line)) return false;
  }
  return true;
}

// What a message quotes of a field: printable ASCII, at most 40 characters.
std::string quoted(std::string_view s) {
  std::string out = "'";
  for (const char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7F) ? c : '?';
  return out + (s.size() > 40 ? "...'" : "'");
}

std::string where(const std::string& name, std::size_t line) { return name + ":" + std::to_string(line) + ": "; }
bool skip(std::string_view line) {
  const auto first = line.find_first_not_of(blanks);
  return first == std::string_view::npos || line[first] == '#';
}

}  // namespace

bool read_regular_file(const std::string& path, std::size_t limit, std::string& out, std::string& error) {
  // Only a regular file, and not more than `limit` bytes of it: a device (/dev/zero), a FIFO or
  // a directory would be read forever or misreported.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    error = path + ": cannot open for reading";
    return false;
  }
  if (!std::filesystem::is_regular_file(status)) {
    error = path + (std::filesystem::is_directory(status) ? ": a directory, not a file" : ": not a regular file");
    return false;
  }
  // The size first, so that a file over the limit is refused before a byte of it is read; the loop
  // below still stops at the limit (the file may grow meanwhile, or report no size).
  const std::uintmax_t declared = std::filesystem::file_size(path, ec);
  if (!ec && declared > limit) {
    error = path + ": larger than " + std::to_string(limit) + " bytes, the most this input may be";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open for reading";
    return false;
  }
  out.clear();
  if (!ec) out.reserve(static_cast<std::size_t>(declared));  // one allocation of the file's size
  char chunk[65536];
  while (in) {
    in.read(chunk, sizeof chunk);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (out.size() + got > limit) {
      error = path + ": larger than " + std::to_string(limit) + " bytes, the most this input may be";
      return false;
    }
    out.append(chunk, got);
  }
  if (in.bad()) {
    error = path + ": read failed";
    return false;
  }
  return true;
}

bool read_text_file(const std::string& path, std::string& out, std::string& error) {
  if (!read_regular_file(path, max_text_file_bytes, out, error)) return false;
  // A UTF-8 byte order mark, as some editors write, is not part of the first field.
  if (out.compare(0, 3, "\xEF\xBB\xBF") == 0) out.erase(0, 3);
  return true;
}

bool parse_q_table(const std::string& text, const std::string& name, q_table& out, std::string& error) {
  q_table q;
  const bool read = for_each_line(text, [&](std::size_t number, std::string_view line) {
    if (skip(line)) return true;
    std::size_t columns = 0;
    if (q.states == 0) {  // the first row sets the width: room for it at once, not by doubling
      for_each_field(line, columns, [](std::size_t, std::string_view) { return true; });
      // No detector takes a wider table, so nothing is allocated for one: a file of one long line
      // costs its text, not eight bytes per field besides.
      if (columns > max_q_table_actions) {
        error = where(name, number) + std::to_string(columns) + " columns: a Q-table has at most " +
                std::to_string(max_q_table_actions) + " actions";
        return false;
      }
      q.values.reserve(columns);
    }
    if (q.states == max_q_table_states) {
      error = where(name, number) + "more than " + std::to_string(max_q_table_states) +
              " rows: a Q-table has at most that many states";
      return false;
    }
    const bool numbers = for_each_field(line, columns, [&](std::size_t k, std::string_view cell) {
      double v;
      if (!text_fields::parse_real(cell, v)) {
        error = where(name, number) + "column " + std::to_string(k + 1) + ": " + quoted(cell) + " is not a number";
        return false;
      }
      if (!std::isfinite(v)) {
        error = where(name, number) + "column " + std::to_string(k + 1) + ": Q-hat entries must be finite";
        return false;
      }
      if (q.states > 0 && k >= q.actions) return true;  // counted, refused below as a row too long
      q.values.push_back(v);
      return true;
    });
    if (!numbers) return false;
    if (q.states == 0) {
      q.actions = columns;
    } else if (columns != q.actions) {
      error = where(name, number) + "expected " + std::to_string(q.actions) + " columns (as on the first row), found " +
              std::to_string(columns);
      return false;
    }
    ++q.states;
    return true;
  });
  if (!read) return false;
  if (q.states == 0) {
    error = name + ": empty file (no Q-table rows)";
    return false;
  }
  q.values.shrink_to_fit();
  out = std::move(q);
  return true;
}

bool read_q_table(const std::string& path, q_table& out, std::string& error) {
  std::string text;
  return read_text_file(path, text, error) && parse_q_table(text, path, out, error);
}

std::string format_q_table(const q_table& q) {
  std::string out;
  char buf[40];
  for (std::size_t x = 0; x < q.states; ++x) {
    for (std::size_t u = 0; u < q.actions; ++u) {
      std::snprintf(buf, sizeof buf, "%.17g", q.values[x * q.actions + u]);
      out += (u ? "," : "");
      out += buf;
    }
    out += '\n';
  }
  return out;
}

bool parse_trajectory(const std::string& text, const std::string& name, std::size_t states, std::size_t actions,
                      std::vector<transition_record>& out, std::string& error) {
  std::vector<transition_record> records;
  const bool read = for_each_line(text, [&](std::size_t number, std::string_view line) {
    if (skip(line)) return true;
    std::string_view cells[4];
    std::size_t columns = 0;
    for_each_field(line, columns, [&](std::size_t k, std::string_view cell) {
      if (k < 4) cells[k] = cell;
      return true;
    });
    if (columns != 4) {
      error = where(name, number) + "expected 4 columns (x, u, r, x_next), found " + std::to_string(columns);
      return false;
    }
    transition_record t{};
    t.line = number;
    const char* names[4] = {"x", "u", "r", "x_next"};
    std::size_t* indices[4] = {&t.x, &t.u, nullptr, &t.x_next};
    for (std::size_t k = 0; k < 4; ++k) {
      if (k == 2) {
        if (!text_fields::parse_real(cells[2], t.r)) {
          error = where(name, number) + "r: " + quoted(cells[2]) + " is not a number";
          return false;
        }
        continue;
      }
      std::uint64_t index = 0;
      if (!text_fields::parse_count(cells[k], index)) {
        error = where(name, number) + names[k] + ": " + quoted(cells[k]) + " is not a non-negative integer";
        return false;
      }
      *indices[k] = static_cast<std::size_t>(index);
    }
    if (t.x >= states || t.x_next >= states) {
      error = where(name, number) + (t.x >= states ? "x" : "x_next") + " = " +
              std::to_string(t.x >= states ? t.x : t.x_next) + " is out of range: the Q-table has " +
              std::to_string(states) + " states";
      return false;
    }
    if (t.u >= actions) {
      error = where(name, number) + "u = " + std::to_string(t.u) + " is out of range: the Q-table has " +
              std::to_string(actions) + " actions";
      return false;
    }
    records.push_back(t);
    return true;
  });
  if (!read) return false;
  if (records.empty()) {
    error = name + ": empty file (no transitions)";
    return false;
  }
  out = std::move(records);
  return true;
}

bool read_trajectory(const std::string& path, std::size_t states, std::size_t actions,
                     std::vector<transition_record>& out, std::string& error) {
  std::string text;
  return read_text_file(path, text, error) && parse_trajectory(text, path, states, actions, out, error);
}

std::string format_trajectory(const std::vector<transition_record>& records) {
  std::string out = "# x,u,r,x_next\n";
  char buf[96];
  for (const auto& t : records) {
    std::snprintf(buf, sizeof buf, "%zu,%zu,%.17g,%zu\n", t.x, t.u, t.r, t.x_next);
    out += buf;
  }
  return out;
}

namespace {

std::string exact(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The tables a firmware header carries, as initialiser text (rows of "{a, b},\n"), the same for the
// C++ and the C header: Q-hat in double, Q-hat as Q16.16 raw values, and gamma * V-hat(x) as Q16.16
// raw values rounded once from double, as detector::configure_from_double computes it, so that
// configure_from_raw() on these tables gives the same detector.
struct firmware_tables {
  std::string q_hat, q_hat_q16_16, discounted_value_q16_16;
  std::int32_t bound_q16_16;
};
// Initialiser rows as the body of a multi-line macro: each line ends in a backslash.
std::string continued(const std::string& rows) {
  std::string out;
  for (const char c : rows) out += c == '\n' ? std::string(" \\\n") : std::string(1, c);
  return out;
}

firmware_tables tables_of(const q_table& q, double gamma, double epsilon_bar) {
  firmware_tables t;
  for (std::size_t x = 0; x < q.states; ++x) {
    t.q_hat += "    {";
    t.q_hat_q16_16 += "    {";
    double v_hat = q.values[x * q.actions];
    for (std::size_t u = 0; u < q.actions; ++u) {
      const double v = q.values[x * q.actions + u];
      v_hat = std::max(v_hat, v);
      t.q_hat += (u ? ", " : "") + exact(v);
      t.q_hat_q16_16 += (u ? ", " : "") + std::to_string(bdd::q16_16(v).raw());
    }
    t.q_hat += "},\n";
    t.q_hat_q16_16 += "},\n";
    t.discounted_value_q16_16 += (x ? ", " : "") + std::to_string(bdd::q16_16(gamma * v_hat).raw());
  }
  t.bound_q16_16 = bdd::q16_16((1.0 + gamma) * epsilon_bar).raw();
  return t;
}

// The provenance as comment text, whatever bytes it holds (it names the --mdp path): printable ASCII
// but for four characters, the rest as %XX. Encoding '*' rules out a "*/" that would end a C
// comment, '\\' a line splice (a backslash before the newline continues a // comment), '?' the C99
// trigraph ??/ (the same splice), and control bytes a newline that would end a // comment; '%' itself,
// so that the text decodes back to the bytes.
std::string comment_text(const std::string& text) {
  static const char hex[] = "0123456789ABCDEF";
  std::string o;
  for (const char ch : text) {
    const auto b = static_cast<unsigned char>(ch);
    if (b >= 0x20 && b <= 0x7E && b != '*' && b != '\\' && b != '?' && b != '%') {
      o += ch;
    } else {
      o += '%';
      o += hex[b >> 4];
      o += hex[b & 15];
    }
  }
  return o;
}

}  // namespace

std::string format_firmware_header(const q_table& q, double gamma, double epsilon_bar, const std::string& ns,
                                   const std::string& provenance) {
  const firmware_tables t = tables_of(q, gamma, epsilon_bar);
  std::ostringstream o;
  o << "// Generated by bdd-sim train: " << comment_text(provenance) << "\n"
    << "// Q-hat in double and as Q16.16 raw values (each rounded once from the double), with gamma,\n"
    << "// epsilon_bar and the security bound xi = (1 + gamma) * epsilon_bar; gamma * V-hat and xi also as\n"
    << "// Q16.16 raw values, for detector::configure_from_raw (no double arithmetic). Freestanding.\n"
    << "#ifndef BDD_EXPORT_" << ns << "_HPP\n#define BDD_EXPORT_" << ns << "_HPP\n\n"
    << "#include <cstddef>\n#include <cstdint>\n\nnamespace " << ns << " {\n\n"
    << "inline constexpr std::size_t states = " << q.states << ";\n"
    << "inline constexpr std::size_t actions = " << q.actions << ";\n"
    << "inline constexpr double gamma = " << exact(gamma) << ";\n"
    << "inline constexpr double epsilon_bar = " << exact(epsilon_bar) << ";\n"
    << "inline constexpr double bound = " << exact((1.0 + gamma) * epsilon_bar) << ";\n"
    << "inline constexpr std::int32_t bound_q16_16 = " << t.bound_q16_16 << ";\n\n"
    << "inline constexpr double q_hat[" << q.states << "][" << q.actions << "] = {\n"
    << t.q_hat << "};\n\ninline constexpr std::int32_t q_hat_q16_16[" << q.states << "][" << q.actions << "] = {\n"
    << t.q_hat_q16_16 << "};\n\ninline constexpr std::int32_t discounted_value_q16_16[" << q.states << "] = {"
    << t.discounted_value_q16_16 << "};\n\n}  // namespace " << ns << "\n\n#endif\n";
  return o.str();
}

std::string format_firmware_c_header(const q_table& q, double gamma, double epsilon_bar, const std::string& prefix,
                                     const std::string& provenance) {
  const firmware_tables t = tables_of(q, gamma, epsilon_bar);
  std::string p;
  for (const char c : prefix) p += static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  std::ostringstream o;
  o << "/* Generated by bdd-sim train: " << comment_text(provenance) << "\n"
    << " * The tables as C99 initialisers, for the C interface (bdd/bdd.h): define the arrays where they\n"
    << " * belong (const: flash), e.g.\n"
    << " *   static const int32_t q_raw[" << p << "_STATES][" << p << "_ACTIONS] = " << p << "_Q_HAT_Q16_16;\n"
    << " *   static const int32_t discounted_raw[" << p << "_STATES] = " << p << "_DISCOUNTED_VALUE_Q16_16;\n"
    << " *   bdd_q16_paper_configure_from_raw(monitor, &q_raw[0][0], discounted_raw, " << p
    << "_BOUND_Q16_16, min_samples, NULL);\n"
    << " * Q16.16 raw values are each rounded once from the double; gamma * V-hat and the bound\n"
    << " * xi = (1 + gamma) * epsilon_bar as configure from the doubles computes them. */\n"
    << "#ifndef BDD_EXPORT_" << p << "_H\n#define BDD_EXPORT_" << p << "_H\n\n"
    << "#define " << p << "_STATES " << q.states << "u\n"
    << "#define " << p << "_ACTIONS " << q.actions << "u\n"
    << "#define " << p << "_GAMMA " << exact(gamma) << "\n"
    << "#define " << p << "_EPSILON_BAR " << exact(epsilon_bar) << "\n"
    << "#define " << p << "_BOUND " << exact((1.0 + gamma) * epsilon_bar) << "\n"
    << "#define " << p << "_BOUND_Q16_16 " << t.bound_q16_16 << "\n\n"
    << "#define " << p << "_Q_HAT { \\\n"
    << continued(t.q_hat) << "}\n\n"
    << "#define " << p << "_Q_HAT_Q16_16 { \\\n"
    << continued(t.q_hat_q16_16) << "}\n\n"
    << "#define " << p << "_DISCOUNTED_VALUE_Q16_16 {" << t.discounted_value_q16_16 << "}\n\n#endif\n";
  return o.str();
}

}  // namespace bdd::sim
