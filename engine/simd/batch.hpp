/// @brief The one place that names xsimd: a batch of W lanes of T, with W = 1 the plain scalar.
/// Kernels are written once as templates on W; W = 1 is the scalar path, native_width<T> the
/// widest batch the compile target has (SSE2 without -march: 2 doubles, 4 floats; AVX-512 with
/// MPS_NATIVE=ON: 8 doubles, 16 floats).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <xsimd/xsimd.hpp>

namespace mps::simd {

/// Lanes of the widest native batch of T on the compile target.
template <class T>
inline constexpr std::size_t native_width = xsimd::batch<T>::size;

namespace detail {
template <class T, std::size_t W>
struct BatchOf {
  using type = xsimd::make_sized_batch_t<T, W>;
  static_assert(!std::is_void_v<type>, "no batch of this width on the compile target");
};
template <class T>
struct BatchOf<T, 1> {
  using type = T;
};
}  // namespace detail

/// W lanes of T: T itself for W = 1, an xsimd batch otherwise.
template <class T, std::size_t W>
using Batch = typename detail::BatchOf<T, W>::type;

/// Every lane equal to value.
template <std::size_t W, class T>
Batch<T, W> broadcast(T value) {
  if constexpr (W == 1)
    return value;
  else
    return Batch<T, W>(value);
}

/// W consecutive values from memory (no alignment needed); U is the stored type, converted to T.
template <std::size_t W, class T, class U>
Batch<T, W> load(const U* values) {
  if constexpr (W == 1)
    return static_cast<T>(*values);
  else
    return Batch<T, W>::load_unaligned(values);
}

/// Lane l = base[index[l]] (a neighbour gather); U is the stored type, converted to T.
template <std::size_t W, class T, class U>
Batch<T, W> gather(const U* base, const std::uint32_t* index) {
  if constexpr (W == 1) {
    return static_cast<T>(base[*index]);
  } else {
    alignas(Batch<T, W>) T lanes[W];
    for (std::size_t l = 0; l < W; ++l)
      lanes[l] = static_cast<T>(base[index[l]]);
    return Batch<T, W>::load_aligned(lanes);
  }
}

/// Sum of the lanes, in a fixed order (the same bits on every call).
template <class B>
auto reduce_add(const B& batch) {
  if constexpr (std::is_arithmetic_v<B>)
    return batch;
  else
    return xsimd::hadd(batch);
}

/// Per lane: the smaller of a and b (b where they compare equal, as std::min(b, a)).
template <class B>
B minimum(const B& a, const B& b) {
  if constexpr (std::is_arithmetic_v<B>)
    return a < b ? a : b;
  else
    return xsimd::select(a < b, a, b);
}

/// Smallest lane, found in a fixed order (the same bits on every call).
template <class B>
auto reduce_min(const B& batch) {
  if constexpr (std::is_arithmetic_v<B>) {
    return batch;
  } else {
    alignas(B) typename B::value_type lanes[B::size];
    batch.store_aligned(lanes);
    auto lowest = lanes[0];
    for (std::size_t l = 1; l < B::size; ++l)
      lowest = minimum(lanes[l], lowest);
    return lowest;
  }
}

/// Per lane: sqrt.
template <class B>
B sqrt(const B& batch) {
  if constexpr (std::is_arithmetic_v<B>)
    return std::sqrt(batch);
  else
    return xsimd::sqrt(batch);
}

/// Per lane: condition ? yes : no, the condition computed from two batches by compare.
template <class B, class Condition>
B select(const Condition& condition, const B& yes, const B& no) {
  if constexpr (std::is_arithmetic_v<B>)
    return condition ? yes : no;
  else
    return xsimd::select(condition, yes, no);
}

/// Per lane: a && b for the results of two comparisons.
template <class Condition>
Condition both(const Condition& a, const Condition& b) {
  if constexpr (std::is_same_v<Condition, bool>)
    return a && b;
  else
    return a & b;
}

}  // namespace mps::simd
