// SPDX-License-Identifier: MIT
// What the firmware programs print: one line of text at a time, built without a C library and
// written over semihosting (the board support's bdd_semihost_write). Each program includes it once.
#ifndef BDD_FIRMWARE_PRINT_HPP
#define BDD_FIRMWARE_PRINT_HPP

extern "C" void bdd_semihost_write(const char* text);

namespace {

char line[160];
unsigned used = 0;
void put(const char* s) {
  while (*s && used + 1 < sizeof line) line[used++] = *s++;
}
void put_int(long long v) {
  char digits[24];
  int n = 0;
  const bool negative = v < 0;
  unsigned long long m = negative ? 0ull - static_cast<unsigned long long>(v) : static_cast<unsigned long long>(v);
  do {
    digits[n++] = static_cast<char>('0' + m % 10);
    m /= 10;
  } while (m != 0);
  if (negative) put("-");
  while (n > 0) {
    const char c[2] = {digits[--n], 0};
    put(c);
  }
}
void flush() {
  line[used] = 0;
  bdd_semihost_write(line);
  used = 0;
}

}  // namespace

#endif  // BDD_FIRMWARE_PRINT_HPP
