# FindMPFR: multiple-precision floating point with correct rounding (needs GMP).
#   Result: MPFR_FOUND, MPFR_VERSION, MPFR_INCLUDE_DIR, MPFR_LIBRARY; target MPFR::MPFR.
#   Hints: MPFR_ROOT.
include(FindPackageHandleStandardArgs)

if(NOT TARGET GMP::GMP)
    find_package(GMP QUIET)
endif()

find_path(MPFR_INCLUDE_DIR NAMES mpfr.h)
find_library(MPFR_LIBRARY NAMES mpfr)

if(MPFR_INCLUDE_DIR AND EXISTS "${MPFR_INCLUDE_DIR}/mpfr.h")
    file(STRINGS "${MPFR_INCLUDE_DIR}/mpfr.h" _mpfr_line
         REGEX "^#define[ \t]+MPFR_VERSION_STRING[ \t]+\"[^\"]*\"")
    if(_mpfr_line MATCHES "\"([0-9]+(\\.[0-9]+)*)")
        set(MPFR_VERSION "${CMAKE_MATCH_1}")
    endif()
    unset(_mpfr_line)
endif()

find_package_handle_standard_args(MPFR
    REQUIRED_VARS MPFR_LIBRARY MPFR_INCLUDE_DIR GMP_FOUND
    VERSION_VAR MPFR_VERSION)

if(MPFR_FOUND AND NOT TARGET MPFR::MPFR)
    add_library(MPFR::MPFR UNKNOWN IMPORTED)
    set_target_properties(MPFR::MPFR PROPERTIES
        IMPORTED_LOCATION "${MPFR_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${MPFR_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES GMP::GMP)
endif()

mark_as_advanced(MPFR_INCLUDE_DIR MPFR_LIBRARY)
