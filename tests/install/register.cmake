# Included from tests/CMakeLists.txt: registers the ctest `install.find_package` (label
# `install`), which installs this build tree and builds a consumer project against it.

# Where the dependencies were found is forwarded to the consumer (`;` travels as `|`).
set(_algvor_install_test_hints)
foreach(_var CMAKE_PREFIX_PATH GMP_ROOT MPFR_ROOT FLINT_ROOT Arb_ROOT nlohmann_json_ROOT)
    if(DEFINED ${_var} AND NOT "${${_var}}" STREQUAL "")
        string(REPLACE ";" "|" _value "${${_var}}")
        list(APPEND _algvor_install_test_hints "-DALGVOR_FWD_${_var}=${_value}")
    endif()
endforeach()

add_test(NAME install.find_package
    COMMAND ${CMAKE_COMMAND}
        -DALGVOR_BINARY_DIR=${PROJECT_BINARY_DIR}
        -DALGVOR_CONSUMER_SOURCE_DIR=${CMAKE_CURRENT_LIST_DIR}
        -DALGVOR_CONFIG=$<CONFIG>
        -DALGVOR_CXX_COMPILER=${CMAKE_CXX_COMPILER}
        -DALGVOR_GENERATOR=${CMAKE_GENERATOR}
        -DALGVOR_SANITIZE=${ALGVOR_SANITIZE}
        "-DALGVOR_SANITIZER_FLAGS=${ALGVOR_SANITIZER_FLAGS}"
        ${_algvor_install_test_hints}
        -P ${CMAKE_CURRENT_LIST_DIR}/run_install_test.cmake)
set_tests_properties(install.find_package PROPERTIES
    LABELS install
    TIMEOUT 900
    # Builds and installs into the build tree: keep it apart from tests running in parallel.
    RUN_SERIAL TRUE)
unset(_algvor_install_test_hints)
