"""The import layers of docs/ARCHITECTURE.md, enforced from the source (issue 12, deliverable 1).

Every ``.py`` file of the four project packages is parsed with :mod:`ast`; every ``import`` and
``from ... import`` statement counts, at module level or inside a function, relative imports
resolved, and so does ``importlib.import_module("a.literal.name")``.
From them the module import graph is built and checked:

* no arrow goes up a layer (:data:`LAYER_TABLE`: a module may import its own layer and lower ones);
* the two cores import no ROS module (rclpy, rcl_interfaces, any message/service package);
* ``flight_ros`` imports no node module;
* no import cycle among project modules;
* no private name (``_name``) of one project module is used by another (``from x import _y``,
  ``x._y``; a private *module* such as ``flight_sim.kernels`` may be imported inside its own
  package), nor a private attribute that only another project module defines (``obj._y``).

:data:`LAYER_TABLE` is the one statement of the layers: docs/ARCHITECTURE.md shows the same table,
and :func:`test_architecture_doc_shows_the_layer_table` checks that it does.
"""

import pytest

from conftest import REPO
from import_graph import (
    collect,
    cycle_violations,
    discover,
    key,
    layer_violations,
    private_violations,
    ros_violations,
)

#: The layers, lowest first: (number, name, packages, what it holds).  A module belongs to the row
#: whose package is the longest prefix of its name (``flight_sim.nodes.x`` is an adapter,
#: ``flight_sim.x`` plant core).  A module may import its own layer and lower ones.
LAYER_TABLE = (
    (
        1,
        "plant core",
        ("flight_sim",),
        "physics, vehicles, trim, linearization, simulation core, scenarios, bags; no ROS, no "
        "flight_control",
    ),
    (
        2,
        "control core",
        ("flight_control",),
        "controllers, filters, gain design, linear analysis; no ROS",
    ),
    (
        3,
        "ROS adapters",
        ("flight_ros", "flight_sim.nodes", "flight_control.nodes"),
        "flight_ros: message conversion, parameter descriptors, start-up/shutdown, spinning; the "
        "node modules "
        "(flight_ros imports no node module)",
    ),
    (
        4,
        "applications",
        ("flight_apps",),
        "fly, the demo, config validation, the flight-analyze CLI",
    ),
)
PACKAGES = ("flight_sim", "flight_control", "flight_ros", "flight_apps")
NODE_PACKAGES = ("flight_sim.nodes", "flight_control.nodes")
ADAPTER_PACKAGE = "flight_ros"
CORE_LAYERS = (1, 2)

#: Violations other branches of the issue-12 redesign remove; the integrator empties this set after
#: merging.
KNOWN_VIOLATIONS: set[str] = set()


# -- the table
# ------------------------------------------------------------------------------------------


def layer_of(module):
    """(number, name) of the layer ``module`` belongs to (longest package prefix of the table)."""
    best = None
    for number, name, packages, _what in LAYER_TABLE:
        for pkg in packages:
            if (module == pkg or module.startswith(pkg + ".")) and (
                best is None or len(pkg) > len(best[0])
            ):
                best = (pkg, number, name)
    if best is None:
        raise KeyError(f"{module} is in no layer of LAYER_TABLE")
    return best[1], best[2]


def layer_table_markdown():
    """The table as docs/ARCHITECTURE.md shows it."""
    lines = ["| layer | packages | holds | may import |", "| --- | --- | --- | --- |"]
    for number, name, packages, what in LAYER_TABLE:
        pkgs = ", ".join(
            f"`{p}`" + (" (not `.nodes`)" if p in ("flight_sim", "flight_control") else "")
            for p in packages
        )
        below = "layer 1" if number == 1 else f"layers 1–{number}"
        lines.append(f"| {number} {name} | {pkgs} | {what} | {below} |")
    return "\n".join(lines)


def all_violations(modules, edges):
    """(violations, cycles) of the tree by the rules of this file."""
    found = (
        layer_violations(modules, edges, layer_of, NODE_PACKAGES, ADAPTER_PACKAGE)
        + ros_violations(modules, layer_of, CORE_LAYERS)
        + private_violations(modules, PACKAGES)
    )
    return found, cycle_violations(modules, edges)


@pytest.fixture(scope="module")
def graph():
    modules = discover(REPO, PACKAGES)
    return modules, collect(modules, PACKAGES)


# -- tests
# ------------------------------------------------------------------------------------------------


def test_every_project_module_has_a_layer(graph):
    modules, _edges = graph
    assert len(modules) > 50
    for name in modules:
        layer_of(name)


def test_no_import_goes_up_a_layer(graph):
    modules, edges = graph
    bad = [
        v
        for v in layer_violations(modules, edges, layer_of, NODE_PACKAGES, ADAPTER_PACKAGE)
        if key(v) not in KNOWN_VIOLATIONS
    ]
    assert not bad, "imports against the layer table (docs/ARCHITECTURE.md):\n" + "\n".join(bad)


def test_cores_import_no_ros_module(graph):
    modules, _edges = graph
    bad = ros_violations(modules, layer_of, CORE_LAYERS)
    assert not bad, "\n".join(bad)


def test_no_import_cycle(graph):
    modules, edges = graph
    bad = [
        f"{k}: {path}" for k, path in cycle_violations(modules, edges) if k not in KNOWN_VIOLATIONS
    ]
    assert not bad, "import cycles among project modules:\n" + "\n".join(bad)


def test_no_private_name_used_outside_its_module(graph):
    modules, _edges = graph
    bad = [v for v in private_violations(modules, PACKAGES) if key(v) not in KNOWN_VIOLATIONS]
    assert not bad, "\n".join(bad)


def test_known_violations_are_still_there(graph):
    """KNOWN_VIOLATIONS holds only what the tree still does: one fixed is removed from the set."""
    modules, edges = graph
    found, cycles = all_violations(modules, edges)
    keys = {key(v) for v in found} | {k for k, _path in cycles}
    stale = sorted(KNOWN_VIOLATIONS - keys)
    assert not stale, "fixed, remove from KNOWN_VIOLATIONS:\n" + "\n".join(stale)


def test_architecture_doc_shows_the_layer_table():
    doc = (REPO / "docs" / "ARCHITECTURE.md").read_text()
    table = layer_table_markdown()
    assert table in doc, (
        f"docs/ARCHITECTURE.md must show the layer table of test/test_layers.py:\n{table}"
    )


def test_the_checks_catch_what_they_are_for(tmp_path):
    """Negative cases on a synthetic tree: an upward import (also through importlib), a ROS import
    in a core, flight_ros importing a node module, a cycle and a private name (imported, or read on
    the module) are each reported."""
    files = {
        "flight_sim/__init__.py": "",
        "flight_sim/a.py": "from flight_sim import b\nimport rclpy\n",
        "flight_sim/b.py": (
            "def f():\n    from . import a\n    from flight_control.x import _hidden\n"
        ),
        "flight_sim/nodes/__init__.py": "",
        "flight_sim/nodes/n.py": "",
        "flight_control/__init__.py": "",
        "flight_control/x.py": "_hidden = 1\n",
        "flight_control/y.py": "import importlib\nfrom flight_control import x\n"
        "importlib.import_module('flight_ros.r')\nprint(x._hidden)\n",
        "flight_ros/__init__.py": "",
        "flight_ros/r.py": "from flight_sim.nodes import n\n",
        "flight_apps/__init__.py": "",
    }
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    modules = discover(tmp_path, PACKAGES)
    found, cycles = all_violations(modules, collect(modules, PACKAGES))
    text = "\n".join(found)
    assert "upward: flight_sim.b (1 plant core) imports flight_control.x (2 control core)" in text
    assert "ros: flight_sim.a imports rclpy" in text
    assert "adapter: flight_ros.r imports the node module flight_sim.nodes.n" in text
    assert "private: flight_sim.b uses flight_control.x._hidden" in text
    assert (
        "upward: flight_control.y (2 control core) imports flight_ros.r (3 ROS adapters)" in text
    )
    assert "private: flight_control.y uses flight_control.x._hidden" in text
    assert cycles == [
        ("cycle: flight_sim.a flight_sim.b", "flight_sim.a -> flight_sim.b -> flight_sim.a")
    ]
