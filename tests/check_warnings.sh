#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tests/check_warnings.sh SOURCE_DIR: compiles tests/instantiate_all.cpp with -Wall -Wextra -Wpedantic
# -Wconversion -Wsign-conversion -Wshadow -Werror by g++ and clang++ for the host, by
# arm-none-eabi-g++ and by clang++ --target=... (on the arm-none-eabi headers) for the Cortex-M4F and
# the Cortex-M0+, and by riscv64-unknown-elf-g++ for RV32IMAC. GCC compiles at -O2 (some of its
# warnings come from the optimiser); clang's warnings all come from its front end, which instantiates
# every template it is asked for, so clang stops after it (-fsyntax-only: a second, not 14). Fails if
# any compiler is missing.
set -euo pipefail
src="$1"
tu="$src/tests/instantiate_all.cpp"
warn=(-std=c++17 -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror -Wno-psabi -O2
      "-I$src/include" -c -o /dev/null)
clang_only=(-fsyntax-only)
free=(-ffreestanding -fno-exceptions -fno-rtti)
m4=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
m0=(-mcpu=cortex-m0plus -mthumb)
# clang targets the same cores with GCC's arm-none-eabi C++ headers for the matching multilib
arm_headers() {
  local multilib version root=/usr/lib/arm-none-eabi/include
  multilib=$(arm-none-eabi-g++ "$@" -print-multi-directory)
  version=$(arm-none-eabi-g++ -dumpversion)
  echo "-isystem $root/c++/$version -isystem $root/c++/$version/arm-none-eabi/$multilib -isystem $root"
}
run() {
  echo "+ $*" | cut -c1-160
  "$@"
}
run g++ "${warn[@]}" "$tu"
run clang++ "${warn[@]}" "${clang_only[@]}" "$tu"
run arm-none-eabi-g++ "${warn[@]}" "${free[@]}" "${m4[@]}" "$tu"
run arm-none-eabi-g++ "${warn[@]}" "${free[@]}" "${m0[@]}" "$tu"
# shellcheck disable=SC2046
run clang++ "${warn[@]}" "${clang_only[@]}" "${free[@]}" --target=thumbv7em-none-eabihf -mcpu=cortex-m4 -mfloat-abi=hard \
  $(arm_headers "${m4[@]}") "$tu"
# shellcheck disable=SC2046
run clang++ "${warn[@]}" "${clang_only[@]}" "${free[@]}" --target=thumbv6m-none-eabi -mcpu=cortex-m0plus $(arm_headers "${m0[@]}") "$tu"
# RV32IMAC: Debian ships no libstdc++ for riscv64-unknown-elf; as toolchain/riscv-rv32imac.cmake does,
# the four C++ headers bdd needs come from the arm-none-eabi copy
version=$(arm-none-eabi-g++ -dumpversion)
cxx=/usr/lib/arm-none-eabi/include/c++/$version
run riscv64-unknown-elf-g++ "${warn[@]}" "${free[@]}" -march=rv32imac -mabi=ilp32 -isystem "$cxx" \
  -isystem "$cxx/arm-none-eabi/thumb/v6-m/nofp" "$tu"
echo "every public template compiles warning-free: g++ and clang++ (host, Cortex-M4F, Cortex-M0+), RV32IMAC g++"
