"""The packages' floors, in the order data flows (docs/architecture.md): a module imports only
from its own floor or the floors below it, never upward, lazy imports inside functions included.
"""

import ast
from pathlib import Path

import mjlander

SRC = Path(mjlander.__file__).resolve().parent

# lowest first; a module is on the floor of the longest name here it starts with
FLOORS = (
    "mjlander.resources",
    "mjlander.config",
    "mjlander.core",
    "mjlander.world",         # the package's own __init__ (a docstring): below its children
    "mjlander.world.sea",
    "mjlander.world.ship",
    "mjlander.world.air",
    "mjlander.vehicle",
    "mjlander.sim",
    "mjlander.tasks.path",
    "mjlander.tasks.landing",
    "mjlander.tasks",         # the package's __init__: task_for picks between its children
    "mjlander.viz",
    "mjlander.envs",
    "mjlander.studies",
    "mjlander.studies.paper",
    "mjlander.app",
    "mjlander.equivalence",   # python -m mjlander.equivalence: the app's command of that name
)
PUBLIC_API = "mjlander"   # the package's __init__: above every floor


def _floor(module: str) -> int:
    if module == PUBLIC_API:
        return len(FLOORS)
    best = None
    for i, name in enumerate(FLOORS):
        if module == name or module.startswith(name + "."):
            if best is None or len(name) > len(FLOORS[best]):
                best = i
    assert best is not None, f"{module} is on no floor: add its package to FLOORS"
    return best


def _modules():
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).with_suffix("")
        parts = ("mjlander",) + rel.parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts), path


def _imports(path: Path):
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and \
                node.module.startswith("mjlander"):
            if node.module == "mjlander":   # from mjlander import config: the submodule
                yield from (f"mjlander.{a.name}" for a in node.names)
            else:
                yield node.module
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith("mjlander"))


def test_every_module_is_on_a_floor_and_imports_none_above_its_own():
    upward = []
    count = 0
    for name, path in _modules():
        here = _floor(name)
        for imported in _imports(path):
            count += 1
            if _floor(imported) > here:
                upward.append(f"{name} ({FLOORS[here] if here < len(FLOORS) else 'api'}) "
                              f"imports {imported}")
    assert count > 200   # the walk saw the imports
    assert not upward, "\n".join(upward)


def test_no_module_is_left_in_the_package_root_but_the_api_and_resources():
    loose = sorted(p.name for p in SRC.glob("*.py"))
    assert loose == ["__init__.py", "resources.py"], loose
