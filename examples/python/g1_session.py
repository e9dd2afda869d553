#!/usr/bin/env python3
"""A session with the Unitree G1, as published, from Python (docs/python.md).

Loads the G1 (43 joints, Dex3 hands, STL meshes made convex hulls for FCL) from ../shared/robots,
queries the demos' matrix on it, runs facing-and-waving at a person walking by (planned with OMPL,
checked against its meshes with FCL every period) and writes the replay page and the timeline:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/g1_session.py [OUTPUT_FOLDER]
"""
import os
import pathlib
import sys

import taskmatrix as tm

project = pathlib.Path(__file__).resolve().parents[2]
shared = pathlib.Path(os.environ.get("TASKMATRIX_SHARED_ROBOTS_DIR", project.parent / "shared" / "robots"))
output = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "demo-output")
urdf = shared / "unitree_g1" / "g1_29dof_with_hand_rev_1_0.urdf"
if not urdf.exists():
    print(f"SKIPPED: the Unitree G1 is not at {urdf.parent} (it lives in ../shared beside the project)")
    sys.exit(0)
data = project / "tests" / "data"

# The robot: its URDF as published, the project's chain map, postures, motions and exclusions.
g1 = tm.load_robot(str(urdf), str(data / "unitree_g1.chains.xml"), robot_dir=str(data / "unitree_g1"),
                   exclusions=str(data / "unitree_g1.exclusions.xml"))
print(g1, f"{g1.mass:.1f} kg")
for chain in g1.chains:
    print(f"  {chain.name:10} {len(chain.joints)} joints, tip {chain.tip_link or '-'}")
hand = g1.fk(g1.chain("rightarm").tip_link, g1.rest_position())
print("right hand at rest:", hand[:3, 3].round(3))

# The matrix: the demos' tasks, those the G1 cannot run kept with the reason.
matrix = tm.Matrix(g1)
matrix.load(os.path.join(tm.robots_directory(), "demos.matrix.xml"))
print("macro tasks:", [e.name for e in matrix.tasks(task_class="macro")])
print("taking a person:", [e.name for e in matrix.tasks(takes="person")])
for entry in matrix.tasks(include_inapplicable=True):
    if not entry.applicable:
        print(f"  not applicable: {entry.name}: {entry.why_not[:100]}...")

# Running: a person walks by; the G1 turns to face them, gets ready, waves, stops facing.
session = tm.Session(matrix)
session.world.add_person("alice", (2.0, 2.5, 1.7), velocity=(0.0, -0.25))
print("can start facing-and-waving:", session.can_start("facing-and-waving"))
outcome = session.run("facing-and-waving", person="alice", waves=2.0)
print(outcome, f"collisions: {outcome.collisions}")
print(session.trace())

output.mkdir(parents=True, exist_ok=True)
session.timeline_svg(str(output / "g1-python-timeline.svg"))
try:
    session.replay_page(str(output / "g1-python-replay.html"), title="G1 facing and waving (Python)")
    print("wrote", output / "g1-python-replay.html")
except RuntimeError as error:  # three.js missing (no npm): say so, the run itself stands
    print("no replay page:", error)
sys.exit(0 if outcome.status == "completed" and outcome.collisions == 0 else 1)
