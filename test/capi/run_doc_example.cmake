# Keeps doc/capi.md honest: extracts its first ```c block, builds it as strict C99 against the
# freshly built libld_c and runs it on a test image.
# cmake -DDOC=... -DWORK=... -DCC=... -DINCLUDE=... -DLIBDIR=... -DIMAGE=... -P run_doc_example.cmake
file(READ ${DOC} text)
string(FIND "${text}" "```c\n" begin)
if(begin LESS 0)
  message(FATAL_ERROR "no ```c block in ${DOC}")
endif()
math(EXPR begin "${begin} + 5")
string(SUBSTRING "${text}" ${begin} -1 rest)
string(FIND "${rest}" "```" end)
string(SUBSTRING "${rest}" 0 ${end} code)
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/doc_example.c "${code}")
separate_arguments(extra UNIX_COMMAND "${EXTRA}")
execute_process(COMMAND ${CC} ${extra} -std=c99 -Wall -Wextra -pedantic -Werror ${WORK}/doc_example.c -I${INCLUDE}
                        -L${LIBDIR} -lld_c -lm -Wl,-rpath,${LIBDIR} -o ${WORK}/doc_example RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the C example of ${DOC} does not build")
endif()
execute_process(COMMAND ${WORK}/doc_example ${IMAGE} ${WORK}/doc_example_out.pgm RESULT_VARIABLE rc
                OUTPUT_VARIABLE out)
message(STATUS "${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "p = 1\\.0[0-4]")
  message(FATAL_ERROR "the C example of ${DOC} failed (${rc}) or missed p = 1")
endif()
