cmake_minimum_required(VERSION 3.25)
project(ssch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SSCH_BUILD_TESTS "Build the ctest suite" ON)
option(SSCH_BUILD_BENCH "Build the Google Benchmark programs in tests/bench" ON)
option(SSCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SSCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

option(SSCH_SANITIZE_THREAD "Build with ThreadSanitizer (run: ctest -L threads)" OFF)
if(SSCH_SANITIZE_THREAD)
  if(SSCH_SANITIZE OR SSCH_FUZZ)
    message(FATAL_ERROR "SSCH_SANITIZE_THREAD excludes SSCH_SANITIZE and SSCH_FUZZ: TSan and ASan "
                        "cannot share a process")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

option(SSCH_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang; ASan and UBSan)" OFF)
if(SSCH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(urdfdom REQUIRED)  # Debian's urdfdom 3 ships CMake config files

# Warnings are errors on the project's own code only; dependencies come in as system headers.
add_library(ssch_warnings INTERFACE)
target_compile_options(ssch_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(SSCH_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC documents that the sanitizers make -Wmaybe-uninitialized report false positives; with
  # GCC 12 they come from inlined system headers (std::regex, CGAL's Epic_converter). The normal
  # build keeps the warning.
  target_compile_options(ssch_warnings INTERFACE -Wno-maybe-uninitialized)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # Clang warns that the lane helpers (core/src/lanes.hpp) take AVX vectors by value in functions
  # not compiled for AVX. They are internal, inlined into the target("avx2") kernels or compiled
  # for both sides within one file, so no ABI crosses a library boundary.
  target_compile_options(ssch_warnings INTERFACE -Wno-psabi)
endif()

add_subdirectory(core)
add_subdirectory(fitter)

if(SSCH_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(SSCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
