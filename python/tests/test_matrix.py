"""The matrix from Python: load and save XML, fragments, queries, entries, refused files change nothing."""
import pytest

import taskmatrix as tm
from conftest import DEMOS, SOURCE


def test_the_demos_file_loads_with_where_each_entry_was_defined(demos):
    assert len(demos) == 11  # with the bow and the greeting (Fig. 3)
    assert "pick-and-place" in demos and "nothing" not in demos
    entry = demos["pick-and-place"]
    assert entry.task_class == "macro" and entry.chains == "singlearm singlehand base?"
    assert entry.file == str(DEMOS) and entry.line > 0
    assert entry.definition.startswith("<macro") and 'name="pick-and-place"' in entry.definition
    states = {s["name"]: s for s in entry.states}
    assert states["retreat"]["final"] and states["retreat"]["outcome"] == "recovered"
    assert {p["name"] for p in entry.parameters} == {"object", "place"}
    assert demos["wave"].preconditions == ["ready-to-wave"]
    with pytest.raises(tm.ModelError, match="no task 'wav'"):
        demos["wav"]


def test_queries_by_kind_tag_chain_parameter_type_and_class(demos):
    names = lambda entries: sorted(e.name for e in entries)  # noqa: E731
    assert names(demos.tasks(task_class="macro")) == ["facing-and-waving", "greeting", "pick-and-place"]
    assert names(demos.tasks(takes="person")) == ["facing", "facing-and-waving"]
    assert "wave" in names(demos.tasks(chain="rightarm"))
    assert "facing" not in names(demos.tasks(chain="rightarm"))
    with_duration = demos.tasks(parameter="duration")
    assert "wave" in names(with_duration) and "pick-and-place" not in names(with_duration)
    assert all("duration" in [p["name"] for p in e.parameters] for e in with_duration)
    assert names(demos.tasks(kind="wave")) == ["wave"]
    demos.add('<tasks><postural name="salute" kinematic-chain="singlearm" posture="wave-posture.xml" '
              'kind="greeting" tags="social polite"/></tasks>')
    assert names(demos.tasks(tag="social")) == ["salute"]
    assert names(demos.tasks(kind="greeting")) == ["greeting", "salute"]  # the Fig. 3 macro is one too
    with pytest.raises(tm.ModelError, match="unknown task class"):
        demos.tasks(task_class="canned")


def test_a_malformed_file_is_refused_with_its_line_and_the_matrix_is_unchanged(demos, tmp_path):
    version, count = demos.version, len(demos)
    bad = tmp_path / "bad.matrix.xml"
    bad.write_text('<task-matrix>\n  <tasks>\n    <postural name="x" kinematic-chain="rightarm" posture="nope.xml"/>\n'
                   '    <pcanned name="y" kinematic-chain="rightarm" trajectory-set="wave.xml" colour="red"/>\n'
                   '  </tasks>\n</task-matrix>\n')
    with pytest.raises(tm.LoadError) as caught:
        demos.load(str(bad))
    error = caught.value
    assert error.file == str(bad) and error.line in (3, 4) and error.element
    assert str(bad) in str(error)
    assert demos.version == version and len(demos) == count and "x" not in demos
    with pytest.raises(tm.LoadError):
        demos.add("<tasks><macro name='m'>", name="typed in")
    assert demos.version == version


def test_save_writes_what_loads_again(demos, humanoid, tmp_path):
    path = tmp_path / "saved.matrix.xml"
    demos.save(str(path))
    again = tm.Matrix(humanoid)
    again.load(str(path))
    assert sorted(e.name for e in again.tasks()) == sorted(e.name for e in demos.tasks())
    assert again.to_xml() == demos.to_xml()


def test_the_papers_figure_2_loads(humanoid):
    matrix = tm.Matrix(humanoid)
    matrix.load(str(SOURCE / "robots" / "paper-figure2.matrix.xml"))
    assert len(matrix) > 0


def test_a_task_for_a_part_the_robot_lacks_is_kept_not_applicable(h1):
    matrix = tm.Matrix(h1)  # the H1 has no hands
    matrix.load(str(DEMOS))
    assert "pick-and-place" not in [e.name for e in matrix.tasks()]
    kept = matrix.tasks(include_inapplicable=True)
    entry = next(e for e in kept if e.name == "pick-and-place")
    assert not entry.applicable and entry.why_not
    assert matrix["facing-and-waving"].applicable


def test_the_g1s_dex3_hands_make_its_grasping_tasks_applicable(g1):
    matrix = tm.Matrix(g1)
    matrix.load(str(DEMOS))
    names = [e.name for e in matrix.tasks()]
    assert "grasp" in names and "pick-and-place" in names
    assert not [e.name for e in matrix.tasks(include_inapplicable=True) if not e.applicable]
