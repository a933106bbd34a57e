#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs, from Debian's packages, what the build needs and the machine lacks. Idempotent: a package
# already installed is skipped, and apt-get runs only when something is missing.
#   toolchain/install-deps.sh            host build, tests and benchmarks
#   toolchain/install-deps.sh cross      also the Cortex-M and RISC-V cross compilers and QEMU, clang with its
#                                        sanitizer runtimes and libFuzzer (the asan-clang preset)
set -euo pipefail

packages=(cmake ninja-build g++ doctest-dev libbenchmark-dev valgrind clang-format clang-tidy cppcheck parallel meson pkgconf python3 python3-yaml)
if [[ "${1:-}" == "cross" ]]; then
  packages+=(gcc-arm-none-eabi libnewlib-dev libnewlib-arm-none-eabi libstdc++-arm-none-eabi-dev
             libstdc++-arm-none-eabi-newlib qemu-system-arm clang libclang-rt-14-dev
             libfuzzer-14-dev gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf qemu-system-misc)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
