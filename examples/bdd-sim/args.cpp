// SPDX-License-Identifier: MIT
#include "args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cli {

bool parse_decimal(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.size() > 20) return false;
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (v > (UINT64_MAX - digit) / 10) return false;  // would not fit 64 bits
    v = v * 10 + digit;
  }
  out = v;
  return true;
}

std::string shown(const std::string& text) {
  constexpr std::size_t limit = 60;
  std::string out;
  for (std::size_t k = 0; k < text.size() && out.size() < limit; ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c < 0x20 || c == 0x7F) {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xF];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (out.size() >= limit && text.size() > limit)
    out = out.substr(0, limit) + "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string args::canonical(const std::vector<std::string>& except) const {
  std::string out;
  for (const auto& [name, value] : values_) {  // a std::map: sorted by name
    if (std::find(except.begin(), except.end(), name) == except.end()) out += name + "=" + value + "\n";
  }
  return out;
}

void args::no_positional() const {
  if (!positional_.empty()) throw usage_error{"unexpected argument '" + shown(positional_.front()) + "' (see --help)"};
}

args::args(int argc, char** argv, int first, const std::vector<std::string>& flags,
           const std::vector<std::string>& switches) {
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    bool inline_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    if (std::find(switches.begin(), switches.end(), name) != switches.end()) {
      if (inline_value) throw usage_error{"--" + name + " takes no value"};
      switches_[name] = true;
      continue;
    }
    if (std::find(flags.begin(), flags.end(), name) == flags.end()) {
      throw usage_error{"unknown option --" + shown(name) + " (see --help)"};
    }
    if (!inline_value) {
      if (i + 1 >= argc) throw usage_error{"--" + name + " needs a value"};
      value = argv[++i];
    }
    if (values_.count(name)) throw usage_error{"--" + name + " given twice"};
    values_[name] = value;
  }
}

std::string args::text(const std::string& flag, const std::string& fallback) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

std::uint64_t args::count(const std::string& flag, std::uint64_t fallback, std::uint64_t min, std::uint64_t max) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& s = it->second;
  std::uint64_t v = 0;
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
    throw usage_error{"--" + flag + " '" + shown(s) + "': expected a non-negative integer"};
  }
  if (!parse_decimal(s, v) || v < min || v > max) {
    throw usage_error{"--" + flag + " " + shown(s) + ": must be between " + std::to_string(min) + " and " +
                      std::to_string(max)};
  }
  return v;
}

double args::real(const std::string& flag, double fallback, double min, double max) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& s = it->second;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) {
    throw usage_error{"--" + flag + " '" + shown(s) + "': expected a number"};
  }
  // strtod rounds a magnitude below the smallest normal double to a subnormal or to 0 and says so:
  // 1e-400 would be taken as 0, a value the user did not write.
  if (errno == ERANGE) {
    throw usage_error{"--" + flag + " '" + shown(s) + "': too small in magnitude for a double (it would round to " +
                      (v == 0 ? std::string("0") : std::string("a subnormal")) + ")"};
  }
  if (v < min || v > max) {
    char range[64];  // %g: "between 0 and 0.5", not std::to_string's "0.000000 and 0.500000"
    std::snprintf(range, sizeof range, "%g and %g", min, max);
    throw usage_error{"--" + flag + " " + shown(s) + ": must be between " + range};
  }
  return v;
}

std::vector<std::size_t> args::list(const std::string& flag, const std::vector<std::size_t>& fallback) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& s = it->second;
  const auto bad = [&] {
    return usage_error{"--" + flag + " '" + shown(s) + "': expected a list like 1,2,5 or a range 1..10 or 10..100:10"};
  };
  auto number = [&](const std::string& t) -> std::size_t {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) throw bad();
    return static_cast<std::size_t>(std::stoul(t));
  };
  std::vector<std::size_t> out;
  if (const auto dots = s.find(".."); dots != std::string::npos) {
    std::string rest = s.substr(dots + 2);
    std::size_t step = 1;
    if (const auto colon = rest.find(':'); colon != std::string::npos) {
      step = number(rest.substr(colon + 1));
      rest = rest.substr(0, colon);
    }
    const std::size_t lo = number(s.substr(0, dots)), hi = number(rest);
    if (lo > hi || step == 0) throw bad();
    if ((hi - lo) / step >= max_list_values) {
      throw usage_error{"--" + flag + " '" + shown(s) + "': more than " + std::to_string(max_list_values) + " values"};
    }
    for (std::size_t v = lo; v <= hi; v += step) out.push_back(v);
  } else {
    std::size_t start = 0;
    for (;;) {
      const auto comma = s.find(',', start);
      out.push_back(number(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      if (out.size() == max_list_values) {
        throw usage_error{"--" + flag + " '" + shown(s) + "': more than " + std::to_string(max_list_values) +
                          " values"};
      }
      start = comma + 1;
    }
  }
  if (!std::is_sorted(out.begin(), out.end()) || std::adjacent_find(out.begin(), out.end()) != out.end()) {
    throw usage_error{"--" + flag + " '" + shown(s) + "': values must be increasing"};
  }
  return out;
}

std::size_t args::one_of_list(const std::string& flag, std::size_t fallback) const {
  const std::vector<std::size_t> v = list(flag, {fallback});
  if (v.size() != 1)
    throw usage_error{"--" + flag + " '" + shown(text(flag, "")) + "': this subcommand takes one value"};
  return v.front();
}

}  // namespace cli
