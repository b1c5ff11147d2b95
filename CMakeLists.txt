cmake_minimum_required(VERSION 3.25)
project(reefsph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(REEFSPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(REEFSPH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(REEFSPH_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
# Instruction set: the pair loops are written to vectorise over neighbours,
# which pays with AVX2 (x86-64-v3, any x86 CPU since 2013-2015). Results do
# not depend on it: with FMA contraction off (below) every vector operation
# rounds exactly as its scalar form.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(REEFSPH_ARCH_DEFAULT "x86-64-v3")
else()
  set(REEFSPH_ARCH_DEFAULT "")
endif()
set(REEFSPH_ARCH "${REEFSPH_ARCH_DEFAULT}" CACHE STRING
    "-march= value for the build (x86-64-v3, native, x86-64 for any x86-64 CPU; empty: the compiler's default)")
option(REEFSPH_NATIVE "Optimise for the build machine (-march=native; overrides REEFSPH_ARCH)" OFF)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Every dependency is a Debian package (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS C)
set(HDF5_PREFER_PARALLEL ON)
# HDF5 linked from its static archive: Debian's shared libhdf5 depends on
# libcurl for its S3 driver, which reefsph never opens, and loading curl's
# chain (TLS, Kerberos, LDAP, SSH) costs every process 6 MB of resident
# memory (a run of 925 particles peaks at 19.7 MB with the shared library,
# 13.3 MB with the archive). From the archive only the objects reefsph
# calls are linked, and --as-needed drops the shared libraries FindHDF5
# lists for the parts left out. OFF for an HDF5 without a static archive.
option(REEFSPH_STATIC_HDF5 "Link HDF5 from its static archive (6 MB less resident memory a process)" ON)
set(HDF5_USE_STATIC_LIBRARIES ${REEFSPH_STATIC_HDF5})
find_package(HDF5 REQUIRED COMPONENTS C)
add_link_options(LINKER:--as-needed)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(reefsph_warnings INTERFACE)
target_compile_options(reefsph_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion)
# sqrt need not set errno and floating-point exceptions are not trapped, so
# that loops calling sqrt or selecting between formulas vectorise (neither
# changes a value); no FMA contraction, so that results are the same
# whatever the instruction set.
target_compile_options(reefsph_warnings INTERFACE -fno-math-errno -fno-trapping-math -ffp-contract=off)
if(REEFSPH_NATIVE)
  target_compile_options(reefsph_warnings INTERFACE -march=native)
elseif(REEFSPH_ARCH)
  target_compile_options(reefsph_warnings INTERFACE -march=${REEFSPH_ARCH})
endif()

add_subdirectory(core)
add_subdirectory(parallel)
add_subdirectory(apps)
if(REEFSPH_FUZZ)
  add_subdirectory(fuzz)
endif()

if(REEFSPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(REEFSPH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
