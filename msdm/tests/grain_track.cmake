# scripts/grain_track.py on a run with a movie (docs/g65.md, "Grains caught in the entry's
# pit"): one row per frame; in the first frame of the first pass the grain sits on the intact
# surface, so the load reference is the original top and the grain's top row is its height
# above it, 3 spacings, and it starts over the specimen's first free column. The absorbing
# layers beside the specimen are not counted as columns. A run without frames is exit 2.
find_program(PYTHON3 python3 REQUIRED)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(WRITE ${OUT}/movie.toml "problem = \"g65\"\nmaterials = \"${SRC}/cases/materials.toml\"
[lattice]\nspacing_m = 100e-6\nmass_scale = 4000.0\n[specimen]\nmaterial = \"Al6061\"
nx = 30\nny = 12\nboundary = \"absorbing\"\n[sand]\ngrains = 1\n[output]\nmovie_pass = 1
frames_per_pass = 10\n")
execute_process(COMMAND ${MSDM} --threads 1 run ${OUT}/movie.toml --out ${OUT}/movie --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "msdm run movie.toml: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/grain_track.py ${OUT}/movie
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
file(GLOB frames ${OUT}/movie/movie/pass1_*.vtu)
list(LENGTH frames nframes)
string(REGEX MATCHALL "\n[0-9]+,[0-9]+,[^\n]*" rows "${table}")
list(LENGTH rows nrows)
string(REGEX MATCH "\n0,9,([0-9.]+),0\\.00,3\\.00,yes\n" first "${table}")
set(centre "${CMAKE_MATCH_1}")
if(NOT rc EQUAL 0 OR NOT nrows EQUAL nframes OR nframes LESS 10 OR NOT first OR centre LESS 2
   OR centre GREATER 3)
  message(FATAL_ERROR "grain_track.py: exit ${rc}, ${nrows} rows for ${nframes} frames, first "
                      "frame '${first}' (centre column ${centre}, asked 2-3)\n${table}${err}")
endif()
file(REMOVE_RECURSE ${OUT}/movie/movie)
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/grain_track.py ${OUT}/movie
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "movie holds no frames")
  message(FATAL_ERROR "grain_track.py without frames: exit ${rc}\n${err}")
endif()
