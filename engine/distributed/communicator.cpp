/// @brief The communicator handle: deterministic reductions (gathered, then added in rank order)
/// and the all-to-all message exchange.
#include "distributed/communicator.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace mps::distributed {
namespace {

void check(int code, const char* call) {
  if (code != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    throw std::runtime_error(std::string(call) + " failed: " + std::string(text, length));
  }
}

template <class T>
std::vector<T> gather_by_rank(MPI_Comm comm, int ranks, std::span<const T> local,
                              MPI_Datatype type) {
  std::vector<T> all(local.size() * static_cast<std::size_t>(ranks));
  check(MPI_Allgather(local.data(), static_cast<int>(local.size()), type, all.data(),
                      static_cast<int>(local.size()), type, comm),
        "MPI_Allgather");
  return all;
}

/// Element k of the result: the ranks' k-th values added in rank order.
template <class T>
std::vector<T> add_in_rank_order(const std::vector<T>& gathered, std::size_t length, int ranks) {
  std::vector<T> total(length, T{0});
  for (int r = 0; r < ranks; ++r) {
    for (std::size_t k = 0; k < length; ++k)
      total[k] += gathered[static_cast<std::size_t>(r) * length + k];
  }
  return total;
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised)
    throw std::logic_error("MpiSession: MPI is already initialised in this process");
  check(MPI_Init(&argc, &argv), "MPI_Init");
  // Errors come back as codes (check() turns them into exceptions) instead of aborting.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

Communicator::MpiScope::MpiScope(const Communicator& comm) : comm_(comm) {
  if (comm_.mpi_depth_++ == 0)
    start_ = MPI_Wtime();
}

Communicator::MpiScope::~MpiScope() {
  if (--comm_.mpi_depth_ == 0)
    comm_.mpi_seconds_ += MPI_Wtime() - start_;
}

Communicator::Communicator(MPI_Comm comm) : comm_(comm) {
  check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
}

double Communicator::sum(double local) const {
  return sum(std::span<const double>(&local, 1))[0];
}

std::uint64_t Communicator::sum(std::uint64_t local) const {
  return sum(std::span<const std::uint64_t>(&local, 1))[0];
}

std::vector<double> Communicator::sum(std::span<const double> local) const {
  const MpiScope timed(*this);
  return add_in_rank_order(gather_by_rank(comm_, size_, local, MPI_DOUBLE), local.size(), size_);
}

std::vector<std::uint64_t> Communicator::sum(std::span<const std::uint64_t> local) const {
  const MpiScope timed(*this);
  return add_in_rank_order(gather_by_rank(comm_, size_, local, MPI_UINT64_T), local.size(), size_);
}

double Communicator::max(double local) const {
  const MpiScope timed(*this);
  double result = 0;
  check(MPI_Allreduce(&local, &result, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
  return result;
}

double Communicator::min(double local) const {
  const MpiScope timed(*this);
  double result = 0;
  check(MPI_Allreduce(&local, &result, 1, MPI_DOUBLE, MPI_MIN, comm_), "MPI_Allreduce");
  return result;
}

std::vector<std::uint64_t> Communicator::all_gather(std::uint64_t local) const {
  const MpiScope timed(*this);
  return gather_by_rank(comm_, size_, std::span<const std::uint64_t>(&local, 1), MPI_UINT64_T);
}

std::vector<double> Communicator::all_gather(double local) const {
  const MpiScope timed(*this);
  return gather_by_rank(comm_, size_, std::span<const double>(&local, 1), MPI_DOUBLE);
}

namespace {

/// MPI_Allgatherv of a varying number of T per rank (T: std::uint64_t or double).
template <class T>
std::vector<T> gather_varying_on_all(const Communicator& comm, std::span<const T> local,
                                     MPI_Datatype type) {
  const std::vector<std::uint64_t> lengths = comm.all_gather(std::uint64_t{local.size()});
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<int> counts(ranks), offsets(ranks);
  std::size_t total = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    counts[r] = static_cast<int>(lengths[r]);
    offsets[r] = static_cast<int>(total);
    total += lengths[r];
  }
  std::vector<T> all(total);
  check(MPI_Allgatherv(local.data(), static_cast<int>(local.size()), type, all.data(),
                       counts.data(), offsets.data(), type, comm.handle()),
        "MPI_Allgatherv");
  return all;
}

}  // namespace

std::vector<std::uint64_t> Communicator::all_gather_varying(
    std::span<const std::uint64_t> local) const {
  const MpiScope timed(*this);
  return gather_varying_on_all(*this, local, MPI_UINT64_T);
}

std::vector<double> Communicator::all_gather_varying(std::span<const double> local) const {
  const MpiScope timed(*this);
  return gather_varying_on_all(*this, local, MPI_DOUBLE);
}

std::vector<std::vector<std::byte>> Communicator::all_to_all(
    const std::vector<std::vector<std::byte>>& to_each) const {
  const MpiScope timed(*this);
  if (to_each.size() != static_cast<std::size_t>(size_))
    throw std::logic_error("Communicator::all_to_all: one message per rank expected");
  const auto ranks = static_cast<std::size_t>(size_);
  std::vector<std::uint64_t> send_counts(ranks), receive_counts(ranks);
  for (std::size_t r = 0; r < ranks; ++r)
    send_counts[r] = to_each[r].size();
  check(MPI_Alltoall(send_counts.data(), 1, MPI_UINT64_T, receive_counts.data(), 1, MPI_UINT64_T,
                     comm_),
        "MPI_Alltoall");
  std::vector<std::vector<std::byte>> received(ranks);
  std::vector<MPI_Request> requests;
  requests.reserve(2 * ranks);
  constexpr int tag = 17;
  for (std::size_t r = 0; r < ranks; ++r) {
    if (receive_counts[r] > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      throw std::runtime_error("Communicator::all_to_all: a message over 2 GiB");
    received[r].resize(receive_counts[r]);
    if (receive_counts[r] > 0) {
      requests.emplace_back();
      check(MPI_Irecv(received[r].data(), static_cast<int>(receive_counts[r]), MPI_BYTE,
                      static_cast<int>(r), tag, comm_, &requests.back()),
            "MPI_Irecv");
    }
  }
  for (std::size_t r = 0; r < ranks; ++r) {
    if (send_counts[r] > 0) {
      requests.emplace_back();
      check(MPI_Isend(to_each[r].data(), static_cast<int>(send_counts[r]), MPI_BYTE,
                      static_cast<int>(r), tag, comm_, &requests.back()),
            "MPI_Isend");
    }
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE),
        "MPI_Waitall");
  return received;
}

std::vector<std::byte> Communicator::gather_to_root(std::span<const std::byte> local,
                                                    int root) const {
  const MpiScope timed(*this);
  if (local.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("Communicator::gather_to_root: a message over 2 GiB");
  const int length = static_cast<int>(local.size());
  std::vector<int> lengths(static_cast<std::size_t>(size_)),
      offsets(static_cast<std::size_t>(size_));
  check(MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, root, comm_), "MPI_Gather");
  std::vector<std::byte> all;
  if (rank_ == root) {
    std::size_t total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[r] = static_cast<int>(total);
      total += static_cast<std::size_t>(lengths[r]);
    }
    if (total > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::runtime_error("Communicator::gather_to_root: over 2 GiB in all");
    all.resize(total);
  }
  check(MPI_Gatherv(local.data(), length, MPI_BYTE, all.data(), lengths.data(), offsets.data(),
                    MPI_BYTE, root, comm_),
        "MPI_Gatherv");
  return all;
}

void Communicator::broadcast(std::string& value, int root) const {
  const MpiScope timed(*this);
  std::uint64_t length = value.size();
  check(MPI_Bcast(&length, 1, MPI_UINT64_T, root, comm_), "MPI_Bcast");
  value.resize(length);
  check(MPI_Bcast(value.data(), static_cast<int>(length), MPI_CHAR, root, comm_), "MPI_Bcast");
}

void Communicator::broadcast(long long& value, int root) const {
  const MpiScope timed(*this);
  check(MPI_Bcast(&value, 1, MPI_LONG_LONG, root, comm_), "MPI_Bcast");
}

void Communicator::barrier() const {
  const MpiScope timed(*this);
  check(MPI_Barrier(comm_), "MPI_Barrier");
}

}  // namespace mps::distributed
