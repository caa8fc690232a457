// MemoryCounter: live bytes of the filter's shared structures, kept exact and
// cheap. Objects made with allocate_counted() add their allocation (object and
// reference count block) on creation and remove it when the last owner lets go,
// from any thread. The filter reads the total in O(1) after every update, which
// is what the memory budget needs.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace rbpf {

struct MemoryCounter {
  std::atomic<int64_t> bytes{0};
  std::atomic<int64_t> objects{0};
};

template <typename T>
class CountingAllocator {
 public:
  using value_type = T;
  explicit CountingAllocator(MemoryCounter* counter) : counter_(counter) {}
  template <typename U>
  CountingAllocator(const CountingAllocator<U>& other) : counter_(other.counter()) {}

  T* allocate(size_t n) {
    T* p = std::allocator<T>().allocate(n);  // counted only once it succeeded
    if (counter_) {
      counter_->bytes.fetch_add(static_cast<int64_t>(n * sizeof(T)), std::memory_order_relaxed);
      counter_->objects.fetch_add(1, std::memory_order_relaxed);
    }
    return p;
  }
  void deallocate(T* p, size_t n) {
    if (counter_) {
      counter_->bytes.fetch_sub(static_cast<int64_t>(n * sizeof(T)), std::memory_order_relaxed);
      counter_->objects.fetch_sub(1, std::memory_order_relaxed);
    }
    std::allocator<T>().deallocate(p, n);
  }
  MemoryCounter* counter() const { return counter_; }
  template <typename U>
  bool operator==(const CountingAllocator<U>& o) const { return counter_ == o.counter(); }
  template <typename U>
  bool operator!=(const CountingAllocator<U>& o) const { return counter_ != o.counter(); }

 private:
  MemoryCounter* counter_;
};

// std::make_shared<T>(args...), counted in `counter` (which must outlive the object).
template <typename T, typename... Args>
std::shared_ptr<T> allocate_counted(MemoryCounter* counter, Args&&... args) {
  return std::allocate_shared<T>(CountingAllocator<T>(counter), std::forward<Args>(args)...);
}

}  // namespace rbpf
