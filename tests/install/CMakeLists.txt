# A downstream project that uses an installed algvor (see run_install_test.cmake).
cmake_minimum_required(VERSION 3.25)
project(algvor_consumer LANGUAGES CXX)

find_package(algvor REQUIRED)
message(STATUS "algvor_consumer: algvor ${algvor_VERSION} from ${algvor_DIR}")

# Make sure the freshly installed copy was found, not some other algvor on the system.
if(ALGVOR_EXPECTED_PREFIX)
    file(REAL_PATH "${algvor_DIR}" _found)
    file(REAL_PATH "${ALGVOR_EXPECTED_PREFIX}" _expected)
    string(FIND "${_found}" "${_expected}/" _pos)
    if(NOT _pos EQUAL 0)
        message(FATAL_ERROR "algvor found at ${_found}, expected under ${_expected}")
    endif()
endif()

foreach(_target algvor::algebra algvor::certify)
    if(NOT TARGET ${_target})
        message(FATAL_ERROR "find_package(algvor) did not provide ${_target}")
    endif()
endforeach()

add_executable(algvor_consumer consumer.cpp)
target_link_libraries(algvor_consumer PRIVATE algvor::certify algvor::algebra)
# One output directory for every configuration, so the script knows where to run it.
set_target_properties(algvor_consumer PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin$<0:>")
