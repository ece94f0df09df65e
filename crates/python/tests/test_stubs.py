"""Every signature is written once: the package's functions carry their types inline (no
separate stub file to drift), every parameter and return annotated, each overload a
subsequence of the implementation's parameters with its defaults; the result classes'
declared fields are fields of the documents they wrap; and `softfuse/_core.pyi` (the
extension module has no Python source) names exactly the module's functions (with the
parameters pyo3 records for them), exceptions and attributes."""

import ast
import inspect
import sys
import typing
from pathlib import Path

import pytest

import softfuse

CORE_STUBS = Path(softfuse.__file__).with_name("_core.pyi")


def parameters(f) -> list[tuple[str, str | None]]:
    return [
        (p.name, None if p.default is inspect.Parameter.empty else repr(p.default))
        for p in inspect.signature(f).parameters.values()
    ]


def public_functions() -> list[str]:
    return [n for n in softfuse.__all__ if inspect.isfunction(getattr(softfuse, n))]


def test_there_is_one_source_of_signatures():
    package = Path(softfuse.__file__).parent
    assert not (package / "__init__.pyi").exists(), "a stub file would shadow the typed code"
    assert (package / "py.typed").exists()


def test_every_public_function_is_fully_typed_and_documented():
    for name in public_functions():
        f = getattr(softfuse, name)
        sig = inspect.signature(f)
        untyped = [p.name for p in sig.parameters.values() if p.annotation is inspect.Parameter.empty]
        assert untyped == [], (name, untyped)
        assert sig.return_annotation is not inspect.Signature.empty, f"{name} has no return type"
        assert f.__doc__, f"{name} has no docstring"


@pytest.mark.skipif(sys.version_info < (3, 11), reason="typing.get_overloads is 3.11+")
def test_each_overload_takes_the_implementations_parameters_with_its_defaults():
    overloaded = {}
    for name in public_functions():
        f = getattr(softfuse, name)
        real = parameters(f)
        real_names = [n for n, _ in real]
        for o in typing.get_overloads(f):
            params = parameters(o)
            names = [n for n, _ in params]
            assert [n for n in real_names if n in names] == names, (name, names)
            for n, default in params:
                assert default == dict(real)[n], (name, n, default, dict(real)[n])
            overloaded[name] = overloaded.get(name, 0) + 1
    # The scalar and the vectorised forms.
    assert overloaded == {"qc": 2, "critical_constant": 2}


def fields(cls) -> dict:
    """The fields a result class declares itself (annotations left as written)."""
    return cls.__dict__.get("__annotations__", {})


def test_declared_result_fields_are_fields_of_the_document():
    qc = softfuse.qc(preset="pnas-small", flux="20mL/min")
    cases = [
        (softfuse.DesignResult, qc.to_dict()),
        (softfuse.CriticalConstant, softfuse.critical_constant(8.57).to_dict()),
        (softfuse.FoldResult, softfuse.fold(aspect=8.57, mesh="coarse").to_dict()),
    ]
    for cls, document in cases:
        declared = set(fields(cls))
        assert declared, cls
        assert declared <= set(document), (cls.__name__, sorted(declared - set(document)))
    arrays = softfuse.qc(preset="pnas-small", gap=[90e-6, 100e-6])
    assert set(fields(softfuse.Cutoffs)) == set(arrays.to_dict())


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
