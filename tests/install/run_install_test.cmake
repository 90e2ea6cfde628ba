# cmake -P script run by the ctest `install.find_package`:
#   1. cmake --install <build> --prefix <build>/install-test
#   2. configure tests/install into <build>/install-consumer with CMAKE_PREFIX_PATH=<prefix>
#   3. build it, 4. run the consumer. Any nonzero step fails the test.
# Inputs (-D): ALGVOR_BINARY_DIR, ALGVOR_CONSUMER_SOURCE_DIR, ALGVOR_CONFIG,
#              ALGVOR_CXX_COMPILER, ALGVOR_GENERATOR, ALGVOR_SANITIZE, ALGVOR_SANITIZER_FLAGS,
#              optional ALGVOR_FWD_<var> (dependency hints of the main build, `|` for `;`).
cmake_minimum_required(VERSION 3.25)

foreach(_var ALGVOR_BINARY_DIR ALGVOR_CONSUMER_SOURCE_DIR)
    if(NOT DEFINED ${_var})
        message(FATAL_ERROR "run_install_test.cmake: -D${_var}=... is required")
    endif()
endforeach()

set(_prefix "${ALGVOR_BINARY_DIR}/install-test")
set(_consumer "${ALGVOR_BINARY_DIR}/install-consumer")
set(_config "${ALGVOR_CONFIG}")
if(NOT _config)
    set(_config Release)
endif()

function(_algvor_step what)
    message(STATUS "install test: ${what}: ${ARGN}")
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "install test: ${what} failed (${_rc})")
    endif()
endfunction()

file(REMOVE_RECURSE "${_prefix}" "${_consumer}")

_algvor_step("install" "${CMAKE_COMMAND}" --install "${ALGVOR_BINARY_DIR}"
             --prefix "${_prefix}" --config "${_config}")

# Dependency hints of the main build reach the consumer through the environment (CMake
# reads CMAKE_PREFIX_PATH and <Package>_ROOT from there too, `:`-separated), which keeps
# multi-path values out of the `;`-list argument handling below.
foreach(_var CMAKE_PREFIX_PATH GMP_ROOT MPFR_ROOT FLINT_ROOT Arb_ROOT nlohmann_json_ROOT)
    if(DEFINED ALGVOR_FWD_${_var})
        string(REPLACE "|" ":" _value "${ALGVOR_FWD_${_var}}")
        if(DEFINED ENV{${_var}} AND NOT "$ENV{${_var}}" STREQUAL "")
            string(APPEND _value ":$ENV{${_var}}")
        endif()
        set(ENV{${_var}} "${_value}")
        message(STATUS "install test: ${_var}=${_value} (environment)")
    endif()
endforeach()

set(_configure_args
    -S "${ALGVOR_CONSUMER_SOURCE_DIR}" -B "${_consumer}"
    "-DCMAKE_PREFIX_PATH=${_prefix}"
    "-DCMAKE_BUILD_TYPE=${_config}"
    "-DALGVOR_EXPECTED_PREFIX=${_prefix}")
if(ALGVOR_GENERATOR)
    list(APPEND _configure_args -G "${ALGVOR_GENERATOR}")
endif()
if(ALGVOR_CXX_COMPILER)
    list(APPEND _configure_args "-DCMAKE_CXX_COMPILER=${ALGVOR_CXX_COMPILER}")
endif()
if(ALGVOR_SANITIZE)
    # The installed static libraries are instrumented: the consumer must link the runtimes.
    list(JOIN ALGVOR_SANITIZER_FLAGS " " _san)
    list(APPEND _configure_args "-DCMAKE_CXX_FLAGS=${_san}" "-DCMAKE_EXE_LINKER_FLAGS=${_san}")
endif()

_algvor_step("configure consumer" "${CMAKE_COMMAND}" ${_configure_args})
_algvor_step("build consumer" "${CMAKE_COMMAND}" --build "${_consumer}" --config "${_config}")
_algvor_step("run consumer" "${_consumer}/bin/algvor_consumer")
message(STATUS "install test: passed")
