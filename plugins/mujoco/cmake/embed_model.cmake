# Turns one MJCF file into a C++ source that defines it as a string constant, so the library
# needs no model files at run time. Run as a script at build time (see mofb_embed_model in
# ../CMakeLists.txt), so that editing the XML rebuilds the source:
#   cmake -DMODEL=<xml> -DFILE_NAME=<name> -DSYMBOL=<C++ name> -DOUTPUT=<cpp> -P embed_model.cmake
foreach(variable MODEL FILE_NAME SYMBOL OUTPUT)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "embed_model.cmake: -D${variable}=... is missing")
  endif()
endforeach()

file(READ "${MODEL}" MODEL_TEXT)
# The text goes into a raw string literal: it must not contain the literal's closing sequence.
set(DELIMITER "mofb_mjcf")
string(FIND "${MODEL_TEXT}" ")${DELIMITER}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "embed_model.cmake: ${MODEL} contains ')${DELIMITER}\"'")
endif()

configure_file("${CMAKE_CURRENT_LIST_DIR}/embedded_model.cpp.in" "${OUTPUT}" @ONLY)
# configure_file leaves an unchanged OUTPUT as it was, older than the XML, and the build would
# then run this script every time: the new time stamp marks it up to date.
file(TOUCH "${OUTPUT}")
