/// @brief Gathering a distributed run's particles, and its frames as pieces and .pvtu files.
#include "distributed/distributed_output.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

#include "mps/error.hpp"

namespace mps::distributed {

template <int Dim>
ParticleStore<Dim> gather_particles(const DistributedSimulation<Dim>& simulation, int root) {
  const Communicator& comm = simulation.communicator();
  const ParticleStore<Dim>& local = simulation.store();
  const std::size_t owned = simulation.counts().owned;
  std::vector<std::uint32_t> rows(owned);
  std::iota(rows.begin(), rows.end(), 0u);
  std::vector<std::byte> packed;
  local.columns().pack_rows(rows, packed);
  const std::vector<std::byte> all = comm.gather_to_root(packed, root);
  ParticleStore<Dim> gathered;
  if (comm.rank() != root)
    return gathered;
  gathered.columns().append_rows(all);
  std::vector<std::uint32_t> by_id(gathered.size());
  std::iota(by_id.begin(), by_id.end(), 0u);
  const auto id = std::as_const(gathered).id();
  std::sort(by_id.begin(), by_id.end(),
            [&](std::uint32_t a, std::uint32_t b) { return id[a] < id[b]; });
  gathered.columns().permute(by_id);
  return gathered;
}

DistributedFrameWriter::DistributedFrameWriter(const Communicator& comm,
                                               std::filesystem::path directory,
                                               std::string base_name)
    : comm_(comm), directory_(std::move(directory)), base_name_(std::move(base_name)) {
  if (comm_.rank() == 0)
    collection_ = std::make_unique<VtkSeriesWriter>(directory_, base_name_);
  comm_.barrier();  // the folder exists before any rank writes into it
}

std::filesystem::path DistributedFrameWriter::collection_path() const {
  return directory_ / (base_name_ + ".pvd");
}

template <int Dim>
void DistributedFrameWriter::write_frame(double time,
                                         const DistributedSimulation<Dim>& simulation) {
  const auto piece = [&](int rank) {
    return base_name_ + "_" + std::to_string(frames_) + "_" + std::to_string(rank) + ".vtu";
  };
  write_vtu(directory_ / piece(comm_.rank()), simulation.own_particles());
  if (collection_) {
    std::vector<std::string> pieces;
    for (int r = 0; r < comm_.size(); ++r)
      pieces.push_back(piece(r));
    const std::string frame = base_name_ + "_" + std::to_string(frames_) + ".pvtu";
    write_pvtu(directory_ / frame, pieces);
    collection_->record_frame(time, frame);
  }
  ++frames_;
}

template ParticleStore<2> gather_particles<2>(const DistributedSimulation<2>&, int);
template ParticleStore<3> gather_particles<3>(const DistributedSimulation<3>&, int);
template void DistributedFrameWriter::write_frame<2>(double, const DistributedSimulation<2>&);
template void DistributedFrameWriter::write_frame<3>(double, const DistributedSimulation<3>&);

}  // namespace mps::distributed
