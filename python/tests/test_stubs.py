"""The type stubs editors read: generated beside the module, valid Python, naming the whole API."""
import ast
import pathlib

import taskmatrix as tm


def test_the_stubs_parse_and_name_every_public_class_and_function():
    stub = pathlib.Path(tm._taskmatrix.__file__).with_name("_taskmatrix.pyi")
    assert stub.exists(), stub
    tree = ast.parse(stub.read_text())
    named = {node.name for node in tree.body if isinstance(node, (ast.ClassDef, ast.FunctionDef))}
    named |= {node.target.id for node in tree.body if isinstance(node, ast.AnnAssign)}
    public = {name for name in dir(tm._taskmatrix) if not name.startswith("_")}
    assert public <= named, public - named
    session = next(node for node in tree.body if isinstance(node, ast.ClassDef) and node.name == "Session")
    methods = {node.name for node in session.body if isinstance(node, ast.FunctionDef)}
    assert {"request", "step", "run_until_done", "status", "preempt", "force_quit", "log", "replay_page"} <= methods
    assert ast.get_docstring(session)
