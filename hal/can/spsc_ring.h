#pragma once
// Single-producer single-consumer ring buffer, lock-free and ISR-safe: one side (e.g. a CAN RX
// interrupt) only pushes, the other (the control loop) only pops, or the other way round for TX.
// No OS, no heap, no disabling of interrupts. Correct on a single-core Cortex-M (ISR vs thread)
// and between two threads: indices are std::atomic<uint32_t> (lock-free plain loads/stores on
// ARMv7-M), the producer publishes a slot with a release store of `tail`, the consumer frees it
// with a release store of `head`.
//
// Capacity is a power of two so the free-running 32-bit indices stay consistent when they wrap.
// The algorithm lives in SpscRingBase<T> (compiled once per element type); SpscRing<T, N> adds
// the storage.
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace hqpctl::hal {

template <typename T>
class SpscRingBase {
 public:
  SpscRingBase(const SpscRingBase&) = delete;
  SpscRingBase& operator=(const SpscRingBase&) = delete;

  /// Producer side. False (nothing written) when full.
  bool push(const T& value) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint32_t head = head_.load(std::memory_order_acquire);
    if (tail - head == capacity_) return false;
    slots_[tail & mask_] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Consumer side. False (out untouched) when empty.
  bool pop(T& out) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    const std::uint32_t tail = tail_.load(std::memory_order_acquire);
    if (tail == head) return false;
    out = slots_[head & mask_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Either side; a snapshot (the other side may change it right after).
  std::uint32_t size() const { return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire); }
  bool empty() const { return size() == 0; }
  std::uint32_t capacity() const { return capacity_; }

 protected:
  SpscRingBase(T* slots, std::uint32_t capacity) : slots_(slots), capacity_(capacity), mask_(capacity - 1) {}
  ~SpscRingBase() = default;

 private:
  T* slots_;
  std::uint32_t capacity_;
  std::uint32_t mask_;
  std::atomic<std::uint32_t> head_{0};  // written by the consumer only
  std::atomic<std::uint32_t> tail_{0};  // written by the producer only
};

template <typename T, std::uint32_t N>
class SpscRing final : public SpscRingBase<T> {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two >= 2");

 public:
  SpscRing() : SpscRingBase<T>(storage_, N) {}

 private:
  T storage_[N];
};

}  // namespace hqpctl::hal
