# Every command in a code block of the README and the docs, run as written (issue 16) on a
# reduced copy of the inputs: each must exit 0 and, where it names an --out folder, leave a
# report there (summary.json or .md; a sweep's sweep.csv, the ladder's ladder.md, figures.md). The copy keeps the repository's relative paths
# (cases/, validation/) with rubber-wheel cases cut down (one grain, 31 x 15 sites but for the
# thesis preset, whose contact width needs its specimen, loads, speeds, seeds and dt factors
# swept over their first two values), the ladder as its CI version on its first two rungs (the replica's set-up cannot be
# reduced) and the wear gates cut to one goal (their recorded values do not apply to reduced
# runs; the gates are tested by the suites' own tests). `make` targets are not run here: `make test` is this test
# suite, `make demo` is `msdm-validate suite` plus `msdm-validate wear` (both run below), the
# others are the opt-in heavy runs. A command added to a doc is picked up without editing this.
# Invoked by ctest with -DSRC=<source dir> -DBUILD=<build dir> -DOUT=<scratch> -DLAUNCH=<xvfb>.
file(REMOVE_RECURSE ${OUT})
# The reduced inputs; each doc's commands run in their own copy of it (a doc's commands run in
# order, e.g. a run then its --resume, but two docs may name the same --out folder).
set(W ${OUT}/inputs)
file(MAKE_DIRECTORY ${W}/validation)
file(COPY ${SRC}/cases DESTINATION ${W})
file(GLOB tomls ${SRC}/validation/*.toml)
file(COPY ${tomls} DESTINATION ${W}/validation)
# ladder.toml becomes the CI ladder's reduction of its first two rungs (the replica as printed
# and with Q1 global, the cheapest): the command is what is tested here; every rung of the CI
# ladder runs in the validation_ladder test. The full ladder is kept under another name as the
# base.
file(COPY_FILE ${SRC}/validation/ladder.toml ${W}/validation/ladder_full.toml)
file(READ ${SRC}/validation/ladder_ci.toml text)
string(REPLACE "base = \"ladder.toml\"" "base = \"ladder_full.toml\"" text "${text}")
string(APPEND text "
[[rung]]
name = \"replica, literal\"
case = \"../cases/g65/thesis_code_ch3.toml\"
why = \"The thesis's program as printed.\"

[[rung]]
name = \"Q1 global\"
set = { \"thesis_code.Q1\" = \"global\" }
why = \"Every particle touches the specimen.\"
")
file(WRITE ${W}/validation/ladder.toml "${text}")
# The wear gates' recorded values do not apply to reduced runs: keep only each file's first
# gate, a goal (unmet goals do not fail), so the gate machinery still runs. The strain suite's
# inputs are not reduced and keep their gates.
foreach(g wear_gates wear_gates_robust)
  file(READ ${SRC}/validation/${g}.toml text)
  string(FIND "${text}" "[[gate]]" first)
  string(SUBSTRING "${text}" ${first} -1 rest)
  string(SUBSTRING "${rest}" 8 -1 after_first)
  string(FIND "${after_first}" "[[gate]]" second)
  if(second GREATER -1)
    math(EXPR len "${second} + 8")
    string(SUBSTRING "${rest}" 0 ${len} rest)
  endif()
  if(NOT rest MATCHES "kind = \"goal\"")
    message(FATAL_ERROR "${g}.toml: its first gate is not a goal; update doc_commands.cmake")
  endif()
  file(WRITE ${W}/validation/${g}.toml "# reduced for the docs' commands test\n${rest}")
endforeach()

# A suite's entry variant must leave a grain its path on the reduced 31-site specimens.
file(GLOB wear_suites ${W}/validation/wear_suite*.toml)
foreach(f IN LISTS wear_suites)
  file(READ ${f} text)
  string(REGEX REPLACE "\nentry_spread_spacings *= *[0-9.]+" "\nentry_spread_spacings = 10" text
                       "${text}")
  file(WRITE ${f} "${text}")
endforeach()

# Reduce the rubber-wheel cases (not cases/g65/ci/, already small, nor the replica's, nor the
# strain suite's wheel snapshot: its inputs are not reduced).
file(GLOB g65_cases ${W}/cases/g65/*.toml ${W}/cases/g65/final/*.toml)
foreach(f IN LISTS g65_cases)
  if(f MATCHES "/snapshot_[^/]*$")
    continue()
  endif()
  file(STRINGS ${f} lines)
  set(text "")
  set(section "")
  # The thesis preset's contact is as wide as its relative load says: keep its specimen.
  set(keep_size OFF)
  if(lines MATCHES "preset *= *\"thesis\"")
    set(keep_size ON)
  endif()
  foreach(l IN LISTS lines)
    if(l MATCHES "^\\[([A-Za-z0-9_]+)\\]")
      set(section ${CMAKE_MATCH_1})
    endif()
    if(l MATCHES "^preset *= *\"thesis_code\"")
      set(section replica)
    endif()
    if(NOT section STREQUAL "replica")
      string(REGEX REPLACE "^grains *= *[0-9]+" "grains = 1" l "${l}")
      if(NOT keep_size)
        string(REGEX REPLACE "^nx *= *[0-9]+" "nx = 31" l "${l}")
        string(REGEX REPLACE "^ny *= *[0-9]+" "ny = 15" l "${l}")
      endif()
    endif()
    if(section STREQUAL "sweep")
      # Along-axis values only: materials and fractions name the claims' series.
      string(REGEX REPLACE
             "^(load_N|speed_m_s|relative_load|seed|dt_factor|mass_scale) *= *\\[([^],]+), *([^],]+)[],].*"
             "\\1 = [\\2, \\3]" l "${l}")
    endif()
    string(APPEND text "${l}\n")
  endforeach()
  file(WRITE ${f} "${text}")
endforeach()

# Collect the commands: lines in ``` blocks that start with a tool path, mpirun, xvfb-run or
# make; a trailing backslash continues a line; a " #" starts a comment.
set(docs ${SRC}/README.md ${SRC}/fem_reference/README.md ${SRC}/bench/README.md
         ${SRC}/cases/README.md)
file(GLOB more_docs ${SRC}/docs/*.md)
list(APPEND docs ${more_docs})
set(commands "")
foreach(doc IN LISTS docs)
  if(NOT EXISTS ${doc})
    continue()
  endif()
  # One list element per line, whatever the line holds: CMake lists split on ';' and treat
  # brackets specially, so both are masked first; a trailing backslash joins the next line.
  file(READ ${doc} text)
  string(REPLACE ";" "<semicolon>" text "${text}")
  string(REPLACE "[" "<lbracket>" text "${text}")
  string(REPLACE "]" "<rbracket>" text "${text}")
  string(REPLACE "\\\n" " " text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  file(RELATIVE_PATH doc_name ${SRC} ${doc})
  set(in_block OFF)
  foreach(l IN LISTS lines)
    string(REPLACE "<semicolon>" ";" l "${l}")
    string(REPLACE "<lbracket>" "[" l "${l}")
    string(REPLACE "<rbracket>" "]" l "${l}")
    if(l MATCHES "^```")
      if(in_block)
        set(in_block OFF)
      else()
        set(in_block ON)
      endif()
      continue()
    endif()
    if(NOT in_block OR NOT l MATCHES "^(build/|mpirun |xvfb-run |make( |$))")
      continue()
    endif()
    string(REGEX REPLACE " +#.*$" "" l "${l}")
    string(REGEX REPLACE "  +" " " l "${l}")
    string(STRIP "${l}" l)
    # Commands are kept '|'-joined with their doc; a ';' in one would split the list.
    string(REPLACE ";" "<semicolon>" l "${l}")
    list(APPEND commands "${doc_name}|${l}")
  endforeach()
endforeach()

execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ran 0)
set(skipped "")
foreach(entry IN LISTS commands)
  string(REGEX REPLACE "^([^|]*)\\|(.*)$" "\\1" doc "${entry}")
  string(REGEX REPLACE "^([^|]*)\\|(.*)$" "\\2" cmd "${entry}")
  string(REPLACE "<semicolon>" ";" cmd "${cmd}")
  if(cmd MATCHES "^make")
    list(APPEND skipped "${cmd}")
    continue()
  endif()
  separate_arguments(argv UNIX_COMMAND "${cmd}")
  set(run_argv "")
  set(out_dir "")
  set(next_is_out OFF)
  foreach(a IN LISTS argv)
    if(a MATCHES "^build/")
      string(REGEX REPLACE "^build/" "${BUILD}/" a "${a}")
    endif()
    if(next_is_out)
      set(out_dir ${a})
      set(next_is_out OFF)
    endif()
    if(a STREQUAL "--out")
      set(next_is_out ON)
    endif()
    list(APPEND run_argv "${a}")
    # As the README says: Open MPI refuses root without these two flags.
    if(a STREQUAL "mpirun" AND uid STREQUAL "0")
      list(APPEND run_argv --allow-run-as-root --oversubscribe)
    endif()
  endforeach()
  if(run_argv MATCHES "^xvfb-run" AND NOT LAUNCH)
    list(APPEND skipped "${cmd} (no xvfb-run)")
    continue()
  endif()
  string(MAKE_C_IDENTIFIER "${doc}" doc_dir)
  set(D ${OUT}/${doc_dir})
  if(NOT EXISTS ${D})
    file(COPY ${W}/ DESTINATION ${D})
  endif()
  message(STATUS "[${doc}] ${cmd}")
  execute_process(COMMAND ${run_argv} WORKING_DIRECTORY ${D} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[${doc}] `${cmd}` exited with ${rc}:\n${out}${err}")
  endif()
  if(out_dir)
    file(GLOB reports ${D}/${out_dir}/summary.json ${D}/${out_dir}/summary.md
         ${D}/${out_dir}/sweep.csv ${D}/${out_dir}/ladder.md ${D}/${out_dir}/figures.md)
    if(NOT reports)
      message(FATAL_ERROR "[${doc}] `${cmd}` wrote no report (summary.json/.md, sweep.csv, ladder.md or figures.md) in ${out_dir}")
    endif()
  endif()
  math(EXPR ran "${ran} + 1")
endforeach()
list(LENGTH skipped n_skipped)
message(STATUS "ran ${ran} documented commands; not run here (make targets): ${n_skipped}")
foreach(s IN LISTS skipped)
  message(STATUS "  ${s}")
endforeach()
if(ran LESS 20)
  message(FATAL_ERROR "only ${ran} commands found in the docs: is the extraction broken?")
endif()
