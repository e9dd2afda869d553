"""Fixtures of the taskmatrix pytest suite (run by ctest as python_tests; docs/python.md).

The module comes from PYTHONPATH (build/python); the project's files from TASKMATRIX_SOURCE_DIR
(default: this file's project); the robots nobody here wrote (Unitree H1 and G1) from
TASKMATRIX_SHARED_ROBOTS_DIR (default: ../shared/robots beside the project): tests needing them are
skipped, saying why, only where that folder is absent.
"""
import os
import pathlib

import pytest

import taskmatrix as tm

SOURCE = pathlib.Path(os.environ.get("TASKMATRIX_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHARED = pathlib.Path(os.environ.get("TASKMATRIX_SHARED_ROBOTS_DIR", SOURCE.parent / "shared" / "robots"))
DATA = SOURCE / "tests" / "data"
DEMOS = SOURCE / "robots" / "demos.matrix.xml"


def shared_robot(folder, urdf):
    path = SHARED / folder / urdf
    if not path.exists():
        pytest.skip(f"SKIPPED: the shared robot {folder} is not at {path.parent} (../shared is absent)")
    return path


@pytest.fixture(scope="session")
def humanoid():
    return tm.humanoid26()


@pytest.fixture(scope="session")
def dualarm():
    return tm.dualarm()


@pytest.fixture(scope="session")
def h1():
    urdf = shared_robot("unitree_h1", "h1.urdf")
    return tm.load_robot(str(urdf), str(DATA / "unitree_h1.chains.xml"), robot_dir=str(DATA / "unitree_h1"))


@pytest.fixture(scope="session")
def g1():
    urdf = shared_robot("unitree_g1", "g1_29dof_with_hand_rev_1_0.urdf")
    return tm.load_robot(str(urdf), str(DATA / "unitree_g1.chains.xml"), robot_dir=str(DATA / "unitree_g1"),
                         exclusions=str(DATA / "unitree_g1.exclusions.xml"))


@pytest.fixture
def demos(humanoid):
    matrix = tm.Matrix(humanoid)
    matrix.load(str(DEMOS))
    return matrix


@pytest.fixture
def output_dir(tmp_path):
    folder = os.environ.get("TASKMATRIX_TEST_OUTPUT")
    if folder:
        os.makedirs(folder, exist_ok=True)
        return pathlib.Path(folder)
    return tmp_path
