#pragma once
/// \file timeline_svg.hpp
/// The execution log as a picture: a standalone SVG timeline (no scripts, fonts or other files).
///
/// One row per chain of the robot, time along the bottom. Every run is a bar in each row of the
/// chains it was granted, from its `admitted` entry to its `ended` entry (a run the log never saw
/// end is drawn to the log's last time, with a dashed outline). Bars are coloured by task name
/// (a stable hash into a palette; two names of one picture that pick the same colour are moved
/// apart) and labelled with it where there is room; their end shows how
/// they ended (a red cap for failed, a grey one for force-quit and preempted). A macro task's
/// reservation is a light hatched band behind its states' bars, in the rows of its chains.
/// Messages are small markers on the sender's rows at the time they were sent (goal-achieved a
/// green diamond, planning-started a blue triangle, user messages a purple circle), each with a
/// tooltip naming the task, the message and its detail. A legend explains the colours and marks.
///
///     write_timeline_svg_file("run.svg", manager.log(), manager.model().chains, {1400, 28, "pick and place"});
///
/// Off the tick: it allocates freely.

#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/exec/execution_log.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace taskmatrix {

/// How the timeline is drawn.
struct TimelineOptions {
  int width = 1200;                          ///< width of the picture, px (at least 300 is used)
  int row_height = 30;                       ///< height of one chain's row, px (at least 16 is used)
  std::string title = "Execution timeline";  ///< drawn at the top and as the document's title; empty: none
};

namespace detail::timeline {

// Appends `text` to `out` as XML character data or attribute text: & < > " ' escaped, characters
// XML 1.0 forbids (most controls, U+FFFE/U+FFFF) and malformed UTF-8 (a name cut by a FixedString
// in the middle of a character) replaced, so that the document always parses.
inline void append_escaped(std::string& out, std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const auto continuation = [&](std::size_t i) { return i < text.size() && (byte(i) & 0xC0u) == 0x80u; };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = byte(i);
    if (c < 0x80u) {
      switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        case '\t': case '\n': case '\r': out += static_cast<char>(c); break;
        default: out += c < 0x20u ? ' ' : static_cast<char>(c); break;
      }
      ++i;
      continue;
    }
    std::size_t length = 0;
    if (c >= 0xC2u && c <= 0xDFu) length = 2;
    else if (c >= 0xE0u && c <= 0xEFu) length = 3;
    else if (c >= 0xF0u && c <= 0xF4u) length = 4;
    bool valid = length > 0;
    for (std::size_t k = 1; valid && k < length; ++k) valid = continuation(i + k);
    if (valid && length >= 3) {
      const unsigned char second = byte(i + 1);
      if (c == 0xE0u && second < 0xA0u) valid = false;                        // overlong
      if (c == 0xEDu && second >= 0xA0u) valid = false;                       // surrogates
      if (c == 0xF0u && second < 0x90u) valid = false;                        // overlong
      if (c == 0xF4u && second >= 0x90u) valid = false;                       // beyond U+10FFFF
      if (c == 0xEFu && second == 0xBFu && (byte(i + 2) & 0xFEu) == 0xBEu) valid = false;  // U+FFFE, U+FFFF
    }
    if (valid) {
      out.append(text.data() + i, length);
      i += length;
    } else {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
    }
  }
}

// `text` escaped.
inline std::string escaped(std::string_view text) {
  std::string out;
  append_escaped(out, text);
  return out;
}

// `value` with `decimals` decimals, whatever the C locale says (an SVG needs decimal points).
inline std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "0";
  long long scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const long long scaled = std::llround(std::fabs(value) * static_cast<double>(scale));
  std::string text = (value < 0 && scaled != 0 ? "-" : "") + std::to_string(scaled / scale);
  if (decimals > 0) {
    std::string fraction = std::to_string(scaled % scale);
    text += '.' + std::string(static_cast<std::size_t>(decimals) - fraction.size(), '0') + fraction;
  }
  return text;
}

// A coordinate or length, px.
inline std::string px(double value) { return fixed(value, 2); }

// Characters (UTF-8 code points) in `text`.
inline std::size_t characters(std::string_view text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0u) != 0x80u ? 1 : 0;
  return n;
}

// The width `text` takes at `size` px, estimated (no font metrics in a header-only writer).
inline double text_width(std::string_view text, double size) { return 0.6 * size * static_cast<double>(characters(text)); }

// FNV-1a: the same name gets the same colour in every picture, on every platform.
inline std::uint32_t hash(std::string_view text) {
  std::uint32_t h = 2166136261u;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 16777619u;
  }
  return h;
}

// The palette task colours are taken from (no red or grey: those mean failed and stopped).
inline constexpr const char* palette[] = {"#4e79a7", "#f28e2b", "#76b7b2", "#59a14f", "#edc948", "#b07aa1",
                                          "#ff9da7", "#9c755f", "#a0cbe8", "#ffbe7d", "#8cd17d", "#b6992d",
                                          "#499894", "#86bcb6", "#d4a6c8", "#fabfd2"};
inline constexpr std::size_t palette_size = sizeof palette / sizeof palette[0];

// A colour for each of `names`: the palette entry its hash picks, so that a name keeps its colour
// from picture to picture; when two names of one picture pick the same entry, the one later in
// (hash, name) order takes the next free entry (while there is one), so neighbours stay apart.
inline std::unordered_map<std::string, const char*> colours_of(std::vector<std::string> names) {
  std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    const auto ha = hash(a) % palette_size, hb = hash(b) % palette_size;
    return ha != hb ? ha < hb : a < b;
  });
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::unordered_map<std::string, const char*> colours;
  bool used[palette_size] = {};
  std::size_t in_use = 0;
  for (const auto& name : names) {
    std::size_t k = hash(name) % palette_size;
    if (in_use < palette_size)
      while (used[k]) k = (k + 1) % palette_size;
    if (!used[k]) ++in_use;
    used[k] = true;
    colours[name] = palette[k];
  }
  return colours;
}

// Dark or light text, whichever reads on `colour` (#rrggbb).
inline const char* text_colour_on(const char* colour) {
  const auto channel = [&](int at) { return static_cast<double>(std::stoi(std::string(colour + at, 2), nullptr, 16)) / 255.0; };
  const double luminance = 0.299 * channel(1) + 0.587 * channel(3) + 0.114 * channel(5);
  return luminance < 0.5 ? "#ffffff" : "#1a1a1a";
}

// Colours of the ends and the marks.
inline constexpr const char* failed_colour = "#d62728";
inline constexpr const char* stopped_colour = "#7f7f7f";
inline constexpr const char* goal_colour = "#2ca02c";
inline constexpr const char* planning_colour = "#1f77b4";
inline constexpr const char* user_colour = "#9467bd";
inline constexpr const char* other_message_colour = "#555555";

// One run as the log tells it.
struct Run {
  TaskId id = 0;
  TaskId parent = 0;
  std::string name;
  ChainSet chains;
  double start = 0, end = 0;
  bool ended = false;
  bool start_lost = false;  // its admitted entry was overwritten in the ring
  TaskStatus status = TaskStatus::running;
  std::string detail;
  bool macro = false;       // a macro task: some entry names it as parent
  int depth = 0;            // macro tasks it runs in
};

// One message.
struct Mark {
  double time = 0;
  TaskId task = 0;
  std::string name;
  ChainSet chains;
  MessageKind kind = MessageKind::user;
  std::string message;
  std::string detail;
};

// The words for a message in tooltips and the legend.
inline std::string message_text(MessageKind kind, std::string_view name) {
  if (kind == MessageKind::user) return "user message '" + std::string(name) + "'";
  return message_name(kind);
}

// The mark for a message of `kind` centred at (x, y), `size` px from centre to tip, in a group of
// class `group`, with its tooltip `title` (escaped already) and attributes `extra` (escaped already).
inline void append_marker(std::string& svg, const char* group, MessageKind kind, double x, double y, double size,
                          const std::string& title, const std::string& extra) {
  const std::string open = "<g class=\"" + std::string(group) + "\" data-kind=\"" + std::string(message_name(kind)) + "\"" + extra + ">";
  svg += open;
  if (!title.empty()) svg += "<title>" + title + "</title>";
  const std::string outline = " stroke=\"#ffffff\" stroke-width=\"0.8\"";
  switch (kind) {
    case MessageKind::goal_achieved:
      svg += "<polygon points=\"" + px(x) + "," + px(y - size) + " " + px(x + size) + "," + px(y) + " " + px(x) + "," +
             px(y + size) + " " + px(x - size) + "," + px(y) + "\" fill=\"" + goal_colour + "\"" + outline + "/>";
      break;
    case MessageKind::planning_started:
      svg += "<polygon points=\"" + px(x - size) + "," + px(y - size * 0.8) + " " + px(x + size) + "," + px(y - size * 0.8) +
             " " + px(x) + "," + px(y + size) + "\" fill=\"" + planning_colour + "\"" + outline + "/>";
      break;
    case MessageKind::user:
      svg += "<circle cx=\"" + px(x) + "\" cy=\"" + px(y) + "\" r=\"" + px(size * 0.85) + "\" fill=\"" + user_colour + "\"" +
             outline + "/>";
      break;
    default:
      svg += "<rect x=\"" + px(x - size * 0.75) + "\" y=\"" + px(y - size * 0.75) + "\" width=\"" + px(size * 1.5) +
             "\" height=\"" + px(size * 1.5) + "\" fill=\"" +
             (kind == MessageKind::task_failed ? failed_colour : other_message_colour) + "\"" + outline + "/>";
      break;
  }
  svg += "</g>";
}

}  // namespace detail::timeline

/// The timeline of `log` as an SVG document: one row per chain of `chains` (the robot's chain
/// table, `model.chains`), the runs as bars, macro tasks' reservations as hatched bands, messages
/// as marks, a time axis in seconds and a legend. All text from the log is escaped.
inline std::string timeline_svg(const ExecutionLog& log, const ChainTable& chains, const TimelineOptions& options = {}) {
  namespace tl = detail::timeline;
  using tl::px;

  // ---- What happened: runs, marks, the time span. ----
  std::vector<tl::Run> runs;
  std::vector<tl::Mark> marks;
  std::unordered_map<TaskId, std::size_t> run_of;
  std::unordered_set<TaskId> parents;
  double first = 0, last = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const LogEntry& e = log[i];
    if (i == 0) first = last = e.time;
    first = std::min(first, e.time);
    last = std::max(last, e.time);
    if (e.parent != 0) parents.insert(e.parent);
  }
  for (std::size_t i = 0; i < log.size(); ++i) {
    const LogEntry& e = log[i];
    switch (e.event) {
      case LogEvent::admitted: {
        tl::Run run;
        run.id = e.task;
        run.parent = e.parent;
        run.name = e.name.str();
        run.chains = e.chains;
        run.start = run.end = e.time;
        run_of[e.task] = runs.size();
        runs.push_back(std::move(run));
        break;
      }
      case LogEvent::ended: {
        const auto it = run_of.find(e.task);
        if (it != run_of.end()) {
          tl::Run& run = runs[it->second];
          run.ended = true;
          run.end = e.time;
          run.status = e.status;
          run.detail = e.detail.str();
        } else if (!e.chains.empty() && e.status != TaskStatus::timed_out && e.status != TaskStatus::refused) {
          tl::Run run;  // admitted before the first entry the ring kept
          run.id = e.task;
          run.parent = e.parent;
          run.name = e.name.str();
          run.chains = e.chains;
          run.start = first;
          run.end = e.time;
          run.ended = true;
          run.start_lost = true;
          run.status = e.status;
          run.detail = e.detail.str();
          run_of[e.task] = runs.size();
          runs.push_back(std::move(run));
        }
        break;
      }
      case LogEvent::message: {
        tl::Mark mark;
        mark.time = e.time;
        mark.task = e.task;
        mark.name = e.name.str();
        mark.chains = e.chains;
        mark.kind = e.message;
        mark.message = e.message_name.str();
        mark.detail = e.detail.str();
        marks.push_back(std::move(mark));
        break;
      }
      default: break;
    }
  }
  for (auto& run : runs) {
    if (!run.ended) run.end = last;
    run.macro = parents.count(run.id) > 0;
    TaskId up = run.parent;
    for (int guard = 0; up != 0 && guard < 64; ++guard) {  // the ring may hold a parent chain only in part
      ++run.depth;
      const auto it = run_of.find(up);
      up = it == run_of.end() ? 0 : runs[it->second].parent;
    }
  }

  std::vector<std::string> names;
  for (const auto& run : runs) names.push_back(run.name);
  const auto colours = tl::colours_of(names);
  const auto colour_of = [&](const std::string& name) { return colours.at(name); };

  // ---- Geometry. ----
  const double width = std::max(300, options.width);
  const double row = std::max(16, options.row_height);
  const int rows = chains.size();
  double label_width = 0;
  for (const auto& chain : chains.chains()) label_width = std::max(label_width, tl::text_width(chain.name, 12));
  const double left = std::clamp(label_width + 20, 60.0, width / 3);
  const double right = 24;
  const double plot_width = width - left - right;
  double top = options.title.empty() ? 14 : 40;
  if (log.overwritten() > 0) top += 16;
  const double plot_bottom = top + row * rows;

  double span = last - first;
  if (!(span > 0)) span = 1;
  const double raw_step = span / std::max(2.0, plot_width / 90);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  const double normal = raw_step / magnitude;
  const double step = (normal <= 1 ? 1 : normal <= 2 ? 2 : normal <= 5 ? 5 : 10) * magnitude;
  const double lo = std::floor(first / step + 1e-9) * step;
  double hi = std::ceil((first + span) / step - 1e-9) * step;
  if (hi <= lo) hi = lo + step;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  const auto x_of = [&](double t) { return left + (t - lo) / (hi - lo) * plot_width; };
  const auto row_top = [&](ChainId c) { return top + row * static_cast<double>(c); };
  const double bar_offset = row * 0.34, bar_height = row * 0.56;
  const double label_size = std::min(12.0, bar_height * 0.72);
  const double mark_size = std::clamp(row * 0.15, 3.0, 6.0);
  const auto chain_name = [&](ChainId c) { return chains[c].name; };
  const auto on_table = [&](ChainId c) { return static_cast<int>(c) < rows; };

  // ---- The legend's items, laid out before the height is known. ----
  enum class Item { task, macro, failed, stopped, open, mark };
  struct LegendItem {
    Item item;
    std::string label;
    const char* colour;
    MessageKind kind;
  };
  std::vector<LegendItem> legend;
  {
    std::unordered_set<std::string> seen;
    for (const auto& run : runs)
      if (seen.insert(run.name).second)
        legend.push_back({run.macro ? Item::macro : Item::task, run.macro ? run.name + " (macro task's reservation)" : run.name,
                          colour_of(run.name), MessageKind::user});
    legend.push_back({Item::failed, "failed", tl::failed_colour, MessageKind::user});
    legend.push_back({Item::stopped, "force-quit / preempted", tl::stopped_colour, MessageKind::user});
    legend.push_back({Item::open, "not ended in the log", "#ffffff", MessageKind::user});
    legend.push_back({Item::mark, "goal-achieved", tl::goal_colour, MessageKind::goal_achieved});
    legend.push_back({Item::mark, "planning-started", tl::planning_colour, MessageKind::planning_started});
    legend.push_back({Item::mark, "user message", tl::user_colour, MessageKind::user});
    bool other = false;
    for (const auto& mark : marks)
      other = other || (mark.kind != MessageKind::goal_achieved && mark.kind != MessageKind::planning_started && mark.kind != MessageKind::user);
    if (other) legend.push_back({Item::mark, "other message", tl::other_message_colour, MessageKind::task_complete});
  }
  const double legend_top = plot_bottom + 50, legend_line = 20, legend_size = 11;
  std::vector<std::pair<double, double>> legend_at;  // x, y of each item
  {
    double x = 16, y = legend_top + 20;
    for (const auto& item : legend) {
      const double w = 22 + tl::text_width(item.label, legend_size) + 18;
      if (x > 16 && x + w > width - 16) {
        x = 16;
        y += legend_line;
      }
      legend_at.emplace_back(x, y);
      x += w;
    }
  }
  const double height = (legend_at.empty() ? legend_top + 20 : legend_at.back().second) + 16;

  // ---- The document. ----
  std::string svg;
  svg.reserve(4096 + 600 * (runs.size() + marks.size()));
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + px(width) + "\" height=\"" + px(height) +
         "\" viewBox=\"0 0 " + px(width) + " " + px(height) + "\" font-family=\"Helvetica, Arial, sans-serif\"" +
         // The time axis, for pages that draw a cursor on the picture (the replay page does).
         " data-time-lo=\"" + tl::fixed(lo, 6) + "\" data-time-hi=\"" + tl::fixed(hi, 6) + "\" data-plot-left=\"" + px(left) +
         "\" data-plot-width=\"" + px(plot_width) + "\" data-plot-top=\"" + px(top) + "\" data-plot-bottom=\"" + px(plot_bottom) +
         "\">\n";
  if (!options.title.empty()) svg += "<title>" + tl::escaped(options.title) + "</title>\n";
  svg += "<defs><pattern id=\"tm-hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\">"
         "<rect width=\"6\" height=\"6\" fill=\"none\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#000000\" "
         "stroke-opacity=\"0.18\" stroke-width=\"2\"/></pattern></defs>\n";
  svg += "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" + px(width) + "\" height=\"" + px(height) + "\" fill=\"#ffffff\"/>\n";
  if (!options.title.empty())
    svg += "<text class=\"title\" x=\"" + px(left) + "\" y=\"26\" font-size=\"16\" font-weight=\"bold\" fill=\"#1a1a1a\">" +
           tl::escaped(options.title) + "</text>\n";
  if (log.overwritten() > 0)
    svg += "<text class=\"note\" x=\"" + px(left) + "\" y=\"" + px(top - 6) + "\" font-size=\"11\" fill=\"#a0522d\">" +
           std::to_string(log.overwritten()) +
           " earlier log entries were overwritten (the log's capacity): runs begun before are drawn from the first entry kept</text>\n";

  // Rows and their labels.
  svg += "<g class=\"rows\">\n";
  for (int c = 0; c < rows; ++c) {
    const ChainId id = static_cast<ChainId>(c);
    const ChainInfo& chain = chains[id];
    const double y = row_top(id);
    svg += "<rect class=\"row\" x=\"" + px(left) + "\" y=\"" + px(y) + "\" width=\"" + px(plot_width) + "\" height=\"" + px(row) +
           "\" fill=\"" + (c % 2 == 0 ? "#f6f6f6" : "#ffffff") + "\"/>\n";
    svg += "<text class=\"chain-label\" data-chain=\"" + tl::escaped(chain.name) + "\" x=\"" + px(left - 8) + "\" y=\"" +
           px(y + row / 2 + 4) + "\" font-size=\"12\" text-anchor=\"end\" fill=\"#1a1a1a\">";
    if (!chain.role.empty() && chain.role != chain.name) svg += "<title>" + tl::escaped(chain.name + " (" + chain.role + ")") + "</title>";
    svg += tl::escaped(chain.name) + "</text>\n";
  }
  svg += "</g>\n";

  // The time axis, with a light grid.
  svg += "<g class=\"axis\">\n";
  const int ticks = static_cast<int>(std::llround((hi - lo) / step));
  for (int k = 0; k <= ticks; ++k) {
    const double t = lo + step * k;
    const double x = x_of(t);
    svg += "<line x1=\"" + px(x) + "\" y1=\"" + px(top) + "\" x2=\"" + px(x) + "\" y2=\"" + px(plot_bottom) +
           "\" stroke=\"#dddddd\" stroke-width=\"1\"/>\n";
    svg += "<line x1=\"" + px(x) + "\" y1=\"" + px(plot_bottom) + "\" x2=\"" + px(x) + "\" y2=\"" + px(plot_bottom + 5) +
           "\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
    svg += "<text class=\"tick\" x=\"" + px(x) + "\" y=\"" + px(plot_bottom + 18) + "\" font-size=\"11\" text-anchor=\"middle\" fill=\"#333333\">" +
           tl::fixed(t, decimals) + "</text>\n";
  }
  svg += "<line x1=\"" + px(left) + "\" y1=\"" + px(plot_bottom) + "\" x2=\"" + px(left + plot_width) + "\" y2=\"" + px(plot_bottom) +
         "\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
  svg += "<text class=\"axis-label\" x=\"" + px(left + plot_width / 2) + "\" y=\"" + px(plot_bottom + 36) +
         "\" font-size=\"12\" text-anchor=\"middle\" fill=\"#333333\">time (s)</text>\n";
  svg += "</g>\n";

  const auto span_text = [&](const tl::Run& run) {
    std::string text = (run.start_lost ? "before " : "") + tl::fixed(run.start, 3) + " s to " + tl::fixed(run.end, 3) + " s";
    if (run.ended) {
      text += std::string(", ") + status_name(run.status);
      if (!run.detail.empty()) text += ": " + run.detail;
    } else {
      text += ", not ended in the log";
    }
    return text;
  };
  const auto cap = [&](const tl::Run& run, double x_end, double y, double h) {
    const char* colour = run.status == TaskStatus::failed ? tl::failed_colour
                         : run.status == TaskStatus::force_quit || run.status == TaskStatus::preempted ? tl::stopped_colour
                                                                                                      : nullptr;
    if (!run.ended || colour == nullptr) return std::string();
    return "<rect class=\"end end-" + std::string(status_name(run.status)) + "\" x=\"" + px(x_end - 4) + "\" y=\"" + px(y) +
           "\" width=\"4\" height=\"" + px(h) + "\" fill=\"" + colour + "\"/>";
  };
  const auto data = [&](const tl::Run& run, ChainId c) {
    return " data-task=\"" + std::to_string(run.id) + "\" data-name=\"" + tl::escaped(run.name) + "\" data-chain=\"" +
           tl::escaped(chain_name(c)) + "\" data-start=\"" + tl::fixed(run.start, 6) + "\" data-end=\"" + tl::fixed(run.end, 6) +
           "\" data-status=\"" + (run.ended ? status_name(run.status) : "running") + "\"";
  };

  // Macro tasks' reservations, outer ones first, behind everything else.
  std::vector<const tl::Run*> machines;
  for (const auto& run : runs)
    if (run.macro) machines.push_back(&run);
  std::stable_sort(machines.begin(), machines.end(), [](const tl::Run* a, const tl::Run* b) { return a->depth < b->depth; });
  svg += "<g class=\"reservations\">\n";
  for (const tl::Run* machine : machines) {
    const char* colour = colour_of(machine->name);
    const double x0 = x_of(machine->start), x1 = std::max(x_of(machine->end), x0 + 2);
    const double inset = 1 + 2.0 * std::min(machine->depth, 4);
    machine->chains.for_each([&](ChainId c) {
      if (!on_table(c)) return;
      const double y = row_top(c) + inset, h = row - 2 * inset;
      svg += "<g class=\"reservation\"" + data(*machine, c) + "><title>" +
             tl::escaped("macro task " + machine->name + " (#" + std::to_string(machine->id) + ") reserves " + chain_name(c) + ": " +
                         span_text(*machine)) +
             "</title>";
      svg += "<rect x=\"" + px(x0) + "\" y=\"" + px(y) + "\" width=\"" + px(x1 - x0) + "\" height=\"" + px(h) + "\" fill=\"" + colour +
             "\" fill-opacity=\"0.22\" stroke=\"" + colour + "\" stroke-opacity=\"0.8\" stroke-width=\"1\"" +
             (machine->ended ? "" : " stroke-dasharray=\"4 2\"") + "/>";
      svg += "<rect x=\"" + px(x0) + "\" y=\"" + px(y) + "\" width=\"" + px(x1 - x0) + "\" height=\"" + px(h) + "\" fill=\"url(#tm-hatch)\"/>";
      const double size = std::min(10.0, bar_offset - inset - 1);
      if (size >= 6 && tl::text_width(machine->name, size) + 6 <= x1 - x0)
        svg += "<text x=\"" + px(x0 + 3) + "\" y=\"" + px(y + size) + "\" font-size=\"" + px(size) +
               "\" font-style=\"italic\" fill=\"#444444\">" + tl::escaped(machine->name) + "</text>";
      svg += cap(*machine, x1, y, h);
      svg += "</g>\n";
    });
  }
  svg += "</g>\n";

  // The runs: a bar per (run, chain).
  svg += "<g class=\"runs\">\n";
  for (const auto& run : runs) {
    if (run.macro) continue;
    const char* colour = colour_of(run.name);
    const double x0 = x_of(run.start), x1 = std::max(x_of(run.end), x0 + 2);
    std::string label = run.name;
    if (tl::text_width(label, label_size) + 8 > x1 - x0) {
      const auto slash = run.name.rfind('/');  // `machine/state`: the state may fit
      label = slash == std::string::npos ? std::string() : run.name.substr(slash + 1);
      if (tl::text_width(label, label_size) + 8 > x1 - x0) label.clear();
    }
    run.chains.for_each([&](ChainId c) {
      if (!on_table(c)) return;
      const double y = row_top(c) + bar_offset;
      svg += "<g class=\"run\"" + data(run, c) + "><title>" +
             tl::escaped(run.name + " (#" + std::to_string(run.id) + ") on " + chain_name(c) + ": " + span_text(run)) + "</title>";
      svg += "<rect class=\"bar\" x=\"" + px(x0) + "\" y=\"" + px(y) + "\" width=\"" + px(x1 - x0) + "\" height=\"" + px(bar_height) +
             "\" rx=\"2\" fill=\"" + colour + "\" stroke=\"" + (run.ended ? "#ffffff" : "#333333") + "\" stroke-width=\"" +
             (run.ended ? "0.8" : "1") + "\"" + (run.ended ? "" : " stroke-dasharray=\"3 2\"") + "/>";
      if (!label.empty())
        svg += "<text class=\"label\" x=\"" + px(x0 + 4) + "\" y=\"" + px(y + bar_height / 2 + label_size * 0.36) + "\" font-size=\"" +
               px(label_size) + "\" fill=\"" + tl::text_colour_on(colour) + "\">" + tl::escaped(label) + "</text>";
      svg += cap(run, x1, y, bar_height);
      svg += "</g>\n";
    });
  }
  svg += "</g>\n";

  // Messages, on top.
  svg += "<g class=\"messages\">\n";
  for (const auto& mark : marks) {
    const double x = x_of(mark.time);
    std::string title = mark.name + " (#" + std::to_string(mark.task) + "): " + tl::message_text(mark.kind, mark.message) + " at " +
                        tl::fixed(mark.time, 3) + " s";
    if (!mark.detail.empty()) title += ": " + mark.detail;
    mark.chains.for_each([&](ChainId c) {
      if (!on_table(c)) return;
      const double y = row_top(c);
      const char* colour = mark.kind == MessageKind::goal_achieved      ? tl::goal_colour
                           : mark.kind == MessageKind::planning_started ? tl::planning_colour
                           : mark.kind == MessageKind::user             ? tl::user_colour
                                                                        : tl::other_message_colour;
      svg += "<line x1=\"" + px(x) + "\" y1=\"" + px(y + row * 0.17) + "\" x2=\"" + px(x) + "\" y2=\"" + px(y + row * 0.95) +
             "\" stroke=\"" + colour + "\" stroke-width=\"1\" stroke-opacity=\"0.7\"/>\n";
      tl::append_marker(svg, "message", mark.kind, x, y + row * 0.17, mark_size, tl::escaped(title),
                        " data-task=\"" + std::to_string(mark.task) + "\" data-chain=\"" + tl::escaped(chain_name(c)) +
                            "\" data-time=\"" + tl::fixed(mark.time, 6) + "\"");
      svg += '\n';
    });
  }
  svg += "</g>\n";

  // The legend.
  svg += "<g class=\"legend\">\n<text x=\"16\" y=\"" + px(legend_top + 4) +
         "\" font-size=\"12\" font-weight=\"bold\" fill=\"#1a1a1a\">Legend</text>\n";
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const auto& item = legend[i];
    const double x = legend_at[i].first, y = legend_at[i].second;  // y: the baseline
    const double sy = y - 10;
    svg += "<g class=\"legend-item\">";
    switch (item.item) {
      case Item::task:
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(sy) + "\" width=\"16\" height=\"12\" rx=\"2\" fill=\"" + item.colour + "\"/>";
        break;
      case Item::macro:
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(sy) + "\" width=\"16\" height=\"12\" fill=\"" + item.colour +
               "\" fill-opacity=\"0.22\" stroke=\"" + item.colour + "\"/><rect x=\"" + px(x) + "\" y=\"" + px(sy) +
               "\" width=\"16\" height=\"12\" fill=\"url(#tm-hatch)\"/>";
        break;
      case Item::failed:
      case Item::stopped:
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(sy) + "\" width=\"16\" height=\"12\" rx=\"2\" fill=\"#cccccc\"/><rect x=\"" +
               px(x + 12) + "\" y=\"" + px(sy) + "\" width=\"4\" height=\"12\" fill=\"" + item.colour + "\"/>";
        break;
      case Item::open:
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(sy) + "\" width=\"16\" height=\"12\" rx=\"2\" fill=\"#cccccc\" stroke=\"#333333\" "
               "stroke-dasharray=\"3 2\"/>";
        break;
      case Item::mark: tl::append_marker(svg, "legend-mark", item.kind, x + 8, sy + 6, 5, {}, {}); break;
    }
    svg += "<text x=\"" + px(x + 22) + "\" y=\"" + px(y) + "\" font-size=\"" + px(legend_size) + "\" fill=\"#1a1a1a\">" +
           tl::escaped(item.label) + "</text></g>\n";
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

/// Writes the timeline of `log` (see timeline_svg()) to `out`.
inline void write_timeline_svg(std::ostream& out, const ExecutionLog& log, const ChainTable& chains, const TimelineOptions& options = {}) {
  const std::string svg = timeline_svg(log, chains, options);
  out.write(svg.data(), static_cast<std::streamsize>(svg.size()));
}

/// Writes the timeline of `log` (see timeline_svg()) to the file `path`; throws
/// std::runtime_error naming the path when it cannot be written.
inline void write_timeline_svg_file(const std::string& path, const ExecutionLog& log, const ChainTable& chains,
                                    const TimelineOptions& options = {}) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error("timeline: cannot open '" + path + "' for writing");
  write_timeline_svg(file, log, chains, options);
  file.close();
  if (!file) throw std::runtime_error("timeline: writing '" + path + "' failed");
}

}  // namespace taskmatrix
