/// @brief The processes of a distributed run and the messages between them (MPI, Debian's
/// OpenMPI): a handle on a communicator that the caller owns, with the few collective and
/// neighbour operations the distributed stages use. Every reduction of floating-point values
/// sums the ranks' partial sums in rank order, so that a result does not depend on the
/// reduction tree MPI picks: the same bits run to run for a fixed rank count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <mpi.h>

namespace mps::distributed {

/// MPI_Init and MPI_Finalize for a program's main: constructed first, destroyed last. Refuses a
/// second session in one process (MPI allows one).
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

class Communicator {
 public:
  /// A handle on `comm` (MPI_COMM_WORLD or one the caller made); the caller frees it.
  explicit Communicator(MPI_Comm comm = MPI_COMM_WORLD);

  int rank() const noexcept { return rank_; }
  int size() const noexcept { return size_; }
  MPI_Comm handle() const noexcept { return comm_; }

  /// Sum over the ranks of each rank's value, added in rank order (deterministic).
  double sum(double local) const;
  std::uint64_t sum(std::uint64_t local) const;
  /// Element-wise sums of equal-length vectors, each element added in rank order.
  std::vector<double> sum(std::span<const double> local) const;
  std::vector<std::uint64_t> sum(std::span<const std::uint64_t> local) const;
  double max(double local) const;
  double min(double local) const;
  /// Every rank's value, by rank.
  std::vector<std::uint64_t> all_gather(std::uint64_t local) const;
  std::vector<double> all_gather(double local) const;
  /// Every rank's values concatenated by rank (the lengths may differ).
  std::vector<std::uint64_t> all_gather_varying(std::span<const std::uint64_t> local) const;
  std::vector<double> all_gather_varying(std::span<const double> local) const;

  /// One message to each rank (to_each[r], possibly empty; to_each.size() == size()); returns
  /// the message from each rank. Counts travel first (MPI_Alltoall), then the bytes.
  std::vector<std::vector<std::byte>> all_to_all(
      const std::vector<std::vector<std::byte>>& to_each) const;

  /// Every rank's bytes, concatenated by rank, on `root` (empty elsewhere).
  std::vector<std::byte> gather_to_root(std::span<const std::byte> local, int root) const;

  /// root's value on every rank.
  void broadcast(std::string& value, int root) const;
  void broadcast(long long& value, int root) const;

  void barrier() const;

  /// Seconds this handle's operations, and the halo exchanges timed on it (MpiScope), spent in
  /// MPI since its construction, the waits for other ranks included: the rank's time not spent
  /// computing (docs/scaling.md reads the ranks' busy time from it).
  double seconds_in_mpi() const noexcept { return mpi_seconds_; }

  /// Counts the scope's wall time into seconds_in_mpi() (a scope within a scope counts once).
  class MpiScope {
   public:
    explicit MpiScope(const Communicator& comm);
    ~MpiScope();
    MpiScope(const MpiScope&) = delete;
    MpiScope& operator=(const MpiScope&) = delete;

   private:
    const Communicator& comm_;
    double start_ = 0;
  };

 private:
  MPI_Comm comm_;
  int rank_ = 0;
  int size_ = 1;
  mutable double mpi_seconds_ = 0;
  mutable int mpi_depth_ = 0;
};

}  // namespace mps::distributed
