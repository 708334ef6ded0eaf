# The layers (docs/architecture.md): a folder's code includes only its own headers and those of
# the layers below it. Run with -DSRC=<repository root>; fails naming the file and the include.
#   msdm_core (msdm/)                    <- the engine: nothing but itself
#   msdm_reports (reports/)              <- writers: the engine
#   msdm_fem (fem_reference/)            <- the FEM reference: the engine and the writers
#   msdm_runner (runner/)                <- run folders, sweep.csv: the engine and the writers
#   msdm_validation (validation/)        <- the harness: everything above
#   the msdm tool (runner/tools/)        <- runner, writers, engine
set(layers
  "msdm:msdm,support"
  "reports:msdm,msdm_reports"
  "fem_reference:msdm,msdm_reports,msdm_fem"
  "runner:msdm,msdm_reports,msdm_runner"
  "bench:msdm,support")
set(bad "")
set(checked 0)
foreach(layer IN LISTS layers)
  string(REPLACE ":" ";" parts "${layer}")
  list(GET parts 0 folders)
  list(GET parts 1 allowed)
  string(REPLACE "|" ";" folders "${folders}")
  string(REPLACE "," ";" allowed "${allowed}")
  foreach(folder IN LISTS folders)
    file(GLOB_RECURSE files ${SRC}/${folder}/*.cpp ${SRC}/${folder}/*.hpp ${SRC}/${folder}/*.cc
         ${SRC}/${folder}/*.h)
    foreach(f IN LISTS files)
      file(STRINGS ${f} includes REGEX "^#include \"[a-z_]+/")
      math(EXPR checked "${checked} + 1")
      foreach(inc IN LISTS includes)
        string(REGEX REPLACE "^#include \"([a-z_]+)/.*" "\\1" top "${inc}")
        list(FIND allowed "${top}" found)
        if(found EQUAL -1)
          file(RELATIVE_PATH rel ${SRC} ${f})
          string(APPEND bad "\n  ${rel}: ${inc} (${folder} may include: ${allowed})")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()
if(checked LESS 100)
  message(FATAL_ERROR "only ${checked} files found under ${SRC}: wrong SRC?")
endif()
if(bad)
  message(FATAL_ERROR "includes across the layers:${bad}")
endif()
message(STATUS "${checked} files: every include within its layer")
