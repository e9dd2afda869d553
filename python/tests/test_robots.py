"""Robots from Python: every robot loads (the H1 and G1 as published), joints, chains, limits, FK, IK."""
import numpy as np
import pytest

import taskmatrix as tm
from conftest import DATA


def test_builtin_robots_load_with_their_joints_chains_and_limits(humanoid, dualarm):
    assert humanoid.name == "humanoid26" and humanoid.dof == 26
    assert len(humanoid.joint_names) == 26
    names = [c.name for c in humanoid.chains]
    assert {"head", "rightarm", "leftarm", "righthand", "base"} <= set(names)
    assert "singlearm" in humanoid.abstract_chains
    assert humanoid.lower.shape == (26,) and np.all(humanoid.lower < humanoid.upper)
    assert np.all(humanoid.max_velocity > 0)
    arm = humanoid.chain("rightarm")
    assert len(arm.joints) == 5 and arm.tip_link
    assert humanoid.joint_index(humanoid.joint_names[3]) == 3
    assert dualarm.name == "dualarm" and dualarm.dof > 0 and "lift" in [c.name for c in dualarm.chains]


def test_shared_robots_load_as_published(h1, g1):
    assert h1.name == "h1_description" and h1.dof == 19
    assert g1.name == "g1_29dof_with_hand_rev_1_0" and g1.dof == 43
    assert not g1.adjacent_only
    assert g1.mass > 20


def test_fk_gives_a_rigid_transform_and_ik_finds_the_pose_again(humanoid):
    rng = np.random.default_rng(3)
    arm = humanoid.chain("rightarm")
    q = humanoid.rest_position()
    for j in arm.joints:
        q[j] = rng.uniform(max(humanoid.lower[j], -1.5), min(humanoid.upper[j], 1.5))
    target = humanoid.fk(arm.tip_link, q)
    assert target.shape == (4, 4)
    assert np.allclose(target[:3, :3] @ target[:3, :3].T, np.eye(3), atol=1e-9)
    result = humanoid.ik(arm.tip_link, target[:3, 3], chains="rightarm", time_budget=0.5)
    assert result.converged, result.position_error
    reached = humanoid.fk(arm.tip_link, result.position)
    assert np.linalg.norm(reached[:3, 3] - target[:3, 3]) < 1e-4
    # The joints outside the chain are left as the seed had them.
    others = [j for j in range(humanoid.dof) if j not in arm.joints]
    assert np.allclose(result.position[others], humanoid.rest_position()[others])


def test_fk_moves_with_the_base(humanoid):
    q = humanoid.rest_position()
    at_origin = humanoid.fk("torso" if "torso" in humanoid.link_names else humanoid.link_names[0], q)
    moved = humanoid.fk("torso" if "torso" in humanoid.link_names else humanoid.link_names[0], q, base=(1.0, 2.0, 0.0))
    assert np.allclose(moved[:3, 3] - at_origin[:3, 3], [1.0, 2.0, 0.0])


def test_vectors_of_the_wrong_shape_are_refused_saying_so(humanoid):
    with pytest.raises(tm.ModelError, match="takes 26 joint values.*shape \\(3,\\)"):
        humanoid.fk(humanoid.link_names[-1], np.zeros(3))
    with pytest.raises(tm.ModelError, match="no link 'nose'"):
        humanoid.fk("nose", humanoid.rest_position())
    with pytest.raises(tm.ModelError, match="rigid transform"):
        humanoid.ik(humanoid.chain("rightarm").tip_link, np.ones((4, 4)))
    with pytest.raises(ValueError):  # a ModelError is a ValueError
        humanoid.joint_index("no-such-joint")


def test_a_malformed_chain_map_is_a_load_error_with_its_line(tmp_path, humanoid):
    bad = tmp_path / "bad.chains.xml"
    text = (DATA.parent.parent / "robots" / "humanoid26" / "humanoid26.chains.xml").read_text()
    lines = text.splitlines()
    index = next(i for i, line in enumerate(lines) if '<chain name="head"' in line)
    lines[index] = lines[index].replace('<chain name="head"', '<chain name="head" side="middle"')
    bad.write_text("\n".join(lines))
    urdf = DATA.parent.parent / "robots" / "humanoid26" / "humanoid26.urdf"
    with pytest.raises(tm.LoadError) as caught:
        tm.load_robot(str(urdf), str(bad))
    error = caught.value
    assert error.file == str(bad) and error.line == index + 1 and error.element == "chain"
    assert "side" in error.message and str(bad) in str(error)


def test_mimic_joints_follow_their_leaders_in_fk():
    folder = DATA / "mimic_arm"
    arm = tm.load_robot(str(folder / "mimic_arm.urdf"), str(folder / "mimic_arm.chains.xml"))
    assert arm.dof == 7
    leader, multiplier, offset = arm.mimics["wrist_roll"]  # a mimic of a mimic, composed
    assert leader == "elbow" and multiplier == pytest.approx(1.0) and offset == pytest.approx(0.2)
    assert arm.mimics["finger_right_joint"][0] == "finger_left_joint"
    q = np.zeros(arm.dof)
    q[arm.joint_index("elbow")] = 0.8
    coupled = arm.follow_mimics(q)
    assert coupled[arm.joint_index("wrist_pitch")] == pytest.approx(0.5 * 0.8 + 0.1)
    assert coupled[arm.joint_index("wrist_roll")] == pytest.approx(0.8 + 0.2)
    # fk reads a follower from its leader: what its own slot holds changes nothing.
    q[arm.joint_index("wrist_roll")] = 2.0
    assert np.allclose(arm.fk("palm", q), arm.fk("palm", coupled), atol=1e-12)
    assert any("follows 'elbow'" in w for w in arm.warnings)


def test_a_collision_mesh_found_nowhere_is_refused_or_replaced_as_asked(tmp_path):
    # The bolted arm with its palm's collision a mesh no folder holds, its box kept as the visual.
    folder = DATA / "bolted_arm"
    text = (folder / "bolted_arm.urdf").read_text()
    box = '<collision><origin xyz="0 0 0.02"/><geometry><box size="0.08 0.06 0.03"/></geometry></collision>'
    assert box in text
    mesh = '<collision><origin xyz="0 0 0.02"/><geometry><mesh filename="package://gripper/palm.stl"/></geometry></collision>'
    urdf = tmp_path / "bolted_arm.urdf"
    urdf.write_text(text.replace(box, box.replace("collision", "visual") + mesh))
    chains = str(folder / "bolted_arm.chains.xml")
    with pytest.raises(tm.LoadError, match="palm.stl"):
        tm.load_robot(str(urdf), chains)
    visual = tm.load_robot(str(urdf), chains, missing_meshes="visual")
    assert any("palm.stl" in w and "taken from its 1 visual shape(s)" in w for w in visual.warnings)
    left_out = tm.load_robot(str(urdf), chains, missing_meshes="leave_out")
    assert any("palm.stl" in w and "left out of collision checks" in w for w in left_out.warnings)
    with pytest.raises(tm.ModelError, match="'refuse' .* 'leave_out' or 'visual'"):
        tm.load_robot(str(urdf), chains, missing_meshes="skip")
