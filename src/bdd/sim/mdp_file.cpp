// SPDX-License-Identifier: MIT
#include "bdd/sim/mdp_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>
#include <vector>

#include "bdd/sim/io.hpp"
#include "bdd/sim/text_fields.hpp"

namespace bdd::sim {
namespace {

constexpr const char* blanks = " \t\r\v\f";
constexpr const char* format_tag = "# bdd MDP v1";

// Views into the file's text: a row is read without a copy or an allocation (a 10^6-state model has
// ten million of them).
std::string_view trim(std::string_view s) {
  const auto a = s.find_first_not_of(blanks), b = s.find_last_not_of(blanks);
  return a == std::string_view::npos ? std::string_view() : s.substr(a, b - a + 1);
}
// What is echoed of a bad field: printable ASCII, at most 40 characters.
std::string shown(std::string_view s) {
  std::string out;
  for (const char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7F) ? c : '?';
  return "'" + out + (s.size() > 40 ? "...'" : "'");
}
bool parse_index(std::string_view s, std::size_t limit, std::size_t& out) {
  std::uint64_t v = 0;
  if (!text_fields::parse_count(s, v) || v >= limit) return false;
  out = static_cast<std::size_t>(v);
  return true;
}

struct mdp_parser {
  mdp_parser(const std::string& file, std::string& message) : name(file), error(message) {}
  const std::string& name;
  std::string& error;
  std::size_t line = 0;
  finite_mdp m;
  bool have_gamma = false, have_absorbing = false, have_rows = false;
  struct parsed_row {
    listed_transition t;
    std::size_t line;
  };
  std::vector<parsed_row> rows;  // as read; sorted in finish(), where a repeated (x,u,x') is refused

  bool fail(const std::string& problem) {
    error = name + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + problem;
    return false;
  }
  bool key(const std::vector<std::string>& words) {
    const std::string& k = words[0];
    if (have_rows) return fail(shown(k) + " after the first transition row: keys come first");
    if (k == "states" || k == "actions") {
      std::size_t& target = k == "states" ? m.states : m.actions;
      const std::size_t limit = k == "states" ? max_mdp_states : max_mdp_actions;
      std::uint64_t v = 0;
      if (target != 0) return fail(shown(k) + " given twice");
      if (words.size() != 2 || !text_fields::parse_count(words[1], v) || v == 0 || v > limit) {
        return fail(shown(k) + " needs one integer from 1 to " + std::to_string(limit));
      }
      target = static_cast<std::size_t>(v);
      if (m.states != 0 && m.actions != 0 && m.states > max_mdp_cells / m.actions) {
        return fail("states x actions = " + std::to_string(std::uint64_t{m.states} * m.actions) + " is more than the " +
                    std::to_string(max_mdp_cells) + " pairs a model may have");
      }
      return true;
    }
    if (k == "gamma") {
      if (have_gamma) return fail("'gamma' given twice");
      if (words.size() != 2 || !text_fields::parse_number(words[1], m.gamma) || !(m.gamma >= 0 && m.gamma < 1)) {
        return fail("'gamma' needs one number in [0, 1)");
      }
      have_gamma = true;
      return true;
    }
    if (k == "absorbing") {
      if (have_absorbing) return fail("'absorbing' given twice");
      if (m.states == 0) return fail("'absorbing' before 'states'");
      have_absorbing = true;
      m.absorbing.assign(m.states, false);
      for (std::size_t i = 1; i < words.size(); ++i) {
        std::size_t x = 0;
        if (!parse_index(words[i], m.states, x)) {
          return fail("absorbing state " + shown(words[i]) + " is not a state index below " + std::to_string(m.states));
        }
        if (m.absorbing[x]) return fail("absorbing state " + std::to_string(x) + " listed twice");
        m.absorbing[x] = true;
      }
      return true;
    }
    return fail("unknown key " + shown(k) + " (expected states, actions, gamma, absorbing or a row x,u,x_next,p,r)");
  }
  bool start_rows() {
    if (m.states == 0 || m.actions == 0 || !have_gamma) {
      return fail("a transition row before 'states', 'actions' and 'gamma' are all given");
    }
    have_rows = true;
    if (m.absorbing.empty()) m.absorbing.assign(m.states, false);
    return true;
  }
  bool row(std::string_view text) {
    if (!have_rows && !start_rows()) return false;
    std::string_view f[5];
    std::size_t fields = 0, start = 0;
    for (;;) {
      const std::size_t at = text.find(',', start);
      if (fields < 5) f[fields] = trim(text.substr(start, at == std::string_view::npos ? at : at - start));
      ++fields;
      if (at == std::string_view::npos) break;
      start = at + 1;
    }
    if (fields != 5)
      return fail("a row has 5 fields x,u,x_next,probability,reward; this one has " + std::to_string(fields));
    std::size_t x = 0, u = 0, xn = 0;
    if (!parse_index(f[0], m.states, x))
      return fail("x " + shown(f[0]) + " is not a state index below " + std::to_string(m.states));
    if (!parse_index(f[1], m.actions, u))
      return fail("u " + shown(f[1]) + " is not an action index below " + std::to_string(m.actions));
    if (!parse_index(f[2], m.states, xn))
      return fail("x_next " + shown(f[2]) + " is not a state index below " + std::to_string(m.states));
    double p = 0, r = 0;
    if (!text_fields::parse_number(f[3], p) || p < 0 || p > 1) {
      return fail("probability " + shown(f[3]) + " is not a finite number in [0, 1]");
    }
    if (!text_fields::parse_number(f[4], r) || std::fabs(r) > max_mdp_reward) {
      return fail("reward " + shown(f[4]) + " is not a finite number of magnitude at most 1e6");
    }
    if (m.absorbing[x] && p != 0 && !(xn == x && p == 1)) {
      return fail("state " + std::to_string(x) +
                  " is absorbing: its rows are the self-loop with probability 1 or probability 0");
    }
    if (rows.size() == max_mdp_rows)
      return fail("more than the " + std::to_string(max_mdp_rows) + " rows a model may have");
    rows.push_back(
        {{static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(xn), p, r}, line});
    return true;
  }
  bool finish() {
    line = 0;
    if (!have_rows) return fail("no transition rows (needs states, actions, gamma and rows x,u,x_next,p,r)");
    // Sorted by (x, u, x'), then by line: a repeated transition sits next to its first row.
    const auto before = [](const parsed_row& a, const parsed_row& b) {
      if (a.t.x != b.t.x) return a.t.x < b.t.x;
      if (a.t.u != b.t.u) return a.t.u < b.t.u;
      return a.t.x_next != b.t.x_next ? a.t.x_next < b.t.x_next : a.line < b.line;
    };
    // Files usually list their rows in order: a check, then no sort.
    if (!std::is_sorted(rows.begin(), rows.end(), before)) std::sort(rows.begin(), rows.end(), before);
    std::size_t repeated = 0;  // the line of the earliest repetition, if any
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const listed_transition &a = rows[i - 1].t, &b = rows[i].t;
      if (a.x == b.x && a.u == b.u && a.x_next == b.x_next && (repeated == 0 || rows[i].line < rows[repeated].line))
        repeated = i;
    }
    if (repeated != 0) {
      const listed_transition& t = rows[repeated].t;
      line = rows[repeated].line;
      return fail("a second row for " + std::to_string(t.x) + "," + std::to_string(t.u) + "," +
                  std::to_string(t.x_next));
    }
    std::vector<listed_transition> listed;
    listed.reserve(rows.size() + m.states);
    std::size_t interior = 0, i = 0;
    for (std::size_t x = 0; x < m.states; ++x) {
      if (!m.absorbing[x]) ++interior;
      for (std::size_t u = 0; u < m.actions; ++u) {
        const std::size_t first = i;
        double sum = 0;
        bool self_listed = false;
        for (; i < rows.size() && rows[i].t.x == x && rows[i].t.u == u; ++i) {
          listed_transition t = rows[i].t;
          if (m.absorbing[x] && t.x_next == x) {
            t.p = 1.0;  // every action stays
            self_listed = true;
          }
          sum += t.p;
          listed.push_back(t);
        }
        if (m.absorbing[x]) {
          if (!self_listed) {
            listed.push_back({static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(u),
                              static_cast<std::uint32_t>(x), 1.0, 0.0});
          }
          continue;
        }
        if (sum == 0)
          return fail("no rows with probability for the pair x=" + std::to_string(x) + " u=" + std::to_string(u));
        if (std::fabs(sum - 1.0) > 1e-9) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "%.12g", sum);
          line = rows[first].line;
          for (std::size_t k = first; k < i; ++k) line = std::min(line, rows[k].line);
          return fail("the probabilities of x=" + std::to_string(x) + " u=" + std::to_string(u) + " sum to " + buf +
                      ", not 1 within 1e-9");
        }
      }
    }
    if (interior == 0) return fail("every state is absorbing: an episode has nowhere to start");
    rows.clear();
    rows.shrink_to_fit();
    set_rows(m, std::move(listed));
    return true;
  }
};

}  // namespace

bool parse_mdp(const std::string& text, const std::string& name, finite_mdp& out, std::string& error) {
  mdp_parser p(name, error);
  const std::string_view all(text);
  for (std::size_t start = 0; start < all.size();) {
    // getline's lines: up to each '\n', the last one without it
    const std::size_t end = all.find('\n', start);
    std::string_view raw = all.substr(start, end == std::string_view::npos ? end : end - start);
    start = end == std::string_view::npos ? all.size() : end + 1;
    ++p.line;
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    if (p.line == 1) {
      if (trim(raw) != format_tag) return p.fail("not a bdd MDP file: the first line must be '# bdd MDP v1'");
      continue;
    }
    if (raw.find('\0') != std::string_view::npos) return p.fail("a NUL byte: not a text file");
    const std::string_view line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    if (line.find(',') != std::string_view::npos) {
      if (!p.row(line)) return false;
      continue;
    }
    std::istringstream words_of{std::string(line)};
    std::vector<std::string> words;
    for (std::string w; words_of >> w;) words.push_back(w);
    if (!p.key(words)) return false;
  }
  if (p.line == 0) return p.fail("empty file");
  if (!p.finish()) return false;
  out = std::move(p.m);
  return true;
}

bool read_mdp_file(const std::string& path, finite_mdp& out, std::string& error) {
  std::string text;
  return read_text_file(path, text, error) && parse_mdp(text, path, out, error);
}

std::string format_mdp(const finite_mdp& m, const std::string& comment) {
  std::string s = std::string(format_tag) + "\n";
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string l; std::getline(lines, l);) s += "# " + l + "\n";
  }
  char buf[128];
  std::snprintf(buf, sizeof buf, "states %zu\nactions %zu\ngamma %.17g\n", m.states, m.actions, m.gamma);
  s += buf;
  std::string absorbing;
  for (std::size_t x = 0; x < m.states; ++x) {
    if (m.absorbing[x]) absorbing += " " + std::to_string(x);
  }
  if (!absorbing.empty()) s += "absorbing" + absorbing + "\n";
  s += "# x,u,x_next,probability,reward\n";
  for (std::size_t x = 0; x < m.states; ++x) {
    for (std::size_t u = 0; u < m.actions; ++u) {
      const std::size_t cell = x * m.actions + u;
      for (std::size_t i = m.transition.begin(cell); i < m.transition.end(cell); ++i) {
        // Every listed transition, even of probability 0 and reward 0: the file lists what the
        // model lists, so that its rows' width (and so the walk's draws) read back as they were.
        const double p = m.transition.probability[i], r = m.reward[i];
        std::snprintf(buf, sizeof buf, "%zu,%zu,%u,%.17g,%.17g\n", x, u, m.transition.next[i], p, r);
        s += buf;
      }
    }
  }
  return s;
}

}  // namespace bdd::sim
