# src/ - the diagram layer and the `algvor` command line.
#
# algvor::core is the diagram pipeline: scenes, fields, subdivision, meshing, the diagram and
# its input/output. Its sources are scene/ plus whichever of the optional files below exist,
# so that their authors can land them without editing this file. EXISTS is evaluated when
# CMake configures: after adding one of these files, re-run cmake (the directories are
# configure dependencies, which makes the build tools re-run it by themselves).
set(ALGVOR_CORE_SOURCES scene/scene.cpp scene/random.cpp)
set(ALGVOR_CORE_OPTIONAL_SOURCES
    fields/difference.cpp
    fields/field.cpp
    fields/implicit.cpp
    subdivision/subdivision.cpp
    mesh/segments.cpp
    mesh/leaf.cpp
    mesh/faces.cpp
    mesh/degenerate.cpp
    diagram/cells.cpp
    diagram/compute.cpp
    diagram/diagram.cpp
    io/geojson.cpp
    io/svg.cpp
    io/verify.cpp
    io/files.cpp)
foreach(_file IN LISTS ALGVOR_CORE_OPTIONAL_SOURCES)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_file})
        list(APPEND ALGVOR_CORE_SOURCES ${_file})
    endif()
    get_filename_component(_dir ${CMAKE_CURRENT_SOURCE_DIR}/${_file} DIRECTORY)
    if(IS_DIRECTORY ${_dir})
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_dir})
    endif()
endforeach()
unset(_file)
unset(_dir)

algvor_library(NAME algvor_core EXPORT_NAME core
    SOURCES ${ALGVOR_CORE_SOURCES}
    DEPS algvor::certify algvor::algebra nlohmann_json::nlohmann_json
    HEADERS src)
# The side segments' closed-form envelopes and the leaves' closed-form zeros on their sides
# run interval arithmetic under an UpwardRounding guard: compiled as algebra/ is
# (-frounding-math; no contraction, as everywhere: the top-level CMakeLists.txt), these files
# may use the inline operations of algebra/numeric/interval_ops.hpp instead of a call per
# operation.
set_source_files_properties(mesh/segments.cpp mesh/leaf.cpp PROPERTIES
    COMPILE_OPTIONS "-frounding-math")
# The GeoJSON writer states the version in its "algvor" member (FORMATS.md).
target_compile_definitions(algvor_core PRIVATE ALGVOR_VERSION="${PROJECT_VERSION}")

# The command line: diagram, random, verify (FORMATS.md), and the algebra demonstration.
add_executable(algvor cli/main.cpp cli/demo.cpp)
target_link_libraries(algvor PRIVATE algvor::core algvor::certify algvor::algebra)
algvor_use_allocator(algvor)
target_compile_definitions(algvor PRIVATE ALGVOR_VERSION="${PROJECT_VERSION}")
algvor_set_warnings(algvor)
install(TARGETS algvor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
