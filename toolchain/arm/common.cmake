# Shared part of the bare-metal Arm toolchain files (included by arm-cortex-*.cmake).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
find_program(CMAKE_NM arm-none-eabi-nm)
find_program(CMAKE_OBJDUMP arm-none-eabi-objdump)
find_program(BDD_ARM_SIZE arm-none-eabi-size)
find_program(BDD_ARM_READELF arm-none-eabi-readelf)

set(CMAKE_C_FLAGS_INIT "${BDD_ARM_CPU_FLAGS} -ffreestanding -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${BDD_ARM_CPU_FLAGS} -ffreestanding -fno-exceptions -fno-rtti -ffunction-sections -fdata-sections -fno-threadsafe-statics")
# No C library at all: the strictest proof that the library is freestanding. libgcc stays for the
# compiler's own helpers (64-bit multiply and divide on ARMv6-M, soft float).
set(CMAKE_EXE_LINKER_FLAGS_INIT "${BDD_ARM_CPU_FLAGS} -nostdlib -nostartfiles -Wl,--gc-sections -L${CMAKE_CURRENT_LIST_DIR} -T${BDD_ARM_LINKER_SCRIPT}")
set(CMAKE_CXX_STANDARD_LIBRARIES "-lgcc")
set(CMAKE_C_STANDARD_LIBRARIES "-lgcc")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# ctest runs the firmware in QEMU; semihosting carries its output and its exit status.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-system-arm -M ${BDD_ARM_QEMU_MACHINE} -nographic -monitor none -serial none
    -semihosting-config enable=on,target=native -kernel)
set(BDD_ARM_STARTUP "${CMAKE_CURRENT_LIST_DIR}/startup.cpp")
