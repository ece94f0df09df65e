"""The type stubs say what the functions take: every public function's parameters in
`softfuse/__init__.pyi` are the implementation's, in order, with the same defaults, and
`softfuse/_core.pyi` names exactly the extension module's functions (with the parameters
pyo3 records for them), exceptions and attributes."""

import ast
import inspect
from pathlib import Path

import softfuse

STUBS = Path(softfuse.__file__).with_name("__init__.pyi")


def stub_functions() -> dict[str, list[ast.FunctionDef]]:
    tree = ast.parse(STUBS.read_text())
    out: dict[str, list[ast.FunctionDef]] = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, []).append(node)
    return out


def stub_parameters(f: ast.FunctionDef) -> list[tuple[str, str | None]]:
    args = f.args
    positional = args.posonlyargs + args.args
    defaults = [None] * (len(positional) - len(args.defaults)) + list(args.defaults)
    params = [(a.arg, None if d is None else ast.unparse(d)) for a, d in zip(positional, defaults)]
    params += [
        (a.arg, None if d is None else ast.unparse(d))
        for a, d in zip(args.kwonlyargs, args.kw_defaults)
    ]
    return params


def test_every_public_function_has_a_stub_with_its_parameters():
    stubs = stub_functions()
    public = [n for n in softfuse.__all__ if inspect.isfunction(getattr(softfuse, n))]
    assert set(public) == set(stubs), "functions without stubs or stubs without functions"
    for name in public:
        real = [
            (p.name, None if p.default is inspect.Parameter.empty else repr(p.default))
            for p in inspect.signature(getattr(softfuse, name)).parameters.values()
        ]
        real_names = [n for n, _ in real]
        for overload in stubs[name]:
            params = stub_parameters(overload)
            names = [n for n, _ in params]
            # Each overload takes a subsequence of the real parameters, with their defaults.
            assert [n for n in real_names if n in names] == names, (name, names)
            for n, default in params:
                assert default == dict(real)[n], (name, n, default, dict(real)[n])
        if len(stubs[name]) == 1:
            assert [n for n, _ in stub_parameters(stubs[name][0])] == real_names, name
        assert getattr(softfuse, name).__doc__, f"{name} has no docstring"


CORE_STUBS = STUBS.with_name("_core.pyi")


def core_stub_mismatches(core) -> list[str]:
    """What `softfuse/_core.pyi` says that the extension module `core` does not: functions
    (and their parameters and defaults, from the signatures pyo3 records), exception
    classes (and their bases) and module attributes, both ways."""
    tree = ast.parse(CORE_STUBS.read_text())
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    attributes = {
        n.target.id
        for n in tree.body
        if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
    }
    members = {n: getattr(core, n) for n in dir(core) if not n.startswith("_")}
    real_classes = {n for n, v in members.items() if isinstance(v, type)}
    real_functions = {n for n, v in members.items() if callable(v) and n not in real_classes}
    out = []
    if set(functions) != real_functions:
        out.append(f"functions: stubs {sorted(functions)}, module {sorted(real_functions)}")
    if set(classes) != real_classes:
        out.append(f"classes: stubs {sorted(classes)}, module {sorted(real_classes)}")
    for name in set(functions) & real_functions:
        real = [
            (p.name, None if p.default is inspect.Parameter.empty else repr(p.default))
            for p in inspect.signature(getattr(core, name)).parameters.values()
        ]
        if stub_parameters(functions[name]) != real:
            out.append(f"{name}: stub {stub_parameters(functions[name])}, module {real}")
    for name in set(classes) & real_classes:
        bases = [ast.unparse(b) for b in classes[name].bases]
        real_bases = [b.__name__ for b in getattr(core, name).__bases__]
        if bases != real_bases:
            out.append(f"{name}: stub bases {bases}, module {real_bases}")
    for name in attributes:
        if not hasattr(core, name):
            out.append(f"attribute {name} is in the stubs, not in the module")
    return out


def test_the_extension_module_matches_its_stubs():
    from softfuse import _core

    assert core_stub_mismatches(_core) == []
