# A project outside msdm that uses the installed package: the msdm_install_downstream test
# configures, builds and runs it against a fresh `cmake --install`.
cmake_minimum_required(VERSION 3.25)
project(msdm_downstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(msdm 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE msdm::core msdm::validation)
target_compile_definitions(downstream PRIVATE MSDM_DATA="${msdm_DATA_DIR}")
