// A single-producer, single-consumer triple buffer: the producer (a worker thread) publishes whole values, the
// consumer (the control thread) takes the newest one; neither side waits, locks or allocates.
//
//   TripleBuffer<Goal> buffer(initial);           // three copies of initial, made once
//   buffer.writeSlot() = next; buffer.publish();  // producer thread
//   const Goal& latest = buffer.read();           // consumer thread: the newest published value, or the last one
//
// Why it is race-free (and clean under ThreadSanitizer): of the three slots, one belongs to the producer (back_),
// one to the consumer (front_) and one is in hand-over (the index in middle_). Each side touches only its own slot's
// data; slots change hands only through middle_.exchange(), a read-modify-write with acq_rel order. The producer's
// exchange releases its writes to the slot it hands over; the consumer's exchange acquires them when it takes that
// slot; the consumer's release of its old slot happens before the producer's acquire of it in its next exchange.
// So every write to a slot happens before every later read of it: no data race, and no torn value.
#pragma once

#include <atomic>
#include <cstdint>

namespace rmpkit {

/// Wait-free SPSC hand-over of whole values of T (copy-assignable); read() and publish() allocate nothing as long
/// as T's copy assignment between equal-sized values does not (fixed-size types, or vectors sized once).
template <typename T>
class TripleBuffer {
 public:
  /// All three slots start as initial; read() returns it until the first publish().
  explicit TripleBuffer(const T& initial) : slots_{initial, initial, initial} {}
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  /// Producer only: the slot to fill before publish() (its contents are an older value, not necessarily the last).
  T& writeSlot() { return slots_[back_]; }
  /// Producer only: hands the filled slot to the consumer; a value not yet read is replaced (never queued).
  void publish() { back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex; }
  /// Consumer only: takes the newest published value if there is one; returns whether it did.
  bool update() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  /// Consumer only: the newest published value (update() first), valid until the next call of read() or update().
  const T& read() {
    update();
    return slots_[front_];
  }
  /// Consumer only: the value taken by the last update() or read(), without looking for a newer one.
  const T& current() const { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;  // the slot index in middle_
  static constexpr std::uint8_t kFresh = 0x4;  // set by publish(), cleared by the consumer's exchange
  T slots_[3];
  std::uint8_t back_ = 0;                   // producer's slot
  std::atomic<std::uint8_t> middle_{1};     // hand-over slot, with the fresh bit
  std::uint8_t front_ = 2;                  // consumer's slot
};

}  // namespace rmpkit
