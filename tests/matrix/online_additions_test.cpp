// Online additions: a thread adds, replaces and removes tasks continuously (from C++, from XML
// fragments, and from a plugin library) while the execution manager runs a macro task at a 1 kHz
// control period. The run's result is what it is without the
// editing thread; requests made meanwhile see the version published when they were made; and the
// control loop never waits for an edit (a whole run happens while one edit is held open). CI also
// runs this test under ThreadSanitizer (scripts/test.sh).
#include "../exec/rig.hpp"
#include "../exec/scripted_task.hpp"

#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/task/facing.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <set>
#include <thread>

using namespace taskmatrix;
using R = test::Humanoid26;
using test::params;
using test::scripted;

namespace {
// The machine: face alice (recurrent) while the head looks and the arm gestures; the gesture's
// completion ends facing and the machine.
void fill(MatrixEdit<R>& e) {
  e.add_task(std::make_shared<FacingTask<R>>());
  e.add_task(scripted<R>("look", "head"));
  e.add_task(scripted<R>("gesture", "rightarm"));
  e.add_task(MacroBuilder<R>("greet")
                 .parameter("person", ParameterType::person)
                 .state("facing", e.current().at("facing").task)
                 .wire("person", from_parameter("person"))
                 .state("look", e.current().at("look").task)
                 .set("ticks", 300L)
                 .state("gesture", e.current().at("gesture").task)
                 .set("ticks", 600L)
                 .final()
                 .on_start()
                 .execute("facing")
                 .on("facing", "goal-achieved")
                 .execute("look")
                 .when("look_done == 0 && not(look_active)")
                 .on("look", "task-complete")
                 .execute("gesture")
                 .on("gesture", "task-complete")
                 .terminate("facing")
                 .build());
}

struct Result {
  TaskStatus status = TaskStatus::unknown;
  std::vector<std::pair<std::string, TaskStatus>> endings;  // state, how it ended, in order
  long ticks = 0;
  double worst_tick = 0;  // s
};

// Runs the machine at 1 kHz; `during(cycle)` runs between service() and tick().
template <class F>
Result run(TaskMatrix<R>& matrix, F&& during) {
  test::Rig<R> rig(0.001);
  rig.world.people.push_back({"alice", Eigen::Vector3d(1.0, 2.0, 1.7)});
  Parameters who;
  who.set("person", std::string("alice"));
  const auto admitted = rig.manager.request(matrix.snapshot()->at("greet").task, who);
  REQUIRE(admitted);
  Result result;
  while (!ended(rig.manager.status(admitted.id)) && result.ticks < 20000) {
    rig.manager.service();
    during(rig, result.ticks);
    const auto start = std::chrono::steady_clock::now();
    rig.manager.tick(rig.sim.time(), rig.command);
    result.worst_tick =
        std::max(result.worst_tick, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ++result.ticks;
    rig.sim.step(rig.command);
  }
  rig.manager.service();
  result.status = rig.manager.status(admitted.id);
  rig.manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::ended && e.parent == admitted.id) result.endings.emplace_back(e.name.str(), e.status);
  });
  return result;
}
}  // namespace

TEST_CASE("a thread edits the matrix while the manager runs a macro task; nothing it runs changes",
          "[matrix][online][threads]") {
  TaskMatrix<R> matrix(test::model<R>());
  matrix.edit(fill);
  const Result alone = run(matrix, [](test::Rig<R>&, long) {});
  REQUIRE(alone.status == TaskStatus::completed);

  std::atomic<bool> stop{false};
  std::atomic<long> edits{0};
  io::MatrixContext<R> context(test::model<R>(), installed_robot(test::model<R>().name));
  io::add_builtin_procedures(context);
  // The fragments name the plugin by its path in the build tree: a folder plugins may come from.
  context.plugin_folders.push_back(std::filesystem::path(TASKMATRIX_FACING_PLUGIN).parent_path().string());
  std::atomic<long> fragments{0}, plugins{0}, refused{0};
  std::thread editor([&] {
    long i = 0;
    while (!stop) {
      ++i;
      if (i % 3 == 0) {  // an XML fragment: a good one, and now and then one that must change nothing
        const std::string name = "xml-face" + std::to_string(i % 20);
        io::load_matrix_string(matrix, "fragment",
                               "<tasks><procedural name=\"" + name + "-" + std::to_string(i) +
                                   "\" library=\"facing.so\" kinematic-chain=\"base\"/></tasks>",
                               context);
        ++fragments;
        try {
          io::load_matrix_string(
              matrix, "bad fragment",
              "<tasks><procedural name=\"x\" library=\"facing.so\" kinematic-chain=\"tail\"/></tasks>", context);
        } catch (const LoadError&) {
          ++refused;
        }
      }
      if (i % 10 == 0) {  // a task from a plugin library, added and replaced by path
        io::load_matrix_string(matrix, "plugin fragment",
                               "<tasks><procedural name=\"plugin-face" + std::to_string(i % 4) + "-" +
                                   std::to_string(i) + "\" library=\"" + std::string(TASKMATRIX_FACING_PLUGIN) +
                                   "\" task=\"facing\" kinematic-chain=\"base\"/></tasks>",
                               context);
        ++plugins;
      }
      matrix.edit([&](MatrixEdit<R>& e) {
        e.put_task(scripted<R>("extra" + std::to_string(i % 50), i % 2 ? "base" : "singlearm"));  // add, then replace
        e.put_task(scripted<R>("look", "head"));  // a new version of a task the machine uses
        if (i % 7 == 0 && e.current().task("extra" + std::to_string((i + 25) % 50)))
          e.remove(Reference::Kind::task, "extra" + std::to_string((i + 25) % 50));
      });
      ++edits;
    }
  });
  std::vector<std::pair<std::uint64_t, const Task<R>*>> seen;  // version, the "look" in it
  const Result busy = run(matrix, [&](test::Rig<R>&, long cycle) {
    if (cycle % 97 == 0) {
      // On a loaded machine the editor may not have published anything yet: wait for its first
      // edit once (simulated time stands still meanwhile), so that a new version can be seen.
      for (int waited = 0; seen.size() == 1 && edits.load() == 0 && waited < 20000; ++waited)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const auto snapshot = matrix.snapshot();
      seen.emplace_back(snapshot->version(), snapshot->at("look").task.get());
    }
  });
  while (edits < 50 || plugins < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  stop = true;
  editor.join();

  INFO("edits " << edits << " (XML fragments " << fragments << ", refused " << refused << ", plugin loads " << plugins
                << "), ticks " << busy.ticks << ", worst tick " << busy.worst_tick * 1e6 << " us");
  CHECK(refused == fragments);                     // every bad fragment was refused...
  CHECK(matrix.snapshot()->task("x") == nullptr);  // ...and left nothing behind
  int from_plugins = 0;
  for (const auto& entry : matrix.snapshot()->tasks())
    from_plugins += entry.task->name().rfind("plugin-face", 0) == 0 ? 1 : 0;
  CHECK(from_plugins == plugins);
  CHECK(busy.status == alone.status);
  CHECK(busy.endings == alone.endings);
  CHECK(busy.ticks == alone.ticks);
  // Snapshots only move forward, and requests see new versions as they are published.
  std::set<const Task<R>*> versions;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (i > 0) CHECK(seen[i].first >= seen[i - 1].first);
    versions.insert(seen[i].second);
  }
  CHECK(versions.size() > 1);
  CHECK(matrix.snapshot()->version() >= static_cast<std::uint64_t>(edits.load()));
}

TEST_CASE("an edit held open does not stop the control loop", "[matrix][online][threads]") {
  TaskMatrix<R> matrix(test::model<R>());
  matrix.edit(fill);
  std::atomic<bool> open{false}, release{false};
  std::thread editor([&] {
    matrix.edit([&](MatrixEdit<R>& e) {
      open = true;
      while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      e.add_task(scripted<R>("late", "head"));
    });
  });
  while (!open) std::this_thread::yield();
  long ticks = 0;
  const Result result = run(matrix, [&](test::Rig<R>&, long) {
    ++ticks;
    CHECK(matrix.snapshot()->task("late") == nullptr);  // not published while the edit is open
  });
  release = true;
  editor.join();
  CHECK(result.status == TaskStatus::completed);  // the whole run happened while the edit was open
  CHECK(ticks > 500);
  CHECK(matrix.snapshot()->task("late") != nullptr);
}
