#!/usr/bin/env python3
"""Runs every benchmark and writes docs/benchmarks.md.

    python3 scripts/benchmark_report.py                 # configure, build, run, write the report
    python3 scripts/benchmark_report.py --quick         # a short run (min_time 0.05 s)
    python3 scripts/benchmark_report.py --build-dir /tmp/b --only bench_matrix_load bench_online_addition
    python3 scripts/benchmark_report.py --report-only   # rewrite the report from the last run (after editing notes)

Builds the benchmark targets in the build directory (default build-bench/, configured Release with
TASKMATRIX_BUILD_BENCHMARKS=ON), one job at a time; waits for a
quiet machine (1-minute load average at most --max-load, for up to --wait minutes); runs each
binary with --benchmark_format=json --benchmark_out=<build>/benchmark-results/<binary>.json,
3 repetitions, and reports the median of each.

Every row of the report pairs one of our benchmarks with its peer's, by the explicit table in rows()
below (benchmark names as Google Benchmark prints them), as figure | ours | peer | ratio | note.
The ratio is peer / ours for times (above 1: ours is faster by that factor). Where ours is slower
the row says so, and the note says why (the notes are written here, with the rows). Figures with
no peer (the manager tick, online additions, matrix edits) are in the absolute tables.

Standard library only.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import shlex
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

ROOT = Path(__file__).resolve().parent.parent

# The benchmark binaries, in the order they run, with the area each serves.
BINARIES = [
    "bench_kinematics",
    "bench_self_collision",
    "bench_planning",
    "bench_mdm_dispatch",
    "bench_manager_tick",
    "bench_matrix_load",
    "bench_matrix_query",
    "bench_online_addition",
    "bench_chain_claim",
    "bench_control_loop",
    "bench_python",
]

# Binaries whose one iteration is a long fixed-time run (the control loop: 60 s a row): run once,
# not `--repetitions` times; `--quick` shortens them through the environment.
SINGLE_RUN = {"bench_control_loop": ("TASKMATRIX_CONTROL_LOOP_SECONDS", "60", "5")}

PEER_PACKAGES = [  # Debian packages whose versions the header lists (when dpkg-query is there)
    ("Orocos KDL", "liborocos-kdl-dev"),
    ("FCL", "libfcl-dev"),
    ("OMPL", "libompl-dev"),
    ("Boost (MSM, Statechart)", "libboost-dev"),
    ("pugixml", "libpugixml-dev"),
    ("Google Benchmark", "libbenchmark-dev"),
]

PAR = 0.03  # ratios within 3 % of 1 are called par (run-to-run noise on this kind of machine)


# --------------------------------------------------------------------------------------------
# What is measured: a metric picks one number out of a benchmark's median entry, in ns or as is.


@dataclass(frozen=True)
class Metric:
    key: str  # "real_time", "cpu_time" or a counter name
    scale: float = 1.0  # to ns (time metrics); counters in seconds use 1e9, in microseconds 1e3
    is_time: bool = True  # False: a plain number (success rate, share of 1 ms)

    def value(self, entry: dict) -> Optional[float]:
        if self.key in ("real_time", "cpu_time"):
            unit = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[entry.get("time_unit", "ns")]
            return float(entry[self.key]) * unit
        if self.key not in entry:
            return None
        return float(entry[self.key]) * self.scale


REAL = Metric("real_time")
PER_MESSAGE = Metric("per_message", 1e9)  # s per message (bench_mdm_dispatch), from CPU time
WORST_TICK = Metric("worst_tick_us", 1e3)
WORST_PERIOD = Metric("worst_period_us", 1e3)


@dataclass
class Row:
    area: str
    figure: str
    binary: str
    ours: str
    peer: str
    peer_label: str
    metric: Metric = REAL
    note: str = ""  # always shown
    slower: str = ""  # shown when ours is slower: why
    extra: list = field(default_factory=list)  # (label, counter, formatter) shown for ours and peer


def pct(v: float) -> str:
    return f"{100 * v:.1f} %"


def share(v: float) -> str:
    return f"{100 * v:.2g} %" if v < 0.01 else f"{100 * v:.1f} %"


def count(v: float) -> str:
    return f"{v:.0f}"


SUCCESS = [("success", "success", pct)]

NOTE_PLANNING = ("Both sides are the same OMPL RRTConnect with the same TaskMatrix collision checker, seeds, budget, resolution "
                 "and simplification, so the ratio should be about 1.")
SLOWER_PLANNING = ("Ours is a SimpleSetup too; per plan it also checks the start and the goal against the joint limits and for "
                   "collision, sets a path-length objective (used when simplifying), and copies the way-points back into joint "
                   "vectors. These are small beside the search: the time per plan is dominated by how long RRTConnect searches, "
                   "which varies a lot from seed to seed, so a gap of some per cent is within the planner's own variance over 100 "
                   "plans.")

NOTE_MSM = ("Boost.MSM compiles the transition table into templates at compile time: one active state, a dispatch table per event "
            "type indexed by state id, guards inlined.")
SLOWER_MSM = ("Ours is built at run time (from XML or MacroBuilder) with concurrent states. When the machine is built its "
              "transitions are compiled to a table of 16-byte cells indexed by (sender, message kind), each holding what its "
              "first transition does, so the usual message reads one cell; a guard that compares one variable with a number "
              "(`holding > 0`) is read directly, any other is muParser byte code. Per message it still keeps the sender's and "
              "the target's activity (for concurrency, the manager's pending states and the stuck check, as counters each "
              "written once per message), the guard variables when the machine has guards, and queues the action for the "
              "manager in a ring the harness drains, as the manager does. MSM resolves all of that at compile time for one "
              "active state. Still ns per message, far below a 1 ms tick.")
NOTE_SC = "Boost.Statechart allocates and frees a state object on every transition (its default allocator), as it is usually used."
SLOWER_SC = SLOWER_MSM
NOTE_SWITCH = "The switch is the floor: a hand-written next-state function (out of line), no machine at all."
SLOWER_SWITCH = ("The floor knows the machine at compile time and only picks the next state; ours does what a run-time, concurrent "
                 "machine must: the states' activity, a table lookup, its guards, an action queue.")

NOTE_LOAD = ("Raw pugixml only parses. Ours parses the same text with pugixml, then checks every element's attributes, makes each "
             "task with its library, reads and checks its postures and trajectory sets from robots/humanoid26 (and retimes the "
             "motions), builds the macro machines (muParser compiles the guards), checks every reference and publishes an indexed "
             "snapshot (its stores persistent maps, built task by task in place).")
SLOWER_LOAD = ("By construction: the peer is only the parse, which ours does too, with the same pugixml; the ratio is the cost of "
               "everything ours does after it (above the table).")
SLOWER_LOAD_GENERATED = (SLOWER_LOAD + " At 1,000 tasks (perf record --call-graph dwarf on this row, 2026-12-24): no single "
                         "hot spot is left. Since the snapshots became persistent maps (issue 16) the load builds the matrix's "
                         "trees task by task: adding the 1,000 tasks to the edit (entries, name table, a dozen posting lists "
                         "and the references each) is ~26 % of the time, its check ~6 % and freeing the snapshot ~4 %, about "
                         "1.3 ms more than the arrays rebuilt once (3.5 ms before): the price of edits that cost 3 us instead "
                         "of a copy of the matrix. The rest is the loader's: building each task (~30 %: its conditions, "
                         "schema and element checks), the parse and its checks (~9 %), copying each element into its "
                         "Definition for save_matrix (~5 %), std::map lookups by name and malloc/free throughout. "
                         "Reaching 10x the bare parse needs an arena and string_view keys for the whole load, not a fix.")

# bench_kinematics solves the TRAC-IK protocol's 10,000 poses per robot; a short run (--benchmark_min_time under
# 0.5 s: ctest's entry, --quick here) solves the first 200, and its IK rows are then absent.
IK_POSES = 10000

NOTE_IK = ("Counters: success rate (solved within 5 ms and within the joint limits). Compare success before time: a solver that "
           "gives up early is fast and fails.")
SLOWER_IK_LMA = ("KDL's LMA stops at its iteration cap, has no restarts and ignores joint limits (its solutions outside them are counted "
                 "failed: see outside_limits); ours keeps the joints within limits and, while the 5 ms budget lasts, restarts a stalled "
                 "descent from random configurations, so the hard goals cost more time and are solved more often.")
SLOWER_IK_NR = ("KDL's NR_JL clamps to the limits and runs its 2,000 iterations on a goal it cannot reach; ours, with a time budget, "
                "restarts from random configurations while time remains: the hard goals cost more time and are solved more often.")

NOTE_FK = ("Target (issue 13): at least 3. Missed, by 12 % (Humanoid26), 17 % (DualArm) and 31 % (the H1 and G1). Ours "
           "already folds fixed joints, specialises each turn by axis, skips identity origins and computes the path's "
           "sines and cosines together; what is left is each joint's sine and cosine, which KDL computes too, the "
           "rotation and offset products, and the base pose, which ours composes and KDL's chain (from the root) does "
           "not: a larger share on the H1's and G1's short arms. Not yet measured apart. To try next: one fixed-size loop "
           "per chain length, unrolled.")
SLOWER_FK = ("The same product of joint transforms from the hand to the root on both sides. Ours is compiled once into "
             "KinematicsData: fixed joints folded into the next moving one, each joint's turn specialised by axis (a coordinate "
             "axis mixes two columns), identity origin rotations and zero offsets skipped, the path's sines and cosines "
             "computed together; KDL multiplies two frames per segment (joint pose, then the segment's tip) after building "
             "the joint's rotation from its axis. Both sides pay a sine and a cosine per joint, which bounds the ratio.")
SLOWER_JACOBIAN = ("Both sides compute only the arm chain's frames. Ours fills the 6 x dof Jacobian of the whole robot (zeroed each "
                   "call) from one root-to-hand pass of the compiled joints; KDL's ChainJntToJacSolver fills a 6 x n Jacobian "
                   "of the chain.")
SLOWER_FK_ALL = ("Ours is one parents-first pass over every link of the compiled joints; Simbody realizes the Position stage "
                 "(every mobilizer's transform) and is asked for each link's pose; KDL's tree solver is asked once per frame, "
                 "at the same joint values.")

SLOWER_COLLISION = ("Ours checks a precomputed list of allowed primitive pairs, each first against both primitives' bounding boxes, "
                    "before fcl::collide; the peer's AABB tree culls by box too, refitting the tree to the new poses each check. If ours "
                    "is slower, it is on configurations where most boxes overlap and neither cull buys much.")

SLOWER_QUERY = ("The indexed query intersects sorted posting lists; a scan can win only on a tiny matrix, where building the "
                "intersection costs more than testing every task.")
SLOWER_CLAIM = "Ours tests bitsets of chain ids; the peer compares strings in a std::set. Slower would be noise."
SLOWER_ONLINE = ("The tick itself never reads the matrix and takes no lock an edit holds, so a longer worst tick with additions comes "
                 "from the machine, not from waiting on the edit: the editing thread and the control thread share this machine's "
                 "cores (two here) with everything else, so the control thread is sometimes preempted inside tick(), and an "
                 "addition's parsing and allocations evict the tick's data from the shared caches. Worst-case figures over a few "
                 "hundred ticks vary a lot from run to run; see the missed deadlines.")

SLOWER_PERIOD = ("A period is the wake-up of sleep_until plus service, tick and step. The control thread runs at normal "
                 "priority with no core of its own: while an addition keeps one core busy, the other work on the machine competes "
                 "with the control thread for the other, so it wakes late more often; on a real robot the control thread gets "
                 "a real-time priority (SCHED_FIFO) or an isolated core, which these benchmarks do not set.")
# Benchmark errors seen and understood, with what to do (shown in the header when they occur).
KNOWN_ERRORS = {
    ("bench_manager_tick", "a task ended during the benchmark"):
        "Its never-ending task writes 0.001 x (count % 10) rad to every joint it holds, outside r_elbow's limits [-2.6, 0]; since the "
        "execution manager ends a task that commands a set-point past a joint limit (fault containment), the task fails on its "
        "first steps. The fix is in benchmarks/exec/manager_tick.cpp: clamp the set-point to the joint's limits, as "
        "tests/exec/scripted_task.hpp does.",
}

MISSED = [("missed deadlines / ticks", "missed_deadlines", count, "ticks")]


# Area titles, in report order, with what the area compares.
AREAS = {
    "kinematics": ("Kinematics: ours vs Orocos KDL", "bench_kinematics: the same URDF-loaded description, KDL chains and trees built from it "
                   "as kdl_parser builds them. IK follows the TRAC-IK protocol: 10,000 random reachable poses of the right arm, tolerance "
                   "1e-5, 5 ms budget, mid-range seed; the time is the mean per solve, failures included, and a solve counts only within "
                   "the budget and the joint limits."),
    "collision": ("Self-collision: ours vs raw FCL", "bench_self_collision: TaskMatrix's CollisionModel against raw FCL on the same geometry "
                  "(Humanoid26's primitives; the G1's 38 STL meshes as the very same shared fcl::Convex hulls), link poses and exclusions. "
                  "Ours culls pairs by a tight box, then an oriented-box separating-axis test, before FCL's narrow phase. The peer is FCL as its users run self-collision: a DynamicAABBTreeCollisionManager "
                  "broadphase (refitted to the new poses each check, the exclusions in its callback), which culls by bounding box as ours "
                  "does. The binary also times every allowed pair through fcl::collide with no box test (BM_RawFcl_EveryPairNoBoxCull), "
                  "for information only: without the cull ours has it is no fair peer, so no ratio is reported against it. All agree on "
                  "every one of the 256 configurations before timing. free_only:1 keeps collision-free configurations (every pair is "
                  "checked); free_only:0 stops at the first contact."),
    "planning": ("Motion planning: ours vs bare OMPL", "bench_planning: rest to wave-ready for the right arm among four boxes; 100 seeded "
                 "plans, 1 s budget, RRTConnect, the same state checker, resolution and simplification. The time is per plan."),
    "mdm": ("Message dispatch in a Message-Driven Machine: ours vs Boost.MSM, Boost.Statechart, a switch",
            "bench_mdm_dispatch: the time from \"state S ended with message M\" to \"the machine knows what to start next\", per message. "
            "small: the paper's pick-and-place cycling (7 messages a cycle; guarded: two guards per cycle, `holding > 0` and `holding == 0`); large: 64 states, "
            "192 transitions."),
    "load": ("Loading matrix files: ours vs a raw pugixml parse", "bench_matrix_load: io::load_matrix_string into a fresh TaskMatrix "
             "each iteration, with real skills (planning::PlanningSkill, collision::GraspSkill, made once), against pugi::xml_document::load_string "
             "of the same text in memory: the floor, parsing only. generated: 1,000 facing.so tasks over 100 conditions. " + NOTE_LOAD),
    "query": ("Matrix queries: indexed vs scan", "bench_matrix_query: the same queries on matrices of 1,000 to 100,000 tasks, answered "
              "by the indexed select() (posting lists, persistent B+-trees of task ids, intersected by cursors that seek forward) "
              "and by a scan testing every task, written as a user would (over a vector of the entries), with each "
              "task's chain keys computed once before timing (not per query): the same answers, checked against select_by_scan() too. "
              "query 0: a kind; 1: a tag and a chain request; 2: an object parameter, a chain request and a tag."),
    "online": ("Online additions during a 1 kHz control loop: worst tick and period, with and without additions",
               "bench_online_addition: a control thread runs the execution manager at 1 kHz (sleep_until on a 1 ms grid) with four "
               "never-ending tasks while the benchmark thread adds to the matrix back to back (an XML fragment through "
               "load_matrix_string, or a C++ task through edit(put_task)); the peer is the same loop with no addition. The figures are the "
               "longest ExecutionManager::tick() in the measured window, and the longest period: from the period's start on the "
               "1 ms grid to the end of its service + tick + simulator step, wake-up latency included; a deadline is missed when "
               "that exceeds 1 ms. Both threads run at normal priority, unpinned."),
    "claim": ("Chain claims: ours vs string-keyed claiming", "bench_chain_claim: resolving `singlearm base` against the chains in use, "
              "by ChainTable's bitsets against a std::set of joint-interface names claimed one by one (as resource managers such as "
              "ros2_control's do). The peer builds its names once, as a resource manager does (the candidate lists and the names in "
              "use, from the same chains as ours), and grants its pre-built lists: no string is made or copied per claim. Both grant "
              "the same joints before timing."),
    "python": ("Python: a period and a task from Python vs the same in C++",
               "bench_python: the taskmatrix module imported into an interpreter the binary embeds, its Session stepped "
               "through the CPython API (as a Python loop calls it), against the same period written in C++ (service, tick, "
               "kinematic simulator, forward kinematics, carrying held objects; no recording, no FCL on either side), on the "
               "humanoid loaded as RuntimeRobot. The task holds the head's tilt joint every period: a C++ TaskRun, and a "
               "taskmatrix.Task subclass whose step takes the GIL. Here the \"peer\" is the same work in C++: the ratio is what "
               "Python costs, not a contest (docs/python.md)."),
}


SLOWER_PYTHON = ("Expected: this row measures what Python costs, against the same work in C++. A call from Python parses "
                 "its arguments and lets go of the GIL and takes it back (about 1 µs a period); a Python task's step "
                 "takes the GIL, calls a Python method and makes Python objects for what it reads (about 0.8 µs more a "
                 "period). Both are a fraction of a per cent of a 5 ms period, and the reason Python tasks are for "
                 "simulation and supervision, not hard real time (docs/python.md).")


def rows() -> list[Row]:
    r: list[Row] = []
    # Kinematics (UnitreeH1, UnitreeG1: read from the shared robots folder; their rows are absent when it is).
    robots = ("Humanoid26", "DualArm", "UnitreeH1", "UnitreeG1")
    for robot in robots:
        r.append(Row("kinematics", f"FK, right-arm end pose, {robot} (per call)", "bench_kinematics", f"BM_Ours_FK_ArmEnd<{robot}>",
                     f"BM_KDL_FK_ArmEnd<{robot}>", "KDL ChainFkSolverPos_recursive", note=NOTE_FK, slower=SLOWER_FK))
    for robot in robots:
        r.append(Row("kinematics", f"FK, every link frame, {robot} (per call)", "bench_kinematics", f"BM_Ours_FK_AllFrames<{robot}>",
                     f"BM_Simbody_FK_AllFrames<{robot}>", "Simbody realizePosition + every link's transform",
                     slower=SLOWER_FK_ALL))
        r.append(Row("kinematics", f"FK, every link frame, {robot} (per call)", "bench_kinematics", f"BM_Ours_FK_AllFrames<{robot}>",
                     f"BM_KDL_FK_AllFrames<{robot}>", "KDL TreeFkSolverPos_recursive, once per frame", slower=SLOWER_FK_ALL))
    for robot in robots:
        r.append(Row("kinematics", f"Jacobian, right-arm end, {robot} (per call; FK included on both sides)", "bench_kinematics",
                     f"BM_Ours_Jacobian_ArmEnd<{robot}>", f"BM_KDL_Jacobian_ArmEnd<{robot}>", "KDL ChainJntToJacSolver",
                     slower=SLOWER_JACOBIAN))
    for robot in ("DualArm", "Humanoid26", "UnitreeH1", "UnitreeG1"):
        r.append(Row("kinematics", f"IK, full pose, {robot} (mean per solve)", "bench_kinematics", f"BM_Ours_IK_Pose<{robot}>/iterations:{IK_POSES}",
                     f"BM_KDL_NR_JL_IK_Pose<{robot}>/iterations:{IK_POSES}", "KDL ChainIkSolverPos_NR_JL", note=NOTE_IK, slower=SLOWER_IK_NR,
                     extra=SUCCESS))
        r.append(Row("kinematics", f"IK, full pose, {robot} (mean per solve)", "bench_kinematics", f"BM_Ours_IK_Pose<{robot}>/iterations:{IK_POSES}",
                     f"BM_KDL_LMA_IK_Pose<{robot}>/iterations:{IK_POSES}", "KDL ChainIkSolverPos_LMA", note=NOTE_IK, slower=SLOWER_IK_LMA,
                     extra=SUCCESS + [("outside limits", "outside_limits", pct)]))
    # Self-collision.
    for robot, suffix in (("Humanoid26 (primitives)", ""), ("Unitree G1 (38 STL meshes as convex hulls)", "_G1")):
        for free, what in ((1, "collision-free configurations"), (0, "random configurations")):
            # The tree only: BM_RawFcl_EveryPairNoBoxCull lacks the box cull ours has (informational, no ratio).
            r.append(Row("collision", f"{robot} self-collision check, {what} (per check)", "bench_self_collision",
                         f"BM_TaskMatrix_SelfCollision{suffix}/free_only:{free}", f"BM_RawFcl_DynamicAABBTree{suffix}/free_only:{free}",
                         "raw FCL, dynamic AABB tree broadphase", slower=SLOWER_COLLISION))
    # Planning.
    r.append(Row("planning", "Posture plan, right arm among boxes (per plan)", "bench_planning", "BM_TaskMatrix_MotionPlanner/iterations:100",
                 "BM_BareOmpl_SimpleSetup/iterations:100", "bare OMPL SimpleSetup + RRTConnect", note=NOTE_PLANNING,
                 slower=SLOWER_PLANNING, extra=[("success", "success_rate", pct)]))
    # Message dispatch.
    peers = (("msm_peer::BM_{}_BoostMSM", "Boost.MSM", NOTE_MSM, SLOWER_MSM), ("sc_peer::BM_{}_BoostStatechart", "Boost.Statechart", NOTE_SC, SLOWER_SC),
             ("switch_peer::BM_{}_Switch", "hand-written switch (floor)", NOTE_SWITCH, SLOWER_SWITCH))
    for machine, suffix, what in (("Small", "/guarded:0", "pick-and-place, no guards"), ("Small", "/guarded:1", "pick-and-place, 2 guards a cycle"),
                                  ("Large", "", "64 states, 192 transitions")):
        for peer, label, note, slower in peers:
            r.append(Row("mdm", f"Dispatch, {what} (per message)", "bench_mdm_dispatch", f"BM_{machine}_TaskMatrix{suffix}",
                         peer.format(machine) + suffix, label, PER_MESSAGE, note=note, slower=slower))
    # Loading.
    for name, what, slower in (("demos", "robots/demos.matrix.xml (9 tasks, 2 macro)", SLOWER_LOAD),
                               ("figure2", "robots/paper-figure2.matrix.xml (5 tasks)", SLOWER_LOAD),
                               ("generated", "generated, 1,000 tasks, 100 conditions", SLOWER_LOAD_GENERATED)):
        r.append(Row("load", f"Load {what}", "bench_matrix_load", f"BM_TaskMatrix_LoadMatrix/{name}", f"BM_RawPugixml_Parse/{name}",
                     "pugixml load_string (parse only)", slower=slower))
    # Queries.
    for n in (1000, 10000, 100000):
        for q, what in ((0, "a kind"), (1, "tag + chain"), (2, "object parameter + chain + tag")):
            r.append(Row("query", f"Query {what}, {n:,} tasks", "bench_matrix_query", f"BM_MatrixSelect_Indexed/tasks:{n}/query:{q}",
                         f"BM_MatrixSelect_Scan/tasks:{n}/query:{q}", "scan of every task, keys precomputed", slower=SLOWER_QUERY,
                         extra=[("found", "found", count)]))
    # Online additions: ours = the loop with additions, peer = the loop alone.
    for kind, what in (("Xml", "XML fragment"), ("Cpp", "C++ put_task")):
        for n in (100, 10000):
            ours, peer = f"BM_OnlineAddition_{kind}/tasks:{n}/manual_time", f"BM_TickLoop_NoAddition/tasks:{n}/manual_time"
            r.append(Row("online", f"Worst tick, {what} additions, {n:,} tasks", "bench_online_addition", ours, peer,
                         "the same loop, no addition", WORST_TICK, slower=SLOWER_ONLINE))
            r.append(Row("online", f"Worst period (wake-up + work), {what} additions, {n:,} tasks", "bench_online_addition", ours, peer,
                         "the same loop, no addition", WORST_PERIOD, slower=SLOWER_PERIOD, extra=MISSED))
    # Chain claims.
    for busy in (0, 1):
        r.append(Row("claim", f"Claim `singlearm base`{', right arm busy' if busy else ''}", "bench_chain_claim",
                     f"BM_TaskMatrix_ResolveSingleArmBase/right_arm_busy:{busy}", f"BM_StringSet_ClaimSingleArmBase/right_arm_busy:{busy}",
                     "std::set of interface names, built once", slower=SLOWER_CLAIM))
    # Python's costs: ours from Python, the "peer" the same in C++.
    r.append(Row("python", "One control period, nothing running (session.step() from Python)", "bench_python",
                 "BM_Period/python/task:0", "BM_Period/cpp/task:0", "the same period in C++",
                 note="The difference is the binding: argument parsing, releasing and taking back the GIL.",
                 slower=SLOWER_PYTHON))
    r.append(Row("python", "One control period, one task on the head (Python task vs C++ task)", "bench_python",
                 "BM_Period/python/task:1", "BM_Period/cpp/task:1", "C++ task, period in C++", slower=SLOWER_PYTHON))
    r.append(Row("python", "The manager's tick with that task (Python task vs C++ task)", "bench_python",
                 "BM_Tick/python_task/manual_time", "BM_Tick/cpp_task/manual_time", "the C++ task's tick",
                 note="A Python task's step takes the GIL and calls into the interpreter every period: outside hard real "
                      "time (docs/python.md).", slower=SLOWER_PYTHON))
    return r


# --------------------------------------------------------------------------------------------
# Formatting.


def fmt_ns(ns: Optional[float]) -> str:
    if ns is None:
        return "n/a"
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def fmt_ratio(ratio: float) -> str:
    if ratio >= 100:
        return f"{ratio:.0f}"
    if ratio >= 10:
        return f"{ratio:.1f}"
    return f"{ratio:.2f}" if ratio >= 0.095 else f"{ratio:.2g}"


def verdict(ratio: float) -> tuple[str, bool]:
    """The ratio column (peer / ours) and whether ours is slower."""
    if ratio >= 1 + PAR:
        return f"{fmt_ratio(ratio)} (ours faster)", False
    if ratio >= 1:
        return f"{fmt_ratio(ratio)} (par)", False
    if ratio > 1 - PAR:
        return f"{fmt_ratio(ratio)} (par; ours slower by {100 * (1 - ratio):.1f} %)", True
    return f"**{fmt_ratio(ratio)} (ours slower" + (f", {1 / ratio:.3g}×" if ratio < 0.5 else "") + ")**", True


def cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


# --------------------------------------------------------------------------------------------
# Results.


class Results:
    """Median entries by (binary, run name), and errors."""

    def __init__(self) -> None:
        self.entries: dict[tuple[str, str], dict] = {}
        self.context: dict = {}  # Google Benchmark's context of the last binary read

    def load(self, binary: str, path: Path) -> None:
        data = json.loads(path.read_text())
        self.context = data.get("context", {})
        singles: dict[str, dict] = {}
        for b in data.get("benchmarks", []):
            name = b.get("run_name", b["name"])
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    self.entries[(binary, name)] = b
            else:
                singles.setdefault(name, b)  # a run of one repetition has no aggregates; errors are reported per run
        for name, b in singles.items():
            if (binary, name) not in self.entries or b.get("error_occurred"):
                self.entries[(binary, name)] = b

    def get(self, binary: str, name: str) -> Optional[dict]:
        return self.entries.get((binary, name))


def problem(entry: Optional[dict]) -> Optional[str]:
    if entry is None:
        return "not run"
    if entry.get("error_occurred"):
        return "error: " + entry.get("error_message", "?")
    return None


# --------------------------------------------------------------------------------------------
# The machine.


def read(path: str) -> str:
    try:
        return Path(path).read_text()
    except OSError:
        return ""


def run_text(cmd: list[str], cwd: Optional[Path] = None) -> str:
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def cmake_cache(build: Path) -> dict[str, str]:
    out: dict[str, str] = {}
    for line in read(str(build / "CMakeCache.txt")).splitlines():
        if not line or line[0] in "#/" or "=" not in line or ":" not in line.split("=", 1)[0]:
            continue
        key, value = line.split("=", 1)
        out[key.split(":", 1)[0]] = value
    return out


def load_average() -> tuple[float, float, float]:
    parts = read("/proc/loadavg").split()
    return (float(parts[0]), float(parts[1]), float(parts[2])) if len(parts) >= 3 else (0.0, 0.0, 0.0)


def machine(build: Path) -> list[tuple[str, str]]:
    cpuinfo = read("/proc/cpuinfo")
    model = next((l.split(":", 1)[1].strip() for l in cpuinfo.splitlines() if l.startswith("model name")), platform.processor() or "unknown")
    logical = sum(1 for l in cpuinfo.splitlines() if l.startswith("processor")) or os.cpu_count() or 0
    mhz = next((l.split(":", 1)[1].strip() for l in cpuinfo.splitlines() if l.startswith("cpu MHz")), "")
    mem_kb = next((int(l.split()[1]) for l in read("/proc/meminfo").splitlines() if l.startswith("MemTotal")), 0)
    cache = cmake_cache(build)
    compiler = cache.get("CMAKE_CXX_COMPILER", "")
    version = (run_text([compiler, "--version"]).splitlines() or ["unknown"])[0] if compiler else "unknown"
    build_type = cache.get("CMAKE_BUILD_TYPE", "") or "(none)"
    flags = " ".join(f for f in (cache.get("CMAKE_CXX_FLAGS", ""), cache.get(f"CMAKE_CXX_FLAGS_{build_type.upper()}", "")) if f).strip()
    os_name = next((l.split("=", 1)[1].strip('"') for l in read("/etc/os-release").splitlines() if l.startswith("PRETTY_NAME=")), platform.system())
    peers = []
    if shutil.which("dpkg-query"):
        for label, package in PEER_PACKAGES:
            v = run_text(["dpkg-query", "-W", "-f", "${Version}", package])
            if v:
                peers.append(f"{label} {v}")
    commit = run_text(["git", "rev-parse", "--short", "HEAD"], ROOT)
    dirty = run_text(["git", "status", "--porcelain", "--untracked-files=no"], ROOT)
    governor = read("/sys/devices/system/cpu/cpu0/cpufreq/scaling_governor").strip()
    return [
        ("CPU", f"{model}, {logical} logical cores" + (f", {float(mhz):.0f} MHz" if mhz else "") + (f", governor {governor}" if governor else "")),
        ("RAM", f"{mem_kb / 1024 / 1024:.1f} GiB"),
        ("OS", f"{os_name}, Linux {platform.release()}"),
        ("Compiler", f"{version} (`{compiler}`)"),
        ("Build", f"{build_type}, `{flags}`" if flags else build_type),
        ("Peers", ", ".join(peers) if peers else "see the build's CMakeCache.txt"),
        ("Source", f"commit {commit}" + (" with uncommitted changes" if dirty else "") if commit else "not a git checkout"),
    ]


# --------------------------------------------------------------------------------------------
# Build and run.


def log(message: str) -> None:
    print(f"[benchmark_report] {message}", flush=True)


def with_compile_section(path: Path, report: str) -> str:
    """`report` with the '## Compile time' section of the report it replaces kept at its end: that
    section is scripts/compile_time.py's, not this script's."""
    old = path.read_text() if path.exists() else ""
    start = old.find("\n## Compile time")
    if start < 0:
        return report
    end = old.find("\n## ", start + 1)
    section = old[start + 1:end if end >= 0 else len(old)].rstrip("\n")
    return report.rstrip("\n") + "\n\n" + section + "\n"


def configure_and_build(build: Path, targets: list[str], jobs: int) -> dict[str, str]:
    """Configures `build` and builds `targets`; returns the targets that failed to build, with the error."""
    # Always Release: scripts/test.sh builds build/ at -O1 for speed, and figures need -O3.
    cmd = ["cmake", "-S", str(ROOT), "-B", str(build), "-DTASKMATRIX_BUILD_BENCHMARKS=ON", "-DCMAKE_BUILD_TYPE=Release"]
    if Path("/usr/bin/python3").exists():  # bench_python: Debian's interpreter, with numpy (docs/python.md)
        cmd.append("-DPython3_EXECUTABLE=/usr/bin/python3")
    log("configuring: " + shlex.join(cmd))
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    cmd = ["cmake", "--build", str(build), "--target", *targets, f"-j{jobs}"]
    log("building: " + shlex.join(cmd))
    if subprocess.run(cmd).returncode == 0:
        return {}
    failed: dict[str, str] = {}
    for target in targets:  # one by one, to run those that do build
        done = subprocess.run(["cmake", "--build", str(build), "--target", target, f"-j{jobs}"], capture_output=True, text=True)
        if done.returncode != 0:
            errors = [l for l in (done.stdout + done.stderr).splitlines() if "error" in l]
            failed[target] = errors[0] if errors else "the build failed"
            log(f"{target} does not build: {failed[target]}")
    return failed


def wait_for_quiet(max_load: float, minutes: float) -> tuple[bool, float]:
    """Waits until the 1-minute load average is at most `max_load`; returns (quiet, load)."""
    deadline = time.monotonic() + 60 * minutes
    while True:
        load = load_average()[0]
        if load <= max_load:
            return True, load
        if time.monotonic() >= deadline:
            return False, load
        log(f"load average {load:.2f} > {max_load}: waiting for a quiet machine")
        time.sleep(30)


def bench_flags(args: argparse.Namespace, out: Path) -> list[str]:
    flags = ["--benchmark_format=json", f"--benchmark_out={out}", "--benchmark_out_format=json",
             f"--benchmark_repetitions={args.repetitions}", "--benchmark_report_aggregates_only=true"]
    if args.quick:
        flags.append("--benchmark_min_time=0.05")
    return flags


def run_binary(binary: Path, flags: list[str], quick: bool = False) -> tuple[bool, float, str]:
    env = dict(os.environ)
    if binary.name in SINGLE_RUN:
        variable, full, short = SINGLE_RUN[binary.name]
        env[variable] = short if quick else full
        flags = [f for f in flags if not f.startswith("--benchmark_repetitions=")] + ["--benchmark_repetitions=1"]
    started = time.monotonic()
    done = subprocess.run([str(binary), *flags], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    return done.returncode == 0, time.monotonic() - started, done.stderr.strip()


# --------------------------------------------------------------------------------------------
# The report.


def paired_tables(results: Results, ran: set[str]) -> tuple[list[str], list[str]]:
    """The report's paired sections and the list of rows where ours is slower."""
    lines: list[str] = []
    slower_rows: list[str] = []
    all_rows = rows()
    for area, (title, description) in AREAS.items():
        area_rows = [r for r in all_rows if r.area == area and r.binary in ran]
        if not area_rows:
            continue
        lines += [f"## {title}", "", description, "", "| figure | ours | peer | ratio (peer / ours) | note |", "|---|---|---|---|---|"]
        for r in area_rows:
            ours, peer = results.get(r.binary, r.ours), results.get(r.binary, r.peer)
            bad = problem(ours) or problem(peer)
            fmt = fmt_ns if r.metric.is_time else (lambda v: "n/a" if v is None else f"{v:.3g}")
            a = r.metric.value(ours) if not problem(ours) else None
            b = r.metric.value(peer) if not problem(peer) else None
            notes = [r.note] if r.note else []
            shown = []
            for label, key, f, *of in r.extra:
                def show(e: Optional[dict]) -> Optional[str]:
                    if problem(e) or key not in e:
                        return None
                    return f(float(e[key])) + (f" / {f(float(e[of[0]]))}" if of and of[0] in e else "")
                sides = [f"{side} {v}" for side, v in (("ours", show(ours)), ("peer", show(peer))) if v is not None]
                if sides:
                    shown.append(f"{label}: {', '.join(sides)}")
            if shown:
                notes.append("; ".join(shown) + ".")
            if bad or a is None or b is None or a <= 0:
                ratio = "n/a"
                notes.insert(0, f"ours: {problem(ours)}" if problem(ours) else f"peer: {problem(peer)}" if problem(peer) else "no figure")
            else:
                ratio, is_slower = verdict(b / a)
                if is_slower:
                    why = r.slower or "No explanation recorded: investigate."
                    notes.insert(1 if r.note else 0, ("**Slower:** " if b / a <= 1 - PAR else "Within noise, ours behind: ") + why)
                    slower_rows.append(f"- {title.split(':')[0]}: {r.figure}, against {r.peer_label}: ratio {fmt_ratio(b / a)}"
                                       + (" (within noise)." if b / a > 1 - PAR else "."))
            lines.append(f"| {cell(r.figure)} | {fmt(a)} | {fmt(b)} ({cell(r.peer_label)}) | {ratio} | {cell(' '.join(notes))} |")
        lines.append("")
    return lines, slower_rows


def absolute_tables(results: Results, ran: set[str]) -> list[str]:
    lines: list[str] = ["## Figures without a peer", ""]
    if "bench_manager_tick" in ran:
        lines += ["### Execution manager tick", "",
                  "bench_manager_tick: one ExecutionManager<Humanoid26>::tick() with that many running tasks (each never ends, has one "
                  "incondition and writes its chain's joints; up to 8 hold a chain, the rest none), as time per tick and as its share of "
                  "a 1 ms control period (this thread's CPU time per tick / 1 ms). macro:1 runs a macro task with 4 concurrent states "
                  "among them. The tick walks every slot of the manager (capacity), running or not.", "",
                  "| running tasks | macro task | capacity | time per tick | share of 1 ms | runs |", "|---|---|---|---|---|---|"]
        for tasks, macro, capacity in ((1, 0, 256), (8, 0, 256), (32, 0, 256), (128, 0, 256), (8, 1, 256), (32, 1, 256), (128, 1, 256),
                                       (1, 0, 16), (8, 0, 16), (8, 1, 16)):
            e = results.get("bench_manager_tick", f"BM_ManagerTick/tasks:{tasks}/macro:{macro}/capacity:{capacity}")
            if problem(e):
                lines.append(f"| {tasks} | {'yes' if macro else 'no'} | {capacity} | {problem(e)} | | |")
                continue
            tick_share = e.get("share_of_1ms")
            lines.append(f"| {tasks} | {'yes' if macro else 'no'} | {capacity} | {fmt_ns(REAL.value(e))} | "
                         f"{'n/a' if tick_share is None else share(float(tick_share))} | {count(float(e.get('runs', 0)))} |")
        lines.append("")
    if "bench_online_addition" in ran:
        lines += ["### Online addition latency during the 1 kHz loop", "",
                  "bench_online_addition: the time of one addition, from the start of the call to the publication of the new snapshot "
                  "(load_matrix_string for the XML fragment: parse, check, make the task, share the snapshot, index, check, publish; "
                  "TaskMatrix::edit for put_task), median and worst over the window, while the control loop runs; and the loop's "
                  "missed deadlines. The XML variant removes the task again after each addition (an untimed second edit).", "",
                  "| addition | matrix | latency (median) | worst addition | worst tick | worst period | missed deadlines / ticks |",
                  "|---|---|---|---|---|---|---|"]
        for kind, what in (("Xml", "XML fragment (load_matrix_string)"), ("Cpp", "C++ task (edit + put_task)"), ("NoAddition", "none (the loop alone)")):
            for n in (100, 10000):
                name = f"BM_TickLoop_NoAddition/tasks:{n}/manual_time" if kind == "NoAddition" else f"BM_OnlineAddition_{kind}/tasks:{n}/manual_time"
                e = results.get("bench_online_addition", name)
                if problem(e):
                    lines.append(f"| {what} | {n:,} tasks | {problem(e)} | | | | |")
                    continue
                latency = "—" if kind == "NoAddition" else fmt_ns(REAL.value(e))
                worst_add = "—" if kind == "NoAddition" else fmt_ns(Metric("worst_addition_us", 1e3).value(e))
                lines.append(f"| {what} | {n:,} tasks | {latency} | {worst_add} | {fmt_ns(WORST_TICK.value(e))} | {fmt_ns(WORST_PERIOD.value(e))} | "
                             f"{count(float(e.get('missed_deadlines', 0)))} / {count(float(e.get('ticks', 0)))} |")
        lines.append("")
    if "bench_control_loop" in ran:
        lines += ["### The control loop at 1 kHz", "",
                  "bench_control_loop: ControlLoop<Humanoid26> against the kinematic simulator as a robot interface (SimulatedRobot), "
                  "once for 60 s (one run, not three): eight tasks on the eight chains (seven that run throughout, and a postural task "
                  "on the left arm planned by OMPL with a 2 s budget on the manager's planning worker, posted every 5 s), and an online "
                  "addition (a 50 ms left-hand task posted from another thread) every 100 ms. /fifo asks for SCHED_FIFO priority 80 and "
                  "mlockall; /normal runs under SCHED_OTHER. A missed deadline is a period whose command was written after the period "
                  "ended; the period is the time between two wake-ups (absolute clock_nanosleep). Target: 0 missed with SCHED_FIFO. "
                  "No peer: ros2_control's controller manager is not packaged for Debian 12; the first row is the machine's own floor "
                  "(BM_PlatformFloor: a thread that only sleeps the same way under SCHED_FIFO; a wake-up more than a period late is a "
                  "missed deadline there too). This machine's kernel is PREEMPT_NONE in a VM: a real-time thread that does nothing still "
                  "wakes milliseconds late a few dozen times a minute, so 0 missed needs a PREEMPT_RT (or preempt=full) kernel on "
                  "dedicated cores.", "",
                  "| scheduling | periods | missed | worst tick | worst service() | worst wake-up | worst period | 99.9th pct period | "
                  "plans / posted | additions |", "|---|---|---|---|---|---|---|---|---|---|"]
        floor = results.get("bench_control_loop", "BM_PlatformFloor/fifo/iterations:1/manual_time")
        if not problem(floor):
            us = lambda key: fmt_ns(float(floor.get(key, 0)) * 1e3)
            lines.append(f"| the machine's floor: a bare SCHED_FIFO 1 ms sleep loop, nothing else | {count(float(floor.get('periods', 0)))} | "
                         f"{count(float(floor.get('missed', 0)))} | — | — | {us('worst_wake_us')} | {us('worst_period_us')} | "
                         f"{us('p999_period_us')} | — | — |")
        for mode in ("fifo", "normal"):
            e = results.get("bench_control_loop", f"BM_ControlLoop/{mode}/iterations:1/manual_time")
            if problem(e):
                lines.append(f"| {mode} | {problem(e)} | | | | | | | | |")
                continue
            what = "SCHED_FIFO" if mode == "fifo" else "SCHED_OTHER"
            if mode == "fifo" and not float(e.get("fifo", 0)):
                what = "SCHED_FIFO refused: " + str(e.get("label", "?"))
            us = lambda key: fmt_ns(float(e.get(key, 0)) * 1e3)
            lines.append(f"| {cell(what)} | {count(float(e.get('periods', 0)))} | {count(float(e.get('missed', 0)))} | "
                         f"{us('worst_tick_us')} | {us('worst_service_us')} | {us('worst_wake_us')} | {us('worst_period_us')} | "
                         f"{us('p999_period_us')} | {count(float(e.get('plans', 0)))} / {count(float(e.get('plans_posted', 0)))} | "
                         f"{count(float(e.get('additions', 0)))} |")
        lines.append("")
    if "bench_matrix_query" in ran:
        lines += ["### One matrix edit, no control loop", "",
                  "bench_matrix_query BM_MatrixEdit: one put_task into a matrix of that many tasks (share the snapshot, index the "
                  "task, check what it touched, publish), the benchmark thread alone. Target (issue 16): at 100,000 tasks within 3x "
                  "of 1,000 and under 1 ms.", "", "| matrix | time per edit |", "|---|---|"]
        for n in (1000, 10000, 100000):
            e = results.get("bench_matrix_query", f"BM_MatrixEdit/tasks:{n}")
            lines.append(f"| {n:,} tasks | {problem(e) or fmt_ns(REAL.value(e))} |")
        lines.append("")
    return lines


def write_report(args: argparse.Namespace, build: Path, results: Results, ran: set[str], runs: list[tuple[str, bool, float, str]],
                 load_before: tuple[bool, float], load_after: tuple[float, float, float], timing: str, command: str, date: str) -> str:
    quiet, load = load_before
    header = [
        "# Benchmarks",
        "",
        "Written by `scripts/benchmark_report.py`, which builds and runs every benchmark in `benchmarks/` and pairs each of our "
        "figures with its peer's (the pairs are an explicit table in the script). Do not edit by hand: run the script again "
        "(`--report-only` rewrites it from the last run's results, after editing the notes in the script).",
        "",
        f"Each figure is the median of {args.repetitions} repetitions of Google Benchmark's real (wall-clock) time per iteration, unless the row "
        "says otherwise (message dispatch: per message, from CPU time; online additions: the worst tick or period in the window). "
        "Worst-case figures are the noisiest: one preemption sets them. The ratio is "
        "**peer / ours**: above 1, ours is faster by that factor; below 1 the row says **slower** and the note says why. Ratios "
        f"within {100 * PAR:.0f} % of 1 are called par.",
        "",
        "## Machine and command",
        "",
        "| | |",
        "|---|---|",
        f"| Date | {date} |",
    ]
    header += [f"| {k} | {cell(v)} |" for k, v in machine(build)]
    if results.context:
        ctx = results.context
        header.append(f"| Google Benchmark | library built as {ctx.get('library_build_type', '?')} (the distribution's package; the timed "
                      f"loops are inlined into our binaries, built {cmake_cache(build).get('CMAKE_BUILD_TYPE', '?')}); CPU scaling "
                      f"{'enabled' if ctx.get('cpu_scaling_enabled') else 'disabled or unknown'} |")
    header += [
        f"| Command | `{command}` (from the repository's root; `--quick` for a short run, `--only BINARY...` for some, `--help`) |",
        f"| Each binary | `{build.name}/benchmarks/<binary> {' '.join(bench_flags(args, Path(build.name) / 'benchmark-results' / '<binary>.json'))}` |",
        f"| Load average | {load:.2f} when the runs started ({'quiet' if quiet else 'busy'}: at most {args.max_load} wanted); "
        f"{load_after[0]:.2f} / {load_after[1]:.2f} / {load_after[2]:.2f} (1 / 5 / 15 min) when they ended |",
        f"| Run time | {timing} |",
        "",
    ]
    if not quiet:
        header += [f"> **Busy machine.** The load average was {load:.2f} when the runs started, above {args.max_load}, after waiting "
                   f"{args.wait:g} minutes for it to fall: other work shared the cores, so times are inflated and noisy (real time "
                   "more than CPU time; the worst ticks and missed deadlines most of all). Treat the ratios as indicative and "
                   "run the script again on a quiet machine.", ""]
    if args.quick:
        header += ["> **Quick run** (`--quick`: min_time 0.05 s): fewer iterations, noisier figures.", ""]
    failed = [(name, err) for name, ok, _, err in runs if not ok]
    for name, err in failed:
        header += [f"> **{name} failed**: {cell(err.splitlines()[-1] if err else 'no output')}", ""]
    errors: dict[tuple[str, str], list[str]] = {}  # (binary, message): benchmarks that reported it
    for (binary, name), entry in results.entries.items():
        if entry.get("error_occurred"):
            errors.setdefault((binary, entry.get("error_message", "?")), []).append(name)
    for (binary, message), names in sorted(errors.items()):
        header += [f"> **{binary}: {len(names)} benchmark{'s' if len(names) > 1 else ''} reported an error** and gave no figure: "
                   f"\"{cell(message)}\" ({', '.join(f'`{n}`' for n in names[:3])}{', ...' if len(names) > 3 else ''}). "
                   + KNOWN_ERRORS.get((binary, message), "Not explained yet: run the binary to see why."), ""]
    body, slower_rows = paired_tables(results, ran)
    summary = ["## Where ours is slower", ""]
    summary += slower_rows if slower_rows else ["Nowhere in this run."]
    summary += ["", "Each of these rows has a note saying why.", ""]
    pairing = ["## The pairs", "", "The benchmarks behind each paired row (binary: ours against the peer), as the script's table has them.", ""]
    for r in rows():
        if r.binary in ran:
            pairing.append(f"- {r.figure}: `{r.binary}` `{r.ours}` against `{r.peer}` ({r.peer_label})")
    pairing.append("")
    return "\n".join(header + summary + body + absolute_tables(results, ran) + pairing).rstrip() + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", default="build-bench", help="the CMake build directory, built Release (default: build-bench)")
    parser.add_argument("--quick", action="store_true", help="a short run: --benchmark_min_time=0.05")
    parser.add_argument("--repetitions", type=int, default=3, help="repetitions of each benchmark; the median is reported (default 3)")
    parser.add_argument("--only", nargs="+", metavar="BINARY", choices=BINARIES, help="run only these benchmark binaries")
    parser.add_argument("--no-build", action="store_true", help="use the binaries already built")
    parser.add_argument("--jobs", type=int, default=1, help="build jobs (default 1)")
    parser.add_argument("--max-load", type=float, default=1.5, help="the 1-minute load average a quiet machine has at most (default 1.5)")
    parser.add_argument("--wait", type=float, default=15, help="minutes to wait for a quiet machine before running anyway (default 15)")
    parser.add_argument("--output", default=str(ROOT / "docs" / "benchmarks.md"), help="the report (default docs/benchmarks.md)")
    parser.add_argument("--report-only", action="store_true",
                        help="run nothing: write the report again from the last run's results in the build directory (after editing notes)")
    args = parser.parse_args()

    build = Path(args.build_dir)
    if not build.is_absolute():
        build = ROOT / build
    out_dir = build / "benchmark-results"
    meta_path = out_dir / "run.json"
    if args.report_only:
        meta = json.loads(meta_path.read_text())
        for key in ("quick", "repetitions", "max_load", "wait"):
            setattr(args, key, meta[key])
        results = Results()
        for name in meta["binaries"]:
            if (out_dir / f"{name}.json").exists():
                results.load(name, out_dir / f"{name}.json")
        runs = [tuple(r) for r in meta["runs"]]
        report = write_report(args, build, results, set(meta["binaries"]), runs, tuple(meta["load_before"]), tuple(meta["load_after"]),
                              meta["timing"], meta["command"], meta["date"])
        Path(args.output).write_text(with_compile_section(Path(args.output), report))
        log(f"wrote {args.output} from the run of {meta['date']}")
        return 0

    niceness = os.nice(0)
    command = shlex.join(["python3", "scripts/benchmark_report.py", *sys.argv[1:]])
    if niceness:
        command = f"nice -n {niceness} " + command
    binaries = args.only or BINARIES
    script_started = time.monotonic()
    unbuilt = {} if args.no_build else configure_and_build(build, binaries, args.jobs)
    build_time = time.monotonic() - script_started
    out_dir.mkdir(parents=True, exist_ok=True)

    waited_from = time.monotonic()
    load_before = wait_for_quiet(args.max_load, args.wait)
    waited = time.monotonic() - waited_from
    log(f"load average {load_before[1]:.2f}: {'quiet' if load_before[0] else 'still busy, running anyway (the report says so)'}")
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    results = Results()
    runs: list[tuple[str, bool, float, str]] = []
    started = time.monotonic()
    for name in binaries:
        if name in unbuilt:
            runs.append((name, False, 0.0, "did not build: " + unbuilt[name]))
            continue
        binary = build / "benchmarks" / name
        out = out_dir / f"{name}.json"
        if out.exists():
            out.unlink()
        log(f"running {name}")
        ok, secs, err = run_binary(binary, bench_flags(args, out), args.quick)
        runs.append((name, ok, secs, err))
        log(f"  {name}: {'done' if ok else 'FAILED'} in {secs:.0f} s")
        if out.exists():
            try:
                results.load(name, out)
            except (json.JSONDecodeError, KeyError) as error:
                runs[-1] = (name, False, secs, f"unreadable results: {error}")
    total = time.monotonic() - started
    load_after = load_average()
    timing = (f"{total / 60:.1f} min of runs ({', '.join(f'{name} {secs:.0f} s' for name, _, secs, _ in runs)}); "
              f"the whole script {(time.monotonic() - script_started) / 60:.1f} min, with {build_time / 60:.1f} min building "
              f"and {waited / 60:.1f} min waiting for a quiet machine")
    meta_path.write_text(json.dumps({"command": command, "date": date, "binaries": binaries, "runs": runs, "load_before": load_before,
                                     "load_after": load_after, "timing": timing, "quick": args.quick, "repetitions": args.repetitions,
                                     "max_load": args.max_load, "wait": args.wait}, indent=1))
    report = write_report(args, build, results, set(binaries), runs, load_before, load_after, timing, command, date)
    Path(args.output).write_text(with_compile_section(Path(args.output), report))
    log(f"wrote {args.output} ({total / 60:.1f} min of runs)")
    return 0 if all(ok for _, ok, _, _ in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
