/// @brief Umbrella header: everything an application needs.
#pragma once

#include "mps/async_writer.hpp"
#include "mps/checkpoint.hpp"
#include "mps/error.hpp"
#include "mps/field_probes.hpp"
#include "mps/options.hpp"
#include "mps/particles.hpp"
#include "mps/probes.hpp"
#include "mps/report.hpp"
#include "mps/run_control.hpp"
#include "mps/scene.hpp"
#include "mps/scene_file.hpp"
#include "mps/simulation.hpp"
#include "mps/types.hpp"
#include "mps/vtk_writer.hpp"
#include "mps/wave_maker.hpp"
#include "mps/wave_probes.hpp"
