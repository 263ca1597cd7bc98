# SPDX-License-Identifier: Apache-2.0
# The .pyi stubs name exactly what the module has: every public function, class, method and
# property of mpg and mpg.promp, with the same parameter names; and every one has a docstring.
import ast
import inspect
import re
from pathlib import Path

import pytest

import mpg
import mpg.promp

STUBS = Path(mpg.__file__).with_name("__init__.pyi"), Path(mpg.__file__).with_name("promp.pyi")
HELPERS = {"Path", "Demonstrations", "Point"}  # type aliases of the stubs themselves


def stub_names(path):
    """{name: None for values, set of members for classes, [params] for functions}."""
    out = {}
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {n.name: [a.arg for a in n.args.args + n.args.kwonlyargs]
                              for n in node.body if isinstance(n, ast.FunctionDef)}
            out[node.name].update({n.target.id: None for n in node.body
                                   if isinstance(n, ast.AnnAssign)})
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = [a.arg for a in node.args.args + node.args.kwonlyargs]
        elif isinstance(node, (ast.AnnAssign, ast.Assign)):
            target = node.target if isinstance(node, ast.AnnAssign) else node.targets[0]
            out[target.id] = None
        elif isinstance(node, ast.ImportFrom) and node.module == "mpg":
            out.update({a.asname or a.name: None for a in node.names})
    return {k: v for k, v in out.items() if k not in HELPERS}


def signature_params(fn):
    """Parameter names of a pybind11 function, from the first line of its docstring (of a
    function written in Python, from its signature)."""
    if inspect.isfunction(fn):
        return list(inspect.signature(fn).parameters)
    m = re.match(r"\w+\((.*?)\) ->", fn.__doc__ or "")
    assert m, fn
    return [p.split(":")[0].strip().lstrip("*") for p in m.group(1).split(",")
            if p.strip() and p.strip() != "*"]


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


EXCEPTION_MEMBERS = {"diagnostics", "explanation"}  # set on the instance when raised


@pytest.mark.parametrize("module,stub", [(mpg, STUBS[0]), (mpg.promp, STUBS[1])],
                         ids=["mpg", "mpg.promp"])
def test_stub_names_match_module(module, stub):
    names = stub_names(stub)
    wanted = public(module) | ({"__version__"} if module is mpg else set())
    wanted -= {"annotations"}
    assert set(names) == wanted
    for name, members in names.items():
        obj = getattr(module, name)
        if inspect.isclass(obj):
            dunder = {m for m in members if m.startswith("__")}
            if issubclass(obj, BaseException):
                assert set(members) == EXCEPTION_MEMBERS & set(members)
                continue
            assert set(members) - dunder == public(obj), name
            for m, params in members.items():
                attr = getattr(obj, m)
                assert (attr.__doc__ or "").strip(), f"{name}.{m} has no docstring"
                if params is not None and callable(attr) and not isinstance(attr, property):
                    got = [p for p in signature_params(attr) if p != "self"]
                    assert got == [p for p in params if p != "self"], (name, m, got)
        elif callable(obj):
            assert obj.__doc__.strip(), name
            assert signature_params(obj) == members, name


def test_every_function_and_class_has_a_docstring():
    for module in (mpg, mpg.promp):
        for name in public(module):
            obj = getattr(module, name)
            if callable(obj):
                assert (obj.__doc__ or "").strip(), name


def callables():
    """Every public function and method of mpg and mpg.promp, with its qualified name."""
    for module, prefix in ((mpg, ""), (mpg.promp, "promp.")):
        for name in public(module):
            obj = getattr(module, name)
            if inspect.isclass(obj) and not issubclass(obj, BaseException):
                for member in public(obj):
                    attr = getattr(obj, member)
                    if callable(attr) and not isinstance(inspect.getattr_static(obj, member),
                                                         property):
                        yield f"{prefix}{name}.{member}", attr
            elif callable(obj) and not inspect.isclass(obj):
                yield prefix + name, obj


def test_signatures_name_the_types():
    # help() shows each parameter's type as the stubs spell it, never pybind11's `handle`.
    seen = 0
    for name, fn in callables():
        if fn is mpg.to_json:  # written in Python: it takes any value
            continue
        signature = inspect.signature(fn)
        for p in signature.parameters.values():
            if p.name == "self":
                continue
            assert p.annotation is not inspect.Parameter.empty, (name, p.name)
            assert re.search(r"\b(handle|object)\b", repr(p.annotation)) is None, (name, p)
        seen += 1
    assert seen > 20
    text = str(inspect.signature(mpg.induce))
    assert "seqs: Union[str, os.PathLike, Sequence[Union[str, Sequence[str]]]]" in text
    assert "op_weights: Union[str, Mapping[str, float]] = ''" in text
    assert "library: Union[mpg.promp.Library, str, os.PathLike, None] = None" in text
