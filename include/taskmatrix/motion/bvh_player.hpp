#pragma once
/// \file bvh_player.hpp
/// Plays a BVH clip into a JointStream on a thread of its own, frame by frame at the clip's frame
/// rate (or a multiple of it), as a live capture feed would arrive: each frame retargeted through
/// a BvhFrameMapper, published, then the thread sleeps until the next frame is due. The other end
/// is an ImitationTask's run (task/imitation.hpp).

#include <taskmatrix/motion/bvh.hpp>
#include <taskmatrix/motion/joint_stream.hpp>
#include <taskmatrix/motion/retarget.hpp>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <thread>
#include <vector>

namespace taskmatrix {

/// How a BvhPlayer plays.
struct BvhPlayOptions {
  double speed = 1.0;      ///< frames come `speed` times as fast as captured (> 0)
  std::size_t frames = 0;  ///< stop after this many frames (0: the whole clip)
  bool finish = true;      ///< end the stream after the last frame (false: it stalls)
  double start_delay = 0;  ///< s before the first frame
};

/// A thread playing one clip into one stream.
template <class R>
class BvhPlayer {
public:
  /// A player of `clip` through `mapper` (whose skeleton is the clip's) into `stream`, whose frames
  /// must have mapper.joints().size() values. Throws ModelError when they do not, or when the
  /// clip's frames are not the mapper's skeleton's.
  BvhPlayer(BvhMotion clip, BvhFrameMapper<R> mapper, std::shared_ptr<JointStream> stream)
      : clip_(std::move(clip)), mapper_(std::move(mapper)), stream_(std::move(stream)) {
    if (!stream_ || stream_->size() != mapper_.joints().size())
      throw ModelError("BvhPlayer: the stream's frames must have one value per mapped joint (" +
                       std::to_string(mapper_.joints().size()) + ")");
    if (clip_.channel_count != mapper_.channel_count())
      throw ModelError("BvhPlayer: the clip's frames have " + std::to_string(clip_.channel_count) +
                       " channels, the mapper's skeleton " + std::to_string(mapper_.channel_count()));
  }
  BvhPlayer(const BvhPlayer&) = delete;
  BvhPlayer& operator=(const BvhPlayer&) = delete;
  /// Stops playing and joins the thread.
  ~BvhPlayer() { stop(); }

  /// Starts playing. No effect until a previous start() has been stopped or joined (call join()
  /// before playing again). Throws ModelError for a speed that is not positive and finite.
  void start(const BvhPlayOptions& options = {}) {
    if (thread_.joinable()) return;
    if (!(options.speed > 0) || !std::isfinite(options.speed)) throw ModelError("BvhPlayer: speed must be positive");
    stopping_ = false;
    done_ = false;
    thread_ = std::thread([this, options] { play(options); });
  }
  /// Stops after the current frame (without finishing the stream) and joins.
  void stop() {
    stopping_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// Waits until the clip has played (or stop()).
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  /// True once the thread has published its last frame.
  bool done() const noexcept { return done_; }
  /// The clip.
  const BvhMotion& clip() const noexcept { return clip_; }

private:
  void play(BvhPlayOptions options) {
    using clock = std::chrono::steady_clock;
    std::vector<double> values(mapper_.joints().size());
    const std::size_t count = options.frames > 0 ? std::min(options.frames, clip_.frames()) : clip_.frames();
    const auto period = std::chrono::duration<double>(clip_.frame_time / options.speed);
    const auto begin =
        clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(options.start_delay));
    std::this_thread::sleep_until(begin);
    mapper_.reset();
    for (std::size_t f = 0; f < count && !stopping_; ++f) {
      mapper_.map(clip_.values.data() + f * static_cast<std::size_t>(clip_.channel_count), values.data());
      stream_->publish(values.data(), static_cast<double>(f) * clip_.frame_time);
      std::this_thread::sleep_until(begin + std::chrono::duration_cast<clock::duration>(period * (f + 1)));
    }
    if (!stopping_ && options.finish) stream_->finish();
    done_ = true;
  }

  BvhMotion clip_;
  BvhFrameMapper<R> mapper_;
  std::shared_ptr<JointStream> stream_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> done_{false};
};

}  // namespace taskmatrix
