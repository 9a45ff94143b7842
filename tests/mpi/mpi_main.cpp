/// @brief The distributed tests' main: MPI for the whole Catch2 session. Every rank runs every
/// test case, and each assertion reads values reduced over the ranks, so that the ranks pass or
/// fail together (a rank that stopped early would leave the others waiting in a collective).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "distributed/communicator.hpp"

int main(int argc, char** argv) {
  mps::distributed::MpiSession mpi(argc, argv);
  return Catch::Session().run(argc, argv);
}
