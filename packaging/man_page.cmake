# One man page from a program's --help: help2man, then gzip -9n (cmake -P, from packaging/install.cmake).
#   -DHELP2MAN= -DPROGRAM= -DABOUT= -DVERSION= -DOUT=
string(REGEX REPLACE "\\.gz$" "" page "${OUT}")
execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr --version-string=${VERSION}
                        "--name=${ABOUT}" --output=${page} ${PROGRAM} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "help2man ${PROGRAM} failed (${status})")
endif()
execute_process(COMMAND gzip -9nf ${page} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "gzip ${page} failed (${status})")
endif()
