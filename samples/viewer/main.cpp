/// @brief mps_viewer: runs a scene live in a window (GLFW + OpenGL + Dear ImGui): pause, single
/// step, reset, drag a paddle, colour by speed or pressure, steps per second. docs/viewer.md.
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <variant>

#include "../common/command_line.hpp"
#include "mps/mps.hpp"
#include "mps/scene_file.hpp"
#include "paddle.hpp"
#include "particle_painter.hpp"
#include "screenshot.hpp"
#include "viewer_options.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using mps::viewer::ColourBy;
using mps::viewer::ViewerOptions;

/// The window and its ImGui context, released in reverse order.
class Window {
 public:
  Window(int width, int height, const std::string& title) {
    if (!glfwInit())
      throw std::runtime_error("GLFW could not be initialised (no display?)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
      glfwTerminate();
      throw std::runtime_error("GLFW could not open an OpenGL 2.1 window");
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini written next to the user's files
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL2_Init();
  }
  ~Window() {
    ImGui_ImplOpenGL2_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  GLFWwindow* get() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

/// Steps per second over the last second of wall time.
class StepRate {
 public:
  void add(std::size_t steps) {
    steps_ += steps;
    const double elapsed = std::chrono::duration<double>(Clock::now() - since_).count();
    if (elapsed >= 1.0) {
      rate_ = steps_ / elapsed;
      steps_ = 0;
      since_ = Clock::now();
    }
  }
  double rate() const { return rate_; }

 private:
  Clock::time_point since_ = Clock::now();
  std::size_t steps_ = 0;
  double rate_ = 0.0;
};

template <int Dim>
int run_viewer(const mps::SceneFile<Dim>& file, const ViewerOptions& viewer,
               const mps::cli::OptionFlags& flags) {
  const mps::Scene<Dim>& scene = file.scene;
  mps::Options options = file.options;  // the file's options with the command line on top
  flags.apply(options);
  auto simulation = std::make_unique<mps::Simulation<Dim>>(scene, options);
  mps::viewer::ParticlePainter<Dim> painter(scene);

  // Colour ranges of the scene: free-fall speed and hydrostatic pressure over the tank height.
  const double g = std::abs(scene.gravity[Dim - 1]) > 0 ? std::abs(scene.gravity[Dim - 1]) : 9.81;
  const double height = scene.tank.hi[Dim - 1] - scene.tank.lo[Dim - 1];
  const double speed_range = std::sqrt(2 * g * height);
  const double pressure_range = scene.fluid.density * g * height;

  Window window(viewer.width, viewer.height, "mps viewer: " + scene.name);
  bool running = viewer.frames > 0;  // a scripted run steps from the first frame
  bool step_once = false;
  int colour_by = 0;  // 0 speed, 1 pressure
  int steps_per_frame = viewer.steps_per_frame;
  std::string error;
  StepRate rate;
  const auto counts = simulation->counts();
  // The scene's first moving wall is the paddle the mouse drags (PADDLE).
  const bool has_paddle = simulation->moving_wall_count() > 0;
  const double paddle_half_width =
      has_paddle ? 0.5 * (scene.moving_walls[0].box.hi[0] - scene.moving_walls[0].box.lo[0]) : 0;
  const double paddle_centre = has_paddle ? scene.moving_walls[0].box.lo[0] + paddle_half_width : 0;
  double frame_time = 0;  // simulated seconds the last frame advanced
  bool was_dragging = false;

  for (int frame = 1; !glfwWindowShouldClose(window.get()); ++frame) {
    glfwPollEvents();
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureKeyboard) {
      running = ImGui::IsKeyPressed(GLFW_KEY_SPACE) ? !running : running;
      step_once = step_once || ImGui::IsKeyPressed(GLFW_KEY_S);
      if (ImGui::IsKeyPressed(GLFW_KEY_R)) {
        simulation = std::make_unique<mps::Simulation<Dim>>(scene, options);
        error.clear();
      }
    }
    const int steps = step_once ? 1 : (running && error.empty() ? steps_per_frame : 0);
    step_once = false;
    // PADDLE: while the left button is held outside the panel, the paddle is driven towards
    // the mouse's x (in the tank), at the velocity that gets it there in one frame (at most
    // max_paddle_speed); released, it stops. Until the first drag a scene's own motion (a wave
    // maker's stroke) runs. --drive-paddle replaces the mouse in scripts.
    const bool dragging =
        has_paddle && !io.WantCaptureMouse && ImGui::IsMouseDown(ImGuiMouseButton_Left);
    if (has_paddle && (viewer.drive_paddle || dragging || was_dragging)) {
      mps::Vec<Dim> velocity{};
      if (viewer.drive_paddle) {
        velocity[0] = *viewer.drive_paddle;
      } else if (dragging) {
        const double target =
            std::clamp(painter.scene_x(io.MousePos.x, static_cast<int>(io.DisplaySize.x),
                                       static_cast<int>(io.DisplaySize.y)),
                       scene.tank.lo[0] + paddle_half_width, scene.tank.hi[0] - paddle_half_width);
        const double current = paddle_centre + simulation->wall_displacement(0)[0];
        // The next frame is expected to advance as far as the last one did.
        velocity[0] = mps::viewer::drag_velocity(current, target, frame_time);
      }
      simulation->drive_wall(0, steps > 0 ? velocity : mps::Vec<Dim>{});
    }
    was_dragging = dragging;
    const double time_before = simulation->time();
    try {
      for (int k = 0; k < steps; ++k)
        simulation->step();
      rate.add(static_cast<std::size_t>(steps));
      if (steps > 0)
        frame_time = simulation->time() - time_before;
    } catch (const mps::SimulationError& failure) {
      error = failure.what();  // the simulation keeps its last good state: show it
      running = false;
    }

    ImGui_ImplOpenGL2_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    // Top right, over the air above the water of the built-in scenes.
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 10, 10), ImGuiCond_FirstUseEver,
                            ImVec2(1, 0));
    ImGui::Begin("mps");
    ImGui::Text("%s: %zu fluid, %zu wall, %zu dummy", scene.name.c_str(), counts.fluid, counts.wall,
                counts.dummy);
    ImGui::Text("t = %.4f s, step %zu, %.1f steps/s", simulation->time(), simulation->step_count(),
                rate.rate());
    if (ImGui::Button(running ? "Pause" : "Run"))
      running = !running;
    ImGui::SameLine();
    if (ImGui::Button("Step"))
      step_once = true;
    ImGui::SameLine();
    if (ImGui::Button("Reset")) {
      simulation = std::make_unique<mps::Simulation<Dim>>(scene, options);
      error.clear();
    }
    ImGui::SliderInt("steps per frame", &steps_per_frame, 1, 50);
    ImGui::RadioButton("speed", &colour_by, 0);
    ImGui::SameLine();
    ImGui::RadioButton("pressure", &colour_by, 1);
    ImGui::Text("colour 0 .. %.3g %s", colour_by == 0 ? speed_range : pressure_range,
                colour_by == 0 ? "m/s" : "Pa");
    if (has_paddle) {
      ImGui::Text("paddle at %+.3f m, %+.2f m/s (drag: left mouse)",
                  simulation->wall_displacement(0)[0], simulation->wall_velocity(0)[0]);
    } else {
      ImGui::TextDisabled("no paddle (--paddle adds one)");
    }
    if (!error.empty())
      ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", error.c_str());
    ImGui::End();
    ImGui::Render();

    int width = 0, height = 0;
    glfwGetFramebufferSize(window.get(), &width, &height);
    painter.draw(simulation->particles(), colour_by == 0 ? ColourBy::speed : ColourBy::pressure,
                 colour_by == 0 ? speed_range : pressure_range, width, height);
    ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
    if (viewer.frames > 0 && frame >= viewer.frames) {
      if (!viewer.screenshot.empty())
        mps::viewer::save_screenshot(viewer.screenshot, width, height);
      std::cout << "mps_viewer: " << frame << " frames, " << simulation->step_count()
                << " steps to t = " << simulation->time() << " s"
                << (viewer.screenshot.empty() ? "" : ", screenshot " + viewer.screenshot) << "\n";
      if (has_paddle)
        std::cout << "mps_viewer: paddle displacement " << simulation->wall_displacement(0)[0]
                  << " m\n";
      break;
    }
    glfwSwapBuffers(window.get());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto command_line =
      mps::cli::make_app("mps_viewer: a scene live in a window", "mps_viewer");
  CLI::App& app = *command_line;
  ViewerOptions viewer;
  mps::viewer::add_viewer_flags(app, viewer);
  const mps::cli::OptionFlags flags(app);
  if (const auto code = mps::cli::parse(app, flags, argc, argv))
    return *code;
  return mps::cli::exit_code_of("mps_viewer", [&] {
    mps::viewer::finish_viewer_flags(viewer);
    mps::BuiltinSceneSize size;
    size.resolution = viewer.resolution;
    mps::AnySceneFile file = std::filesystem::path(viewer.scene).extension() == ".toml"
                                 ? mps::load_scene_file(viewer.scene)
                                 : mps::builtin_scene_file(viewer.scene, size);
    return std::visit(
        [&](auto& scene_file) {
          if (viewer.paddle)
            mps::viewer::add_paddle(scene_file.scene);
          return run_viewer(scene_file, viewer, flags);
        },
        file);
  });
}
