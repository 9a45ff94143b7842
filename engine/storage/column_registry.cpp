/// @brief Column registry: resize and permute every registered column together.
#include "storage/column_registry.hpp"

#include <stdexcept>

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

}  // namespace mps
