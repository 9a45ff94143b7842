/// @brief One registry of per-particle columns: every column is resized and permuted together,
/// so a Morton reorder cannot forget an array (manifold's Permute, SPlisHSPlasH's field registry).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mps {

/// Typed index of a column in a ColumnRegistry.
template <class T>
struct ColumnHandle {
  std::size_t index = static_cast<std::size_t>(-1);
};

class ColumnRegistry {
 public:
  ColumnRegistry() = default;
  ColumnRegistry(const ColumnRegistry& other);
  ColumnRegistry& operator=(const ColumnRegistry& other);
  ColumnRegistry(ColumnRegistry&&) noexcept = default;
  ColumnRegistry& operator=(ColumnRegistry&&) noexcept = default;
  ~ColumnRegistry() = default;

  /// Registers a column of `size()` values initialised to `initial`.
  template <class T>
  ColumnHandle<T> add(std::string name, T initial = T{}) {
    columns_.push_back(std::make_unique<Typed<T>>(std::move(name), size_, initial));
    return ColumnHandle<T>{columns_.size() - 1};
  }

  template <class T>
  std::span<T> get(ColumnHandle<T> handle) {
    return static_cast<Typed<T>&>(*columns_[handle.index]).values;
  }
  template <class T>
  std::span<const T> get(ColumnHandle<T> handle) const {
    return static_cast<const Typed<T>&>(*columns_[handle.index]).values;
  }

  std::size_t size() const noexcept { return size_; }
  std::size_t column_count() const noexcept { return columns_.size(); }
  const std::string& column_name(std::size_t column) const { return columns_[column]->name; }
  /// The index of the column registered as `name`; std::out_of_range naming it if there is none.
  std::size_t column_index(std::string_view name) const;
  /// Bytes held per particle by all columns.
  std::size_t bytes_per_particle() const;

  /// Resizes every column; new entries take each column's initial value.
  void resize(std::size_t size);
  /// Reorders every column: new[k] = old[new_to_old[k]]. new_to_old must be a permutation.
  void permute(std::span<const std::uint32_t> new_to_old);
  /// Copies all values from a registry with the same columns (a saved state).
  void copy_values_from(const ColumnRegistry& other);

  /// What a column's values are, for code that stores columns generically (checkpoints):
  /// 'f' floating point, 'i' signed integer, 'u' unsigned integer (and bool), 'e' enumeration,
  /// 'r' other trivially copyable; `bytes` is sizeof of one value.
  struct ValueType {
    char code = 'r';
    std::size_t bytes = 0;
    bool operator==(const ValueType&) const = default;
  };
  ValueType value_type(std::size_t column) const { return columns_[column]->value_type(); }
  /// The raw bytes of a column's values (size() * value_type().bytes). Throws std::logic_error
  /// for a column whose values are not trivially copyable.
  std::span<const std::byte> column_bytes(std::size_t column) const {
    return columns_[column]->bytes();
  }
  std::span<std::byte> column_bytes(std::size_t column) { return columns_[column]->bytes(); }

  /// Appends the values of every column at `rows`, row after row, to `out` (row_bytes() each):
  /// what a particle that leaves one store for another takes with it.
  void pack_rows(std::span<const std::uint32_t> rows, std::vector<std::byte>& out) const;
  /// Appends rows packed by pack_rows of a registry with the same columns; returns the index
  /// of the first new row. Throws std::invalid_argument where the bytes are not whole rows.
  std::size_t append_rows(std::span<const std::byte> packed);
  /// Keeps the rows where keep[i] != 0, in order (the others are gone).
  void keep_rows(std::span<const std::uint8_t> keep);
  /// Bytes of one packed row: bytes_per_particle().
  std::size_t row_bytes() const { return bytes_per_particle(); }

 private:
  struct Column {
    explicit Column(std::string column_name) : name(std::move(column_name)) {}
    virtual ~Column() = default;
    virtual void resize(std::size_t size) = 0;
    virtual void permute(std::span<const std::uint32_t> new_to_old) = 0;
    virtual std::size_t value_bytes() const = 0;
    virtual std::unique_ptr<Column> clone() const = 0;
    virtual void copy_values_from(const Column& other) = 0;
    virtual ValueType value_type() const = 0;
    virtual std::span<std::byte> bytes() = 0;
    std::string name;
  };
  template <class T>
  struct Typed final : Column {
    Typed(std::string column_name, std::size_t size, T initial_value)
        : Column(std::move(column_name)), values(size, initial_value), initial(initial_value) {}
    void resize(std::size_t size) override { values.resize(size, initial); }
    void permute(std::span<const std::uint32_t> new_to_old) override {
      std::vector<T> reordered(new_to_old.size());
      for (std::size_t k = 0; k < new_to_old.size(); ++k)
        reordered[k] = values[new_to_old[k]];
      values.swap(reordered);
    }
    std::size_t value_bytes() const override { return sizeof(T); }
    std::unique_ptr<Column> clone() const override { return std::make_unique<Typed>(*this); }
    void copy_values_from(const Column& other) override {
      values = static_cast<const Typed&>(other).values;
    }
    ValueType value_type() const override {
      if constexpr (std::is_floating_point_v<T>)
        return {'f', sizeof(T)};
      else if constexpr (std::is_enum_v<T>)
        return {'e', sizeof(T)};
      else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>)
        return {'i', sizeof(T)};
      else if constexpr (std::is_integral_v<T>)
        return {'u', sizeof(T)};
      else
        return {'r', sizeof(T)};
    }
    std::span<std::byte> bytes() override {
      if constexpr (std::is_trivially_copyable_v<T>) {
        return std::as_writable_bytes(std::span<T>(values));
      } else {
        throw std::logic_error("ColumnRegistry: column '" + name + "' is not trivially copyable");
      }
    }
    std::vector<T> values;
    T initial;
  };

  std::vector<std::unique_ptr<Column>> columns_;
  std::size_t size_ = 0;
};

}  // namespace mps
