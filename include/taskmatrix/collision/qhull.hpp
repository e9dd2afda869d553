#pragma once
/// \file qhull.hpp
/// One run of reentrant qhull (Debian's libqhull-dev) over points of any dimension, with what it
/// writes to its error stream kept for messages: the convex hulls of meshes (mesh.hpp) and of
/// contact wrenches (grasp_quality.hpp) share it.

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

extern "C" {
#include <libqhull_r/libqhull_r.h>
}
// qhull's headers define these as macros; nothing below needs them, and users' code must not get them.
#undef True
#undef False

namespace taskmatrix::collision::detail {

/// The hull qhull computes of `count` points of `dimension` coordinates each, laid out one point
/// after the other in `coordinates` (which must outlive the run), with qhull `options`
/// (`"qhull Qt"`). Freed when the run is destroyed.
class QhullRun {
public:
  QhullRun(int dimension, std::vector<double>& coordinates, const char* options)
      : errors_(open_memstream(&error_text_, &error_size_)), qh_(std::make_unique<qhT>()) {
    qh_zero(qh_.get(), errors_);
    const int count = dimension > 0 ? static_cast<int>(coordinates.size()) / dimension : 0;
    code_ =
        qh_new_qhull(qh_.get(), dimension, count, coordinates.data(), 0, const_cast<char*>(options), nullptr, errors_);
    if (errors_) std::fflush(errors_);
    if (error_text_) message_.assign(error_text_, error_size_);
  }
  ~QhullRun() {
    qh_freeqhull(qh_.get(), 0);
    int long_blocks = 0, long_bytes = 0;
    qh_memfreeshort(qh_.get(), &long_blocks, &long_bytes);
    if (errors_) std::fclose(errors_);
    std::free(error_text_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  /// True when qhull built the hull.
  bool ok() const noexcept { return code_ == 0; }
  /// qhull's exit code (0: the hull was built).
  int code() const noexcept { return code_; }
  /// The first line qhull wrote to its error stream, or its exit code.
  std::string first_error_line() const {
    if (message_.empty()) return "code " + std::to_string(code_);
    return message_.substr(0, message_.find('\n'));
  }
  /// The qhull state, for walking its facets (`get()->facet_list`, qh_pointid).
  qhT* get() const noexcept { return qh_.get(); }

  /// Calls `f(facetT&)` for every facet of the hull (none when it was not built).
  template <class F>
  void for_each_facet(F&& f) const {
    if (code_ != 0) return;
    for (facetT* facet = qh_->facet_list; facet && facet->next; facet = facet->next) f(*facet);
  }

private:
  char* error_text_ = nullptr;
  std::size_t error_size_ = 0;
  std::FILE* errors_;
  std::unique_ptr<qhT> qh_;
  int code_ = -1;
  std::string message_;
};

}  // namespace taskmatrix::collision::detail
