"""The type stubs say what the functions take: every public function's parameters in
`softfuse/__init__.pyi` are the implementation's, in order, with the same defaults."""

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
