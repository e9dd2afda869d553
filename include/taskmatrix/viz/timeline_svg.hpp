#pragma once
/// \file timeline_svg.hpp
/// The execution log as a picture: a standalone SVG timeline (no scripts, fonts or other files).
///
/// One row per chain of the robot, time along the bottom. Every run is a bar in each row of the
/// chains it was granted, from its `admitted` entry to its `ended` entry (a run the log never saw
/// end is drawn to the log's last time, with a dashed outline). Bars are coloured by task name
/// (a stable hash into a palette; two names of one picture that pick the same colour are moved
/// apart) and labelled with it where there is room; their end shows how
/// they ended (a red cap for failed, a grey one for force-quit and preempted, dark orange for
/// recovered); a preemption is a dark mark on the rows the run lost, saying by whom. A macro task's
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
#include <taskmatrix/viz/detail/svg_text.hpp>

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

// The text helpers, by their short names.
using svg::append_escaped;
using svg::characters;
using svg::escaped;
using svg::fixed;
using svg::px;
using svg::text_width;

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
  const auto channel = [&](int at) {
    return static_cast<double>(std::stoi(std::string(colour + at, 2), nullptr, 16)) / 255.0;
  };
  const double luminance = 0.299 * channel(1) + 0.587 * channel(3) + 0.114 * channel(5);
  return luminance < 0.5 ? "#ffffff" : "#1a1a1a";
}

// Colours of the ends and the marks.
inline constexpr const char* failed_colour = "#d62728";
inline constexpr const char* stopped_colour = "#7f7f7f";
inline constexpr const char* recovered_colour = "#b35900";
inline constexpr const char* preemption_colour = "#1a1a1a";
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
  bool macro = false;  // a macro task: some entry names it as parent
  int depth = 0;       // macro tasks it runs in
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
  bool preemption = false;  // not a message: the run lost `chains` to a higher priority (detail: to whom)
};

// The words for a message in tooltips and the legend.
inline std::string message_text(MessageKind kind, std::string_view name) {
  if (kind == MessageKind::user) return "user message '" + std::string(name) + "'";
  return message_name(kind);
}

// The mark for a message of `kind` centred at (x, y), `size` px from centre to tip, in a group of
// class `group`, with its tooltip `title` (escaped already) and attributes `extra` (escaped already).
inline void append_marker(std::string& svg, const char* group, MessageKind kind, double x, double y, double size,
                          const std::string& title, const std::string& extra, const char* fill = nullptr) {
  const std::string open =
      "<g class=\"" + std::string(group) + "\" data-kind=\"" + std::string(message_name(kind)) + "\"" + extra + ">";
  svg += open;
  if (!title.empty()) svg += "<title>" + title + "</title>";
  const std::string outline = " stroke=\"#ffffff\" stroke-width=\"0.8\"";
  switch (kind) {
    case MessageKind::goal_achieved:
      svg += "<polygon points=\"" + px(x) + "," + px(y - size) + " " + px(x + size) + "," + px(y) + " " + px(x) + "," +
             px(y + size) + " " + px(x - size) + "," + px(y) + "\" fill=\"" + goal_colour + "\"" + outline + "/>";
      break;
    case MessageKind::planning_started:
      svg += "<polygon points=\"" + px(x - size) + "," + px(y - size * 0.8) + " " + px(x + size) + "," +
             px(y - size * 0.8) + " " + px(x) + "," + px(y + size) + "\" fill=\"" + planning_colour + "\"" + outline +
             "/>";
      break;
    case MessageKind::user:
      svg += "<circle cx=\"" + px(x) + "\" cy=\"" + px(y) + "\" r=\"" + px(size * 0.85) + "\" fill=\"" + user_colour +
             "\"" + outline + "/>";
      break;
    default:
      svg += "<rect x=\"" + px(x - size * 0.75) + "\" y=\"" + px(y - size * 0.75) + "\" width=\"" + px(size * 1.5) +
             "\" height=\"" + px(size * 1.5) + "\" fill=\"" +
             (fill                               ? fill
              : kind == MessageKind::task_failed ? failed_colour
                                                 : other_message_colour) +
             "\"" + outline + "/>";
      break;
  }
  svg += "</g>";
}

// What the log tells: its runs, its messages and the time span of its entries.
struct Story {
  std::vector<Run> runs;
  std::vector<Mark> marks;
  double first = 0, last = 0;
};

// Adds what entry `e` tells to `story`: a run admitted, a run ended (one admitted before the first
// entry the ring kept is drawn from the first entry), a message or a preemption. `run_of` finds a
// task's run.
inline void read_entry(Story& story, std::unordered_map<TaskId, std::size_t>& run_of, const LogEntry& e) {
  switch (e.event) {
    case LogEvent::admitted: {
      Run run;
      run.id = e.task;
      run.parent = e.parent;
      run.name = e.name.str();
      run.chains = e.chains;
      run.start = run.end = e.time;
      run_of[e.task] = story.runs.size();
      story.runs.push_back(std::move(run));
      break;
    }
    case LogEvent::ended: {
      const auto it = run_of.find(e.task);
      if (it != run_of.end()) {
        Run& run = story.runs[it->second];
        run.ended = true;
        run.end = e.time;
        run.status = e.status;
        run.detail = e.detail.str();
      } else if (!e.chains.empty() && e.status != TaskStatus::timed_out && e.status != TaskStatus::refused) {
        Run run;  // admitted before the first entry the ring kept
        run.id = e.task;
        run.parent = e.parent;
        run.name = e.name.str();
        run.chains = e.chains;
        run.start = story.first;
        run.end = e.time;
        run.ended = true;
        run.start_lost = true;
        run.status = e.status;
        run.detail = e.detail.str();
        run_of[e.task] = story.runs.size();
        story.runs.push_back(std::move(run));
      }
      break;
    }
    case LogEvent::preempted:  // drawn like a message, on the rows the run lost
    case LogEvent::message: {
      Mark mark;
      mark.time = e.time;
      mark.task = e.task;
      mark.name = e.name.str();
      mark.chains = e.chains;
      mark.preemption = e.event == LogEvent::preempted;
      mark.kind = mark.preemption ? MessageKind::force_quit : e.message;
      if (!mark.preemption) mark.message = e.message_name.str();
      mark.detail = e.detail.str();
      story.marks.push_back(std::move(mark));
      break;
    }
    default:
      break;
  }
}

// The story of `log`: its time span, then its entries in order, then which runs are macro tasks
// and how deep each run sits in them; a run the log never saw end lasts to the last entry.
inline Story read_log(const ExecutionLog& log) {
  Story story;
  std::unordered_map<TaskId, std::size_t> run_of;
  std::unordered_set<TaskId> parents;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const LogEntry& e = log[i];
    if (i == 0) story.first = story.last = e.time;
    story.first = std::min(story.first, e.time);
    story.last = std::max(story.last, e.time);
    if (e.parent != 0) parents.insert(e.parent);
  }
  for (std::size_t i = 0; i < log.size(); ++i) read_entry(story, run_of, log[i]);
  for (auto& run : story.runs) {
    if (!run.ended) run.end = story.last;
    run.macro = parents.count(run.id) > 0;
    TaskId up = run.parent;
    for (int guard = 0; up != 0 && guard < 64; ++guard) {  // the ring may hold a parent chain only in part
      ++run.depth;
      const auto it = run_of.find(up);
      up = it == run_of.end() ? 0 : story.runs[it->second].parent;
    }
  }
  return story;
}

// Where things go: the picture's width, the rows, the plot's box, the time axis and its ticks, the
// sizes of bars, labels and marks.
struct Layout {
  double width = 0, row = 0;
  int rows = 0;
  double left = 0, plot_width = 0, top = 0, plot_bottom = 0;
  double lo = 0, hi = 0, step = 0;  // the axis, s, and its tick step
  int decimals = 0;                 // of the ticks' labels
  double bar_offset = 0, bar_height = 0, label_size = 0, mark_size = 0;
  // The x of time `t`.
  double x_of(double t) const { return left + (t - lo) / (hi - lo) * plot_width; }
  // The top of chain `c`'s row.
  double row_top(ChainId c) const { return top + row * static_cast<double>(c); }
  // True when `c` has a row.
  bool on_table(ChainId c) const { return static_cast<int>(c) < rows; }
};

// The layout of a timeline of `chains` over [first, last] s, drawn as `options` say.
inline Layout layout_of(const ExecutionLog& log, const ChainTable& chains, const TimelineOptions& options, double first,
                        double last) {
  Layout at;
  at.width = std::max(300, options.width);
  at.row = std::max(16, options.row_height);
  at.rows = chains.size();
  double label_width = 0;
  for (const auto& chain : chains.chains()) label_width = std::max(label_width, text_width(chain.name, 12));
  at.left = std::clamp(label_width + 20, 60.0, at.width / 3);
  const double right = 24;
  at.plot_width = at.width - at.left - right;
  at.top = options.title.empty() ? 14 : 40;
  if (log.overwritten() > 0) at.top += 16;
  at.plot_bottom = at.top + at.row * at.rows;

  double span = last - first;
  if (!(span > 0)) span = 1;
  const double raw_step = span / std::max(2.0, at.plot_width / 90);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  const double normal = raw_step / magnitude;
  at.step = (normal <= 1 ? 1 : normal <= 2 ? 2 : normal <= 5 ? 5 : 10) * magnitude;
  at.lo = std::floor(first / at.step + 1e-9) * at.step;
  at.hi = std::ceil((first + span) / at.step - 1e-9) * at.step;
  if (at.hi <= at.lo) at.hi = at.lo + at.step;
  at.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(at.step) + 1e-9)));
  at.bar_offset = at.row * 0.34;
  at.bar_height = at.row * 0.56;
  at.label_size = std::min(12.0, at.bar_height * 0.72);
  at.mark_size = std::clamp(at.row * 0.15, 3.0, 6.0);
  return at;
}

// Each task name's colour (see colours_of()).
using Colours = std::unordered_map<std::string, const char*>;

// What a legend entry shows.
enum class Item { task, macro, failed, stopped, open, mark };

// A legend entry: what it shows, its words, its colour and, for a message mark, the kind.
struct LegendItem {
  Item item;
  std::string label;
  const char* colour;
  MessageKind kind;
};

// The legend: its entries and where each goes (x, and y of its baseline), in lines under the plot.
struct Legend {
  std::vector<LegendItem> items;
  std::vector<std::pair<double, double>> at;
  double top = 0, line = 20, size = 11;
  // The picture's height, to the legend's last line.
  double bottom() const { return (at.empty() ? top + 20 : at.back().second) + 16; }
};

// The legend of `story`: each task name once (a macro task's as its reservation), the ends, the
// marks (other messages only when there are some), laid out in lines within the width.
inline Legend legend_of(const Story& story, const Colours& colours, const Layout& layout) {
  Legend legend;
  auto& items = legend.items;
  std::unordered_set<std::string> seen;
  for (const auto& run : story.runs)
    if (seen.insert(run.name).second)
      items.push_back({run.macro ? Item::macro : Item::task,
                       run.macro ? run.name + " (macro task's reservation)" : run.name, colours.at(run.name),
                       MessageKind::user});
  items.push_back({Item::failed, "failed", failed_colour, MessageKind::user});
  items.push_back({Item::stopped, "force-quit / preempted", stopped_colour, MessageKind::user});
  if (std::any_of(story.runs.begin(), story.runs.end(),
                  [](const Run& run) { return run.ended && run.status == TaskStatus::recovered; }))
    items.push_back({Item::stopped, "recovered", recovered_colour, MessageKind::user});
  items.push_back({Item::open, "not ended in the log", "#ffffff", MessageKind::user});
  items.push_back({Item::mark, "goal-achieved", goal_colour, MessageKind::goal_achieved});
  items.push_back({Item::mark, "planning-started", planning_colour, MessageKind::planning_started});
  items.push_back({Item::mark, "user message", user_colour, MessageKind::user});
  bool other = false, preempted = false;
  for (const auto& mark : story.marks) {
    preempted = preempted || mark.preemption;
    other = other || (!mark.preemption && mark.kind != MessageKind::goal_achieved &&
                      mark.kind != MessageKind::planning_started && mark.kind != MessageKind::user);
  }
  if (other) items.push_back({Item::mark, "other message", other_message_colour, MessageKind::task_complete});
  if (preempted)
    items.push_back({Item::mark, "preempted (its tooltip: by whom)", preemption_colour, MessageKind::force_quit});

  legend.top = layout.plot_bottom + 50;
  double x = 16, y = legend.top + 20;
  for (const auto& item : items) {
    const double w = 22 + text_width(item.label, legend.size) + 18;
    if (x > 16 && x + w > layout.width - 16) {
      x = 16;
      y += legend.line;
    }
    legend.at.emplace_back(x, y);
    x += w;
  }
  return legend;
}

// The document's start: the prolog, the <svg> element (with the time axis for pages that draw a
// cursor on it), the title, the hatch pattern, the background, the heading and the note on
// overwritten entries.
inline void append_head(std::string& svg, const ExecutionLog& log, const TimelineOptions& options, const Layout& at,
                        double height) {
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + px(at.width) + "\" height=\"" +
         px(height) + "\" viewBox=\"0 0 " + px(at.width) + " " + px(height) +
         "\" font-family=\"Helvetica, Arial, sans-serif\"" +
         // The time axis, for pages that draw a cursor on the picture (the replay page does).
         " data-time-lo=\"" + fixed(at.lo, 6) + "\" data-time-hi=\"" + fixed(at.hi, 6) + "\" data-plot-left=\"" +
         px(at.left) + "\" data-plot-width=\"" + px(at.plot_width) + "\" data-plot-top=\"" + px(at.top) +
         "\" data-plot-bottom=\"" + px(at.plot_bottom) + "\">\n";
  if (!options.title.empty()) svg += "<title>" + escaped(options.title) + "</title>\n";
  svg +=
      "<defs><pattern id=\"tm-hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
      "patternTransform=\"rotate(45)\">"
      "<rect width=\"6\" height=\"6\" fill=\"none\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#000000\" "
      "stroke-opacity=\"0.18\" stroke-width=\"2\"/></pattern></defs>\n";
  svg += "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" + px(at.width) + "\" height=\"" + px(height) +
         "\" fill=\"#ffffff\"/>\n";
  if (!options.title.empty())
    svg += "<text class=\"title\" x=\"" + px(at.left) +
           "\" y=\"26\" font-size=\"16\" font-weight=\"bold\" fill=\"#1a1a1a\">" + escaped(options.title) + "</text>\n";
  if (log.overwritten() > 0)
    svg += "<text class=\"note\" x=\"" + px(at.left) + "\" y=\"" + px(at.top - 6) +
           "\" font-size=\"11\" fill=\"#a0522d\">" + std::to_string(log.overwritten()) +
           " earlier log entries were overwritten (the log's capacity): runs begun before are drawn from the first "
           "entry kept</text>\n";
}

// The rows, striped, and their chains' labels (a chain with its own role names it in a tooltip).
inline void append_rows(std::string& svg, const ChainTable& chains, const Layout& at) {
  svg += "<g class=\"rows\">\n";
  for (int c = 0; c < at.rows; ++c) {
    const ChainId id = static_cast<ChainId>(c);
    const ChainInfo& chain = chains[id];
    const double y = at.row_top(id);
    svg += "<rect class=\"row\" x=\"" + px(at.left) + "\" y=\"" + px(y) + "\" width=\"" + px(at.plot_width) +
           "\" height=\"" + px(at.row) + "\" fill=\"" + (c % 2 == 0 ? "#f6f6f6" : "#ffffff") + "\"/>\n";
    svg += "<text class=\"chain-label\" data-chain=\"" + escaped(chain.name) + "\" x=\"" + px(at.left - 8) + "\" y=\"" +
           px(y + at.row / 2 + 4) + "\" font-size=\"12\" text-anchor=\"end\" fill=\"#1a1a1a\">";
    if (!chain.role.empty() && chain.role != chain.name)
      svg += "<title>" + escaped(chain.name + " (" + chain.role + ")") + "</title>";
    svg += escaped(chain.name) + "</text>\n";
  }
  svg += "</g>\n";
}

// The time axis: a light grid line, a tick and a label per step, the axis line and its caption.
inline void append_axis(std::string& svg, const Layout& at) {
  svg += "<g class=\"axis\">\n";
  const int ticks = static_cast<int>(std::llround((at.hi - at.lo) / at.step));
  for (int k = 0; k <= ticks; ++k) {
    const double t = at.lo + at.step * k;
    const double x = at.x_of(t);
    svg += "<line x1=\"" + px(x) + "\" y1=\"" + px(at.top) + "\" x2=\"" + px(x) + "\" y2=\"" + px(at.plot_bottom) +
           "\" stroke=\"#dddddd\" stroke-width=\"1\"/>\n";
    svg += "<line x1=\"" + px(x) + "\" y1=\"" + px(at.plot_bottom) + "\" x2=\"" + px(x) + "\" y2=\"" +
           px(at.plot_bottom + 5) + "\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
    svg += "<text class=\"tick\" x=\"" + px(x) + "\" y=\"" + px(at.plot_bottom + 18) +
           "\" font-size=\"11\" text-anchor=\"middle\" fill=\"#333333\">" + fixed(t, at.decimals) + "</text>\n";
  }
  svg += "<line x1=\"" + px(at.left) + "\" y1=\"" + px(at.plot_bottom) + "\" x2=\"" + px(at.left + at.plot_width) +
         "\" y2=\"" + px(at.plot_bottom) + "\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
  svg += "<text class=\"axis-label\" x=\"" + px(at.left + at.plot_width / 2) + "\" y=\"" + px(at.plot_bottom + 36) +
         "\" font-size=\"12\" text-anchor=\"middle\" fill=\"#333333\">time (s)</text>\n";
  svg += "</g>\n";
}

// A run's span and ending, for its tooltip.
inline std::string span_text(const Run& run) {
  std::string text = (run.start_lost ? "before " : "") + fixed(run.start, 3) + " s to " + fixed(run.end, 3) + " s";
  if (run.ended) {
    text += std::string(", ") + status_name(run.status);
    if (!run.detail.empty()) text += ": " + run.detail;
  } else {
    text += ", not ended in the log";
  }
  return text;
}

// The cap at the end (x_end) of a bar at y, h high, that shows how a run ended: red for failed,
// grey for force-quit and preempted, dark orange for recovered; none otherwise.
inline std::string end_cap(const Run& run, double x_end, double y, double h) {
  const char* colour = run.status == TaskStatus::failed                                              ? failed_colour
                       : run.status == TaskStatus::force_quit || run.status == TaskStatus::preempted ? stopped_colour
                       : run.status == TaskStatus::recovered                                         ? recovered_colour
                                                                                                     : nullptr;
  if (!run.ended || colour == nullptr) return std::string();
  return "<rect class=\"end end-" + std::string(status_name(run.status)) + "\" x=\"" + px(x_end - 4) + "\" y=\"" +
         px(y) + "\" width=\"4\" height=\"" + px(h) + "\" fill=\"" + colour + "\"/>";
}

// The data attributes of a run's group on the row of `chain`.
inline std::string run_data(const Run& run, const std::string& chain) {
  return " data-task=\"" + std::to_string(run.id) + "\" data-name=\"" + escaped(run.name) + "\" data-chain=\"" +
         escaped(chain) + "\" data-start=\"" + fixed(run.start, 6) + "\" data-end=\"" + fixed(run.end, 6) +
         "\" data-status=\"" + (run.ended ? status_name(run.status) : "running") + "\"";
}

// Macro tasks' reservations, outer ones first, behind everything else: a light hatched band in
// each of their chains' rows, inset by their depth, named where there is room.
inline void append_reservations(std::string& svg, const std::vector<Run>& runs, const Colours& colours,
                                const ChainTable& chains, const Layout& at) {
  std::vector<const Run*> machines;
  for (const auto& run : runs)
    if (run.macro) machines.push_back(&run);
  std::stable_sort(machines.begin(), machines.end(), [](const Run* a, const Run* b) { return a->depth < b->depth; });
  svg += "<g class=\"reservations\">\n";
  for (const Run* machine : machines) {
    const char* colour = colours.at(machine->name);
    const double x0 = at.x_of(machine->start), x1 = std::max(at.x_of(machine->end), x0 + 2);
    const double inset = 1 + 2.0 * std::min(machine->depth, 4);
    machine->chains.for_each([&](ChainId c) {
      if (!at.on_table(c)) return;
      const std::string chain = chains[c].name;
      const double y = at.row_top(c) + inset, h = at.row - 2 * inset;
      svg += "<g class=\"reservation\"" + run_data(*machine, chain) + "><title>" +
             escaped("macro task " + machine->name + " (#" + std::to_string(machine->id) + ") reserves " + chain +
                     ": " + span_text(*machine)) +
             "</title>";
      svg += "<rect x=\"" + px(x0) + "\" y=\"" + px(y) + "\" width=\"" + px(x1 - x0) + "\" height=\"" + px(h) +
             "\" fill=\"" + colour + "\" fill-opacity=\"0.22\" stroke=\"" + colour +
             "\" stroke-opacity=\"0.8\" stroke-width=\"1\"" + (machine->ended ? "" : " stroke-dasharray=\"4 2\"") +
             "/>";
      svg += "<rect x=\"" + px(x0) + "\" y=\"" + px(y) + "\" width=\"" + px(x1 - x0) + "\" height=\"" + px(h) +
             "\" fill=\"url(#tm-hatch)\"/>";
      const double size = std::min(10.0, at.bar_offset - inset - 1);
      if (size >= 6 && text_width(machine->name, size) + 6 <= x1 - x0)
        svg += "<text x=\"" + px(x0 + 3) + "\" y=\"" + px(y + size) + "\" font-size=\"" + px(size) +
               "\" font-style=\"italic\" fill=\"#444444\">" + escaped(machine->name) + "</text>";
      svg += end_cap(*machine, x1, y, h);
      svg += "</g>\n";
    });
  }
  svg += "</g>\n";
}

// The runs that are not macro tasks: a bar per (run, chain), coloured by task name, labelled with
// the name (or a state's own name, `machine/state`) where it fits, capped by how it ended.
inline void append_runs(std::string& svg, const std::vector<Run>& runs, const Colours& colours,
                        const ChainTable& chains, const Layout& at) {
  svg += "<g class=\"runs\">\n";
  for (const auto& run : runs) {
    if (run.macro) continue;
    const char* colour = colours.at(run.name);
    const double x0 = at.x_of(run.start), x1 = std::max(at.x_of(run.end), x0 + 2);
    std::string label = run.name;
    if (text_width(label, at.label_size) + 8 > x1 - x0) {
      const auto slash = run.name.rfind('/');  // `machine/state`: the state may fit
      label = slash == std::string::npos ? std::string() : run.name.substr(slash + 1);
      if (text_width(label, at.label_size) + 8 > x1 - x0) label.clear();
    }
    run.chains.for_each([&](ChainId c) {
      if (!at.on_table(c)) return;
      const std::string chain = chains[c].name;
      const double y = at.row_top(c) + at.bar_offset;
      svg += "<g class=\"run\"" + run_data(run, chain) + "><title>" +
             escaped(run.name + " (#" + std::to_string(run.id) + ") on " + chain + ": " + span_text(run)) + "</title>";
      svg += "<rect class=\"bar\" x=\"" + px(x0) + "\" y=\"" + px(y) + "\" width=\"" + px(x1 - x0) + "\" height=\"" +
             px(at.bar_height) + "\" rx=\"2\" fill=\"" + colour + "\" stroke=\"" + (run.ended ? "#ffffff" : "#333333") +
             "\" stroke-width=\"" + (run.ended ? "0.8" : "1") + "\"" + (run.ended ? "" : " stroke-dasharray=\"3 2\"") +
             "/>";
      if (!label.empty())
        svg += "<text class=\"label\" x=\"" + px(x0 + 4) + "\" y=\"" +
               px(y + at.bar_height / 2 + at.label_size * 0.36) + "\" font-size=\"" + px(at.label_size) + "\" fill=\"" +
               text_colour_on(colour) + "\">" + escaped(label) + "</text>";
      svg += end_cap(run, x1, y, at.bar_height);
      svg += "</g>\n";
    });
  }
  svg += "</g>\n";
}

// The messages, on top: on each of the sender's rows, a line down the row and the mark of the
// message's kind at its top, with a tooltip naming the task, the message and its detail.
inline void append_messages(std::string& svg, const std::vector<Mark>& marks, const ChainTable& chains,
                            const Layout& at) {
  svg += "<g class=\"messages\">\n";
  for (const auto& mark : marks) {
    const double x = at.x_of(mark.time);
    std::string title =
        mark.name + " (#" + std::to_string(mark.task) +
        "): " + (mark.preemption ? std::string("lost these chains") : message_text(mark.kind, mark.message)) + " at " +
        fixed(mark.time, 3) + " s";
    if (!mark.detail.empty()) title += ": " + mark.detail;
    mark.chains.for_each([&](ChainId c) {
      if (!at.on_table(c)) return;
      const double y = at.row_top(c);
      const char* colour = mark.preemption                              ? preemption_colour
                           : mark.kind == MessageKind::goal_achieved    ? goal_colour
                           : mark.kind == MessageKind::planning_started ? planning_colour
                           : mark.kind == MessageKind::user             ? user_colour
                                                                        : other_message_colour;
      svg += "<line x1=\"" + px(x) + "\" y1=\"" + px(y + at.row * 0.17) + "\" x2=\"" + px(x) + "\" y2=\"" +
             px(y + at.row * 0.95) + "\" stroke=\"" + colour + "\" stroke-width=\"1\" stroke-opacity=\"0.7\"/>\n";
      append_marker(svg, mark.preemption ? "preemption" : "message", mark.kind, x, y + at.row * 0.17, at.mark_size,
                    escaped(title),
                    " data-task=\"" + std::to_string(mark.task) + "\" data-chain=\"" + escaped(chains[c].name) +
                        "\" data-time=\"" + fixed(mark.time, 6) + "\"",
                    colour);
      svg += '\n';
    });
  }
  svg += "</g>\n";
}

// The legend: its heading, then each entry's swatch (a bar, a band, a cap, an open bar or a mark)
// and its words.
inline void append_legend(std::string& svg, const Legend& legend) {
  svg += "<g class=\"legend\">\n<text x=\"16\" y=\"" + px(legend.top + 4) +
         "\" font-size=\"12\" font-weight=\"bold\" fill=\"#1a1a1a\">Legend</text>\n";
  for (std::size_t i = 0; i < legend.items.size(); ++i) {
    const auto& item = legend.items[i];
    const double x = legend.at[i].first, y = legend.at[i].second;  // y: the baseline
    const double sy = y - 10;
    svg += "<g class=\"legend-item\">";
    switch (item.item) {
      case Item::task:
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(sy) + "\" width=\"16\" height=\"12\" rx=\"2\" fill=\"" +
               item.colour + "\"/>";
        break;
      case Item::macro:
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(sy) + "\" width=\"16\" height=\"12\" fill=\"" + item.colour +
               "\" fill-opacity=\"0.22\" stroke=\"" + item.colour + "\"/><rect x=\"" + px(x) + "\" y=\"" + px(sy) +
               "\" width=\"16\" height=\"12\" fill=\"url(#tm-hatch)\"/>";
        break;
      case Item::failed:
      case Item::stopped:
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(sy) +
               "\" width=\"16\" height=\"12\" rx=\"2\" fill=\"#cccccc\"/><rect x=\"" + px(x + 12) + "\" y=\"" + px(sy) +
               "\" width=\"4\" height=\"12\" fill=\"" + item.colour + "\"/>";
        break;
      case Item::open:
        svg += "<rect x=\"" + px(x) + "\" y=\"" + px(sy) +
               "\" width=\"16\" height=\"12\" rx=\"2\" fill=\"#cccccc\" stroke=\"#333333\" "
               "stroke-dasharray=\"3 2\"/>";
        break;
      case Item::mark:
        append_marker(svg, "legend-mark", item.kind, x + 8, sy + 6, 5, {}, {}, item.colour);
        break;
    }
    svg += "<text x=\"" + px(x + 22) + "\" y=\"" + px(y) + "\" font-size=\"" + px(legend.size) +
           "\" fill=\"#1a1a1a\">" + escaped(item.label) + "</text></g>\n";
  }
  svg += "</g>\n";
}

}  // namespace detail::timeline

/// The timeline of `log` as an SVG document: one row per chain of `chains` (the robot's chain
/// table, `model.chains`), the runs as bars, macro tasks' reservations as hatched bands, messages
/// as marks, a time axis in seconds and a legend. All text from the log is escaped.
inline std::string timeline_svg(const ExecutionLog& log, const ChainTable& chains,
                                const TimelineOptions& options = {}) {
  namespace tl = detail::timeline;
  const tl::Story story = tl::read_log(log);
  std::vector<std::string> names;
  for (const auto& run : story.runs) names.push_back(run.name);
  const tl::Colours colours = tl::colours_of(names);
  const tl::Layout layout = tl::layout_of(log, chains, options, story.first, story.last);
  const tl::Legend legend = tl::legend_of(story, colours, layout);  // laid out before the height is known

  std::string svg;
  svg.reserve(4096 + 600 * (story.runs.size() + story.marks.size()));
  tl::append_head(svg, log, options, layout, legend.bottom());
  tl::append_rows(svg, chains, layout);
  tl::append_axis(svg, layout);
  tl::append_reservations(svg, story.runs, colours, chains, layout);
  tl::append_runs(svg, story.runs, colours, chains, layout);
  tl::append_messages(svg, story.marks, chains, layout);
  tl::append_legend(svg, legend);
  svg += "</svg>\n";
  return svg;
}

/// Writes the timeline of `log` (see timeline_svg()) to `out`.
inline void write_timeline_svg(std::ostream& out, const ExecutionLog& log, const ChainTable& chains,
                               const TimelineOptions& options = {}) {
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
