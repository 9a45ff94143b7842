/// @brief VTK XML output: the .vtu files parse (header, appended raw binary with UInt64 size
/// headers) and give back the particles written; the .pvd collection lists the frames.
/// Format: VTK file formats guide, "XML File Formats" (appended data start after '_').
#include <catch2/catch.hpp>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "mps/async_writer.hpp"
#include "mps/error.hpp"
#include "mps/vtk_writer.hpp"
#include "storage/particle_store.hpp"

namespace fs = std::filesystem;

namespace {

/// A fresh folder under the system temp folder, removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device device;
    path = fs::temp_directory_path() /
           ("mps_test_vtk_" + std::to_string(device()) + "_" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  REQUIRE(in);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct ArrayInfo {
  std::string type;
  int components = 0;
  std::size_t offset = 0;
};

/// A parsed .vtu: attributes of the Piece, the DataArrays by name and the appended bytes.
struct Vtu {
  std::size_t points = 0, cells = 0;
  std::map<std::string, ArrayInfo> arrays;
  std::string appended;  // the bytes after '_' up to the closing tag's leading newline

  explicit Vtu(const std::string& text) {
    REQUIRE(text.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"", 0) == 0);
    REQUIRE(text.find("byte_order=\"LittleEndian\"") != std::string::npos);
    REQUIRE(text.find("header_type=\"UInt64\"") != std::string::npos);
    const std::string start_tag = "<AppendedData encoding=\"raw\">";
    const std::size_t start = text.find(start_tag);
    REQUIRE(start != std::string::npos);
    const std::string xml = text.substr(0, start);  // header only: binary may contain anything
    std::smatch m;
    REQUIRE(std::regex_search(
        xml, m, std::regex("<Piece NumberOfPoints=\"(\\d+)\" NumberOfCells=\"(\\d+)\">")));
    points = std::stoul(m[1]);
    cells = std::stoul(m[2]);
    const std::regex array_regex(
        "<DataArray type=\"(\\w+)\" Name=\"(\\w+)\" NumberOfComponents=\"(\\d+)\" "
        "format=\"appended\" "
        "offset=\"(\\d+)\"/>");
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), array_regex);
         it != std::sregex_iterator(); ++it) {
      arrays[(*it)[2]] = ArrayInfo{(*it)[1], std::stoi((*it)[3]), std::stoul((*it)[4])};
    }
    const std::size_t underscore = text.find('_', start + start_tag.size());
    REQUIRE(underscore != std::string::npos);
    // Only whitespace between the tag and the '_' marker.
    for (std::size_t k = start + start_tag.size(); k < underscore; ++k)
      REQUIRE(std::isspace(static_cast<unsigned char>(text[k])));
    const std::string end_tag = "\n  </AppendedData>\n</VTKFile>\n";
    REQUIRE(text.size() >= end_tag.size());
    REQUIRE(text.compare(text.size() - end_tag.size(), end_tag.size(), end_tag) == 0);
    appended = text.substr(underscore + 1, text.size() - end_tag.size() - underscore - 1);
  }

  /// The values of one array: checks its UInt64 byte-count header.
  template <class T>
  std::vector<T> values(const std::string& name, std::size_t expected_count) const {
    const auto found = arrays.find(name);
    REQUIRE(found != arrays.end());
    const std::size_t offset = found->second.offset;
    REQUIRE(offset + sizeof(std::uint64_t) <= appended.size());
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, appended.data() + offset, sizeof bytes);
    REQUIRE(bytes == expected_count * sizeof(T));
    REQUIRE(offset + sizeof bytes + bytes <= appended.size());
    std::vector<T> out(expected_count);
    if (bytes > 0)
      std::memcpy(out.data(), appended.data() + offset + sizeof bytes, bytes);
    return out;
  }
};

template <int Dim>
mps::ParticleStore<Dim> sample_particles(std::size_t n, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  mps::ParticleStore<Dim> store;
  for (std::size_t i = 0; i < n; ++i) {
    mps::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = u(random) * std::pow(10.0, d);
    store.append(p, static_cast<mps::ParticleKind>(i % 3));
    for (int d = 0; d < Dim; ++d)
      store.velocity(d)[i] = u(random);
    store.pressure()[i] = 1000 * u(random);
    store.number_density()[i] = 6 + u(random);
  }
  // Reverse the storage so that ids differ from indices.
  std::vector<std::uint32_t> reverse(n);
  for (std::size_t k = 0; k < n; ++k)
    reverse[k] = static_cast<std::uint32_t>(n - 1 - k);
  store.columns().permute(reverse);
  return store;
}

template <int Dim>
void check_vtu(const fs::path& file, const mps::ParticleView<Dim>& view) {
  const Vtu vtu(read_all(file));
  const std::size_t n = view.size();
  CHECK(vtu.points == n);
  CHECK(vtu.cells == n);
  REQUIRE(vtu.arrays.count("position") == 1);
  CHECK(vtu.arrays.at("position").type == "Float64");
  CHECK(vtu.arrays.at("position").components == 3);
  CHECK(vtu.arrays.at("velocity").components == 3);
  CHECK(vtu.arrays.at("pressure").type == "Float64");
  CHECK(vtu.arrays.at("id").type == "Int32");

  const auto position = vtu.values<double>("position", 3 * n);
  const auto velocity = vtu.values<double>("velocity", 3 * n);
  const auto pressure = vtu.values<double>("pressure", n);
  const auto number_density = vtu.values<double>("number_density", n);
  const auto id = vtu.values<std::int32_t>("id", n);
  const auto kind = vtu.values<std::int32_t>("kind", n);
  const auto connectivity = vtu.values<std::int64_t>("connectivity", n);
  const auto offsets = vtu.values<std::int64_t>("offsets", n);
  const auto types = vtu.values<std::uint8_t>("types", n);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      // Positions are padded with 0 to three components in 2D; the bits are the input's.
      const double p = d < Dim ? view.position[d][i] : 0.0;
      const double v = d < Dim ? view.velocity[d][i] : 0.0;
      if (std::memcmp(&position[3 * i + d], &p, sizeof p) != 0)
        ++wrong;
      if (velocity[3 * i + d] != v)
        ++wrong;
    }
    if (pressure[i] != view.pressure[i] || number_density[i] != view.number_density[i])
      ++wrong;
    if (id[i] != static_cast<std::int32_t>(view.id[i]))
      ++wrong;
    if (kind[i] != static_cast<std::int32_t>(view.kind[i]))
      ++wrong;
    if (connectivity[i] != static_cast<std::int64_t>(i) ||
        offsets[i] != static_cast<std::int64_t>(i + 1))
      ++wrong;
    if (types[i] != 1)
      ++wrong;  // VTK_VERTEX
  }
  CHECK(wrong == 0);
  // The blocks tile the appended data: every array's offset is unique and the last one ends it.
  std::size_t total = 0;
  for (const auto& [name, info] : vtu.arrays) {
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, vtu.appended.data() + info.offset, sizeof bytes);
    total += sizeof bytes + bytes;
  }
  CHECK(total == vtu.appended.size());
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("write_vtu writes a parsable file with the particles' bits", "[io]",
                       ((int Dim), Dim), 2, 3) {
  TempDir dir;
  for (const std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(257)}) {
    INFO("n = " << n);
    const auto store = sample_particles<Dim>(n, 3u + static_cast<unsigned>(n));
    const fs::path file = dir.path / ("frame_" + std::to_string(n) + ".vtu");
    mps::write_vtu(file, store.view());
    check_vtu<Dim>(file, store.view());
  }
}

TEMPLATE_TEST_CASE_SIG("VtkSeriesWriter writes frames and a .pvd that lists them", "[io]",
                       ((int Dim), Dim), 2, 3) {
  TempDir dir;
  const fs::path out = dir.path / "nested" / "output";  // created on demand
  mps::VtkSeriesWriter writer(out, "run");
  CHECK(fs::is_directory(out));
  CHECK(writer.collection_path() == out / "run.pvd");
  const double times[] = {0.0, 0.025, 0.05};
  std::vector<mps::ParticleStore<Dim>> stores;
  for (int frame = 0; frame < 3; ++frame) {
    stores.push_back(sample_particles<Dim>(50 + 10 * frame, 40u + frame));
    writer.write_frame(times[frame], stores.back().view());
    CHECK(writer.frames() == static_cast<std::size_t>(frame + 1));
    // The collection is rewritten after every frame: it lists exactly the frames so far.
    const std::string pvd = read_all(writer.collection_path());
    REQUIRE(pvd.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"", 0) == 0);
    CHECK(pvd.find("</Collection>") != std::string::npos);
    const std::regex dataset("<DataSet timestep=\"([^\"]+)\" part=\"0\" file=\"([^\"]+)\"/>");
    std::vector<std::pair<double, std::string>> listed;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), dataset);
         it != std::sregex_iterator(); ++it) {
      listed.emplace_back(std::stod((*it)[1]), (*it)[2]);
    }
    REQUIRE(listed.size() == static_cast<std::size_t>(frame + 1));
    for (int k = 0; k <= frame; ++k) {
      CHECK(listed[k].first == Approx(times[k]).margin(1e-12));
      CHECK(listed[k].second == "run_" + std::to_string(k) + ".vtu");
      // File names are relative to the .pvd and each frame holds its own particles.
      check_vtu<Dim>(out / listed[k].second, stores[k].view());
    }
  }
}

TEST_CASE("an unwritable output folder throws InputError", "[io]") {
  TempDir dir;
  const fs::path regular = dir.path / "a_file";
  std::ofstream(regular) << "not a folder";
  REQUIRE(fs::is_regular_file(regular));
  CHECK_THROWS_AS(mps::VtkSeriesWriter(regular / "sub", "run"), mps::InputError);
  CHECK_THROWS_AS(mps::VtkSeriesWriter(regular, "run"), mps::InputError);  // exists, not a folder
  const auto store = sample_particles<2>(5, 1u);
  CHECK_THROWS_AS(mps::write_vtu(regular / "frame.vtu", store.view()), mps::InputError);
  CHECK_THROWS_AS(mps::write_vtu(dir.path / "missing" / "frame.vtu", store.view()),
                  mps::InputError);
  try {
    mps::VtkSeriesWriter writer(regular / "sub", "run");
    FAIL("no InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "output directory");
    CHECK(error.value().find("a_file") != std::string::npos);
  }
}

TEST_CASE("AsyncFrameWriter writes snapshots in order off the calling thread", "[io]") {
  TempDir dir;
  auto store = sample_particles<2>(300, 11);
  std::vector<mps::ParticleStore<2>> expected;
  {
    mps::AsyncFrameWriter<2> writer(dir.path, "frames", 2);
    for (int frame = 0; frame < 5; ++frame) {
      writer.submit(0.1 * frame, store.view());
      expected.push_back(store);
      // The simulation moves on at once: the frame must hold the values at submit time.
      for (std::size_t i = 0; i < store.size(); ++i)
        store.pressure()[i] += 1.0;
    }
    writer.finish();
    CHECK(writer.frames_written() == 5);
  }
  const std::string pvd = read_all(dir.path / "frames.pvd");
  for (int frame = 0; frame < 5; ++frame) {
    INFO("frame " << frame);
    CHECK(pvd.find("file=\"frames_" + std::to_string(frame) + ".vtu\"") != std::string::npos);
    check_vtu<2>(dir.path / ("frames_" + std::to_string(frame) + ".vtu"), expected[frame].view());
  }
}

TEST_CASE("AsyncFrameWriter rethrows a failed background write", "[io]") {
  TempDir dir;
  const fs::path target = dir.path / "out";
  auto store = sample_particles<2>(10, 3);
  mps::AsyncFrameWriter<2> writer(target, "frames");
  // Replace the folder by a regular file after the writer checked it: the write must fail.
  fs::remove_all(target);
  std::ofstream(target) << "not a folder";
  writer.submit(0.0, store.view());
  CHECK_THROWS_AS(writer.finish(), mps::InputError);
}
