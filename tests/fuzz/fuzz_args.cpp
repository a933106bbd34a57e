// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_args.cpp -- libFuzzer target: bdd-sim's command-line parser (examples/bdd-sim/
// args.hpp) on hostile argument vectors. The input is split into arguments at NUL bytes and parsed as
// a subcommand taking a few flags, a switch and positional arguments; then every accessor (text,
// count, real, LIST, one value of a LIST) is asked for each flag. Asserted: the parser either
// accepts or reports a cli::usage_error -- no other exception, no crash -- and a message that
// names the problem in at most a few hundred bytes with no control byte of the input in it; what
// it accepts obeys its contract (a count within its bounds, a LIST of at most max_list_values values
// within its range, a real finite and within its bounds).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "args.hpp"
#include "fuzz_input.hpp"

namespace {

void check_message(const cli::usage_error& e) {
  FUZZ_CHECK(!e.message.empty());
  FUZZ_CHECK(e.message.size() < 1000);
  for (const char c : e.message) FUZZ_CHECK(static_cast<unsigned char>(c) >= 0x20 && c != 0x7F);
}

template <typename Ask>
void ask(Ask question) {
  try {
    question();
  } catch (const cli::usage_error& e) {
    check_message(e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words = {"bdd-sim", "sub"};
  std::string word;
  for (std::size_t k = 0; k < size; ++k) {
    if (data[k] == 0) {
      words.push_back(word);
      word.clear();
    } else {
      word += static_cast<char>(data[k]);
    }
  }
  words.push_back(word);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(&w[0]);
  argv.push_back(nullptr);
  const std::vector<std::string> flags = {"trials", "seed", "gamma", "agent-episodes", "mdp"};
  try {
    const cli::args a(static_cast<int>(words.size()), argv.data(), 2, flags, {"verbose"});
    ask([&] {
      const std::uint64_t n = a.count("trials", 5, 1, 1000000);
      FUZZ_CHECK(n >= 1 && n <= 1000000);
    });
    ask([&] { (void)a.count("seed", 1); });
    ask([&] {
      const double g = a.real("gamma", 0.4, 0.0, 0.999);
      FUZZ_CHECK(std::isfinite(g) && g >= 0.0 && g <= 0.999);
    });
    ask([&] {
      const std::vector<std::size_t> v = a.list("agent-episodes", {2, 4});
      FUZZ_CHECK(!v.empty() && v.size() <= cli::max_list_values);
    });
    ask([&] { (void)a.one_of_list("agent-episodes", 3); });
    ask([&] { (void)a.text("mdp", ""); });
    ask([&] { a.no_positional(); });
    (void)a.canonical({"seed"});
  } catch (const cli::usage_error& e) {
    check_message(e);
  }
  return 0;
}
