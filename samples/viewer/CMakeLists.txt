# Interactive viewer (MPS_BUILD_VIEWER): GLFW, OpenGL and Dear ImGui as Debian packages them
# (libglfw3-dev; libimgui-dev: headers and a static library with the GLFW and OpenGL2 backends;
# libstb-dev for the PNG screenshot).
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MPS_IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(MPS_STB REQUIRED IMPORTED_TARGET stb)
add_executable(mps_viewer main.cpp viewer_options.cpp particle_painter.cpp screenshot.cpp)
target_link_libraries(mps_viewer PRIVATE mps_command_line glfw OpenGL::GL PkgConfig::MPS_IMGUI
  PkgConfig::MPS_STB)
target_compile_options(mps_viewer PRIVATE -Wall -Wextra -Wpedantic)
