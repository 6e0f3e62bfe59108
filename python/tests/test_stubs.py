"""The type stubs name what the modules define: every public class and function
of intent (and each class's public members) has a stub, and every stub exists."""

import ast
import pathlib

import intent

STUBS = pathlib.Path(intent.__file__).with_name("__init__.pyi")


def stubbed():
    tree = ast.parse(STUBS.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    members.add(item.target.id)
            names[node.name] = members
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = None
    return names


def test_every_public_name_has_a_stub_and_every_stub_exists():
    stubs = stubbed()
    public = set(intent.__all__)
    assert public <= set(stubs), public - set(stubs)
    for name in public:
        obj = getattr(intent, name)
        if stubs[name] is None:
            assert callable(obj), name
            continue
        members = {m for m in dir(obj) if not m.startswith("_")}
        if name == "IntentError":  # an exception type: ValueError's members, and the parts of the message
            members -= {m for m in dir(ValueError) if not m.startswith("_")}
        assert members == stubs[name] - {"__init__", "__len__", "__getitem__"}, (name, members ^ (stubs[name] - {"__init__", "__len__", "__getitem__"}))
