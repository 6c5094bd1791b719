# softservo_warnings: the compiler warnings every target of this tree builds
# with, in one place. Targets link it PRIVATE. With SOFTSERVO_WERROR=ON (CI
# passes it: .ci/run) a warning fails the build.
option(SOFTSERVO_WERROR "Treat compiler warnings as errors" OFF)
add_library(softservo_warnings INTERFACE)
target_compile_options(softservo_warnings INTERFACE -Wall -Wextra $<$<BOOL:${SOFTSERVO_WERROR}>:-Werror>)
