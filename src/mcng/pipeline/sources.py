"""Which source files a module of this package depends on.

The workflow lists these files as inputs of the rules that run a module, so that editing the
code of a stage reruns that stage and what follows it, and nothing else.  Dependencies are
found by reading the ``import`` statements (no code is run), transitively within ``mcng``.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parents[1]
PACKAGE = PACKAGE_DIR.name


def _module_file(module: str) -> Path | None:
    parts = module.split(".")[1:]
    candidates = [PACKAGE_DIR.joinpath(*parts, "__init__.py")]
    if parts:
        candidates.insert(0, PACKAGE_DIR.joinpath(*parts[:-1], parts[-1] + ".py"))
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    return None


# Each file is read once per process: a workflow asks for the closure of every stage's script,
# and the stages share most of their modules.
@cache
def _imported_modules(module: str, path: Path) -> frozenset[str]:
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0]
                source = f"{base}.{node.module}" if node.module else base
            else:
                source = node.module or ""
            found.add(source)
            # `from mcng.world import camera` imports the submodule mcng.world.camera.
            found.update(f"{source}.{alias.name}" for alias in node.names)
    return frozenset(name for name in found if name == PACKAGE or name.startswith(PACKAGE + "."))


def file_sources(path: str | Path) -> tuple[Path, ...]:
    """``path`` itself (a script outside the package) and every ``mcng`` file it runs."""
    path = Path(path)
    modules = _imported_modules("__main__", path)
    sources = {path.resolve()}
    for module in modules:
        sources.update(_closure(module, required=False))
    return tuple(sorted(sources))


@cache
def module_sources(module: str) -> tuple[Path, ...]:
    """The files of ``module`` and of every ``mcng`` module it imports, transitively, sorted."""
    return _closure(module, required=True)


@cache
def _closure(module: str, required: bool) -> tuple[Path, ...]:
    seen: dict[str, Path] = {}
    pending = [module]
    while pending:
        name = pending.pop()
        if name in seen:
            continue
        path = _module_file(name)
        if path is None:
            if name == module and required:
                raise ValueError(f"no source file for module {module!r}")
            continue
        seen[name] = path
        # A submodule's package __init__ runs first, so it is a dependency too.
        parents = [name.rsplit(".", k)[0] for k in range(1, name.count(".") + 1)]
        pending.extend(parents)
        pending.extend(_imported_modules(name, path))
    return tuple(sorted(set(seen.values())))
