// The coefficient storage of Laurent (laurent.hpp): a small vector with its elements in place up to
// a fixed count. For trivially copyable coefficients (double, float) it is this file's compact
// TrivialSmallVector, whose byte layout the bulk conversions of series_records.hpp read and write
// (a Laurent<double> is one 32-byte record); other coefficient types use
// boost::container::small_vector.
#pragma once

#include <algorithm>
#include <boost/container/small_vector.hpp>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <type_traits>

namespace g4motion::detail::kernels {

// Inline small-buffer storage for trivially copyable coefficients (double, float): N elements in
// place, heap only beyond that. Implements the subset of the vector interface Laurent uses; other
// coefficient types use boost::container::small_vector. Compact: the inline elements share their
// storage with the heap pointer (the heap is in use exactly when capacity > N), and size and
// capacity are 32-bit, so that a Laurent<double> with N = 2 is 32 bytes.
template <class T, std::size_t N>
class TrivialSmallVector {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(N >= 1 && N < (std::size_t{1} << 31));

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;
  static constexpr std::size_t kInlineCapacity = N;

  TrivialSmallVector() noexcept {}
  TrivialSmallVector(const TrivialSmallVector& o) { copy_from(o); }
  TrivialSmallVector(TrivialSmallVector&& o) noexcept { move_from(o); }
  TrivialSmallVector& operator=(const TrivialSmallVector& o) {
    if (this != &o) {
      size_ = 0;
      reserve(o.size_);
      std::memcpy(data(), o.data(), o.size_ * sizeof(T));
      size_ = o.size_;
    }
    return *this;
  }
  TrivialSmallVector& operator=(TrivialSmallVector&& o) noexcept {
    if (this != &o) {
      release();
      move_from(o);
    }
    return *this;
  }
  ~TrivialSmallVector() {
    if (on_heap()) ::operator delete(store_.heap);
  }

  bool on_heap() const { return cap_ > N; }
  // Whether size and capacity sit at these byte offsets (Laurent's vectorized bulk conversions).
  static constexpr bool layout_is(std::size_t size_offset, std::size_t capacity_offset) {
    return offsetof(TrivialSmallVector, store_) == 0 &&
           offsetof(TrivialSmallVector, size_) == size_offset &&
           offsetof(TrivialSmallVector, cap_) == capacity_offset;
  }
  T* data() { return on_heap() ? store_.heap : store_.inline_elements; }
  const T* data() const { return on_heap() ? store_.heap : store_.inline_elements; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return cap_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  T& front() { return data()[0]; }
  const T& front() const { return data()[0]; }
  T& back() { return data()[size_ - 1]; }
  const T& back() const { return data()[size_ - 1]; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size_; }

  void reserve(std::size_t n) {
    if (n <= cap_) return;
    if (n > kMaxSize) throw std::length_error("Laurent: too many coefficients");
    const std::size_t cap =
        std::min<std::size_t>(std::max<std::size_t>(n, 2 * std::size_t{cap_}), kMaxSize);
    T* p = static_cast<T*>(::operator new(cap * sizeof(T)));
    std::memcpy(p, data(), size_ * sizeof(T));
    if (on_heap()) ::operator delete(store_.heap);
    store_.heap = p;
    cap_ = static_cast<std::uint32_t>(cap);
  }
  void clear() { size_ = 0; }
  void push_back(const T& v) {
    if (size_ == cap_) {
      const T copy = v;
      reserve(std::size_t{size_} + 1);
      data()[size_++] = copy;
      return;
    }
    data()[size_++] = v;
  }
  void pop_back() { --size_; }
  // For Laurent's bulk conversions: the first inline element if the vector holds elements, else 0
  // (for a vector on the heap the value is meaningless; callers check on_heap()). No branch.
  T inline_front_or_zero() const noexcept {
    T x;
    std::memcpy(&x, &store_, sizeof x);  // the union's bytes: no inactive member is read
    return size_ != 0 ? x : T(0);
  }
  // Become the n <= 2 <= N inline elements first, second (second is stored even if n < 2).
  // Requires !on_heap().
  void assign_inline_pair(const T& first, const T& second, std::uint32_t n) noexcept
      requires(N >= 2) {
    store_.inline_elements[0] = first;
    store_.inline_elements[1] = second;
    size_ = n;
  }
  void resize(std::size_t n, const T& v = T()) {
    reserve(n);
    for (std::size_t i = size_; i < n; ++i) data()[i] = v;
    size_ = static_cast<std::uint32_t>(n);
  }
  void assign(std::size_t n, const T& v) {
    size_ = 0;
    resize(n, v);
  }
  void assign(const T* first, const T* last) {
    const std::size_t n = static_cast<std::size_t>(last - first);
    if (n <= N && !on_heap()) [[likely]] {  // inline: a fixed trip count, no call to memcpy
      for (std::size_t i = 0; i < N; ++i) {
        if (i < n) store_.inline_elements[i] = first[i];
      }
      size_ = static_cast<std::uint32_t>(n);
      return;
    }
    size_ = 0;
    reserve(n);
    std::memcpy(data(), first, n * sizeof(T));
    size_ = static_cast<std::uint32_t>(n);
  }
  // Insert n copies of v (or one v) at the front.
  void insert(T* pos, std::size_t n, const T& v) {
    const std::size_t at = static_cast<std::size_t>(pos - data());
    const T copy = v;
    reserve(std::size_t{size_} + n);
    T* d = data();
    std::memmove(d + at + n, d + at, (size_ - at) * sizeof(T));
    for (std::size_t i = 0; i < n; ++i) d[at + i] = copy;
    size_ += static_cast<std::uint32_t>(n);
  }
  void insert(T* pos, const T& v) { insert(pos, 1, v); }
  void erase(T* first, T* last) {
    T* d = data();
    std::memmove(first, last, static_cast<std::size_t>(d + size_ - last) * sizeof(T));
    size_ -= static_cast<std::uint32_t>(last - first);
  }

 private:
  static constexpr std::size_t kMaxSize = std::numeric_limits<std::uint32_t>::max() / 2;
  void release() {
    if (on_heap()) ::operator delete(store_.heap);
    store_.heap = nullptr;
    cap_ = N;
    size_ = 0;
  }
  void copy_from(const TrivialSmallVector& o) {
    reserve(o.size_);
    std::memcpy(data(), o.data(), o.size_ * sizeof(T));
    size_ = o.size_;
  }
  void move_from(TrivialSmallVector& o) {
    if (o.on_heap()) {
      store_.heap = o.store_.heap;
      cap_ = o.cap_;
      size_ = o.size_;
      o.store_.heap = nullptr;
      o.cap_ = N;
      o.size_ = 0;
    } else {
      std::memcpy(store_.inline_elements, o.store_.inline_elements, o.size_ * sizeof(T));
      size_ = o.size_;
    }
  }

  union Store {
    T inline_elements[N];
    T* heap;
  } store_{};  // zero-initialized, so that no byte of a fresh vector is indeterminate
  std::uint32_t size_ = 0;
  std::uint32_t cap_ = N;
};

/// Laurent's storage of N coefficients in place: TrivialSmallVector for trivially copyable T.
template <class T, std::size_t N>
using SmallVector = std::conditional_t<std::is_trivially_copyable_v<T>, TrivialSmallVector<T, N>,
                                       boost::container::small_vector<T, N>>;

}  // namespace g4motion::detail::kernels
