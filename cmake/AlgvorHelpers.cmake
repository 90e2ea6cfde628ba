# Helpers for algvor's sub-directories. Included by the top-level CMakeLists.txt after the
# INTERFACE target `algvor_warnings` is defined.
#
#   algvor_set_warnings(<target>)
#       Links algvor's warning flags (and -Werror under ALGVOR_WERROR) PRIVATE into <target>.
#       Use it for executables that are not made with algvor_library / algvor_add_test.
#
#   algvor_use_allocator(<target>)
#       The executable <target> runs on ALGVOR_ALLOCATOR (top-level CMakeLists.txt): with
#       jemalloc it links it and compiles in its settings (src/cli/allocator.cpp).
#
#   algvor_install_headers(<dir>)
#       <dir> is relative to the source root (e.g. `algebra`). Installs every *.hpp under it
#       to ${CMAKE_INSTALL_INCLUDEDIR}/algvor/<dir>/..., keeping sub-folders, so that the
#       installed tree supports the same `#include "algebra/bernstein/patch.hpp"` spelling.
#
#   algvor_library(NAME <target> EXPORT_NAME <n>
#                  SOURCES <src>... [DEPS <public dep>...] [PRIVATE_DEPS <dep>...]
#                  [HEADERS <dir>])
#       Static library <target> with alias algvor::<n> and EXPORT_NAME <n>; public include
#       root = source root (build) / include/algvor (install); C++20 as a usage requirement;
#       algvor warnings PRIVATE; DEPS linked PUBLIC, PRIVATE_DEPS PRIVATE; installed into
#       the export set `algvorTargets`. Without SOURCES it is an INTERFACE (header-only)
#       library. HEADERS <dir> is a shortcut for algvor_install_headers(<dir>).
#       Any imported target in DEPS/PRIVATE_DEPS must also be found by
#       cmake/algvorConfig.cmake.in (find_dependency), or consumers cannot use the export.

include_guard(GLOBAL)
include(GNUInstallDirs)

function(algvor_set_warnings target)
    get_target_property(_type ${target} TYPE)
    if(_type STREQUAL "INTERFACE_LIBRARY")
        return()
    endif()
    # BUILD_INTERFACE: for static libraries a PRIVATE link still shows up as $<LINK_ONLY:...>
    # in the exported interface; algvor_warnings must not be part of the export.
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:algvor_warnings>)
endfunction()

function(algvor_use_allocator target)
    if(ALGVOR_ALLOCATOR STREQUAL "jemalloc")
        # The source itself, not a library: nothing refers to `malloc_conf`, so an archive
        # member defining it would be left out by the linker.
        target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/allocator.cpp)
        target_link_libraries(${target} PRIVATE Jemalloc::Jemalloc)
    endif()
endfunction()

function(algvor_install_headers dir)
    set(_root "${PROJECT_SOURCE_DIR}/${dir}")
    if(NOT IS_DIRECTORY "${_root}")
        message(FATAL_ERROR "algvor_install_headers: ${_root} is not a directory")
    endif()
    file(GLOB_RECURSE _headers CONFIGURE_DEPENDS RELATIVE "${_root}" "${_root}/*.hpp")
    foreach(_h IN LISTS _headers)
        get_filename_component(_sub "${_h}" DIRECTORY)
        set(_dest "${CMAKE_INSTALL_INCLUDEDIR}/algvor/${dir}")
        if(_sub)
            string(APPEND _dest "/${_sub}")
        endif()
        install(FILES "${_root}/${_h}" DESTINATION "${_dest}")
    endforeach()
endfunction()

function(algvor_library)
    cmake_parse_arguments(PARSE_ARGV 0 ARG "" "NAME;EXPORT_NAME;HEADERS"
                          "SOURCES;DEPS;PRIVATE_DEPS")
    if(ARG_UNPARSED_ARGUMENTS)
        message(FATAL_ERROR "algvor_library: unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
    endif()
    if(NOT ARG_NAME OR NOT ARG_EXPORT_NAME)
        message(FATAL_ERROR "algvor_library: NAME and EXPORT_NAME are required")
    endif()

    if(ARG_SOURCES)
        add_library(${ARG_NAME} STATIC ${ARG_SOURCES})
        set(_pub PUBLIC)
        target_link_libraries(${ARG_NAME} PRIVATE ${ARG_PRIVATE_DEPS})
        algvor_set_warnings(${ARG_NAME})
    else()
        add_library(${ARG_NAME} INTERFACE)
        set(_pub INTERFACE)
        if(ARG_PRIVATE_DEPS)
            message(FATAL_ERROR "algvor_library(${ARG_NAME}): PRIVATE_DEPS without SOURCES")
        endif()
    endif()
    add_library(algvor::${ARG_EXPORT_NAME} ALIAS ${ARG_NAME})
    set_target_properties(${ARG_NAME} PROPERTIES EXPORT_NAME ${ARG_EXPORT_NAME})

    target_include_directories(${ARG_NAME} ${_pub}
        $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/algvor>)
    target_compile_features(${ARG_NAME} ${_pub} cxx_std_20)
    target_link_libraries(${ARG_NAME} ${_pub} ${ARG_DEPS})

    install(TARGETS ${ARG_NAME}
        EXPORT algvorTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

    if(ARG_HEADERS)
        algvor_install_headers(${ARG_HEADERS})
    endif()
endfunction()
