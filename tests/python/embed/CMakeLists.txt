# A program of someone else's that embeds the softservo host: built against
# an installed prefix with find_package alone (host_install_test.sh).
cmake_minimum_required(VERSION 3.25)
project(embed_softservo LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(softservo 0.1 REQUIRED)
add_executable(embed_softservo main.cpp)
target_link_libraries(embed_softservo PRIVATE softservo::host)
