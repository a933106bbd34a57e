# SPDX-License-Identifier: MIT
# A vcpkg overlay port built from this source tree (there are no release archives to hash):
#   vcpkg install bdd --overlay-ports=<bdd>/toolchain/vcpkg
# Header-only: the CMake install of the library alone (no tests, examples or benchmarks), its package
# configuration moved to share/bdd as vcpkg expects, the pkg-config file kept.
set(VCPKG_BUILD_TYPE release)
get_filename_component(SOURCE_PATH "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
vcpkg_cmake_configure(
  SOURCE_PATH "${SOURCE_PATH}"
  OPTIONS -DBDD_BUILD_TESTS=OFF -DBDD_BUILD_EXAMPLES=OFF -DBDD_BUILD_BENCHMARKS=OFF -DBDD_INSTALL=ON)
vcpkg_cmake_install()
vcpkg_cmake_config_fixup(CONFIG_PATH share/cmake/bdd)
vcpkg_install_copyright(FILE_LIST "${SOURCE_PATH}/LICENSE")
