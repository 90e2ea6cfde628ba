# FindArb: ball arithmetic. Two layouts, chosen by detection:
#   (a) FLINT 2.x with the separate Arb 2.x library: headers <arb.h>, <arf.h>, ... (Debian:
#       straight in /usr/include; elsewhere possibly in include/arb or include/flint-arb),
#       library libflint-arb (Debian) or libarb (upstream).
#   (b) FLINT >= 3, where Arb is part of FLINT: headers <flint/arb.h>, no library of its own.
# Result: Arb_FOUND, Arb_VERSION, Arb_IN_FLINT (TRUE for (b)); imported target Arb::Arb
#   that carries INTERFACE_COMPILE_DEFINITIONS ALGVOR_ARB_IN_FLINT=1 (b) or =0 (a) and links
#   FLINT::FLINT. certify/arb_compat.hpp includes the right headers from that definition.
# Hints: Arb_ROOT (layout (a)), FLINT_ROOT.
include(FindPackageHandleStandardArgs)

if(NOT TARGET FLINT::FLINT)
    find_package(FLINT QUIET)
endif()

set(Arb_IN_FLINT FALSE)
unset(Arb_VERSION)
set(_arb_required_vars)

if(FLINT_FOUND)
    # Decide the layout: FLINT's version first; a header check when the version is unknown.
    if(FLINT_VERSION AND FLINT_VERSION VERSION_GREATER_EQUAL 3)
        set(Arb_IN_FLINT TRUE)
    elseif(NOT FLINT_VERSION AND EXISTS "${FLINT_INCLUDE_DIR}/flint/arb.h")
        set(Arb_IN_FLINT TRUE)
    endif()
endif()

if(FLINT_FOUND AND Arb_IN_FLINT)
    # (b) Arb ships with FLINT; the header must sit beside flint/flint.h.
    if(EXISTS "${FLINT_INCLUDE_DIR}/flint/arb.h")
        set(Arb_INCLUDE_DIR "${FLINT_INCLUDE_DIR}")
        set(Arb_VERSION "${FLINT_VERSION}")
    else()
        set(Arb_INCLUDE_DIR "Arb_INCLUDE_DIR-NOTFOUND")
        if(NOT Arb_FIND_QUIETLY)
            message(STATUS "FindArb: FLINT ${FLINT_VERSION} has no flint/arb.h "
                           "in ${FLINT_INCLUDE_DIR}")
        endif()
    endif()
    list(APPEND _arb_required_vars Arb_INCLUDE_DIR)
elseif(FLINT_FOUND)
    # (a) separate Arb library on top of FLINT 2.x.
    find_path(Arb_INCLUDE_DIR NAMES arb.h PATH_SUFFIXES arb flint-arb
              HINTS "${FLINT_INCLUDE_DIR}")
    find_library(Arb_LIBRARY NAMES flint-arb arb)
    if(Arb_INCLUDE_DIR AND EXISTS "${Arb_INCLUDE_DIR}/arb.h")
        file(STRINGS "${Arb_INCLUDE_DIR}/arb.h" _arb_lines
             REGEX "^#[ \t]*define[ \t]+(__ARB_VERSION(_MINOR|_PATCHLEVEL)?|ARB_VERSION)[ \t]")
        set(_arb_parts)
        foreach(_key __ARB_VERSION __ARB_VERSION_MINOR __ARB_VERSION_PATCHLEVEL)
            foreach(_line IN LISTS _arb_lines)
                if(_line MATCHES "^#[ \t]*define[ \t]+${_key}[ \t]+([0-9]+)")
                    list(APPEND _arb_parts "${CMAKE_MATCH_1}")
                    break()
                endif()
            endforeach()
        endforeach()
        list(LENGTH _arb_parts _arb_nparts)
        if(_arb_nparts EQUAL 3)
            list(JOIN _arb_parts "." Arb_VERSION)
        else()
            foreach(_line IN LISTS _arb_lines)
                if(_line MATCHES "^#[ \t]*define[ \t]+ARB_VERSION[ \t]+\"([0-9]+(\\.[0-9]+)*)")
                    set(Arb_VERSION "${CMAKE_MATCH_1}")
                    break()
                endif()
            endforeach()
        endif()
        unset(_arb_lines)
        unset(_arb_parts)
        unset(_arb_nparts)
    endif()
    list(APPEND _arb_required_vars Arb_LIBRARY Arb_INCLUDE_DIR)
    mark_as_advanced(Arb_INCLUDE_DIR Arb_LIBRARY)
endif()

if(NOT FLINT_FOUND)
    set(Arb_INCLUDE_DIR "Arb_INCLUDE_DIR-NOTFOUND")
    list(APPEND _arb_required_vars Arb_INCLUDE_DIR)
endif()
# The first variable is what "Found Arb: ..." prints; FLINT_FOUND guards both layouts.
find_package_handle_standard_args(Arb
    REQUIRED_VARS ${_arb_required_vars} FLINT_FOUND
    VERSION_VAR Arb_VERSION)
unset(_arb_required_vars)

if(Arb_FOUND AND NOT TARGET Arb::Arb)
    if(Arb_IN_FLINT)
        add_library(Arb::Arb INTERFACE IMPORTED)
        set_target_properties(Arb::Arb PROPERTIES
            INTERFACE_LINK_LIBRARIES FLINT::FLINT
            INTERFACE_COMPILE_DEFINITIONS "ALGVOR_ARB_IN_FLINT=1")
    else()
        add_library(Arb::Arb UNKNOWN IMPORTED)
        set_target_properties(Arb::Arb PROPERTIES
            IMPORTED_LOCATION "${Arb_LIBRARY}"
            INTERFACE_INCLUDE_DIRECTORIES "${Arb_INCLUDE_DIR}"
            INTERFACE_LINK_LIBRARIES FLINT::FLINT
            INTERFACE_COMPILE_DEFINITIONS "ALGVOR_ARB_IN_FLINT=0")
    endif()
endif()
