"""TaskMatrix from Python: the task matrix for humanoid robots (docs/python.md).

Load a robot (any URDF and chain map, or a built-in one), fill a Matrix from XML or code, and run its
tasks in a Session: a simulator, the world and the execution manager, which never lets two tasks
drive one limb. Tasks and conditions may be written in Python (subclass Task, make a Condition).

    import taskmatrix as tm
    robot = tm.humanoid26()
    matrix = tm.Matrix(robot)
    matrix.load(tm.robots_directory() + "/demos.matrix.xml")
    session = tm.Session(matrix)
    session.world.add_person("alice", (2.0, 2.5, 1.7), velocity=(0.0, -0.25))
    print(session.run("facing-and-waving", person="alice"))
"""

import os as _os

from . import _paths

# Where the robots, the replay page's script and three.js are, unless the environment says.
for _name, _value in (("TASKMATRIX_ROBOTS_DIR", _paths.ROBOTS_DIR), ("TASKMATRIX_VIZ_DIR", _paths.VIZ_DIR),
                      ("TASKMATRIX_THREE_MODULE", _paths.THREE_MODULE)):
    if _value and not _os.environ.get(_name) and _os.path.exists(_value):
        _os.environ[_name] = _value

from ._taskmatrix import (  # noqa: E402  (the paths above are read when the module loads)
    COMPLETED, RUNNING, Admission, Chain, Condition, ConditionView, Entry, IkResult, LoadError, LogRecord,
    MacroBuilder, Matrix, ModelError, Result, Robot, Run, RunOutcome, Session, Startable, TaskHandle, World,
    builtin_robot, dualarm, failed, graphviz, humanoid26, load_robot, render_graphviz, robots_directory)

__all__ = [
    "COMPLETED", "RUNNING", "Admission", "Chain", "Condition", "ConditionView", "Entry", "IkResult", "LoadError",
    "LogRecord", "MacroBuilder", "Matrix", "ModelError", "Result", "Robot", "Run", "RunOutcome", "Session",
    "Startable", "Task", "TaskHandle", "World", "builtin_robot", "dualarm", "failed", "graphviz", "humanoid26",
    "load_robot", "render_graphviz", "robots_directory",
]


class Task:
    """A task program written in Python, run by the execution manager like any other.

    Subclass it, call ``super().__init__(name, chains, ...)`` and define ``step(self, run)``
    (and, if needed, ``start(self, run)`` and ``stop(self, run)``). Each returns ``RUNNING`` (or
    None), ``COMPLETED`` or ``failed(why)``; whatever they raise ends the run as failed, alone, its
    chains held at the last safe set-point. ``run`` is a :class:`Run`: the measured state, the
    run's parameters, ``run.data`` for its own state, and ``run.set(joint, position)`` for the
    joints of the chains it was granted. Every run of the task calls the same object's methods.

    Python tasks run outside hard real time: each call takes the GIL (docs/python.md says what it
    costs; ``Session.tick_stats`` measures the tick with them).

    Args:
        name: the task's name, unique in a matrix.
        chains: the chains it needs, space-separated, specific (``head``) or abstract (``singlearm``).
        parameters: name -> type (``"float"``) or (type, default); types: float, int, bool, string,
            vector, pose, object, person. Without a default a parameter is required.
        task_class: pcanned, acanned, postural, procedural (the default) or macro.
        tags: semantic tags for queries.
        priority: the priority its requests have when they give none (higher wins).
        preconditions: Conditions that must hold to start it.
        inconditions: Conditions that must keep holding while it runs (checked every period).
    """

    def __init__(self, name, chains, parameters=None, task_class="procedural", tags=(), priority=0,
                 preconditions=(), inconditions=()):
        self.name = str(name)
        self.chains = str(chains)
        self.parameters = dict(parameters or {})
        self.task_class = str(task_class)
        self.tags = [str(t) for t in tags]
        self.priority = int(priority)
        self.preconditions = list(preconditions)
        self.inconditions = list(inconditions)

    def start(self, run):
        """Called once when a run is admitted, before its first step."""
        return RUNNING

    def step(self, run):
        """One control period: set the run's joints with run.set(); return RUNNING, COMPLETED or failed(why)."""
        raise NotImplementedError(f"task '{self.name}' defines no step(self, run)")

    def stop(self, run):
        """Called when a run is force-quit or preempted."""

    def __repr__(self):
        return f"<Python task {self.name} chains '{self.chains}'>"
