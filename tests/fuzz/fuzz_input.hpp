// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_input.hpp -- reads a libFuzzer input as a stream of typed values; past the end
// every read returns zero, so any byte string is a valid input.
#ifndef BDD_TESTS_FUZZ_INPUT_HPP
#define BDD_TESTS_FUZZ_INPUT_HPP

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

// A broken contract: print what and where, then abort so that libFuzzer records the input.
#define FUZZ_CHECK(cond)                                                               \
  do {                                                                                 \
    if (!(cond)) {                                                                     \
      std::fprintf(stderr, "%s:%d: contract broken: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                    \
    }                                                                                  \
  } while (0)

namespace fuzz {

class input {
 public:
  input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint64_t bits(unsigned bytes) {
    std::uint64_t v = 0;
    for (unsigned k = 0; k < bytes; ++k) v |= std::uint64_t{byte()} << (8 * k);
    return v;
  }
  /// An index: mostly in [0, limit], sometimes any 64-bit value.
  std::size_t index(std::size_t limit) {
    const std::uint8_t b = byte();
    return b == 255 ? static_cast<std::size_t>(bits(8)) : static_cast<std::size_t>(b % (limit + 1));
  }
  /// A double: small integers and halves, ordinary magnitudes, or any bit pattern (NaN, inf,
  /// subnormals, the extremes).
  double real() {
    const std::uint8_t kind = byte() % 4;
    if (kind == 0) return static_cast<double>(static_cast<std::int8_t>(byte())) / 2.0;
    if (kind == 1) return static_cast<double>(static_cast<std::int32_t>(bits(4))) / 65536.0;
    const std::uint64_t b = bits(8);
    double v;
    std::memcpy(&v, &b, sizeof v);
    return v;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
};

}  // namespace fuzz

#endif  // BDD_TESTS_FUZZ_INPUT_HPP
