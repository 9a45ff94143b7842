/// @brief Reference data for the tests: the Martin & Moyce (1952) table, Lobovsky et al.
/// (2014)'s impact pressures, the converged VOF answer of the dam break, and linear
/// interpolation.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace mps::testing {

/// Linear interpolation in a table of (x, y) sorted by x; clamps outside.
inline double interpolate(const std::vector<std::pair<double, double>>& table, double x) {
  if (x <= table.front().first)
    return table.front().second;
  if (x >= table.back().first)
    return table.back().second;
  const auto upper =
      std::lower_bound(table.begin(), table.end(), x,
                       [](const std::pair<double, double>& p, double v) { return p.first < v; });
  const auto lower = upper - 1;
  const double s = (x - lower->first) / (upper->first - lower->first);
  return lower->second + s * (upper->second - lower->second);
}

/// Rows of the given kind from the reference csv (kind,T,Z; '#' lines are comments).
inline std::vector<std::pair<double, double>> read_reference(const std::string& file,
                                                             const std::string& kind) {
  std::ifstream in(file);
  REQUIRE(in);
  std::vector<std::pair<double, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("kind,", 0) == 0)
      continue;
    std::istringstream fields(line);
    std::string name, t, z;
    std::getline(fields, name, ',');
    std::getline(fields, t, ',');
    std::getline(fields, z, ',');
    if (name == kind)
      rows.emplace_back(std::stod(t), std::stod(z));
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

/// The reference file shipped with the tests.
inline std::string martin_moyce_file() {
  return std::string(MPS_REFERENCE_DIR) + "/martin_moyce_1952_n2_2.csv";
}

/// Lobovsky et al. (2014)'s impact pressures, H = 300 mm (rows kind, z_mm, value).
inline std::string lobovsky_file() {
  return std::string(MPS_REFERENCE_DIR) + "/lobovsky_2014_h300.csv";
}

/// The dam break's converged answer: OpenFOAM interFoam (VOF) fronts and heights at several cell
/// counts per L (scripts/vof_dam_break.py; columns cells_per_L,t,T,Z,tau,H).
inline std::string vof_dam_break_file() {
  return std::string(MPS_REFERENCE_DIR) + "/vof_interfoam_dam_break_2d.csv";
}

/// The finest case of the VOF file: (T, Z) for `front`, (tau, H) for `height`.
inline std::vector<std::pair<double, double>> read_finest_vof(const std::string& file,
                                                              const std::string& kind) {
  std::ifstream in(file);
  REQUIRE(in);
  std::vector<std::pair<int, std::pair<double, double>>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("cells_per_L,", 0) == 0)
      continue;
    std::istringstream fields(line);
    std::string value[6];
    for (auto& v : value)
      std::getline(fields, v, ',');
    const int cells = std::stoi(value[0]);
    rows.emplace_back(cells, kind == "front"
                                 ? std::make_pair(std::stod(value[2]), std::stod(value[3]))
                                 : std::make_pair(std::stod(value[4]), std::stod(value[5])));
  }
  REQUIRE(!rows.empty());
  int finest = 0;
  for (const auto& row : rows)
    finest = std::max(finest, row.first);
  std::vector<std::pair<double, double>> curve;
  for (const auto& row : rows) {
    if (row.first == finest)
      curve.push_back(row.second);
  }
  std::sort(curve.begin(), curve.end());
  return curve;
}

}  // namespace mps::testing
