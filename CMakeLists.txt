cmake_minimum_required(VERSION 3.25)
project(envmap_conform VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -fno-math-errno)  # sqrt() as one instruction, no errno
# The suite's version, as --version, results.json and the report state it.
add_compile_definitions(ENVMAP_VERSION="${PROJECT_VERSION}")
# LLVM's lld where the compiler can link with it (ci/setup installs it): the sanitizer
# configuration's executables link in half the time GNU ld takes. Without it, GNU ld.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=lld" ENVMAP_LINK_WITH_LLD)
if(ENVMAP_LINK_WITH_LLD)
  add_link_options(-fuse-ld=lld)
endif()

# The sanitizer configuration (ci/test --sanitize): AddressSanitizer and UndefinedBehavior-
# Sanitizer on every target, and with clang the libFuzzer targets (suites/fuzz/).
option(ENVMAP_SANITIZE "build with ASan and UBSan" OFF)
if(ENVMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Every executable keeps the libraries it opens at run time loaded until it exits, so
  # LeakSanitizer names a driver library's leaks after the library is closed
  # (suites/sanitizer/keep_loaded.cpp).
  add_library(envmap_keep_loaded OBJECT suites/sanitizer/keep_loaded.cpp)
  link_libraries($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:envmap_keep_loaded>)
endif()

# Every layer's dependencies are found here, once.
find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(RE2 REQUIRED IMPORTED_TARGET re2)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(Vulkan)
find_package(glslang CONFIG)

enable_testing()
include(GoogleTest)

add_subdirectory(oracles)
add_subdirectory(drivers)
add_subdirectory(suites)
add_subdirectory(cli)
