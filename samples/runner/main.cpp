/// @brief mps_run: runs a built-in scene or a scene file (one run loop: scene_run.cpp), writes VTK
/// frames, the probes' CSV, checkpoints and a summary. Launched by mpirun on several ranks (a
/// build with MPS_WITH_MPI), the same run is split across them (distributed_run.cpp); one
/// process without mpirun never starts MPI.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "../common/command_line.hpp"
#include "mps/mps.hpp"
#include "run_options.hpp"
#include "scene_run.hpp"
#if MPS_WITH_MPI
#include "distributed/communicator.hpp"
#include "distributed_run.hpp"
#endif

namespace {

/// The ranks of an MPI launch (OpenMPI's mpirun sets OMPI_COMM_WORLD_SIZE; PMIx launchers set
/// PMIX_RANK), or 1 for a process started on its own.
int launched_ranks() {
  if (const char* size = std::getenv("OMPI_COMM_WORLD_SIZE"))
    return std::atoi(size);
  return std::getenv("PMIX_RANK") ? 2 : 1;
}

/// Sends std::cout and std::cerr nowhere while it lives (the ranks other than 0 of a distributed
/// run), and puts them back before the program's streams are flushed at exit.
class SilencedStreams {
 public:
  SilencedStreams()
      : out_(std::cout.rdbuf(discarded_.rdbuf())), err_(std::cerr.rdbuf(discarded_.rdbuf())) {}
  ~SilencedStreams() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  SilencedStreams(const SilencedStreams&) = delete;
  SilencedStreams& operator=(const SilencedStreams&) = delete;

 private:
  std::ostringstream discarded_;
  std::streambuf* out_;
  std::streambuf* err_;
};

}  // namespace

int main(int argc, char** argv) {
  const auto command_line =
      mps::cli::make_app("mps_run: a Moving Particle Semi-implicit simulation", "mps_run");
  CLI::App& app = *command_line;
  mps::runner::RunOptions options;
  mps::runner::add_run_flags(app, options);
  const mps::cli::OptionFlags flags(app);
#if MPS_WITH_MPI
  if (launched_ranks() > 1) {
    mps::distributed::MpiSession mpi(argc, argv);
    const mps::distributed::Communicator comm;
    // Every rank reads the same command line and scene and refuses bad input alike: rank 0
    // speaks for all of them, the others stay silent and exit with the same code.
    std::optional<SilencedStreams> silenced;
    if (comm.rank() != 0)
      silenced.emplace();
    if (const auto code = mps::cli::parse(app, flags, argc, argv))
      return *code;
    return mps::cli::exit_code_of("mps_run", [&] {
      mps::runner::finish_run_flags(app, options);
      return mps::runner::run_scene_distributed(comm, mps::runner::scene_to_run(options), options,
                                                flags);
    });
  }
#endif
  if (const auto code = mps::cli::parse(app, flags, argc, argv))
    return *code;
  return mps::cli::exit_code_of("mps_run", [&] {
    mps::runner::finish_run_flags(app, options);
    return mps::runner::run_scene(mps::runner::scene_to_run(options), options, flags);
  });
}
