/// @brief Column registry: resize and permute every registered column together.
#include "storage/column_registry.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

namespace mps {

ColumnRegistry::ColumnRegistry(const ColumnRegistry& other) : size_(other.size_) {
  columns_.reserve(other.columns_.size());
  for (const auto& column : other.columns_)
    columns_.push_back(column->clone());
}

ColumnRegistry& ColumnRegistry::operator=(const ColumnRegistry& other) {
  if (this != &other)
    *this = ColumnRegistry(other);
  return *this;
}

void ColumnRegistry::copy_values_from(const ColumnRegistry& other) {
  if (other.columns_.size() != columns_.size()) {
    throw std::logic_error("ColumnRegistry::copy_values_from: different columns");
  }
  for (std::size_t c = 0; c < columns_.size(); ++c)
    columns_[c]->copy_values_from(*other.columns_[c]);
  size_ = other.size_;
}

std::size_t ColumnRegistry::column_index(std::string_view name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c]->name == name)
      return c;
  }
  throw std::out_of_range("ColumnRegistry: no column named '" + std::string(name) + "'");
}

std::size_t ColumnRegistry::bytes_per_particle() const {
  std::size_t bytes = 0;
  for (const auto& column : columns_)
    bytes += column->value_bytes();
  return bytes;
}

void ColumnRegistry::resize(std::size_t size) {
  for (auto& column : columns_)
    column->resize(size);
  size_ = size;
}

void ColumnRegistry::permute(std::span<const std::uint32_t> new_to_old) {
  if (new_to_old.size() != size_) {
    throw std::logic_error("ColumnRegistry::permute: permutation length differs from size");
  }
  for (auto& column : columns_)
    column->permute(new_to_old);
}

void ColumnRegistry::pack_rows(std::span<const std::uint32_t> rows,
                               std::vector<std::byte>& out) const {
  std::size_t offset = out.size();
  out.resize(offset + rows.size() * row_bytes());
  for (const std::uint32_t row : rows) {
    for (const auto& column : columns_) {
      const std::size_t bytes = column->value_bytes();
      std::memcpy(out.data() + offset, column->bytes().data() + row * bytes, bytes);
      offset += bytes;
    }
  }
}

std::size_t ColumnRegistry::append_rows(std::span<const std::byte> packed) {
  const std::size_t bytes_per_row = row_bytes();
  if (bytes_per_row == 0 || packed.size() % bytes_per_row != 0) {
    throw std::invalid_argument("ColumnRegistry::append_rows: " + std::to_string(packed.size()) +
                                " bytes are not whole rows of " + std::to_string(bytes_per_row));
  }
  const std::size_t first = size_;
  const std::size_t count = packed.size() / bytes_per_row;
  resize(first + count);
  std::size_t offset = 0;
  for (std::size_t row = first; row < first + count; ++row) {
    for (auto& column : columns_) {
      const std::size_t bytes = column->value_bytes();
      std::memcpy(column->bytes().data() + row * bytes, packed.data() + offset, bytes);
      offset += bytes;
    }
  }
  return first;
}

void ColumnRegistry::keep_rows(std::span<const std::uint8_t> keep) {
  if (keep.size() != size_)
    throw std::logic_error("ColumnRegistry::keep_rows: mask length differs from size");
  std::vector<std::uint32_t> kept;
  kept.reserve(size_);
  for (std::size_t i = 0; i < size_; ++i) {
    if (keep[i])
      kept.push_back(static_cast<std::uint32_t>(i));
  }
  for (auto& column : columns_)
    column->permute(kept);
  size_ = kept.size();
}

}  // namespace mps
