# One scene through the command line (tests/sanitize/CMakeLists.txt, algvor_sanitize_scene):
# `algvor random` (TYPE, N, SEED) unless SCENE names a file, then `algvor diagram` and
# `algvor verify --samples 2000`; each must exit 0 (a sanitizer's report ends the process with
# a nonzero status), and the GeoJSON must contain EXPECT where given.
set(_scene ${WORK_DIR}/${NAME}.json)
set(_out ${WORK_DIR}/${NAME}.geojson)
file(REMOVE ${_out})

function(run what)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _o ERROR_VARIABLE _e)
    if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "${what} failed (${_rc}): ${ARGN}\n${_o}\n${_e}")
    endif()
    message(STATUS "${what}: ${_o}")
endfunction()

if(SCENE)
    set(_scene ${SCENE})
else()
    run("algvor random" ${ALGVOR_EXE} random --type ${TYPE} --n ${N} --seed ${SEED} -o ${_scene})
endif()
run("algvor diagram" ${ALGVOR_EXE} diagram ${_scene} -o ${_out} --quiet)
run("algvor verify" ${ALGVOR_EXE} verify ${_scene} ${_out} --samples 2000)
if(EXPECT)
    file(READ ${_out} _geojson)
    string(FIND "${_geojson}" "${EXPECT}" _at)
    if(_at LESS 0)
        message(FATAL_ERROR "${_out} does not contain ${EXPECT}")
    endif()
endif()
