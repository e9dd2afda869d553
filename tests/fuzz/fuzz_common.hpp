#pragma once
/// \file fuzz_common.hpp
/// What the libFuzzer targets of tests/fuzz/ share: the robot, loaded once; a per-process scratch
/// file for the loaders that read files; and the rule that a failure is an exception with a
/// message, never anything else. Built by scripts/fuzz.sh (clang, -fsanitize=fuzzer), not by CMake.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/robot_loader.hpp>

#include <humanoid26/humanoid26.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include <unistd.h>

namespace taskmatrix::fuzz {

using Robot = robots::Humanoid26;

/// The humanoid's model, loaded on first use and kept for the process (never freed, so LeakSanitizer
/// does not see it as a per-input leak).
inline const RobotModel<Robot>& model() {
  static const RobotModel<Robot>* const loaded = [] {
    try {
      return new RobotModel<Robot>(io::load_robot_model<Robot>());
    } catch (const std::exception& error) {
      std::fprintf(stderr, "fuzz: cannot load the humanoid26 model: %s\n", error.what());
      std::abort();
    }
  }();
  return *loaded;
}

/// The input as a string (it may hold any byte, NULs included).
inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Writes `text` to this process's scratch file `<folder>/taskmatrix-fuzz-<pid>-<tag><suffix>` and
/// returns its path. The same file is rewritten for every input. The folder is $TMPDIR when set,
/// else /dev/shm when there is one (memory: on ext4, truncating and closing a file on disk starts a
/// write-back every time, which made these targets 15 times slower), else /tmp.
inline std::string scratch_file(const std::string& tag, const std::string& suffix, const std::string& text) {
  static const std::string directory = [] {
    const char* tmp = std::getenv("TMPDIR");
    if (tmp && *tmp) return std::string(tmp);
    if (::access("/dev/shm", W_OK | X_OK) == 0) return std::string("/dev/shm");
    return std::string("/tmp");
  }();
  const std::string path = directory + "/taskmatrix-fuzz-" + std::to_string(::getpid()) + "-" + tag + suffix;
  static const std::string* const removed_at_exit = [&] {
    static const std::string kept = path;
    std::atexit([] { std::remove(kept.c_str()); });
    return &kept;
  }();
  (void)removed_at_exit;  // one scratch file per target: the tag and suffix do not change
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write the scratch file %s\n", path.c_str());
    std::abort();
  }
  return path;
}

/// Aborts (a finding) with `what`: the target's contract was broken.
[[noreturn]] inline void finding(const char* target, const std::string& what) {
  std::fprintf(stderr, "\nfuzz %s: CONTRACT BROKEN: %s\n", target, what.c_str());
  std::abort();
}

/// True when TASKMATRIX_FUZZ_VERBOSE is set: every target then prints what each input gave.
inline bool verbose() {
  static const bool on = [] {
    const char* env = std::getenv("TASKMATRIX_FUZZ_VERBOSE");
    return env && *env && std::string(env) != "0";
  }();
  return on;
}

/// A documented failure must say what is wrong: an empty message is a finding.
inline void check_message(const char* target, const std::exception& error) {
  if (std::string(error.what()).empty()) finding(target, "an exception with an empty message");
  if (verbose()) std::fprintf(stderr, "fuzz %s: refused: %s\n", target, error.what());
}

/// Runs `body` (one loader call and its checks) under the loaders' contract: a failure is a
/// LoadError with a message; any other exception escaping `entry` is a finding.
template <class F>
void loader_contract(const char* target, const char* entry, F&& body) {
  try {
    body();
  } catch (const LoadError& error) {
    check_message(target, error);
  } catch (const std::exception& error) {
    finding(target, std::string("an exception other than LoadError escaped ") + entry + ": " + error.what());
  } catch (...) {
    finding(target, std::string("a non-std::exception escaped ") + entry);
  }
}

/// Says, when verbose(), that an input was accepted.
inline void accepted(const char* target, const std::string& what = {}) {
  if (verbose()) std::fprintf(stderr, "fuzz %s: accepted%s%s\n", target, what.empty() ? "" : ": ", what.c_str());
}

}  // namespace taskmatrix::fuzz
