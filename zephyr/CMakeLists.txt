# SPDX-License-Identifier: MIT
# The Zephyr module's build (zephyr/module.yml): the headers with CONFIG_BDD, the C interface's
# library with CONFIG_BDD_C_API. ZEPHYR_CURRENT_MODULE_DIR is this repository's root.
if(CONFIG_BDD)
  zephyr_include_directories(${ZEPHYR_CURRENT_MODULE_DIR}/include)
endif()
if(CONFIG_BDD_C_API)
  zephyr_library_named(bdd_c)
  zephyr_library_sources(${ZEPHYR_CURRENT_MODULE_DIR}/examples/c/bdd_c.cpp
                         ${ZEPHYR_CURRENT_MODULE_DIR}/examples/c/bdd_c_deviation.cpp)
  # C++17 from the application's CONFIG_STD_CPP17 (or later); Zephyr compiles C++ without exceptions
  # or RTTI unless the application enables them, which these files do not need.
endif()
