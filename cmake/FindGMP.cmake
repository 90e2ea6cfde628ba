# FindGMP: the GNU multiple precision library.
#   Result: GMP_FOUND, GMP_VERSION, GMP_INCLUDE_DIR, GMP_LIBRARY; imported target GMP::GMP.
#   Hints: GMP_ROOT (CMake's <Package>_ROOT).
include(FindPackageHandleStandardArgs)

find_path(GMP_INCLUDE_DIR NAMES gmp.h)
find_library(GMP_LIBRARY NAMES gmp)

if(GMP_INCLUDE_DIR AND EXISTS "${GMP_INCLUDE_DIR}/gmp.h")
    file(STRINGS "${GMP_INCLUDE_DIR}/gmp.h" _gmp_lines
         REGEX "^#define[ \t]+__GNU_MP_VERSION(_MINOR|_PATCHLEVEL)?[ \t]+[0-9]+")
    set(_gmp_parts)
    foreach(_key __GNU_MP_VERSION __GNU_MP_VERSION_MINOR __GNU_MP_VERSION_PATCHLEVEL)
        foreach(_line IN LISTS _gmp_lines)
            if(_line MATCHES "^#define[ \t]+${_key}[ \t]+([0-9]+)")
                list(APPEND _gmp_parts "${CMAKE_MATCH_1}")
                break()
            endif()
        endforeach()
    endforeach()
    list(JOIN _gmp_parts "." GMP_VERSION)
    unset(_gmp_lines)
    unset(_gmp_parts)
endif()

find_package_handle_standard_args(GMP
    REQUIRED_VARS GMP_LIBRARY GMP_INCLUDE_DIR
    VERSION_VAR GMP_VERSION)

if(GMP_FOUND AND NOT TARGET GMP::GMP)
    add_library(GMP::GMP UNKNOWN IMPORTED)
    set_target_properties(GMP::GMP PROPERTIES
        IMPORTED_LOCATION "${GMP_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${GMP_INCLUDE_DIR}")
endif()

mark_as_advanced(GMP_INCLUDE_DIR GMP_LIBRARY)
