"""The package files a script depends on, read from its imports (not listed by hand).

Snakemake's code trigger sees a rule's own script only; editing a package module it imports
reruns nothing unless that module is an input. `package_files_of(script)` walks the import
graph of a script (or notebook) with `ast`, without importing anything: every `import` or
`from ... import` anywhere in a file (inside functions too: lazy imports are imports),
resolved to the files of the package (`edmd`) and to helper modules beside the script; each
module brings its parent packages' `__init__.py` (Python runs them on import) and the data
files (e.g. a matplotlib style) in its folder. A package `__init__.py` that imports lazily
inside a function (edmd.simulate) brings those imports only to the files that import that
function by name: every analysis imports the package, not the engine behind
`edmd.simulate`.
"""

from __future__ import annotations

import ast
import functools
import json
from pathlib import Path

PACKAGE = "edmd"
PACKAGE_DIR = Path(__file__).resolve().parents[1]  # src/edmd
DATA_SUFFIXES = (".mplstyle", ".json", ".yaml", ".csv", ".txt")


def _sources(path: Path) -> list[str]:
    if path.suffix == ".ipynb":
        cells = json.loads(path.read_text())["cells"]
        return ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]
    return [path.read_text()]


@functools.lru_cache(maxsize=None)  # asked thousands of times while the Snakefile is read
def _module_file(name: str, package_dir: Path) -> Path | None:
    """The file of module `edmd.a.b` under package_dir, or None."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = package_dir.joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


@functools.lru_cache(maxsize=None)  # one listing per folder while the Snakefile is read
def _data_files(folder: Path) -> tuple[Path, ...]:
    return tuple(f for f in folder.iterdir() if f.suffix in DATA_SUFFIXES)


def _module_name(path: Path, package_dir: Path) -> str | None:
    try:
        rel = path.relative_to(package_dir)
    except ValueError:
        return None
    parts = [PACKAGE, *rel.with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _names_of(node, this: str | None, is_package: bool) -> set[str]:
    if isinstance(node, ast.Import):
        return {alias.name for alias in node.names}
    if node.level:
        if this is None:
            return set()
        base = this.split(".")
        base = base[: len(base) - node.level + (1 if is_package else 0)]
        module = ".".join(base + ([node.module] if node.module else []))
    else:
        module = node.module or ""
    return {module} | {f"{module}.{alias.name}" for alias in node.names}


def _import_nodes(body):
    """The import statements in a list of statements, at any depth of nested statements
    (functions, classes, if/try/with/for bodies); expressions are never entered, as no
    import statement sits in one. Walking only statements is 10x faster than ast.walk."""
    for node in body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
            continue
        for field in ("body", "orelse", "finalbody", "handlers", "cases"):
            yield from _import_nodes(getattr(node, field, ()))


def _imports(tree: ast.Module, this: str | None, is_package: bool):
    """(names imported, {function: names imported inside it}); for a package __init__ the
    imports inside its top-level functions are kept apart."""
    names, lazy = set(), {}
    for node in tree.body:
        if is_package and isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            lazy[node.name] = set().union(
                *(_names_of(n, this, is_package) for n in _import_nodes(node.body)))
        else:
            names.update(*(_names_of(n, this, is_package) for n in _import_nodes([node])))
    return names, lazy


@functools.lru_cache(maxsize=None)  # the Snakefile asks for the same modules once per rule
def _file_imports(path: Path, this: str | None, is_package: bool, stamp: tuple):
    """_imports of every source of `path`, once per version of the file (`stamp`: its
    mtime and size)."""
    names, lazy = set(), {}
    for source in _sources(path):
        found_names, functions = _imports(ast.parse(source), this, is_package)
        names |= found_names
        lazy.update(functions)
    return frozenset(names), lazy


def package_files_of(*scripts, package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """Sorted files (package modules, their packages' __init__.py and data files, helper
    modules beside the scripts) that the scripts import, directly or not."""
    package_dir = Path(package_dir).resolve()
    todo = [Path(s).resolve() for s in scripts]
    helpers_dirs = {p.parent for p in todo}
    seen: set[Path] = set()
    found: set[Path] = set()
    lazy: dict[str, dict] = {}  # package name -> {function: names it imports}
    while todo:
        item = todo.pop()
        if isinstance(item, tuple):  # names imported by a lazy function: (names,)
            names, this = item
        else:
            if item in seen:
                continue
            seen.add(item)
            this = _module_name(item, package_dir)
            is_package = item.name == "__init__.py"
            stat = item.stat()
            names, functions = _file_imports(item, this, is_package,
                                             (stat.st_mtime_ns, stat.st_size))
            names = set(names)
            if is_package and this:
                lazy[this] = functions
        for name in sorted(names):
            targets = []
            module = _module_file(name, package_dir)
            parent, _, attr = name.rpartition(".")
            if module is not None:
                parts = name.split(".")
                targets.append(module)
                targets += [f for k in range(1, len(parts))
                            if (f := _module_file(".".join(parts[:k]), package_dir))]
            elif parent and _module_file(parent, package_dir):
                init = _module_file(parent, package_dir)
                if init.name == "__init__.py":
                    if parent not in lazy:  # read the package first, then the function
                        todo.append((names, this))
                        todo.append(init)
                        break
                    if attr in lazy[parent]:
                        todo.append((lazy[parent][attr], parent))
            elif "." not in name:
                targets += [d / f"{name}.py" for d in helpers_dirs
                            if (d / f"{name}.py").is_file()]
            for target in targets:
                found.add(target)
                todo.append(target)
    for module in list(found):
        if module.is_relative_to(package_dir):
            found.update(_data_files(module.parent))
    return sorted(found - {Path(s).resolve() for s in scripts})
