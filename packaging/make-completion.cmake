# The bash completion of synergy (cmake -P; see packaging/CMakeLists.txt):
#   -DPROGRAM=synergy -DLOGIC=packaging/bash-completion/synergy -DOUT=file
# OUT is `PROGRAM --bash-completion` (the commands, options and what their values are, from the
# program's option tables) followed by LOGIC, the completion function that uses them.
execute_process(COMMAND "${PROGRAM}" --bash-completion OUTPUT_VARIABLE data RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} --bash-completion failed (${rc}): ${err}")
endif()
file(READ "${LOGIC}" logic)
file(WRITE "${OUT}.tmp" "${data}\n${logic}")
file(RENAME "${OUT}.tmp" "${OUT}")
