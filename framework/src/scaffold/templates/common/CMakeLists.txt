# Builds the @NAME@ plugin against an installed softservo:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<softservo prefix> && cmake --build build
#   ctest --test-dir build          # runs `softservo conformance` on it
cmake_minimum_required(VERSION 3.25)
project(@NAME@ VERSION 0.1.0 LANGUAGES CXX)

find_package(softservo 0.1 REQUIRED)

softservo_add_plugin(@NAME@ SOURCES @NAME@.cpp)

enable_testing()
softservo_add_conformance_test(@NAME@)

# Ship: `cmake --install build --prefix P` puts @NAME@.so in P/lib/softservo/plugins;
# point the host at it with --plugin-path or SOFTSERVO_PLUGIN_PATH.
include(GNUInstallDirs)
install(TARGETS @NAME@ LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/softservo/plugins)
