# One man page from a program's --help (cmake -P; see synergy_man_page in CMakeLists.txt):
#   -DPROGRAM=exe -DNAME=page-name [-DARGS=subcommand] -DDESCRIPTION=... -DVERSION=x.y.z
#   -DINCLUDE=extra-sections.h2m -DOUT=dir/NAME.1 -DHELP2MAN=... -DGZIP=...   -> OUT.gz
# help2man names the page after the program it runs, so a subcommand's page runs a small
# wrapper called NAME ("synergy-info" runs "synergy info"), which also passes the usage lines
# through help-for-man.awk.
get_filename_component(dir "${OUT}" DIRECTORY)
file(MAKE_DIRECTORY "${dir}/wrappers")
set(wrapper "${dir}/wrappers/${NAME}")
get_filename_component(here "${CMAKE_CURRENT_LIST_FILE}" DIRECTORY)
file(WRITE "${wrapper}" "#!/bin/sh\n"
  "if [ \"$1\" = --help ]; then \"${PROGRAM}\" ${ARGS} --help | awk -f \"${here}/help-for-man.awk\"; exit; fi\n"
  "exec \"${PROGRAM}\" ${ARGS} \"$@\"\n")
file(CHMOD "${wrapper}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE)

set(include_args "")
if(EXISTS "${INCLUDE}")
  set(include_args "--include=${INCLUDE}")
endif()
# The GUI parses its command line after creating its QApplication: no display needed for --help.
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen SYNERGY_RESOURCES_DIR=
          "${HELP2MAN}" --no-info --section=1 "--name=${DESCRIPTION}"
          "--version-string=${VERSION}" ${include_args} --output=${OUT} "${wrapper}"
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man ${NAME} failed (${rc}): ${err}")
endif()
execute_process(COMMAND "${GZIP}" -9nf "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip ${OUT} failed")
endif()
