# cmake -DSOURCE_DIR=... -P one_reader_one_launcher.cmake
#
# Product code (framework/, sdk/, plugins/, tools/) has one CSV reader
# (sdk/src/csv.cpp, softservo/csv.hpp), one way to start a child process
# (sdk/src/process.cpp, softservo/process.hpp), and the log's column names
# spelled in one place (framework/src/run/log_columns.cpp). Fails with one
# line per offence:
#  * a shell or a process started any other way: popen, system(), fork,
#    vfork, posix_spawn, an exec call, waitpid;
#  * CSV split by hand: std::getline with a ',' delimiter, find(',') or
#    find_first_of(","...), strtok, a scanf %[^,];
#  * a reader of log.csv (framework/src/report, framework/src/sweep) that
#    spells a column's name ("err", "x0", "phase", ...) instead of asking
#    the schema (LogGroup).
# Comments are not code: the text after // is ignored.
cmake_minimum_required(VERSION 3.20)
if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "one_reader_one_launcher: -DSOURCE_DIR=... is required")
endif()

set(process_helper sdk/src/process.cpp sdk/include/softservo/process.hpp)
set(csv_reader sdk/src/csv.cpp sdk/include/softservo/csv.hpp)
set(column_table framework/src/run/log_columns.cpp)
# Comma-separated lists that are not files, with why.
set(csv_allowed
  tools/robot_server/main.cpp  # --initial 1,2: a command-line list of numbers
)

set(process_patterns
  "(^|[^A-Za-z_])popen[ \t]*\\("
  "(^|[^A-Za-z_.])system[ \t]*\\("
  "(^|[^A-Za-z_])v?fork[ \t]*\\("
  "posix_spawn"
  "(^|[^A-Za-z_])exec(l|lp|le|v|vp|vpe|ve)[ \t]*\\("
  "(^|[^A-Za-z_])waitpid[ \t]*\\(")
set(csv_patterns
  "getline[ \t]*\\([^;]*,[ \t]*','[ \t]*\\)"
  "find[ \t]*\\([ \t]*','"
  "find_first_of[ \t]*\\([ \t]*\"[^\"]*,"
  "(^|[^A-Za-z_])strtok(_r)?[ \t]*\\("
  "%\\[\\^,")
# A log column's name as a string literal: an indexed name, or a group's prefix.
set(column_pattern
  "\"((x|s|valid|eta|err|u|p|A|z|etadot|xdot)[0-9]+|valid|eta|err|etadot|xdot|phase|cond|near_singular|limited|degenerate)\"")

set(offences "")
file(GLOB_RECURSE sources LIST_DIRECTORIES false RELATIVE ${SOURCE_DIR}
  ${SOURCE_DIR}/framework/*.cpp ${SOURCE_DIR}/framework/*.hpp
  ${SOURCE_DIR}/sdk/*.cpp ${SOURCE_DIR}/sdk/*.hpp
  ${SOURCE_DIR}/plugins/*.cpp ${SOURCE_DIR}/plugins/*.hpp
  ${SOURCE_DIR}/tools/*.cpp ${SOURCE_DIR}/tools/*.hpp)
list(LENGTH sources source_count)
if(source_count EQUAL 0)
  message(FATAL_ERROR "one_reader_one_launcher: no sources under ${SOURCE_DIR}")
endif()

foreach(source IN LISTS sources)
  file(STRINGS ${SOURCE_DIR}/${source} lines)
  set(lineno 0)
  foreach(line IN LISTS lines)
    math(EXPR lineno "${lineno} + 1")
    string(REGEX REPLACE "//.*$" "" code "${line}")
    # The helper's own entry points are not a second mechanism.
    string(REPLACE "ChildProcess::fork" "" code "${code}")
    if(NOT source IN_LIST process_helper)
      foreach(pattern IN LISTS process_patterns)
        if(code MATCHES "${pattern}")
          list(APPEND offences "${source}:${lineno}: starts a process itself (use softservo/process.hpp)")
          break()
        endif()
      endforeach()
    endif()
    if(NOT source IN_LIST csv_reader AND NOT source IN_LIST csv_allowed)
      foreach(pattern IN LISTS csv_patterns)
        if(code MATCHES "${pattern}")
          list(APPEND offences "${source}:${lineno}: splits comma-separated text itself (use softservo/csv.hpp)")
          break()
        endif()
      endforeach()
    endif()
    if(source MATCHES "^framework/src/(report|sweep)/" AND code MATCHES "${column_pattern}")
      list(APPEND offences "${source}:${lineno}: spells a log column name (ask run/log_columns.hpp, LogGroup)")
    endif()
  endforeach()
endforeach()

foreach(required ${process_helper} ${csv_reader} ${column_table})
  if(NOT EXISTS ${SOURCE_DIR}/${required})
    list(APPEND offences "${required} is missing: the one place this check allows")
  endif()
endforeach()

if(offences)
  list(JOIN offences "\n  " text)
  message(FATAL_ERROR "one CSV reader, one process helper, one table of log columns:\n  ${text}")
endif()
message(STATUS "${source_count} product sources: no process started and no CSV split outside the SDK's helpers")
