#pragma once
/// \file joint_stream.hpp
/// A live stream of joint positions from one producer (a capture feed, a BVH player, a
/// teleoperation link) to one consumer (an imitation run in the control tick): the consumer always
/// reads the newest frame, never waits, never allocates, and never sees a frame half written.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace taskmatrix {

/// A wait-free single-producer, single-consumer stream of frames of `size()` values, the newest
/// frame winning (a triple buffer: the producer writes one slot while the consumer reads another;
/// they swap through a third with one atomic exchange).
class JointStream {
public:
  /// One frame as the consumer sees it.
  struct Frame {
    const double* values = nullptr;  ///< size() values
    double stamp = 0;                ///< the producer's time of the frame, s
    std::uint64_t sequence = 0;      ///< 1 for the first frame published, then one more each
  };

  /// A stream of frames of `size` values (allocated here, once).
  explicit JointStream(std::size_t size) : size_(size) {
    for (auto& slot : slots_) slot.values.assign(size, 0.0);
  }
  JointStream(const JointStream&) = delete;
  JointStream& operator=(const JointStream&) = delete;

  /// Values per frame.
  std::size_t size() const noexcept { return size_; }

  // ---- the producer's side (one thread) ----

  /// Publishes a frame of size() `values` stamped `stamp`. Wait-free, allocation-free.
  void publish(const double* values, double stamp) noexcept {
    Slot& slot = slots_[back_];
    for (std::size_t i = 0; i < size_; ++i) slot.values[i] = values[i];
    slot.stamp = stamp;
    slot.sequence = ++published_count_;
    back_ = middle_.exchange(back_ | fresh, std::memory_order_acq_rel) & index_mask;
    published_.store(published_count_, std::memory_order_release);
  }
  /// Says the stream has ended: no frame will follow the last one published.
  void finish() noexcept { finished_.store(true, std::memory_order_release); }

  // ---- the consumer's side (one thread: the run stepping in the tick) ----

  /// The newest frame, when one newer than the last returned has been published (then true).
  /// Wait-free, allocation-free. The frame stays valid until the next call.
  bool latest(Frame& frame) noexcept {
    if (!(middle_.load(std::memory_order_acquire) & fresh)) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & index_mask;
    const Slot& slot = slots_[front_];
    frame.values = slot.values.data();
    frame.stamp = slot.stamp;
    frame.sequence = slot.sequence;
    return true;
  }
  /// True once finish() was called.
  bool finished() const noexcept { return finished_.load(std::memory_order_acquire); }
  /// Frames published so far (any thread).
  std::uint64_t published() const noexcept { return published_.load(std::memory_order_acquire); }

  /// Makes the calling run the stream's one consumer; false when another holds it.
  bool claim() noexcept { return !claimed_.exchange(true, std::memory_order_acq_rel); }
  /// Gives the consumer's role back.
  void release() noexcept { claimed_.store(false, std::memory_order_release); }

private:
  static constexpr unsigned fresh = 4, index_mask = 3;
  struct Slot {
    std::vector<double> values;
    double stamp = 0;
    std::uint64_t sequence = 0;
  };
  std::size_t size_;
  Slot slots_[3];
  unsigned back_ = 0;                // the producer's slot
  unsigned front_ = 1;               // the consumer's slot
  std::atomic<unsigned> middle_{2};  // the slot between them, and whether it holds a fresh frame
  std::uint64_t published_count_ = 0;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<bool> finished_{false};
  std::atomic<bool> claimed_{false};
};

}  // namespace taskmatrix
