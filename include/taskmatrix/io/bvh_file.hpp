#pragma once
/// \file bvh_file.hpp
/// Reads BVH motion capture files (motion/bvh.hpp) with the loaders' rules: a regular file within
/// FileLimits, read whole; every refusal a LoadError naming the file, the line, the keyword or
/// joint, and what to do; structural limits (joints, nesting, frames) checked before anything is
/// sized from the file's own counts.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/file_access.hpp>
#include <taskmatrix/motion/bvh.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix::io {

/// The most joints a BVH file may have (capture skeletons have tens; hands included, about 60).
inline constexpr std::size_t max_bvh_joints = 1024;
/// The deepest joints may nest (the root is level 1).
inline constexpr std::size_t max_bvh_depth = 256;
/// The most frames a BVH file may declare: two hours at 120 frames per second.
inline constexpr std::size_t max_bvh_frames = 864000;
/// The longest frame period accepted, in seconds (capture runs at 24 to 480 frames per second).
inline constexpr double max_bvh_frame_time = 10.0;

namespace detail {

/// A whitespace-separated token reader over a BVH text that knows each token's line.
class BvhTokens {
public:
  BvhTokens(const std::string& file, const std::string& text) : file_(file), text_(text) {
    for (std::size_t i = 0; i < text_.size(); ++i) {
      const auto c = static_cast<unsigned char>(text_[i]);
      if (c == '\n') ++line_;
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
        throw LoadError(file_, line_, "",
                        "byte " + std::to_string(c) +
                            " is not text: a BVH file is plain text (is this a binary file, or a BVH saved in a "
                            "16-bit encoding? save it as ASCII or UTF-8)");
    }
    line_ = 1;
  }

  /// The next token, or an empty view at the end of the text. Sets line() to the token's line.
  std::string_view next() {
    while (at_ < text_.size() && is_space(text_[at_])) {
      if (text_[at_] == '\n') ++line_;
      ++at_;
    }
    const std::size_t start = at_;
    while (at_ < text_.size() && !is_space(text_[at_])) ++at_;
    token_line_ = line_;
    return std::string_view(text_).substr(start, at_ - start);
  }
  /// The next token, which must be `word`; `where` names the element for the error.
  void expect(std::string_view word, const std::string& where) {
    const std::string_view got = next();
    if (got != word)
      fail(where, "expected '" + std::string(word) + "' here, found " +
                      (got.empty() ? std::string("the end of the file") : "'" + excerpt(std::string(got)) + "'"));
  }
  /// The next token as a finite number.
  double number(const std::string& where, const char* what) {
    const std::string_view token = next();
    return to_number(token, where, what);
  }
  /// `token` as a finite number, or a LoadError at its line.
  double to_number(std::string_view token, const std::string& where, const char* what) const {
    const std::string text(token);
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value))
      fail(where, std::string(what) + " must be a finite number, not " +
                      (text.empty() ? std::string("the end of the file") : "'" + excerpt(text) + "'"));
    return value;
  }
  /// True when only white space follows on the current line (and moves past it).
  bool at_line_end() {
    while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\r')) ++at_;
    return at_ >= text_.size() || text_[at_] == '\n';
  }
  /// True at the end of the text (white space aside).
  bool at_end() {
    while (at_ < text_.size() && is_space(text_[at_])) {
      if (text_[at_] == '\n') ++line_;
      ++at_;
    }
    if (at_ >= text_.size()) token_line_ = line_;  // an error at the end names the last line
    return at_ >= text_.size();
  }
  /// The line of the last token read.
  int line() const noexcept { return token_line_; }
  /// Bytes not read yet (a bound on how many values can follow).
  std::size_t remaining() const noexcept { return text_.size() - at_; }
  /// Throws a LoadError at the last token's line.
  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw LoadError(file_, token_line_, where, message);
  }

private:
  static bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  const std::string& file_;
  const std::string& text_;
  std::size_t at_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

inline BvhChannel bvh_channel_of(BvhTokens& tokens, std::string_view word, const std::string& where) {
  static constexpr BvhChannel all[] = {BvhChannel::x_position, BvhChannel::y_position, BvhChannel::z_position,
                                       BvhChannel::x_rotation, BvhChannel::y_rotation, BvhChannel::z_rotation};
  for (BvhChannel channel : all)
    if (word == bvh_channel_name(channel)) return channel;
  tokens.fail(where, "unknown channel '" + excerpt(std::string(word)) +
                         "' (allowed: Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation)");
}

// A joint's body after its name: { OFFSET x y z CHANNELS n names... (children follow).
inline void read_bvh_joint_head(BvhTokens& tokens, BvhMotion& motion, BvhJoint& joint, const std::string& where) {
  tokens.expect("{", where);
  tokens.expect("OFFSET", where);
  for (int i = 0; i < 3; ++i) joint.offset[i] = tokens.number(where, "an OFFSET value");
  tokens.expect("CHANNELS", where);
  const double count = tokens.number(where, "the CHANNELS count");
  if (count < 0 || count > 6 || count != std::floor(count))
    tokens.fail(where, "a joint has 0 to 6 channels, not " + excerpt(std::to_string(count)));
  for (int i = 0; i < static_cast<int>(count); ++i) {
    const std::string_view word = tokens.next();
    const BvhChannel channel = bvh_channel_of(tokens, word, where);
    if (std::find(joint.channels.begin(), joint.channels.end(), channel) != joint.channels.end())
      tokens.fail(where, "channel '" + std::string(word) + "' is listed twice");
    joint.channels.push_back(channel);
  }
  joint.first_channel = motion.channel_count;
  motion.channel_count += static_cast<int>(joint.channels.size());
}

// HIERARCHY ROOT ... : the skeleton, read without recursion (an explicit stack of open joints).
inline void read_bvh_hierarchy(BvhTokens& tokens, BvhMotion& motion) {
  tokens.expect("HIERARCHY", "HIERARCHY");
  tokens.expect("ROOT", "HIERARCHY");
  std::vector<int> open;
  auto add_joint = [&](int parent) {
    const std::string_view name = tokens.next();
    const int line = tokens.line();
    const std::string where = (parent < 0 ? "ROOT " : "JOINT ") + excerpt(std::string(name));
    if (name.empty() || name == "{") tokens.fail(where, "a joint needs a name before its '{'");
    if (motion.joints.size() >= max_bvh_joints)
      tokens.fail(where, "more than " + std::to_string(max_bvh_joints) +
                             " joints (the limit): no capture skeleton has as many; is the file damaged?");
    if (open.size() >= max_bvh_depth)
      tokens.fail(where, "joints nest more than " + std::to_string(max_bvh_depth) + " levels deep (the limit)");
    if (motion.find(std::string(name)) >= 0)
      tokens.fail(where, "a second joint called '" + std::string(name) + "': joint names must be unique");
    BvhJoint joint;
    joint.name = std::string(name);
    joint.parent = parent;
    joint.line = line;
    read_bvh_joint_head(tokens, motion, joint, where);
    motion.joints.push_back(std::move(joint));
    open.push_back(static_cast<int>(motion.joints.size()) - 1);
  };
  add_joint(-1);
  while (!open.empty()) {
    const std::string where = "JOINT " + motion.joints[static_cast<std::size_t>(open.back())].name;
    const std::string_view word = tokens.next();
    if (word == "JOINT") {
      add_joint(open.back());
    } else if (word == "End") {
      tokens.expect("Site", where);
      tokens.expect("{", "End Site");
      tokens.expect("OFFSET", "End Site");
      for (int i = 0; i < 3; ++i) tokens.number("End Site", "an OFFSET value");
      tokens.expect("}", "End Site");
    } else if (word == "}") {
      open.pop_back();
    } else {
      tokens.fail(where,
                  "expected JOINT, End Site or '}', found " +
                      (word.empty() ? std::string("the end of the file") : "'" + excerpt(std::string(word)) + "'"));
    }
  }
}

}  // namespace detail

/// Parses BVH `text` as if read from `file`: one ROOT skeleton, then MOTION with `Frames:` and
/// `Frame Time:` and one line of channel values per frame (degrees for rotations). Throws
/// LoadError with the file, the line, the joint or keyword, and what to do.
inline BvhMotion parse_bvh(const std::string& file, const std::string& text) {
  detail::BvhTokens tokens(file, text);
  BvhMotion motion;
  motion.file = file;
  detail::read_bvh_hierarchy(tokens, motion);
  if (motion.channel_count == 0)
    tokens.fail("HIERARCHY", "the skeleton has no channels: nothing in it moves; give its joints CHANNELS");
  const std::string_view after = tokens.next();
  if (after == "ROOT")
    tokens.fail("ROOT", "a second ROOT: one skeleton per file is supported; split the file, one skeleton each");
  if (after != "MOTION")
    tokens.fail("MOTION",
                "expected 'MOTION' after the skeleton, found " +
                    (after.empty() ? std::string("the end of the file") : "'" + excerpt(std::string(after)) + "'"));
  tokens.expect("Frames:", "MOTION");
  const double declared = tokens.number("MOTION", "the frame count");
  if (declared < 1 || declared > static_cast<double>(max_bvh_frames) || declared != std::floor(declared))
    tokens.fail("MOTION", "the frame count must be a whole number from 1 to " + std::to_string(max_bvh_frames) +
                              " (the limit), not " + excerpt(std::to_string(declared)));
  tokens.expect("Frame", "MOTION");
  tokens.expect("Time:", "MOTION");
  motion.frame_time = tokens.number("MOTION", "the frame time");
  if (!(motion.frame_time > 0) || motion.frame_time > max_bvh_frame_time)
    tokens.fail("MOTION", "the frame time must be positive and at most " + std::to_string(max_bvh_frame_time) +
                              " s, not " + std::to_string(motion.frame_time) + " s");
  const auto frames = static_cast<std::size_t>(declared);
  const auto per_frame = static_cast<std::size_t>(motion.channel_count);
  // Each value takes at least two bytes ("0 "): never reserve more than the text can hold.
  motion.values.reserve(std::min(frames * std::max<std::size_t>(per_frame, 1), tokens.remaining() / 2 + 1));
  for (std::size_t f = 0; f < frames; ++f) {
    const std::string where = "frame " + std::to_string(f + 1);
    if (tokens.at_end())
      tokens.fail(where, "the file ends after " + std::to_string(f) + " of the " + std::to_string(frames) +
                             " frames 'Frames:' declares: complete it, or correct the count");
    for (std::size_t c = 0; c < per_frame; ++c) {
      if (c > 0 && tokens.at_line_end())
        tokens.fail(where, "has " + std::to_string(c) + " values, expected " + std::to_string(per_frame) +
                               " (one per channel of the skeleton)");
      motion.values.push_back(tokens.number(where, "a channel value"));
    }
    if (!tokens.at_line_end())
      tokens.fail(where, "has more than the " + std::to_string(per_frame) +
                             " values the skeleton's channels take (one frame per line)");
  }
  if (!tokens.at_end()) {
    tokens.next();
    tokens.fail("MOTION", "more values after the " + std::to_string(frames) +
                              " frames 'Frames:' declares: correct the count, or remove them");
  }
  return motion;
}

/// Reads the BVH file `path` (read_regular_file(): a regular file within `limits`, inside
/// `confinement`) and parses it with parse_bvh().
inline BvhMotion read_bvh(const std::string& path, const FileLimits& limits = {}, const Confinement& confinement = {}) {
  return parse_bvh(path, read_regular_file(path, limits, confinement));
}

}  // namespace taskmatrix::io
