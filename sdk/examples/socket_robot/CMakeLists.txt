# An out-of-tree robot driver, built against an installed softservo and
# checked against the reference fake peer the SDK installs:
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<softservo prefix>
#   cmake --build build
#   ctest --test-dir build      # softservo conformance build/socket_robot.so --peer "softservo-robot-server ..."
cmake_minimum_required(VERSION 3.25)
project(socket_robot VERSION 1.0.0 LANGUAGES CXX)

find_package(softservo 0.1 REQUIRED)

softservo_add_plugin(socket_robot SOURCES socket_robot.cpp)

enable_testing()
# The peer listens on a UNIX socket in the directory the kit makes for each
# robot check ({dir}, the driver's base_dir, where its `socket` parameter
# points) and reports every command it receives (--report).
softservo_add_conformance_test(socket_robot PEER "softservo-robot-server --socket {dir}/robot.sock --report")

include(GNUInstallDirs)
install(TARGETS socket_robot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/softservo/plugins)
