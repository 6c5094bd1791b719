# cmake -DSOURCE_DIR=... -P one_message_printer.cmake
#
# The host's messages go through one printer (util/messages.hpp:
# print_error, print_warning, print_note, print_line), which writes them
# through the SDK's log channel: after what the components queued, under
# --log-level, to the same sink. No other code of framework/src writes to
# stderr by itself (std::cerr, std::clog, fprintf/fputs to stderr, perror).
# The scaffold's templates are plugins' code, not the host's; the progress
# bar draws on stderr and prints no message. Comments are not code: the text
# after // is ignored. Fails with one line per offence.
cmake_minimum_required(VERSION 3.20)
if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "one_message_printer: -DSOURCE_DIR=... is required")
endif()

file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/framework/src/*.cpp ${SOURCE_DIR}/framework/src/*.hpp)
list(FILTER sources EXCLUDE REGEX "^framework/src/scaffold/templates/")
list(REMOVE_ITEM sources framework/src/util/messages.cpp)
set(patterns "std::cerr" "std::clog" "f(printf|puts|write)[ \t]*\\([^;]*stderr" "(^|[^A-Za-z_])perror[ \t]*\\(")
set(offences 0)
foreach(f IN LISTS sources)
  file(STRINGS ${SOURCE_DIR}/${f} lines)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    string(REGEX REPLACE "//.*$" "" code "${line}")
    foreach(p IN LISTS patterns)
      if(code MATCHES "${p}")
        message("${f}:${n}: writes to stderr itself: use print_error/print_warning/print_note (util/messages.hpp)")
        math(EXPR offences "${offences} + 1")
        break()
      endif()
    endforeach()
  endforeach()
endforeach()
if(offences GREATER 0)
  message(FATAL_ERROR "one_message_printer: ${offences} place(s) write to stderr besides util/messages")
endif()
