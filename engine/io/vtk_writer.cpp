/// @brief VTK XML UnstructuredGrid writer (binary appended, raw, UInt64 headers) and .pvd
/// collections (format: VTK file formats guide, "XML File Formats").
#include "mps/vtk_writer.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "mps/error.hpp"

namespace mps {
namespace {

/// Appended data blocks: each is a UInt64 byte count followed by the raw bytes.
class AppendedData {
 public:
  template <class T>
  std::size_t add(const std::vector<T>& values) {
    const std::size_t offset = bytes_.size();
    const std::uint64_t count = values.size() * sizeof(T);
    append(&count, sizeof count);
    append(values.data(), count);
    return offset;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void append(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  std::string bytes_;
};

void write_file(const std::filesystem::path& file, const std::string& header,
                const std::string& payload, const std::string& footer) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << header << payload << footer;
  out.close();
  if (!out)
    throw InputError("output file", file.string(), "could not be written");
}

}  // namespace

template <int Dim>
void write_vtu(const std::filesystem::path& file, const ParticleView<Dim>& particles) {
  const std::size_t n = particles.size();
  std::vector<double> points(3 * n, 0.0), velocity(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) {
      points[3 * i + d] = particles.position[d][i];
      velocity[3 * i + d] = particles.velocity[d][i];
    }
  }
  std::vector<double> pressure(particles.pressure.begin(), particles.pressure.end());
  std::vector<double> number_density(particles.number_density.begin(),
                                     particles.number_density.end());
  std::vector<std::int32_t> kind(n), id(n), condition(n);
  std::vector<std::int64_t> connectivity(n), offsets(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    kind[i] = static_cast<std::int32_t>(particles.kind[i]);
    condition[i] = static_cast<std::int32_t>(particles.condition[i]);
    id[i] = static_cast<std::int32_t>(particles.id[i]);
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  AppendedData data;
  std::ostringstream xml;
  auto array = [&](const char* type, const char* name, int components, std::size_t offset) {
    xml << "        <DataArray type=\"" << type << "\" Name=\"" << name
        << "\" NumberOfComponents=\"" << components << "\" format=\"appended\" offset=\"" << offset
        << "\"/>\n";
  };
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
      << "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  array("Float64", "velocity", 3, data.add(velocity));
  array("Float64", "pressure", 1, data.add(pressure));
  array("Float64", "number_density", 1, data.add(number_density));
  array("Int32", "kind", 1, data.add(kind));
  array("Int32", "condition", 1, data.add(condition));
  array("Int32", "id", 1, data.add(id));
  xml << "      </PointData>\n      <Points>\n";
  array("Float64", "position", 3, data.add(points));
  xml << "      </Points>\n      <Cells>\n";
  array("Int64", "connectivity", 1, data.add(connectivity));
  array("Int64", "offsets", 1, data.add(offsets));
  array("UInt8", "types", 1, data.add(types));
  xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
      << "  <AppendedData encoding=\"raw\">\n_";
  write_file(file, xml.str(), data.bytes(), "\n  </AppendedData>\n</VTKFile>\n");
}

VtkSeriesWriter::VtkSeriesWriter(std::filesystem::path directory, std::string base_name)
    : directory_(std::move(directory)), base_name_(std::move(base_name)) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error || !std::filesystem::is_directory(directory_)) {
    throw InputError("output directory", directory_.string(),
                     "could not be created" + (error ? ": " + error.message() : std::string()));
  }
}

std::filesystem::path VtkSeriesWriter::collection_path() const {
  return directory_ / (base_name_ + ".pvd");
}

template <int Dim>
void VtkSeriesWriter::write_frame(double time, const ParticleView<Dim>& particles) {
  std::ostringstream name;
  name << base_name_ << "_" << frames_.size() << ".vtu";
  write_vtu(directory_ / name.str(), particles);
  frames_.emplace_back(time, name.str());
  write_collection();
}

void VtkSeriesWriter::record_frame(double time, std::string file) {
  frames_.emplace_back(time, std::move(file));
  write_collection();
}

void write_pvtu(const std::filesystem::path& file, const std::vector<std::string>& pieces) {
  std::ostringstream xml;
  auto array = [&](const char* type, const char* name, int components) {
    xml << "      <PDataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
        << components << "\"/>\n";
  };
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <PUnstructuredGrid GhostLevel=\"0\">\n"
      << "    <PPointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  // The arrays of write_vtu, in its order.
  array("Float64", "velocity", 3);
  array("Float64", "pressure", 1);
  array("Float64", "number_density", 1);
  array("Int32", "kind", 1);
  array("Int32", "condition", 1);
  array("Int32", "id", 1);
  xml << "    </PPointData>\n    <PPoints>\n";
  array("Float64", "position", 3);
  xml << "    </PPoints>\n";
  for (const std::string& piece : pieces)
    xml << "    <Piece Source=\"" << piece << "\"/>\n";
  xml << "  </PUnstructuredGrid>\n</VTKFile>\n";
  write_file(file, xml.str(), "", "");
}

void VtkSeriesWriter::write_collection() const {
  std::ostringstream xml;
  xml.precision(10);
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  for (const auto& [time, file] : frames_) {
    xml << "    <DataSet timestep=\"" << time << "\" part=\"0\" file=\"" << file << "\"/>\n";
  }
  xml << "  </Collection>\n</VTKFile>\n";
  write_file(collection_path(), xml.str(), "", "");
}

template void write_vtu<2>(const std::filesystem::path&, const ParticleView<2>&);
template void write_vtu<3>(const std::filesystem::path&, const ParticleView<3>&);
template void VtkSeriesWriter::write_frame<2>(double, const ParticleView<2>&);
template void VtkSeriesWriter::write_frame<3>(double, const ParticleView<3>&);

}  // namespace mps
