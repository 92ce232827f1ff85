// RingBuffer: a bounded history. push() overwrites the oldest element once full; the
// slots are reused, so pushing into a full buffer of vectors or strings does not allocate
// once their capacities have grown. Index 0 is the oldest element.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "selfsim/util/error.hpp"

namespace selfsim::belief_system {

template <typename T>
class RingBuffer {
 public:
  explicit RingBuffer(std::size_t capacity) : slots_(capacity) {
    if (capacity == 0) throw Error("a ring buffer needs a capacity of at least 1");
  }

  // The slot the next element goes into: assign to it (reusing its storage) or push(value).
  T& push_slot() {
    T& slot = slots_[(begin_ + size_) % slots_.size()];
    if (size_ < slots_.size())
      ++size_;
    else
      begin_ = (begin_ + 1) % slots_.size();
    return slot;
  }
  void push(const T& value) { push_slot() = value; }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return slots_.size(); }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  // i-th oldest (0 = oldest); i < size().
  [[nodiscard]] const T& operator[](std::size_t i) const { return slots_[(begin_ + i) % slots_.size()]; }
  [[nodiscard]] const T& at(std::size_t i) const {
    if (i >= size_) throw Error("ring buffer index " + std::to_string(i) + " out of range");
    return (*this)[i];
  }
  [[nodiscard]] const T& newest() const { return (*this)[size_ - 1]; }
  [[nodiscard]] const T& oldest() const { return (*this)[0]; }
  void clear() noexcept { begin_ = size_ = 0; }

 private:
  std::vector<T> slots_;
  std::size_t begin_ = 0;
  std::size_t size_ = 0;
};

}  // namespace selfsim::belief_system
