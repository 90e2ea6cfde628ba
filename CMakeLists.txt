# algvor: certified Voronoi diagrams of algebraic distance fields via Bernstein patches.
#
# Layout: algebra/ -> certify/ -> src/ (libraries algvor::algebra, algvor::certify,
# algvor::core), tests/ (Catch2), experiments/ (google-benchmark and reproduction runs).
# Helpers for sub-directories live in cmake/AlgvorHelpers.cmake (algvor_library,
# algvor_install_headers, algvor_set_warnings); tests/CMakeLists.txt adds algvor_add_test.
cmake_minimum_required(VERSION 3.25)
project(algvor VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------------------------
# Options
option(ALGVOR_WERROR "Treat compiler warnings as errors" OFF)
option(ALGVOR_BUILD_TESTS "Build the Catch2 tests" ON)
option(ALGVOR_BUILD_EXPERIMENTS "Build the experiments and benchmarks" ON)
option(ALGVOR_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(ALGVOR_BUILD_CORE "Build src/: the diagram pipeline (algvor::core) and the algvor command line" ON)
option(ALGVOR_CORE_SMOKE_TESTS
    "Of src/'s tests build only the sanitizer job's few (tests/sanitize): some of tests/src and the command line on small scenes, not all of tests/src and tests/pipeline"
    OFF)
set(ALGVOR_ALLOCATOR "jemalloc" CACHE STRING
    "Allocator of the executables (algvor, experiments): jemalloc or system")
set_property(CACHE ALGVOR_ALLOCATOR PROPERTY STRINGS jemalloc system)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No contraction of a*b+c into fused multiply-adds anywhere: GCC and Clang contract across
# expressions in C++ (even under -std=c++20) where the target has FMA (-march builds), which
# would change the subdivision's patches, the certified enclosures, the cells' areas and the
# random scenes by target. Every target of the project is compiled alike, so the output is the
# same bits wherever it is built.
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>)

get_property(_algvor_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(NOT _algvor_multi_config AND NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
    message(STATUS "algvor: no CMAKE_BUILD_TYPE given, using Release")
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---------------------------------------------------------------------------------------------
# Warnings: an INTERFACE target that algvor's own targets link PRIVATE (through
# algvor_set_warnings / algvor_library / algvor_add_test), so they never leak to consumers.
add_library(algvor_warnings INTERFACE)
target_compile_options(algvor_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    $<$<BOOL:${ALGVOR_WERROR}>:-Werror>)
# GCC 12 (Debian bookworm's compiler) reports a bogus -Wrestrict overlap inside libstdc++ for
# `"literal" + std::string&&` at -O2/-O3 (GCC bug 105329). Keep it visible but not fatal.
set(_algvor_gcc12 "$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_GREATER_EQUAL:$<CXX_COMPILER_VERSION>,12>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>")
target_compile_options(algvor_warnings INTERFACE
    $<$<AND:$<BOOL:${ALGVOR_WERROR}>,${_algvor_gcc12}>:-Wno-error=restrict>)

# Sanitizers apply to every target of the build (libraries, tests, experiments) so that
# instrumented and uninstrumented C++ code are never mixed.
set(ALGVOR_SANITIZER_FLAGS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
if(ALGVOR_SANITIZE)
    add_compile_options(${ALGVOR_SANITIZER_FLAGS})
    add_link_options(${ALGVOR_SANITIZER_FLAGS})
    list(JOIN ALGVOR_SANITIZER_FLAGS " " _algvor_san)
    message(STATUS "algvor: compiling and linking with ${_algvor_san}")
endif()

include(AlgvorHelpers)

# ---------------------------------------------------------------------------------------------
# Dependencies
find_package(GMP REQUIRED)
find_package(MPFR REQUIRED)
find_package(FLINT REQUIRED)
find_package(Arb REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
message(STATUS "algvor: FLINT ${FLINT_VERSION}, Arb ${Arb_VERSION} "
               "(Arb inside FLINT: ${Arb_IN_FLINT})")
# The executables run on jemalloc with huge pages (src/cli/allocator.cpp says why and what
# it measured); the libraries leave the allocator to the program that links them. Under the
# sanitizers the system's: ASan brings its own allocator.
if(ALGVOR_SANITIZE AND ALGVOR_ALLOCATOR STREQUAL "jemalloc")
    set(ALGVOR_ALLOCATOR "system")
endif()
if(ALGVOR_ALLOCATOR STREQUAL "jemalloc")
    find_package(Jemalloc)
    if(NOT Jemalloc_FOUND)
        message(FATAL_ERROR "algvor: jemalloc not found: install libjemalloc-dev "
                            "(scripts/install-deps.sh), or configure with -DALGVOR_ALLOCATOR=system")
    endif()
elseif(NOT ALGVOR_ALLOCATOR STREQUAL "system")
    message(FATAL_ERROR "algvor: ALGVOR_ALLOCATOR is '${ALGVOR_ALLOCATOR}': jemalloc or system")
endif()
message(STATUS "algvor: executables' allocator: ${ALGVOR_ALLOCATOR}")

# ---------------------------------------------------------------------------------------------
# Libraries, in dependency order: src -> certify -> algebra.
add_subdirectory(algebra)
add_subdirectory(certify)
if(ALGVOR_BUILD_CORE)
    add_subdirectory(src)
endif()

if(ALGVOR_BUILD_TESTS)
    enable_testing()
    find_package(Catch2 2 REQUIRED)
    add_subdirectory(tests)
endif()

if(ALGVOR_BUILD_EXPERIMENTS)
    find_package(benchmark REQUIRED)
    add_subdirectory(experiments)
endif()

# ---------------------------------------------------------------------------------------------
# Install / export: find_package(algvor) gives algvor::algebra, algvor::certify, algvor::core.
set(ALGVOR_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/algvor"
    CACHE STRING "Where algvorConfig.cmake and the find modules are installed")

install(EXPORT algvorTargets
    NAMESPACE algvor::
    FILE algvorTargets.cmake
    DESTINATION "${ALGVOR_INSTALL_CMAKEDIR}")

configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/algvorConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/algvorConfig.cmake"
    INSTALL_DESTINATION "${ALGVOR_INSTALL_CMAKEDIR}")
write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/algvorConfigVersion.cmake"
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMinorVersion)

install(FILES
    "${PROJECT_BINARY_DIR}/algvorConfig.cmake"
    "${PROJECT_BINARY_DIR}/algvorConfigVersion.cmake"
    "${PROJECT_SOURCE_DIR}/cmake/FindGMP.cmake"
    "${PROJECT_SOURCE_DIR}/cmake/FindMPFR.cmake"
    "${PROJECT_SOURCE_DIR}/cmake/FindFLINT.cmake"
    "${PROJECT_SOURCE_DIR}/cmake/FindArb.cmake"
    DESTINATION "${ALGVOR_INSTALL_CMAKEDIR}")
