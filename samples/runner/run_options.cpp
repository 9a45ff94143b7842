/// @brief Parsing of the runner's command line.
#include "run_options.hpp"

#include <cstdlib>

#include "mps/error.hpp"

namespace mps::runner {
namespace {

double number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw InputError(flag, text, "is not a number");
  }
  return value;
}

}  // namespace

std::string usage() {
  return "usage: mps_run [SCENE] [options]\n"
         "  SCENE, --scene SCENE    a built-in name (default dam_break_2d, list below) or a\n"
         "                          scene file FILE.toml (docs/scene-format.md): its scene,\n"
         "                          options, probes, output folder, frame interval and end\n"
         "                          time; the flags below override them. A file fixes l0:\n"
         "                          --resolution, --l0 and --solid-layer are refused for it.\n"
         "                          Writes probes.csv: t,dt,cg_iterations,cg_converged,\n"
         "                          cg_residual, then one column per probe of the file\n"
         "  --resolution R          column width over particle spacing, L / l0 (default 20)\n"
         "  --l0 METRES             particle spacing (L / l0 must be a whole number)\n"
         "  --end-time SECONDS      simulated time (default: the scene's or the file's end_time)\n"
         "  --output DIR            output folder (default out, or the file's output.folder)\n"
         "  --output-interval S     simulated seconds between VTK frames (default 0.02, or the\n"
         "                          file's output.frame_interval; 0: none)\n"
         "  --threads N             worker threads (default: all)\n"
         "  --dt-max S              largest time step\n"
         "  --cfl C                 Courant number (0: fixed dt = dt-max)\n"
         "  --source nd|mixed|hs    pressure source term (seed eq. (13), Tanaka & Masunaga, "
         "Khayyer & Gotoh)\n"
         "  --laplacian std|hl      Laplacian of the pressure equation (seed eq. (7), Khayyer & "
         "Gotoh)\n"
         "  --gradient min|cmps     pressure gradient (eq. (6) with minimum, CMPS)\n"
         "  --scheme seed|default   start from the seed's scheme or the default one, then apply:\n"
         "  --gradient-correction on|off   corrective matrix on the pressure gradient\n"
         "  --dummy-pressure on|off        dummies take an extrapolated wall pressure into the "
         "gradient\n"
         "  --surface nd|count|distribution   free-surface detection\n"
         "  --preconditioner auto|jacobi|ic|eigen-ic|ssor|chebyshev|amg   pressure PCG "
         "preconditioner\n"
         "  --resort-interval N     Morton re-sort every N cell-list builds (0: never)\n"
         "  --neighbor-skin S       neighbour-list skin in l0 (lists rebuilt past half of it)\n"
         "  --preconditioner-blocks B   IC(0) blocks (0: automatic; 1: best on one thread)\n"
         "  --solid-layer           permeable_slope_2d: the layer made solid (impermeable "
         "reference)\n"
         "  --quiet                 no progress line\n"
         "scenes: dam_break_2d, dam_break_3d (resolution = L / l0), hydrostatic_2d, "
         "hydrostatic_3d\n"
         "(resolution = H / l0), uniform_slope_2d, permeable_slope_2d (--l0, default 0.01 m;\n"
         "waves.csv and summary.csv: gauge, run-up, breaking point; docs/waves.md)\n";
}

bool is_scene_file(const std::string& scene) {
  return scene.size() > 5 && scene.compare(scene.size() - 5, 5, ".toml") == 0;
}

RunOptions parse_run_options(const std::vector<std::string>& arguments) {
  RunOptions options;
  for (std::size_t k = 0; k < arguments.size(); ++k) {
    const std::string& flag = arguments[k];
    if (k == 0 && !flag.empty() && flag[0] != '-') {
      options.scene = flag;  // the scene (a built-in name or a .toml file) as first argument
      options.given.insert("--scene");
      continue;
    }
    options.given.insert(flag);
    auto value = [&]() -> const std::string& {
      if (k + 1 >= arguments.size())
        throw InputError(flag, "(missing)", "needs a value");
      return arguments[++k];
    };
    if (flag == "--help" || flag == "-h") {
      options.help = true;
    } else if (flag == "--quiet") {
      options.quiet = true;
    } else if (flag == "--solid-layer") {
      options.solid_layer = true;
    } else if (flag == "--source") {
      options.source = value();
    } else if (flag == "--laplacian") {
      options.laplacian = value();
    } else if (flag == "--gradient") {
      options.gradient = value();
    } else if (flag == "--resort-interval") {
      options.resort_interval = static_cast<int>(number(flag, value()));
    } else if (flag == "--neighbor-skin") {
      const std::string text = value();
      options.neighbor_skin = number(flag, text);
      if (!(options.neighbor_skin >= 0))
        throw InputError(flag, text, "must not be negative");
    } else if (flag == "--preconditioner-blocks") {
      const std::string text = value();
      const double blocks = number(flag, text);
      if (!(blocks >= 0 && blocks <= 4096) || blocks != static_cast<int>(blocks))
        throw InputError(flag, text, "expected a whole number in [0, 4096]");
      options.preconditioner_blocks = static_cast<int>(blocks);
    } else if (flag == "--preconditioner") {
      options.preconditioner = value();
    } else if (flag == "--scheme") {
      options.scheme = value();
    } else if (flag == "--gradient-correction") {
      options.gradient_correction = value();
    } else if (flag == "--dummy-pressure") {
      options.dummy_pressure = value();
    } else if (flag == "--surface") {
      options.surface = value();
    } else if (flag == "--scene") {
      options.scene = value();
    } else if (flag == "--resolution") {
      options.resolution = number(flag, value());
    } else if (flag == "--l0") {
      options.l0 = number(flag, value());
    } else if (flag == "--end-time") {
      options.end_time = number(flag, value());
    } else if (flag == "--output") {
      options.output = value();
    } else if (flag == "--output-interval") {
      options.output_interval = number(flag, value());
    } else if (flag == "--threads") {
      options.threads = static_cast<int>(number(flag, value()));
    } else if (flag == "--dt-max") {
      options.dt_max = number(flag, value());
    } else if (flag == "--cfl") {
      options.cfl = number(flag, value());
    } else {
      throw InputError("command line", flag, "unknown option (see --help)");
    }
  }
  if (options.output_interval < 0) {
    throw InputError("--output-interval", std::to_string(options.output_interval),
                     "must not be negative");
  }
  return options;
}

}  // namespace mps::runner
