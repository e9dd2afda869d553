"""Running from Python: the paper's demos to completion, Python tasks beside C++ ones, faults contained."""
import math
import os

import numpy as np
import pytest

import taskmatrix as tm


class Nod(tm.Task):
    """Nods `times` times (one a second), tilting the head 0.1 rad and back."""

    def __init__(self, **kw):
        super().__init__("nod", chains="head", parameters={"times": ("float", 2.0)}, **kw)
        self.runs = 0

    def start(self, run):
        self.runs += 1
        run.data["tilt"] = run.joint("neck_tilt")
        run.data["from"] = float(run.position[run.data["tilt"]])
        return tm.RUNNING

    def step(self, run):
        t = run.elapsed + run.period
        duration = run.parameters["times"]
        phase = min(t / duration, 1.0) * duration * 2 * math.pi
        j = run.data["tilt"]
        run.set(j, run.data["from"] + 0.05 * (1 - math.cos(phase)), 0.05 * 2 * math.pi * math.sin(phase))
        return tm.COMPLETED if t >= duration else tm.RUNNING


class Raises(tm.Task):
    def __init__(self):
        super().__init__("raises", chains="head")

    def step(self, run):
        if run.elapsed > 0.05:
            raise ValueError("the sensor is unplugged")
        return tm.RUNNING


def pick_and_place_completes(session):
    """Runs pick-and-place of the cup to the table's place: completed, no collision, the cup there and let go."""
    place = session.world.place_for()
    outcome = session.run("pick-and-place", object="cup", place=place)
    assert outcome.status == "completed", outcome
    assert outcome.collisions == 0, outcome.first_collision
    cup = next(o for o in session.world.objects if o["name"] == "cup")
    assert cup["held_by"] is None
    assert np.linalg.norm(cup["pose"][:2, 3] - place[:2]) < 0.03


def test_pick_and_place_runs_to_completion_and_moves_the_cup(demos):
    session = tm.Session(demos)
    assert session.world.add_table() == 0.0  # the humanoid takes the cup at the table's own height
    pick_and_place_completes(session)
    events = [(r.name, r.event) for r in session.log()]
    assert ("pick-and-place/grasp", "admitted") in events


def test_the_g1_picks_and_places_the_cup_from_a_table_raised_into_its_reach(g1):
    matrix = tm.Matrix(g1)
    matrix.load(os.path.join(tm.robots_directory(), "demos.matrix.xml"))
    session = tm.Session(matrix)
    # Where the humanoid's table stands, the G1's Dex3 grasp of the cup is out of its arm's reach
    # from any stand; add_table raises the table until it is not.
    raised = session.world.add_table()
    assert 0.0 < raised <= 0.5
    level = tm.Session(matrix)
    assert level.world.add_table(in_reach=False) == 0.0
    height = {o["name"]: o["pose"][2, 3] for o in level.world.objects}
    for o in session.world.objects:
        assert o["pose"][2, 3] == pytest.approx(height[o["name"]] + (raised if o["name"] != "table" else raised / 2))
    pick_and_place_completes(session)


def test_a_cup_too_large_for_the_hand_takes_the_recovery_path(demos):
    session = tm.Session(demos)
    session.world.add_table(cup_radius=0.08)
    outcome = session.run("pick-and-place", object="cup", place=session.world.place_for())
    assert outcome.status == "recovered", outcome
    assert not outcome


def test_facing_and_waving_follows_a_walking_person(demos):
    session = tm.Session(demos)
    session.world.add_person("alice", (2.0, 2.5, 1.7), velocity=(0.0, -0.25))
    outcome = session.run("facing-and-waving", person="alice", waves=2.0)
    assert outcome.status == "completed", outcome
    assert session.world.people["alice"][1] < 2.5
    assert outcome.collisions == 0


def test_a_python_task_runs_beside_a_cpp_task_on_disjoint_chains(demos):
    session = tm.Session(demos)
    nod = Nod()
    ready = session.request("get-ready-to-wave")
    nodding = session.request(nod, times=2.0)
    assert ready and nodding, (ready, nodding)
    granted = {r["id"]: set(r["chains"]) for r in session.running()}
    assert granted[nodding.id] == {"head"} and not granted[nodding.id] & granted[ready.id]
    tilt = demos.robot.joint_index("neck_tilt")
    highest = 0.0
    start = session.position[tilt]
    while session.status(nodding.id) == "running":
        session.step(0.05)
        highest = max(highest, session.position[tilt] - start)
    assert session.status(nodding.id) == "completed"
    assert 0.08 < highest < 0.11  # it nodded 0.1 rad
    assert session.run_until_done(ready.id) == "completed"
    assert nod.runs == 1
    assert session.tick_stats["ticks"] > 0 and session.tick_stats["max"] > 0


def test_a_python_task_that_raises_ends_alone_with_the_reason(demos):
    session = tm.Session(demos)
    ready = session.request("get-ready-to-wave")
    bad = session.request(Raises())
    assert bad
    assert session.run_until_done(bad.id, limit=2.0) == "failed"
    assert "ValueError: the sensor is unplugged" in session.reason(bad.id)
    assert session.run_until_done(ready.id) == "completed"  # the other task went on


def test_a_python_task_returning_the_wrong_thing_fails_saying_what_to_return(demos):
    class Wrong(tm.Task):
        def __init__(self):
            super().__init__("wrong", chains="head")

        def step(self, run):
            return 42

    session = tm.Session(demos)
    run = session.request(Wrong())
    assert session.run_until_done(run.id, limit=1.0) == "failed"
    assert "returned a int" in session.reason(run.id) and "taskmatrix.COMPLETED" in session.reason(run.id)


def test_a_command_outside_the_granted_chains_fails_the_run(demos):
    class Trespass(tm.Task):
        def __init__(self):
            super().__init__("trespass", chains="head")

        def step(self, run):
            assert not run.set(run.joint(demos.robot.joint_names[demos.robot.chain("rightarm").joints[0]]), 0.1)
            return tm.RUNNING

    session = tm.Session(demos)
    run = session.request(Trespass())
    assert session.run_until_done(run.id, limit=1.0) == "failed"


def test_refusals_preemption_and_force_quit(demos):
    session = tm.Session(demos)
    first = session.request(Nod(), times=5.0)
    second = session.request(Nod())
    assert first and not second and second.status == "refused"
    assert "head" in second.reason
    third = session.request(Nod(priority=3), preempt=True)
    assert third, third
    session.step(0.05)
    assert session.status(first.id) == "preempted"
    assert session.force_quit(third.id)
    session.step(0.05)
    assert session.status(third.id) == "force-quit"
    assert any(r.event == "preempted" for r in session.log())
    assert "preempted" in session.trace()


def test_a_python_condition_gates_a_task_and_says_why(demos):
    def tilted(view):
        j = view.joint("neck_tilt")
        return (bool(view.position[j] > 0.3), "the head is not tilted past 0.3 rad")

    condition = tm.Condition("head-tilted", tilted)
    gated = Nod(preconditions=[condition])
    gated.name = "gated-nod"
    demos.add_task(gated)
    session = tm.Session(demos)
    answer = session.can_start("gated-nod")
    assert not answer and "not tilted past 0.3" in answer.reason
    refused = session.request("gated-nod")
    assert not refused and "not tilted" in refused.reason
    assert "gated-nod" not in session.startable() and "nod" not in session.startable()
    assert "get-ready-to-wave" in session.startable()


def test_a_macro_task_built_in_python_runs_and_draws(demos, output_dir):
    machine = (tm.MacroBuilder("nod-then-wave").chains("head singlearm")
               .state("nod", Nod()).set("times", 1.0)
               .state("ready", demos["get-ready-to-wave"])
               .state("wave", demos["wave"]).set("duration", 1.0).set("period", 1.0).final()
               .on_start().execute("nod")
               .on("nod", "task-complete").execute("ready")
               .on("ready", "task-complete").execute("wave")
               .build())
    session = tm.Session(demos)
    outcome = session.run(machine)
    assert outcome.status == "completed", outcome
    names = [r.name for r in session.log() if r.event == "admitted"]
    assert names[:2] == ["nod-then-wave", "nod-then-wave/nod"]
    dot = tm.graphviz(machine)
    assert "nod" in dot and "wave" in dot
    svg = output_dir / "python-timeline.svg"
    session.timeline_svg(str(svg))
    assert svg.read_text().startswith("<svg") or "<svg" in svg.read_text()[:400]
    three = os.environ.get("TASKMATRIX_THREE_MODULE", "")
    if three and os.path.exists(three):
        page = output_dir / "python-replay.html"
        session.replay_page(str(page), title="nod then wave")
        assert "nod then wave" in page.read_text()


def test_wrong_parameters_are_refused_saying_what_the_task_takes(demos):
    session = tm.Session(demos)
    with pytest.raises(tm.ModelError, match="parameter 'person' is a person: give a str"):
        session.request("facing-and-waving", person=3)
    with pytest.raises(tm.ModelError, match="has no parameter 'colour'.*it takes: person=person waves=float"):
        session.request("facing-and-waving", colour="red")
    with pytest.raises(TypeError, match="a task is wanted"):
        session.request(42)


def test_the_dynamic_simulator_runs_a_postural_task(demos):
    session = tm.Session(demos, dynamic=True)
    assert session.dynamic and session.period == pytest.approx(0.002)
    outcome = session.run("get-ready-to-wave", limit=20.0)
    assert outcome.status == "completed", outcome
    target = demos.robot.posture("wave-posture.xml")
    arm = demos.robot.chain("rightarm").joints
    assert np.max(np.abs(session.position[arm] - target[arm])) < 0.05


def test_a_task_loaded_for_another_robot_is_refused(demos, dualarm):
    from conftest import DEMOS
    other = tm.Matrix(dualarm)
    other.load(str(DEMOS))
    session = tm.Session(other)
    with pytest.raises(tm.ModelError, match="was loaded for robot 'humanoid26'"):
        session.request(demos["get-ready-to-wave"])
    with pytest.raises(tm.ModelError, match="was loaded for robot 'humanoid26'"):
        other.add_task(demos["wave"], kind="greeting")
    with pytest.raises(tm.ModelError, match="another robot"):
        tm.MacroBuilder("mixed").state("a", demos["wave"]).state("b", other["wave"])
    assert session.run("get-ready-to-wave").status == "completed"  # its own matrix's task runs


def test_other_threads_run_while_a_session_simulates_and_wait_to_use_it(demos):
    import threading
    session = tm.Session(demos)
    session.world.add_person("alice", (2.0, 2.5, 1.7), velocity=(0.0, -0.25))
    results = {}
    worker = threading.Thread(target=lambda: results.update(outcome=session.run("facing-and-waving", person="alice")))
    worker.start()
    spins = 0
    while worker.is_alive():  # the GIL is let go while simulating: this thread runs meanwhile
        spins += 1
    worker.join()
    assert results["outcome"].status == "completed", results
    assert spins > 1000, spins
    # A call from another thread waits for the run, then sees where it ended.
    worker = threading.Thread(target=lambda: results.update(second=session.run("get-ready-to-wave")))
    worker.start()
    now = session.time
    worker.join()
    assert results["second"].status == "completed"
    assert now >= results["outcome"].time - 1e-9
    # The thread holding the session is the manager's control thread: after the worker ticked, a
    # request from this thread is answered at once (not posted and waited for).
    import time
    began = time.monotonic()
    ready = session.request("get-ready-to-wave")
    assert ready and ready.status == "running", ready.reason
    assert time.monotonic() - began < 0.5


def test_a_task_calling_its_own_session_from_its_step_is_refused(demos):
    session = tm.Session(demos)

    class Meddles(tm.Task):
        def __init__(self):
            super().__init__("meddles", chains="head")

        def step(self, run):
            session.status(1)
            return tm.RUNNING

    run = session.request(Meddles())
    assert session.run_until_done(run.id, limit=1.0) == "failed"
    assert "called from inside its own tick" in session.reason(run.id)


def test_views_kept_past_their_call_raise_instead_of_reading_freed_memory(demos):
    kept = {}

    class Keeps(tm.Task):
        def __init__(self):
            super().__init__("keeps", chains="head")

        def step(self, run):
            kept["run"] = run
            return tm.COMPLETED

    def remember(view):
        kept["view"] = view
        return True

    session = tm.Session(demos)
    run = session.request(Keeps())
    assert session.run_until_done(run.id, limit=1.0) == "completed"
    gated = Nod(preconditions=[tm.Condition("remembers", remember)])
    assert session.request(gated)
    session.step(0.1)
    del session
    with pytest.raises(RuntimeError, match="only during start"):
        kept["run"].position
    with pytest.raises(RuntimeError, match="the run has ended"):
        kept["run"].output("x", 1.0)
    with pytest.raises(RuntimeError, match="used after its condition returned"):
        kept["view"].position


def test_an_entry_keeps_its_matrix_and_robot_alive():
    import gc
    matrix = tm.Matrix(tm.humanoid26())
    from conftest import DEMOS
    matrix.load(str(DEMOS))
    entry = matrix["get-ready-to-wave"]
    handle = entry.task
    del matrix
    gc.collect()
    assert entry.name == "get-ready-to-wave" and handle.name == "get-ready-to-wave"
    assert entry.line > 0 and entry.definition


def test_a_condition_may_answer_with_numpy_bools_but_not_with_other_numbers(demos):
    session = tm.Session(demos)
    numpy_answer = Nod(preconditions=[tm.Condition("numpy", lambda v: v.position[0] > 100.0)])
    refused = session.request(numpy_answer)
    assert not refused and "'numpy' is false" in refused.reason
    distance = Nod(preconditions=[tm.Condition("distance", lambda v: 0.5)])
    bad = session.request(distance)  # refused alone, saying why; nothing is taken
    assert not bad and "precondition 'distance' threw" in bad.reason
    assert "returned a float: return a bool" in bad.reason
    assert session.request(Nod())


def test_a_task_that_forgot_super_init_is_refused_saying_so(demos):
    class Forgot(tm.Task):
        def __init__(self):
            pass

        def step(self, run):
            return tm.COMPLETED

    with pytest.raises(tm.ModelError, match="call super\\(\\).__init__"):
        tm.Session(demos).request(Forgot())
