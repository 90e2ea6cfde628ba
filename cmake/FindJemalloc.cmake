# FindJemalloc: the jemalloc memory allocator (Debian's libjemalloc-dev, unprefixed: linking it
# replaces malloc/free of the whole program).
#   Result: Jemalloc_FOUND, Jemalloc_LIBRARY; target Jemalloc::Jemalloc.
#   Hints: Jemalloc_ROOT.
include(FindPackageHandleStandardArgs)

find_library(Jemalloc_LIBRARY NAMES jemalloc)

find_package_handle_standard_args(Jemalloc REQUIRED_VARS Jemalloc_LIBRARY)

if(Jemalloc_FOUND AND NOT TARGET Jemalloc::Jemalloc)
    add_library(Jemalloc::Jemalloc UNKNOWN IMPORTED)
    set_target_properties(Jemalloc::Jemalloc PROPERTIES IMPORTED_LOCATION "${Jemalloc_LIBRARY}")
endif()

mark_as_advanced(Jemalloc_LIBRARY)
