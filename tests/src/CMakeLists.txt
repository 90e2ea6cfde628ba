# Tests of algvor::core (src/): every tests/src/<name>_test.cpp is the ctest src.<name>_test,
# label `src`, linked to algvor::core. The glob lets the authors of the pipeline's parts add
# their tests without editing this file (CONFIGURE_DEPENDS re-runs CMake when one appears).
#
# cli_test.cpp is the exception: it runs the real `algvor` binary, named by ALGVOR_EXE, and
# compiles its [pipeline] cases (ALGVOR_TEST_PIPELINE) only once src/diagram/compute.cpp
# exists.
file(GLOB _algvor_src_tests CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(SORT _algvor_src_tests)
foreach(_file IN LISTS _algvor_src_tests)
    get_filename_component(_test ${_file} NAME_WE)
    algvor_add_test(NAME src.${_test}
        SOURCES ${_file}
        LABELS src
        DEPS algvor::core)
    if(_test STREQUAL "cli_test")
        add_dependencies(src.cli_test algvor)
        target_compile_definitions(src.cli_test PRIVATE ALGVOR_EXE="$<TARGET_FILE:algvor>")
        if(EXISTS ${PROJECT_SOURCE_DIR}/src/diagram/compute.cpp)
            target_compile_definitions(src.cli_test PRIVATE ALGVOR_TEST_PIPELINE)
        endif()
    endif()
endforeach()
unset(_algvor_src_tests)
unset(_file)
unset(_test)
