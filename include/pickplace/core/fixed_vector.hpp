#pragma once
// A vector of at most N elements stored in place: no heap allocation, and the slots not in use
// are never initialised (IkResult holds 32 solutions; filling them all would cost as much as
// solving). Elements are constructed as they are added and destroyed with the vector; copies
// copy only the elements in use.
#include <cassert>
#include <cstddef>
#include <memory>
#include <new>
#include <utility>

namespace pickplace {

template <class T, std::size_t N>
class FixedVector {
 public:
  FixedVector() noexcept {}  // NOLINT(modernize-use-equals-default): slots stay uninitialised
  FixedVector(const FixedVector& other) { appendAll(other); }
  FixedVector& operator=(const FixedVector& other) {
    if (this != &other) {
      clear();
      appendAll(other);
    }
    return *this;
  }
  ~FixedVector() { clear(); }

  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  T* data() { return storage_.items; }
  const T* data() const { return storage_.items; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size_; }
  T& operator[](std::size_t i) {
    assert(i < size_);
    return storage_.items[i];
  }
  const T& operator[](std::size_t i) const {
    assert(i < size_);
    return storage_.items[i];
  }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  /// Constructs an element at the end and returns it; with no arguments it is
  /// default-initialised (`new T`, not `new T()`: no zeroing before T's own initialisers), to be
  /// filled in place. @pre !full()
  template <class... Args>
  T& emplace_back(Args&&... args) {
    assert(size_ < N);
    T* slot = storage_.items + size_;
    if constexpr (sizeof...(Args) == 0) {
      ::new (static_cast<void*>(slot)) T;
    } else {
      ::new (static_cast<void*>(slot)) T(std::forward<Args>(args)...);
    }
    ++size_;
    return *slot;
  }
  /// @pre !full()
  void push_back(const T& value) { emplace_back(value); }

  void clear() {
    std::destroy_n(storage_.items, size_);
    size_ = 0;
  }

 private:
  void appendAll(const FixedVector& other) {
    std::uninitialized_copy_n(other.storage_.items, other.size_, storage_.items);
    size_ = other.size_;
  }

  /// Raw slots: a union member is not constructed or destroyed with the union.
  union Storage {
    Storage() {}   // NOLINT(modernize-use-equals-default): no element is constructed
    ~Storage() {}  // NOLINT(modernize-use-equals-default): FixedVector destroys what it made
    T items[N];
  } storage_;
  std::size_t size_ = 0;
};

}  // namespace pickplace
