#pragma once
// A bounded, lock-free queue for one producer thread and one consumer thread:
// a tablet's reader thread pushes pen samples, the animation loop pops them
// before Figure::update. Neither side ever blocks or allocates; when the
// consumer falls behind, new samples are dropped and counted (a stale pen is
// worse than a missing sample).

#include <atomic>
#include <cstddef>
#include <memory>

namespace penmime::tablet {

template <typename T>
class SpscQueue {
 public:
  // Holds up to `capacity` items (rounded up to a power of two).
  explicit SpscQueue(size_t capacity) : mask_(round_up_to_power_of_two(capacity) - 1) {
    slots_ = std::make_unique<T[]>(mask_ + 1);
  }

  // Producer only. False (and counted) when the queue is full.
  bool push(const T& item) {
    const size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) > mask_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[tail & mask_] = item;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. False when the queue is empty.
  bool pop(T& item) {
    const size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    item = slots_[head & mask_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  size_t capacity() const { return mask_ + 1; }
  size_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  static size_t round_up_to_power_of_two(size_t n) {
    size_t p = 1;
    while (p < n) p <<= 1;
    return p;
  }

  // Head and tail on separate cache lines so the two threads do not share one.
  static constexpr size_t kLine = 64;
  alignas(kLine) std::atomic<size_t> head_{0};
  alignas(kLine) std::atomic<size_t> tail_{0};
  alignas(kLine) std::atomic<size_t> dropped_{0};
  size_t mask_;
  std::unique_ptr<T[]> slots_;
};

}  // namespace penmime::tablet
