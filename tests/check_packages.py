# SPDX-License-Identifier: MIT
"""The package manifests, built the way their tools would build them.

    /usr/bin/python3 tests/check_packages.py SOURCE VERSION WORK CMAKE CC CXX

PlatformIO, Zephyr (west), vcpkg and Conan are not installable on this machine, so each manifest is
read here and its build emulated from the tool's documented rules, to the extent this script can:

- every manifest names VERSION (the project's, which bdd/version.h equals);
- PlatformIO's library.json: the sources its srcDir and srcFilter select are compiled with its flags
  and includeDir, for the host (then linked with a C program on the C interface and run) and for a
  Cortex-M4F; its headers and exported paths exist;
- Zephyr's zephyr/module.yml: its build directory and Kconfig exist, the sample's prj.conf sets only
  options the Kconfig defines (and their dependencies), and zephyr/CMakeLists.txt is run under
  stand-ins for the zephyr_* CMake functions with the sample's configuration, the sample's sources
  built and run against what it declares;
- the vcpkg overlay port: vcpkg.json parsed, portfile.cmake run under stand-ins for the vcpkg_*
  functions (configure, install, the config fixup moving share/cmake/bdd to share/bdd with its prefix
  rewritten, the copyright), then a find_package project built and run against the package;
- Conan's conanfile.py: loaded under a stand-in for the conan module, its exports_sources copied, its
  package() and package_info() run, then a C++ program and a C one built and run against the package.
Every compile is at -O0: what is checked is the sources and flags a manifest gives, not the tool's
optimisation (the firmware and consumer tests build the same files optimised). Exits 1 naming the
manifest and what is wrong.
"""
import fnmatch
import json
import os
import re
import shutil
import subprocess
import sys
import types

import yaml

SOURCE, VERSION, WORK, CMAKE, CC, CXX = sys.argv[1:7]


def fail(what):
    print(f"check_packages: {what}", file=sys.stderr)
    sys.exit(1)


def run(cmd, what, cwd=None):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        fail(f"{what}: {' '.join(cmd)} exited {p.returncode}:\n{p.stdout[-4000:]}")
    return p.stdout


def expect_breach(program, what):
    out = run([program], what)
    if "breach=1" not in out:
        fail(f"{what}: the program printed no breach=1: {out!r}")
    return out.strip()


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def files_under(root):
    for folder, _, names in os.walk(root):
        for name in names:
            yield os.path.relpath(os.path.join(folder, name), root)


C_PROGRAM = os.path.join(SOURCE, "tests", "consumer", "c", "main.c")
CXX_PROGRAM = os.path.join(SOURCE, "tests", "consumer", "main.cpp")


# ---- PlatformIO -----------------------------------------------------------------------------------
def platformio():
    manifest = json.load(open(os.path.join(SOURCE, "library.json")))
    if manifest.get("name") != "bdd" or manifest.get("version") != VERSION:
        fail(f"library.json names {manifest.get('name')} {manifest.get('version')}, the project is bdd {VERSION}")
    build = manifest["build"]
    include = os.path.join(SOURCE, build["includeDir"])
    for header in manifest["headers"]:
        if not os.path.isfile(os.path.join(include, header)):
            fail(f"library.json: header {header} is not in {build['includeDir']}")
    for path in manifest["export"]["include"]:
        if not os.path.exists(os.path.join(SOURCE, path)):
            fail(f"library.json: exported path {path} does not exist")
    # srcFilter: "+<glob>" adds and "-<glob>" removes, in order, paths relative to srcDir
    src_dir = os.path.join(SOURCE, build["srcDir"])
    selected = set()
    for entry in build["srcFilter"]:
        m = re.fullmatch(r"([+-])<(.+)>", entry)
        if not m:
            fail(f"library.json: srcFilter entry {entry!r} is not +<glob> or -<glob>")
        matched = {f for f in files_under(src_dir) if fnmatch.fnmatch(f, m.group(2))}
        selected = selected | matched if m.group(1) == "+" else selected - matched
    sources = sorted(f for f in selected if f.endswith((".c", ".cpp", ".cc", ".S")))
    if not sources:
        fail("library.json: srcDir and srcFilter select no source")
    work = fresh(os.path.join(WORK, "platformio"))
    objects = []
    for f in sources:
        obj = os.path.join(work, os.path.basename(f) + ".o")
        run([CXX, *build["flags"], "-O0", f"-I{include}", "-c", os.path.join(src_dir, f), "-o", obj],
            f"library.json: compiling {f} for the host")
        run(["arm-none-eabi-g++", *build["flags"], "-O0", "-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
             "-mfpu=fpv4-sp-d16", f"-I{include}", "-c", os.path.join(src_dir, f), "-o", obj + ".m4f"],
            f"library.json: compiling {f} for a Cortex-M4F")
        objects.append(obj)
    program = os.path.join(work, "c_program")
    run([CC, "-std=c99", f"-I{include}", C_PROGRAM, *objects, "-o", program], "library.json: linking a C program")
    return f"library.json: {', '.join(sources)} built (host, Cortex-M4F); {expect_breach(program, 'library.json')}"


# ---- Zephyr ---------------------------------------------------------------------------------------
def kconfig_symbols(path):
    symbols, current = {}, None
    for line in open(path):
        m = re.match(r"config\s+(\w+)", line)
        if m:
            current = m.group(1)
            symbols[current] = []
            continue
        m = re.match(r"\s+depends on\s+(\w+)", line)
        if m and current:
            symbols[current].append(m.group(1))
    return symbols


def zephyr():
    module = yaml.safe_load(open(os.path.join(SOURCE, "zephyr", "module.yml")))
    if module.get("name") != "bdd":
        fail(f"zephyr/module.yml names module {module.get('name')!r}, not bdd")
    build_dir = os.path.join(SOURCE, module["build"]["cmake"])
    if not os.path.isfile(os.path.join(build_dir, "CMakeLists.txt")):
        fail(f"zephyr/module.yml: build.cmake {module['build']['cmake']} has no CMakeLists.txt")
    symbols = kconfig_symbols(os.path.join(SOURCE, module["build"]["kconfig"]))
    if "BDD" not in symbols:
        fail("zephyr/Kconfig defines no CONFIG_BDD")
    reports = []
    for sample in module["samples"]:
        sample_dir = os.path.join(SOURCE, sample)
        config = {}
        for line in open(os.path.join(sample_dir, "prj.conf")):
            m = re.fullmatch(r"CONFIG_(\w+)=(\S+)", line.strip())
            if m:
                config[m.group(1)] = m.group(2)
        for name, value in config.items():
            if name.startswith("BDD"):
                if name not in symbols:
                    fail(f"{sample}/prj.conf sets CONFIG_{name}, which zephyr/Kconfig does not define")
                for dep in symbols[name]:
                    if config.get(dep) != "y":
                        fail(f"{sample}/prj.conf sets CONFIG_{name} without CONFIG_{dep}, which it depends on")
        if config.get("STD_CPP17") != "y":
            fail(f"{sample}/prj.conf does not choose C++17 (CONFIG_STD_CPP17=y), which bdd needs")
        listed = re.findall(r"target_sources\(app PRIVATE ([^)]+)\)", open(os.path.join(sample_dir, "CMakeLists.txt")).read())
        app_sources = [os.path.join(sample_dir, s) for s in " ".join(listed).split()]
        if not app_sources:
            fail(f"{sample}/CMakeLists.txt adds no source to app")
        work = fresh(os.path.join(WORK, "zephyr"))
        configs = "\n".join(f"set(CONFIG_{k} {v})" for k, v in config.items())
        project = f"""cmake_minimum_required(VERSION 3.21)
project(zephyr_stand_in C CXX)
# Stand-ins for the Zephyr build system's functions that the module uses.
add_library(zephyr_interface INTERFACE)
set(ZEPHYR_CURRENT_MODULE_DIR "{SOURCE}")
function(zephyr_include_directories)
  target_include_directories(zephyr_interface INTERFACE ${{ARGN}})
endfunction()
macro(zephyr_library_named name)
  set(ZEPHYR_CURRENT_LIBRARY ${{name}})
  add_library(${{name}} STATIC)
  target_link_libraries(${{name}} PUBLIC zephyr_interface)
  set_property(GLOBAL APPEND PROPERTY ZEPHYR_LIBS ${{name}})
endmacro()
function(zephyr_library_sources)
  target_sources(${{ZEPHYR_CURRENT_LIBRARY}} PRIVATE ${{ARGN}})
endfunction()
function(zephyr_library_compile_options)
  target_compile_options(${{ZEPHYR_CURRENT_LIBRARY}} PRIVATE ${{ARGN}})
endfunction()
# The sample's configuration, and what Zephyr makes of CONFIG_STD_CPP17 and its C++ defaults.
{configs}
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-std=c++17> $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions>
                    $<$<COMPILE_LANGUAGE:CXX>:-fno-rtti>)
add_subdirectory("{build_dir}" bdd_module)
add_executable(app {' '.join(app_sources)})
get_property(libraries GLOBAL PROPERTY ZEPHYR_LIBS)
target_link_libraries(app PRIVATE zephyr_interface ${{libraries}})
"""
        open(os.path.join(work, "CMakeLists.txt"), "w").write(project)
        run([CMAKE, "-S", work, "-B", os.path.join(work, "build"), f"-DCMAKE_C_COMPILER={CC}",
             f"-DCMAKE_CXX_COMPILER={CXX}"], f"zephyr: configuring {sample} with the module")
        run([CMAKE, "--build", os.path.join(work, "build")], f"zephyr: building {sample}")
        reports.append(f"zephyr: {sample} built with the module ({', '.join(sorted(k for k in config if k.startswith('BDD')))}); "
                       + expect_breach(os.path.join(work, "build", "app"), f"zephyr: {sample}"))
    return "; ".join(reports)


# ---- vcpkg ----------------------------------------------------------------------------------------
VCPKG_STAND_INS = r"""
function(vcpkg_cmake_configure)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "SOURCE_PATH" "OPTIONS")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${arg_SOURCE_PATH} -B ${CURRENT_BUILDTREES_DIR}/rel
                          -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=${CURRENT_PACKAGES_DIR} ${arg_OPTIONS}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "vcpkg_cmake_configure failed")
  endif()
endfunction()
function(vcpkg_cmake_install)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${CURRENT_BUILDTREES_DIR}/rel --target install RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "vcpkg_cmake_install failed")
  endif()
endfunction()
# As vcpkg's: the config files move to share/<port>, and the prefix they compute from their own place
# is rewritten for the new depth.
function(vcpkg_cmake_config_fixup)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "CONFIG_PATH;PACKAGE_NAME" "")
  if(NOT arg_PACKAGE_NAME)
    set(arg_PACKAGE_NAME ${PORT})
  endif()
  set(from ${CURRENT_PACKAGES_DIR}/${arg_CONFIG_PATH})
  set(to ${CURRENT_PACKAGES_DIR}/share/${arg_PACKAGE_NAME})
  if(NOT IS_DIRECTORY ${from})
    message(FATAL_ERROR "vcpkg_cmake_config_fixup: ${arg_CONFIG_PATH} was not installed")
  endif()
  file(GLOB files ${from}/*)
  file(MAKE_DIRECTORY ${to})
  file(COPY ${files} DESTINATION ${to})
  file(REMOVE_RECURSE ${from})
  file(GLOB remaining ${CURRENT_PACKAGES_DIR}/share/cmake/*)
  if(NOT remaining)
    file(REMOVE_RECURSE ${CURRENT_PACKAGES_DIR}/share/cmake)
  endif()
  file(GLOB configs ${to}/*.cmake)
  foreach(f IN LISTS configs)
    file(READ ${f} text)
    string(REGEX REPLACE "get_filename_component\\(PACKAGE_PREFIX_DIR \"\\\${CMAKE_CURRENT_LIST_DIR}/[./]*\" ABSOLUTE\\)"
           "get_filename_component(PACKAGE_PREFIX_DIR \"\${CMAKE_CURRENT_LIST_DIR}/../../\" ABSOLUTE)" text "${text}")
    string(REGEX REPLACE "(get_filename_component\\(_IMPORT_PREFIX \"\\\${_IMPORT_PREFIX}\" PATH\\)\n)+"
           "get_filename_component(_IMPORT_PREFIX \"\${_IMPORT_PREFIX}\" PATH)\nget_filename_component(_IMPORT_PREFIX \"\${_IMPORT_PREFIX}\" PATH)\n"
           text "${text}")
    file(WRITE ${f} "${text}")
  endforeach()
endfunction()
function(vcpkg_install_copyright)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "" "FILE_LIST")
  file(MAKE_DIRECTORY ${CURRENT_PACKAGES_DIR}/share/${PORT})
  file(READ ${arg_FILE_LIST} text)
  file(WRITE ${CURRENT_PACKAGES_DIR}/share/${PORT}/copyright "${text}")
endfunction()
"""


def vcpkg():
    port_dir = os.path.join(SOURCE, "toolchain", "vcpkg", "bdd")
    manifest = json.load(open(os.path.join(port_dir, "vcpkg.json")))
    if manifest.get("name") != "bdd" or manifest.get("version") != VERSION:
        fail(f"toolchain/vcpkg/bdd/vcpkg.json names {manifest.get('name')} {manifest.get('version')}, the project is bdd {VERSION}")
    work = fresh(os.path.join(WORK, "vcpkg"))
    packages = os.path.join(work, "packages", "bdd_x64-linux")
    driver = os.path.join(work, "driver.cmake")
    open(driver, "w").write(VCPKG_STAND_INS + f"""
set(PORT bdd)
set(CURRENT_PACKAGES_DIR "{packages}")
set(CURRENT_BUILDTREES_DIR "{work}/buildtrees/bdd")
include("{port_dir}/portfile.cmake")
""")
    run([CMAKE, "-P", driver], "vcpkg: the overlay port's portfile.cmake")
    for required in ("share/bdd/copyright", "share/bdd/bddConfig.cmake", "include/bdd/bdd.hpp"):
        if not os.path.isfile(os.path.join(packages, required)):
            fail(f"vcpkg: the package has no {required}")
    if os.path.isdir(os.path.join(packages, "share", "cmake")) or os.path.isdir(os.path.join(packages, "debug")):
        fail("vcpkg: the package keeps share/cmake or a debug tree, which vcpkg's post-build checks refuse")
    consumer = os.path.join(work, "consumer")
    run([CMAKE, "-S", os.path.join(SOURCE, "tests", "consumer"), "-B", consumer, "-DMODE=find_package",
         f"-DCMAKE_PREFIX_PATH={packages}", f"-DCMAKE_CXX_COMPILER={CXX}"], "vcpkg: a find_package project")
    run([CMAKE, "--build", consumer], "vcpkg: building the find_package project")
    return f"vcpkg: overlay port installed, find_package(bdd) from it; {run([os.path.join(consumer, 'consumer')], 'vcpkg').strip()}"


# ---- Conan ----------------------------------------------------------------------------------------
def conan_copy(conanfile, pattern, src, dst, keep_path=True):
    copied = []
    if not os.path.isdir(src):
        return copied
    for f in files_under(src):
        if fnmatch.fnmatch(f, pattern):
            target = os.path.join(dst, f if keep_path else os.path.basename(f))
            os.makedirs(os.path.dirname(target), exist_ok=True)
            shutil.copy2(os.path.join(src, f), target)
            copied.append(target)
    return copied


class CppInfo:
    def __init__(self):
        self.includedirs, self.libdirs, self.bindirs, self.properties = ["include"], ["lib"], ["bin"], {}

    def set_property(self, name, value):
        self.properties[name] = value


class Info:
    cleared = False

    def clear(self):
        self.cleared = True


def conan():
    class ConanFile:
        pass

    stand_in = types.ModuleType("conan")
    stand_in.ConanFile = ConanFile
    tools = types.ModuleType("conan.tools")
    files = types.ModuleType("conan.tools.files")
    files.copy = conan_copy
    sys.modules.update({"conan": stand_in, "conan.tools": tools, "conan.tools.files": files})
    namespace = {}
    recipe_path = os.path.join(SOURCE, "conanfile.py")
    exec(compile(open(recipe_path).read(), recipe_path, "exec"), namespace)
    recipes = [v for v in namespace.values() if isinstance(v, type) and issubclass(v, ConanFile) and v is not ConanFile]
    if len(recipes) != 1:
        fail("conanfile.py: not exactly one recipe class")
    recipe = recipes[0]()
    if recipe.name != "bdd" or recipe.version != VERSION:
        fail(f"conanfile.py names {recipe.name} {recipe.version}, the project is bdd {VERSION}")
    work = fresh(os.path.join(WORK, "conan"))
    export = os.path.join(work, "export_sources")
    for pattern in recipe.exports_sources:
        if not conan_copy(recipe, pattern, SOURCE, export):
            fail(f"conanfile.py: exports_sources pattern {pattern!r} matches nothing")
    recipe.recipe_folder, recipe.source_folder = SOURCE, export
    recipe.package_folder = os.path.join(work, "package")
    recipe.info, recipe.cpp_info = Info(), CppInfo()
    recipe.package_id()
    if recipe.package_type == "header-library" and not recipe.info.cleared:
        fail("conanfile.py: a header library whose package_id() does not clear the settings")
    recipe.package()
    recipe.package_info()
    package = recipe.package_folder
    if recipe.cpp_info.properties.get("cmake_target_name") != "bdd::bdd":
        fail("conanfile.py: the CMake target is not bdd::bdd")
    if not os.path.isfile(os.path.join(package, "licenses", "LICENSE")):
        fail("conanfile.py: the package has no licenses/LICENSE")
    includes = [f"-I{os.path.join(package, d)}" for d in recipe.cpp_info.includedirs]
    cxx_program = os.path.join(work, "cxx_program")
    run([CXX, "-std=c++17", *includes, CXX_PROGRAM, "-o", cxx_program], "conan: a C++ program on the package")
    c_sources = sorted(os.path.join(package, "share", "bdd", "c", f) for f in os.listdir(os.path.join(package, "share", "bdd", "c")))
    objects = []
    for f in c_sources:
        obj = os.path.join(work, os.path.basename(f) + ".o")
        run([CXX, "-std=c++17", "-fno-exceptions", "-fno-rtti", "-O0", *includes, "-c", f, "-o", obj], f"conan: compiling {f}")
        objects.append(obj)
    c_program = os.path.join(work, "c_program")
    run([CC, "-std=c99", *includes, C_PROGRAM, *objects, "-o", c_program], "conan: a C program on the package")
    return (f"conan: exports_sources, package() and package_info() run; {run([cxx_program], 'conan').strip()}; "
            + expect_breach(c_program, "conan"))


def meson():
    text = open(os.path.join(SOURCE, "meson.build")).read()
    m = re.search(r"project\('bdd', 'cpp', version : '([0-9.]+)'", text)
    if not m or m.group(1) != VERSION:
        fail(f"meson.build names version {m.group(1) if m else None}, the project is {VERSION}")
    return f"meson.build: version {VERSION} (built by its own consumer tests)"


for check in (meson, platformio, zephyr, vcpkg, conan):
    print(check())
print(f"every package manifest names bdd {VERSION} and builds as its tool would")
