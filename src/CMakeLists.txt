# src/ - the diagram layer and the `algvor` command line. For now the command line offers the
# algebra demonstration (`algvor demo`); the diagram pipeline joins here as algvor::core.
add_executable(algvor cli/main.cpp cli/demo.cpp)
target_link_libraries(algvor PRIVATE algvor::certify algvor::algebra)
target_compile_definitions(algvor PRIVATE ALGVOR_VERSION="${PROJECT_VERSION}")
algvor_set_warnings(algvor)
install(TARGETS algvor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
