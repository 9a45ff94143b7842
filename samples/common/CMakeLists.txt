# The command line that the runner, the viewer and the scene benchmark share (CLI11, Debian
# libcli11-dev), derived from the option table.
find_package(CLI11 CONFIG REQUIRED)
add_library(mps_command_line STATIC command_line.cpp)
target_link_libraries(mps_command_line PUBLIC mps::mps CLI11::CLI11)
target_compile_options(mps_command_line PRIVATE -Wall -Wextra -Wpedantic)
