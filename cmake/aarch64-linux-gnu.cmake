# Cross build for aarch64 Linux with Debian's cross compiler
# (g++-aarch64-linux-gnu); scripts/cross_aarch64.sh uses it. The header-only
# dependencies (Eigen, CLI11, nlohmann-json, toml++ in header-only mode) come
# from the build machine's packages; the target's libraries from
# /usr/aarch64-linux-gnu. Run the result with
# qemu-aarch64 -L /usr/aarch64-linux-gnu.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(QPOLE_TOMLPP_HEADER_ONLY ON CACHE BOOL "" FORCE)
set(QPOLE_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(QPOLE_BUILD_BENCH OFF CACHE BOOL "" FORCE)
set(QPOLE_BUILD_PYTHON OFF CACHE BOOL "" FORCE)
