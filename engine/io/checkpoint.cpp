/// @brief Checkpoint files: the particle columns (all of the registry, generically), the
/// stepping state and a checksum; written atomically, read with every field checked. The byte
/// layout is documented in docs/reliability.md.
#include "mps/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>
#include <thread>
#include <vector>

#include "io/checkpoint_state.hpp"
#include "io/fnv1a.hpp"
#include "simulation_impl.hpp"

namespace mps {
namespace {

static_assert(std::endian::native == std::endian::little,
              "checkpoints are little-endian; a big-endian build needs byte swapping");

constexpr std::array<char, 8> magic = {'M', 'P', 'S', 'C', 'K', 'P', 'T', '\0'};
/// Written as a native u32: reads back as 0x04030201 on a machine of the other byte order.
constexpr std::uint32_t byte_order_mark = 0x01020304;
constexpr std::size_t header_bytes = 80;
constexpr std::size_t file_bytes_offset = 24;
constexpr std::size_t checksum_bytes = 8;

std::string hex(std::uint64_t value) {
  std::ostringstream out;
  out << "0x" << std::hex << std::setw(16) << std::setfill('0') << value;
  return out.str();
}

[[noreturn]] void refuse(const std::string& field, const std::string& value,
                         const std::string& why) {
  throw CheckpointError(field, value, why);
}

/// Appends values in native (little-endian) byte order.
class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* first = reinterpret_cast<const std::byte*>(&value);
    bytes_.insert(bytes_.end(), first, first + sizeof(T));
  }
  void put_bytes(std::span<const std::byte> data) {
    bytes_.insert(bytes_.end(), data.begin(), data.end());
  }
  void put_string(const std::string& text) {
    put(static_cast<std::uint32_t>(text.size()));
    put_bytes(std::as_bytes(std::span(text.data(), text.size())));
  }
  template <class T>
  void patch(std::size_t offset, const T& value) {
    std::memcpy(bytes_.data() + offset, &value, sizeof(T));
  }
  std::vector<std::byte>& bytes() { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
};

/// Reads values back; a read past the end means the layout disagrees with the header (the
/// checksum has already passed, so the writer of this file was not this format).
class ByteReader {
 public:
  ByteReader(std::span<const std::byte> data, std::size_t offset) : data_(data), offset_(offset) {}
  template <class T>
  T get(const char* what) {
    T value;
    std::memcpy(&value, take(sizeof(T), what).data(), sizeof(T));
    return value;
  }
  std::span<const std::byte> take(std::size_t count, const char* what) {
    if (count > data_.size() - offset_) {
      refuse("checkpoint.layout", what,
             "runs past the end of the data: the file is not format version " +
                 std::to_string(checkpoint_format_version));
    }
    const auto part = data_.subspan(offset_, count);
    offset_ += count;
    return part;
  }
  /// Fills `target` with the next target.size() bytes.
  void get_bytes(std::span<std::byte> target, const char* what) {
    const auto source = take(target.size(), what);
    if (!source.empty())  // memcpy from or to a null pointer is undefined even for 0 bytes
      std::memcpy(target.data(), source.data(), source.size());
  }
  /// `values` resized to `count` and filled from the next bytes.
  template <class T>
  void get_values(std::vector<T>& values, std::size_t count, const char* what) {
    values.resize(count);
    get_bytes(std::as_writable_bytes(std::span(values)), what);
  }
  std::string get_string(const char* what) {
    const auto length = get<std::uint32_t>(what);
    const auto chars = take(length, what);
    return std::string(reinterpret_cast<const char*>(chars.data()), chars.size());
  }
  std::size_t offset() const { return offset_; }

 private:
  std::span<const std::byte> data_;
  std::size_t offset_;
};

std::uint64_t checksum_of(std::span<const std::byte> data) {
  Fnv1a64 hash;
  hash.add(data);
  return hash.value();
}

/// The whole file, with magic, version, byte order, length and checksum checked.
struct VerifiedFile {
  std::vector<std::byte> bytes;
  CheckpointHeader header;
};

VerifiedFile read_verified(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in)
    refuse("checkpoint file", file.string(), "cannot be opened for reading");
  VerifiedFile result;
  result.bytes.resize(static_cast<std::size_t>(std::max<std::streamoff>(in.tellg(), 0)));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(result.bytes.data()),
          static_cast<std::streamsize>(result.bytes.size()));
  if (!in)
    refuse("checkpoint file", file.string(), "could not be read");
  const auto& bytes = result.bytes;
  const std::size_t size = bytes.size();

  if (size < magic.size() || std::memcmp(bytes.data(), magic.data(), magic.size()) != 0)
    refuse("checkpoint.magic", file.string(), "not an mps checkpoint file");
  if (size < header_bytes + checksum_bytes) {
    refuse("checkpoint file", file.string(),
           "truncated: " + std::to_string(size) + " bytes, shorter than a header and checksum");
  }
  ByteReader header(bytes, magic.size());
  CheckpointHeader& h = result.header;
  h.format_version = header.get<std::uint32_t>("format_version");
  if (h.format_version != checkpoint_format_version) {
    refuse(
        "checkpoint.version", std::to_string(h.format_version),
        "this build reads format version " + std::to_string(checkpoint_format_version) + " only");
  }
  const auto mark = header.get<std::uint32_t>("byte_order");
  if (mark != byte_order_mark)
    refuse("checkpoint.byte_order", hex(mark), "written on a machine of the other byte order");
  h.dimension = header.get<std::uint32_t>("dimension");
  h.scalar_bytes = header.get<std::uint32_t>("scalar_bytes");
  h.file_bytes = header.get<std::uint64_t>("file_bytes");
  if (h.file_bytes != size) {
    refuse("checkpoint file", file.string(),
           (size < h.file_bytes ? "truncated: " : "trailing data: ") + std::to_string(size) +
               " bytes, the header announces " + std::to_string(h.file_bytes));
  }
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + size - checksum_bytes, checksum_bytes);
  const std::uint64_t computed = checksum_of(std::span(bytes.data(), size - checksum_bytes));
  if (stored != computed) {
    refuse("checkpoint.checksum", hex(stored),
           "does not match the contents (" + hex(computed) + "): the file is corrupted");
  }
  h.particle_count = header.get<std::uint64_t>("particle_count");
  h.time = header.get<double>("time");
  h.step = header.get<std::uint64_t>("step");
  h.scene_fingerprint = header.get<std::uint64_t>("scene_fingerprint");
  h.options_fingerprint = header.get<std::uint64_t>("options_fingerprint");
  return result;
}

/// Writes `bytes` to `file` through a temporary file in the same folder: write, fsync, rename,
/// fsync of the folder (POSIX rename replaces the target atomically).
void write_atomically(const std::filesystem::path& file, std::span<const std::byte> bytes) {
  const std::filesystem::path folder =
      file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  std::ostringstream suffix;
  suffix << ".tmp." << ::getpid() << "."
         << std::hash<std::thread::id>{}(std::this_thread::get_id());
  const std::filesystem::path temporary = folder / (file.filename().string() + suffix.str());
  const auto fail = [&](const char* stage) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    refuse("checkpoint file", file.string(),
           std::string("could not be written (") + stage + "): " + reason);
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    fail("creating the temporary file");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ::ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0) {
      ::close(fd);
      fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync");
  }
  if (::close(fd) != 0)
    fail("close");
  if (::rename(temporary.c_str(), file.c_str()) != 0)
    fail("rename");
  // The rename itself is durable once the folder's entry is on disk.
  const int folder_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder_fd >= 0) {
    ::fsync(folder_fd);
    ::close(folder_fd);
  }
}

}  // namespace

CheckpointHeader read_checkpoint_header(const std::filesystem::path& file) {
  return read_verified(file).header;
}

template <int Dim>
void write_checkpoint_state(const CheckpointState<Dim>& state, const std::filesystem::path& file) {
  const ColumnRegistry& columns = state.columns;
  const typename NeighborCache<Dim>::SavedState& lists = state.lists;
  ByteWriter out;
  out.put(magic);
  out.put(checkpoint_format_version);
  out.put(byte_order_mark);
  out.put(static_cast<std::uint32_t>(Dim));
  out.put(static_cast<std::uint32_t>(sizeof(Real)));
  out.put(std::uint64_t{0});  // file_bytes, patched below
  out.put(static_cast<std::uint64_t>(columns.size()));
  out.put(state.clock.time);
  out.put(static_cast<std::uint64_t>(state.clock.step));
  out.put(state.scene_fingerprint);
  out.put(state.options_fingerprint);
  out.put(static_cast<std::uint32_t>(columns.column_count()));
  out.put(std::uint32_t{0});  // reserved
  // Every column of the registry, by name and value type, so that columns added later are
  // saved without a change here.
  for (std::size_t c = 0; c < columns.column_count(); ++c) {
    const ColumnRegistry::ValueType type = columns.value_type(c);
    out.put_string(columns.column_name(c));
    out.put(static_cast<std::uint8_t>(type.code));
    out.put(std::array<std::uint8_t, 3>{});  // reserved
    out.put(static_cast<std::uint32_t>(type.bytes));
    out.put_bytes(columns.column_bytes(c));
  }
  // The stepping state: what the next step reads besides the columns.
  out.put(lists.builds);
  out.put(lists.displacement);
  out.put(static_cast<std::uint64_t>(lists.list_positions[0].size()));
  for (int d = 0; d < Dim; ++d)
    out.put_bytes(std::as_bytes(std::span(lists.list_positions[d])));
  // The run-time state: gravity and every moving wall's motion as the run left them, so that a
  // restart continues a run that set_gravity, drive_wall or set_wall_motion changed.
  const auto& run = state.run;
  out.put(run.gravity);
  out.put(static_cast<std::uint64_t>(run.wall_motions.size()));
  for (const WallMotion<Dim>& motion : run.wall_motions) {
    out.put(static_cast<std::uint64_t>(motion.table.time.size()));
    out.put_bytes(std::as_bytes(std::span(motion.table.time)));
    out.put_bytes(std::as_bytes(std::span(motion.table.displacement)));
    out.put_bytes(std::as_bytes(std::span(motion.table.velocity)));
    out.put(static_cast<std::uint8_t>(motion.ramp.has_value()));
    if (motion.ramp) {
      out.put(motion.ramp->start);
      out.put(motion.ramp->displacement);
      out.put(motion.ramp->velocity);
    }
  }

  out.patch(file_bytes_offset, static_cast<std::uint64_t>(out.bytes().size() + checksum_bytes));
  out.put(checksum_of(out.bytes()));
  write_atomically(file, out.bytes());
}

template <int Dim>
void write_checkpoint(const Simulation<Dim>& simulation, const std::filesystem::path& file) {
  write_checkpoint_state(
      CheckpointState<Dim>{SimulationAccess::columns(simulation),
                           SimulationClock{simulation.time(), simulation.step_count()},
                           SimulationAccess::built_scene_fingerprint(simulation),
                           options_fingerprint(simulation.options()),
                           SimulationAccess::neighbor_state(simulation),
                           SimulationAccess::run_time_state(simulation)},
      file);
}

template <int Dim>
CheckpointRead<Dim> read_checkpoint_state(const std::filesystem::path& file,
                                          const CheckpointExpectation& expected) {
  const CheckpointMatch match = expected.match;
  const VerifiedFile verified = read_verified(file);
  const CheckpointHeader& h = verified.header;
  if (h.dimension != Dim) {
    refuse("checkpoint.dimension", std::to_string(h.dimension),
           "the simulation is " + std::to_string(Dim) + "D");
  }
  if (h.scalar_bytes != sizeof(Real)) {
    refuse("checkpoint.scalar_bytes", std::to_string(h.scalar_bytes),
           "this build's scalar has " + std::to_string(sizeof(Real)) + " bytes");
  }
  const std::uint64_t scene = expected.scene_fingerprint;
  if (h.scene_fingerprint != scene) {
    refuse("checkpoint.scene_fingerprint", hex(h.scene_fingerprint),
           "written for another scene (this simulation's: " + hex(scene) + ")");
  }
  const std::uint64_t options = expected.options_fingerprint;
  if (match == CheckpointMatch::scene_and_options && h.options_fingerprint != options) {
    refuse("checkpoint.options_fingerprint", hex(h.options_fingerprint),
           "written with other options (this simulation's: " + hex(options) +
               "); CheckpointMatch::scene_only restores it anyway");
  }

  // Everything is parsed into a new registry first: a refused file leaves the simulation as
  // it was.
  const std::span<const std::byte> data(verified.bytes.data(),
                                        verified.bytes.size() - checksum_bytes);
  ByteReader in(data, header_bytes - 8);
  const auto column_count = in.get<std::uint32_t>("column_count");
  in.get<std::uint32_t>("reserved");
  ColumnRegistry columns = expected.layout;
  if (column_count != columns.column_count()) {
    refuse("checkpoint.column_count", std::to_string(column_count),
           "the simulation has " + std::to_string(columns.column_count()) + " columns");
  }
  columns.resize(h.particle_count);
  for (std::size_t c = 0; c < columns.column_count(); ++c) {
    const std::string field = "checkpoint.columns[" + std::to_string(c) + "]";
    const std::string name = in.get_string("column name");
    if (name != columns.column_name(c)) {
      refuse(
          field, name,
          "the simulation's column " + std::to_string(c) + " is '" + columns.column_name(c) + "'");
    }
    ColumnRegistry::ValueType type;
    type.code = static_cast<char>(in.get<std::uint8_t>("column type"));
    in.take(3, "reserved");
    type.bytes = in.get<std::uint32_t>("column value bytes");
    if (type != columns.value_type(c)) {
      refuse(field + ".type", std::string(1, type.code) + std::to_string(type.bytes),
             "column '" + name + "' of the simulation holds " +
                 std::string(1, columns.value_type(c).code) +
                 std::to_string(columns.value_type(c).bytes));
    }
    in.get_bytes(columns.column_bytes(c), "column values");
  }
  typename NeighborCache<Dim>::SavedState lists;
  lists.builds = in.get<std::uint64_t>("builds");
  lists.displacement = in.get<double>("displacement_since_build");
  const auto list_count = in.get<std::uint64_t>("list position count");
  if (list_count != 0 && list_count != h.particle_count) {
    refuse("checkpoint.list_positions", std::to_string(list_count),
           "must be 0 or the particle count " + std::to_string(h.particle_count));
  }
  for (int d = 0; d < Dim; ++d)
    in.get_values(lists.list_positions[d], list_count, "list positions");
  SimulationAccess::RunTimeState<Dim> run;
  run.gravity = in.get<Vec<Dim>>("gravity");
  const auto wall_count = in.get<std::uint64_t>("moving wall count");
  if (wall_count != expected.moving_walls) {
    refuse("checkpoint.wall_motions", std::to_string(wall_count),
           "the simulation has " + std::to_string(expected.moving_walls) + " moving walls");
  }
  run.wall_motions.resize(wall_count);
  for (WallMotion<Dim>& motion : run.wall_motions) {
    const auto rows = in.get<std::uint64_t>("motion table rows");
    if (rows > data.size() / sizeof(double)) {  // more rows than the file has bytes for
      refuse("checkpoint.wall_motions.rows", std::to_string(rows), "longer than the file");
    }
    in.get_values(motion.table.time, rows, "motion times");
    in.get_values(motion.table.displacement, rows, "motion displacements");
    in.get_values(motion.table.velocity, rows, "motion velocities");
    if (in.get<std::uint8_t>("motion ramp") != 0) {
      typename WallMotion<Dim>::Ramp ramp;
      ramp.start = in.get<double>("ramp start");
      ramp.displacement = in.get<Vec<Dim>>("ramp displacement");
      ramp.velocity = in.get<Vec<Dim>>("ramp velocity");
      motion.ramp = ramp;
    }
  }
  if (in.offset() != data.size()) {
    refuse("checkpoint.layout", std::to_string(data.size() - in.offset()) + " bytes",
           "left over after the stepping state");
  }

  return CheckpointRead<Dim>{std::move(columns),
                             SimulationClock{h.time, static_cast<std::size_t>(h.step)},
                             std::move(lists), std::move(run)};
}

template <int Dim>
void restore_checkpoint(Simulation<Dim>& simulation, const std::filesystem::path& file,
                        CheckpointMatch match) {
  ColumnRegistry layout = SimulationAccess::columns(simulation);
  layout.resize(0);
  CheckpointRead<Dim> read = read_checkpoint_state<Dim>(
      file, CheckpointExpectation{layout, SimulationAccess::built_scene_fingerprint(simulation),
                                  options_fingerprint(simulation.options()), match,
                                  simulation.moving_wall_count()});
  SimulationAccess::restore(simulation, std::move(read.columns), read.clock, std::move(read.lists),
                            std::move(read.run));
}

template void write_checkpoint<2>(const Simulation<2>&, const std::filesystem::path&);
template void write_checkpoint<3>(const Simulation<3>&, const std::filesystem::path&);
template void restore_checkpoint<2>(Simulation<2>&, const std::filesystem::path&, CheckpointMatch);
template void restore_checkpoint<3>(Simulation<3>&, const std::filesystem::path&, CheckpointMatch);
template void write_checkpoint_state<2>(const CheckpointState<2>&, const std::filesystem::path&);
template void write_checkpoint_state<3>(const CheckpointState<3>&, const std::filesystem::path&);
template CheckpointRead<2> read_checkpoint_state<2>(const std::filesystem::path&,
                                                    const CheckpointExpectation&);
template CheckpointRead<3> read_checkpoint_state<3>(const std::filesystem::path&,
                                                    const CheckpointExpectation&);

}  // namespace mps
