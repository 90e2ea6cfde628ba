# FindFLINT: the Fast Library for Number Theory (headers <flint/*.h>, library libflint).
#   Result: FLINT_FOUND, FLINT_VERSION ("2.9.0", "3.1.2", ...), FLINT_INCLUDE_DIR (the
#           directory that contains flint/), FLINT_LIBRARY; imported target FLINT::FLINT
#           (links GMP::GMP and MPFR::MPFR).
#   Hints: FLINT_ROOT.
# The version is read from flint/flint.h (__FLINT_VERSION, __FLINT_VERSION_MINOR,
# __FLINT_VERSION_PATCHLEVEL; FLINT_VERSION "x.y.z" as a fallback), which FLINT 2.x and 3.x
# both define. FindArb uses it to tell whether Arb is inside FLINT (>= 3).
include(FindPackageHandleStandardArgs)

if(NOT TARGET GMP::GMP)
    find_package(GMP QUIET)
endif()
if(NOT TARGET MPFR::MPFR)
    find_package(MPFR QUIET)
endif()

find_path(FLINT_INCLUDE_DIR NAMES flint/flint.h)
find_library(FLINT_LIBRARY NAMES flint)

unset(FLINT_VERSION)
if(FLINT_INCLUDE_DIR AND EXISTS "${FLINT_INCLUDE_DIR}/flint/flint.h")
    file(STRINGS "${FLINT_INCLUDE_DIR}/flint/flint.h" _flint_lines
         REGEX "^#[ \t]*define[ \t]+(__FLINT_VERSION(_MINOR|_PATCHLEVEL)?|FLINT_VERSION)[ \t]")
    set(_flint_parts)
    foreach(_key __FLINT_VERSION __FLINT_VERSION_MINOR __FLINT_VERSION_PATCHLEVEL)
        foreach(_line IN LISTS _flint_lines)
            if(_line MATCHES "^#[ \t]*define[ \t]+${_key}[ \t]+([0-9]+)")
                list(APPEND _flint_parts "${CMAKE_MATCH_1}")
                break()
            endif()
        endforeach()
    endforeach()
    list(LENGTH _flint_parts _flint_nparts)
    if(_flint_nparts EQUAL 3)
        list(JOIN _flint_parts "." FLINT_VERSION)
    else()
        foreach(_line IN LISTS _flint_lines)
            if(_line MATCHES "^#[ \t]*define[ \t]+FLINT_VERSION[ \t]+\"([0-9]+(\\.[0-9]+)*)")
                set(FLINT_VERSION "${CMAKE_MATCH_1}")
                break()
            endif()
        endforeach()
    endif()
    unset(_flint_lines)
    unset(_flint_parts)
    unset(_flint_nparts)
endif()

find_package_handle_standard_args(FLINT
    REQUIRED_VARS FLINT_LIBRARY FLINT_INCLUDE_DIR GMP_FOUND MPFR_FOUND
    VERSION_VAR FLINT_VERSION)

if(FLINT_FOUND AND NOT TARGET FLINT::FLINT)
    add_library(FLINT::FLINT UNKNOWN IMPORTED)
    set_target_properties(FLINT::FLINT PROPERTIES
        IMPORTED_LOCATION "${FLINT_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${FLINT_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "MPFR::MPFR;GMP::GMP")
endif()

mark_as_advanced(FLINT_INCLUDE_DIR FLINT_LIBRARY)
