"""``hearth/_core.pyi`` agrees with the compiled ``hearth._core``: the same public names,
the same members per class (methods vs properties), the same exception bases, and the
same parameters (names, kinds, defaults) wherever the compiled module states them."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path
from typing import Any

import pytest

from hearth import _core

STUB = Path(_core.__file__).with_name("_core.pyi")


def _tree() -> ast.Module:
    return ast.parse(STUB.read_text())


def _is_stub_only(node: ast.stmt) -> bool:
    """TypedDicts and type aliases exist only for type checkers."""
    if isinstance(node, ast.ClassDef):
        return any(isinstance(b, ast.Name) and b.id == "TypedDict" for b in node.bases)
    return isinstance(node, ast.Assign)


def _stub_items() -> dict[str, ast.stmt]:
    out: dict[str, ast.stmt] = {}
    for node in _tree().body:
        if _is_stub_only(node):
            continue
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
    return out


def _runtime_names() -> set[str]:
    return {n for n in vars(_core) if not n.startswith("_") or n == "__version__"}


def test_the_stub_names_exactly_the_public_names_of_the_module() -> None:
    stub = set(_stub_items())
    runtime = _runtime_names()
    assert not runtime - stub, f"in hearth._core but not in _core.pyi: {sorted(runtime - stub)}"
    assert not stub - runtime, f"in _core.pyi but not in hearth._core: {sorted(stub - runtime)}"


def _members(cls: ast.ClassDef) -> dict[str, ast.FunctionDef]:
    return {
        n.name: n
        for n in cls.body
        if isinstance(n, ast.FunctionDef) and not (n.name.startswith("_") and n.name != "__init__")
    }


def _is_property(f: ast.FunctionDef) -> bool:
    return any(isinstance(d, ast.Name) and d.id == "property" for d in f.decorator_list)


def _classes() -> list[tuple[str, ast.ClassDef]]:
    return [(n, c) for n, c in _stub_items().items() if isinstance(c, ast.ClassDef)]


@pytest.mark.parametrize("name,node", _classes(), ids=[n for n, _ in _classes()])
def test_each_class_has_the_stubbed_members_and_bases(name: str, node: ast.ClassDef) -> None:
    cls = getattr(_core, name)
    assert isinstance(cls, type), name
    stub = {k: v for k, v in _members(node).items() if k != "__init__"}
    runtime = {k for k in vars(cls) if not k.startswith("_")}
    assert set(stub) == runtime, (
        f"{name}: only in the stub {sorted(set(stub) - runtime)}, "
        f"only compiled {sorted(runtime - set(stub))}"
    )
    for k, f in stub.items():
        is_prop = inspect.isdatadescriptor(vars(cls)[k])
        assert is_prop == _is_property(f), f"{name}.{k}: property in one, method in the other"
    if issubclass(cls, BaseException):
        bases = [b.id for b in node.bases if isinstance(b, ast.Name)]
        assert [b.__name__ for b in cls.__bases__] == bases, name


def _stub_params(f: ast.FunctionDef, method: bool) -> list[tuple[str, str, bool, Any]]:
    a = f.args
    plain = a.posonlyargs + a.args
    defaults: list[ast.expr | None] = [None] * (len(plain) - len(a.defaults)) + list(a.defaults)
    out = []
    for arg, d in zip(plain, defaults, strict=True):
        out.append((arg.arg, "POSITIONAL_OR_KEYWORD", d is not None, d))
    for arg, d in zip(a.kwonlyargs, a.kw_defaults, strict=True):
        out.append((arg.arg, "KEYWORD_ONLY", d is not None, d))
    if method and out and out[0][0] == "self":
        out = out[1:]
    return out


def _literal(d: ast.expr | None) -> Any:
    try:
        return ast.literal_eval(d) if d is not None else None
    except ValueError:
        return ...


def _callables() -> list[tuple[str, Any, ast.FunctionDef, bool]]:
    out = []
    for name, node in _stub_items().items():
        if isinstance(node, ast.FunctionDef):
            out.append((name, getattr(_core, name), node, False))
        elif isinstance(node, ast.ClassDef):
            cls = getattr(_core, name)
            for k, f in _members(node).items():
                if _is_property(f):
                    continue
                target = cls if k == "__init__" else getattr(cls, k)
                out.append((f"{name}.{k}", target, f, True))
    return out


def test_every_stated_signature_matches_the_stub() -> None:
    compared, wrong = 0, []
    for name, obj, node, method in _callables():
        try:
            sig = inspect.signature(obj)
        except (ValueError, TypeError):
            continue  # the compiled callable states no signature
        params = [
            p
            for p in sig.parameters.values()
            if p.name not in ("self", "cls", "$self", "$cls")
            and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
        ]
        stub = _stub_params(node, method)
        got = [(p.name, p.default is not p.empty) for p in params]
        want = [(n, has) for n, _, has, _ in stub]
        compared += 1
        if got != want:
            wrong.append(f"{name}: compiled {sig}, stub {want}")
            continue
        for p, (n, kind, _, d) in zip(params, stub, strict=True):
            if kind == "KEYWORD_ONLY" and p.kind is not p.KEYWORD_ONLY:
                wrong.append(f"{name}({n}): keyword-only in the stub only")
            stub_default = _literal(d)
            stated = p.default is not p.empty and ... not in (stub_default, p.default)
            if stated and p.default != stub_default:
                wrong.append(f"{name}({n}): default {p.default!r}, stub {stub_default!r}")
    assert not wrong, "\n".join(wrong)
    # Most functions and methods state their signature: the comparison really ran.
    assert compared >= 40, compared
