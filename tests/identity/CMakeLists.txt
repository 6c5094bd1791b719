# The identity of the method's results: every shipped pipeline's log.csv,
# run in virtual time, has the SHA-256 recorded in logs.sha256
# (scripts/log-identity.sh). A refactoring keeps them byte for byte; a
# change meant to move results re-records the list and says why.
#
# Floating-point results depend on the compiler and its flags, so the check
# is registered only for the build the list was recorded with: GCC,
# RelWithDebInfo with CMake's default flags, no sanitizer.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo"
   AND CMAKE_CXX_FLAGS_RELWITHDEBINFO STREQUAL "-O2 -g -DNDEBUG" AND NOT CMAKE_CXX_FLAGS
   AND NOT SOFTSERVO_SANITIZE AND NOT SOFTSERVO_TSAN)
  add_test(NAME log_identity
    COMMAND ${CMAKE_COMMAND} -E env JOBS=2 ${PROJECT_SOURCE_DIR}/scripts/log-identity.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(log_identity PROPERTIES LABELS "identity;long" TIMEOUT 600)
endif()
