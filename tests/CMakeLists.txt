# algvor tests (Catch2 2.x).
#
#   algvor_add_test(NAME <name> SOURCES <src>... [LABELS <label>...] [DEPS <target>...]
#                   [TIMEOUT <seconds>])
#       Builds executable <name> (also the target name, so it must be a valid target name,
#       e.g. `algebra.split_test`) from SOURCES with the shared Catch2 main, links DEPS and
#       algvor's warnings, and registers the ctest <name>:
#           <exe> --rng-seed 20261213 --order rand -r compact
#       with the LABELS property (the asan preset runs the labels `algebra`, `certify` and
#       `sanitize`).
#       The compile definition ALGVOR_SOURCE_DIR="<repo root>" lets tests find data files;
#       the test runs in the current binary directory.

add_library(algvor_catch_main STATIC catch_main.cpp)
target_link_libraries(algvor_catch_main PUBLIC Catch2::Catch2)

set(ALGVOR_TEST_RNG_SEED 20261213 CACHE STRING "Catch2 --rng-seed for every algvor test")

function(algvor_add_test)
    cmake_parse_arguments(PARSE_ARGV 0 ARG "" "NAME;TIMEOUT" "SOURCES;LABELS;DEPS")
    if(ARG_UNPARSED_ARGUMENTS)
        message(FATAL_ERROR "algvor_add_test: unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
    endif()
    if(NOT ARG_NAME OR NOT ARG_SOURCES)
        message(FATAL_ERROR "algvor_add_test: NAME and SOURCES are required")
    endif()

    add_executable(${ARG_NAME} ${ARG_SOURCES})
    target_link_libraries(${ARG_NAME} PRIVATE algvor_catch_main Catch2::Catch2 ${ARG_DEPS})
    target_compile_definitions(${ARG_NAME} PRIVATE
        ALGVOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    algvor_set_warnings(${ARG_NAME})

    add_test(NAME ${ARG_NAME}
             COMMAND ${ARG_NAME} --rng-seed ${ALGVOR_TEST_RNG_SEED} --order rand -r compact)
    if(ARG_LABELS)
        set_tests_properties(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}")
    endif()
    if(ARG_TIMEOUT)
        set_tests_properties(${ARG_NAME} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
    endif()
endfunction()

include(install/register.cmake)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/algebra/CMakeLists.txt)
    add_subdirectory(algebra)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/certify/CMakeLists.txt)
    add_subdirectory(certify)
endif()
# The sanitizer job (preset debug-asan): of the core's tests only the few in sanitize/ (label
# `sanitize`), which fit CI's time under ASan at -O0.
if(ALGVOR_BUILD_CORE AND ALGVOR_CORE_SMOKE_TESTS)
    add_subdirectory(sanitize)
else()
    if(ALGVOR_BUILD_CORE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt)
        add_subdirectory(src)
    endif()
    if(ALGVOR_BUILD_CORE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/CMakeLists.txt)
        add_subdirectory(pipeline)
    endif()
    # The reproduction harness's quick mode (needs the experiments: table1 and figures).
    if(ALGVOR_BUILD_CORE AND ALGVOR_BUILD_EXPERIMENTS AND
       EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/experiments/CMakeLists.txt)
        add_subdirectory(experiments)
    endif()
endif()
