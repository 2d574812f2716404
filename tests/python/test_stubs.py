"""The type stubs (bindings/asvnav.pyi) against the module: the same public names, and for every
function and method the parameters and defaults of the module's own signature (the first line
of each pybind11 docstring), so the stubs cannot drift from the bindings."""
import ast
import os

import pytest

import asvnav
from conftest import SOURCE_DIR

STUB = os.path.join(SOURCE_DIR, "bindings", "asvnav.pyi")
HELPERS = {"PathLike", "FloatArray", "IntArray", "_Estimator"}  # the stub's own aliases


def stub_tree():
    with open(STUB) as f:
        return ast.parse(f.read())


def stub_defs():
    """Module-level functions, classes (methods including their stub bases') and names."""
    funcs, classes, names = {}, {}, set()
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef):
            funcs[node.name] = node
        elif isinstance(node, ast.ClassDef):
            methods = {}
            for b in node.bases:  # methods of a stub base first, overridden by the class's own
                if isinstance(b, ast.Name) and b.id in classes:
                    methods.update(classes[b.id]["methods"])
            methods.update({n.name: n for n in node.body if isinstance(n, ast.FunctionDef)})
            classes[node.name] = {"node": node, "methods": methods}
        elif isinstance(node, (ast.AnnAssign, ast.Assign)):
            t = node.target if isinstance(node, ast.AnnAssign) else node.targets[0]
            names.add(t.id)
    return funcs, classes, names


def runtime_signature(obj):
    """The parameters of a pybind11 function from its docstring's first line."""
    line = obj.__doc__.splitlines()[0]
    return ast.parse("def " + line + ": pass").body[0]


def params(fn):
    """(name, default) per parameter; a default is its literal value, '...' for the stub's
    placeholder and the name for a non-literal (pybind11 writes nan as `nan`)."""
    a = fn.args
    defaults = [None] * (len(a.args) - len(a.defaults)) + list(a.defaults)
    out = []
    for arg, d in zip(a.args, defaults):
        if d is None:
            v = "<required>"
        elif isinstance(d, ast.Constant) and d.value is Ellipsis:
            v = "..."
        elif isinstance(d, ast.Name):
            v = d.id
        else:
            v = ast.literal_eval(d)
        out.append((arg.arg, v))
    return out


def same_params(stub, runtime):
    s, r = params(stub), params(runtime)
    assert [n for n, _ in s] == [n for n, _ in r]
    for (n, sv), (_, rv) in zip(s, r):
        if sv == "...":  # a placeholder stands for a default that is not a literal
            assert rv != "<required>", n
        else:
            assert sv == rv, n


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_names():
    funcs, classes, names = stub_defs()
    stubbed = public(set(funcs) | set(classes) | names) - HELPERS
    assert stubbed == public(dir(asvnav))


@pytest.mark.parametrize("name", sorted(n for n in public(dir(asvnav))
                                        if callable(getattr(asvnav, n))
                                        and not isinstance(getattr(asvnav, n), type)))
def test_function_signatures(name):
    funcs, _, _ = stub_defs()
    same_params(funcs[name], runtime_signature(getattr(asvnav, name)))


@pytest.mark.parametrize("cls", ["Ins", "Ekf"])
def test_estimator_classes(cls):
    _, classes, _ = stub_defs()
    stub = classes[cls]["methods"]
    rt = getattr(asvnav, cls)
    members = {n for n in vars(rt) if not n.startswith("_")} | {"__init__"}
    assert set(stub) == members
    for n, fn in stub.items():
        member = getattr(rt, n)
        if isinstance(member, property):
            assert any(isinstance(d, ast.Name) and d.id == "property" for d in fn.decorator_list), n
        else:
            same_params(fn, runtime_signature(member))


def test_exceptions():
    _, classes, _ = stub_defs()
    for name in ("Error", "ConfigError", "UsageError", "FileError", "DomainError"):
        bases = [b.id for b in classes[name]["node"].bases]
        assert bases == [b.__name__ for b in getattr(asvnav, name).__bases__], name
