"""The import layers of docs/ARCHITECTURE.md, enforced from the source (issue 12, deliverable 1).

Every ``.py`` file of the four project packages is parsed with :mod:`ast`; every ``import`` and
``from ... import`` statement counts, at module level or inside a function, relative imports resolved, and
so does ``importlib.import_module("a.literal.name")``.
From them the module import graph is built and checked:

* no arrow goes up a layer (:data:`LAYER_TABLE`: a module may import its own layer and lower ones);
* the two cores import no ROS module (rclpy, rcl_interfaces, any message/service package);
* ``flight_ros`` imports no node module;
* no import cycle among project modules;
* no private name (``_name``) of one project module is used by another (``from x import _y``, ``x._y``;
  a private *module* such as ``flight_sim._kernels`` may be imported inside its own package), nor a private
  attribute that only another project module defines (``obj._y``).

:data:`LAYER_TABLE` is the one statement of the layers: docs/ARCHITECTURE.md shows the same table, and
:func:`test_architecture_doc_shows_the_layer_table` checks that it does.
"""
import ast
import re
from collections import defaultdict
from pathlib import Path

import pytest

from conftest import REPO

#: The layers, lowest first: (number, name, packages, what it holds).  A module belongs to the row whose
#: package is the longest prefix of its name (``flight_sim.nodes.x`` is an adapter, ``flight_sim.x`` plant
#: core).  A module may import its own layer and lower ones.
LAYER_TABLE = (
    (1, "plant core", ("flight_sim",),
     "physics, vehicles, trim, linearization, simulation core, scenarios, bags; no ROS, no flight_control"),
    (2, "control core", ("flight_control",),
     "controllers, filters, gain design, linear analysis; no ROS"),
    (3, "ROS adapters", ("flight_ros", "flight_sim.nodes", "flight_control.nodes"),
     "flight_ros: message conversion, parameter descriptors, start-up/shutdown, spinning; the node modules "
     "(flight_ros imports no node module)"),
    (4, "applications", ("flight_apps",),
     "fly, the demo, config validation, the flight-analyze CLI"),
)
PACKAGES = ("flight_sim", "flight_control", "flight_ros", "flight_apps")
NODE_PACKAGES = ("flight_sim.nodes", "flight_control.nodes")
CORE_LAYERS = (1, 2)

#: Top-level modules that are ROS (the cores must not import them); besides these, every
#: ``*_msgs``/``*_srvs``/``*_interfaces`` package.  ``mcap_ros2`` (the MCAP file library) is not ROS.
ROS_MODULES = {"rclpy", "rcl_interfaces", "builtin_interfaces", "rosidl_runtime_py", "rosidl_parser",
               "rosbag2_py", "ament_index_python", "launch", "launch_ros", "rosgraph_msgs", "rpyutils"}
ROS_PATTERN = re.compile(r".+_(msgs|srvs|interfaces)$")

#: Violations other branches of the issue-12 redesign remove; the integrator empties this set after merging.
KNOWN_VIOLATIONS = {
    # fixed on branch sim (H3: ChannelLimits and the limits code leave simulation.py); remove at merge
    "cycle: flight_sim.fixed_wing flight_sim.simulation flight_sim.vehicle",
    # fixed on branch settings (H4: the loop specs become a public declaration); remove at merge
    "private: flight_control.nodes.altitude_hold_node uses flight_control.autopilot._SPECS",
    "private: flight_control.nodes.heading_hold_node uses flight_control.autopilot._SPECS",
    "private: flight_control.nodes.pitch_hold_node uses flight_control.autopilot._SPECS",
    "private: flight_control.nodes.roll_autopilot_node uses flight_control.autopilot._SPECS",
    "private: flight_control.nodes.yaw_damper_node uses flight_control.autopilot._SPECS",
    # fixed on branch sim (H3: the command rules of simulator_node move into the core); remove at merge
    "private: flight_sim.nodes.simulator_node uses ._reject",
    # in H2's kernel files (branch physics), which this branch may touch for import paths only: make
    # _kernels._jit public there; remove at merge
    "private: flight_sim.aero.stability_derivative_model uses flight_sim._kernels._jit",
    "private: flight_sim.fixed_wing uses flight_sim._kernels._jit",
    "private: flight_sim.quadrotor uses flight_sim._kernels._jit",
    # in H4's flight_control/quadrotor.py (branch settings), which reaches into QuadrotorPlant's
    # arrays; the plant contract (deliverable 2) gives them public names; remove at merge
    "private: flight_control.quadrotor uses ._prm",
    "private: flight_control.quadrotor uses ._wind_fn",
    "private: flight_control.quadrotor uses ._work",
}


# -- the table ------------------------------------------------------------------------------------------

def layer_of(module):
    """(number, name) of the layer ``module`` belongs to (longest package prefix of the table)."""
    best = None
    for number, name, packages, _what in LAYER_TABLE:
        for pkg in packages:
            if (module == pkg or module.startswith(pkg + ".")) and (best is None or len(pkg) > len(best[0])):
                best = (pkg, number, name)
    if best is None:
        raise KeyError(f"{module} is in no layer of LAYER_TABLE")
    return best[1], best[2]


def layer_table_markdown():
    """The table as docs/ARCHITECTURE.md shows it."""
    lines = ["| layer | packages | holds | may import |", "| --- | --- | --- | --- |"]
    for number, name, packages, what in LAYER_TABLE:
        pkgs = ", ".join(f"`{p}`" + (" (not `.nodes`)" if p in ("flight_sim", "flight_control") else "")
                         for p in packages)
        below = "layer 1" if number == 1 else f"layers 1–{number}"
        lines.append(f"| {number} {name} | {pkgs} | {what} | {below} |")
    return "\n".join(lines)


# -- the graph ------------------------------------------------------------------------------------------

class Module:
    def __init__(self, name, path, root=REPO):
        self.name = name
        self.path = path
        self.rel = path.relative_to(root)     # for messages
        self.is_package = path.name == "__init__.py"
        self.tree = ast.parse(path.read_text(), filename=str(path))
        self.imports = []          # (target module or top-level external name, line, imported names)
        self.defined = set()       # names defined here: top level, class bodies, self.<attr> targets


def discover():
    modules = {}
    for pkg in PACKAGES:
        for path in sorted((REPO / pkg).rglob("*.py")):
            parts = list(path.relative_to(REPO).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            name = ".".join(parts)
            modules[name] = Module(name, path)
    return modules


def resolve_from(mod, node):
    """Absolute module name of ``from <node.module> import ...`` in ``mod`` (relative levels resolved)."""
    if not node.level:
        return node.module
    base = mod.name.split(".") if mod.is_package else mod.name.split(".")[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def collect(modules):
    """Fill ``imports`` and ``defined`` of every module; returns the edges {importer: {imported: line}}."""
    edges = defaultdict(dict)
    for mod in modules.values():
        for node in ast.walk(mod.tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                mod.defined.add(node.name)
            elif isinstance(node, (ast.Name,)) and isinstance(node.ctx, ast.Store):
                mod.defined.add(node.id)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                mod.defined.add(node.attr)
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    mod.imports.append((alias.name, node.lineno, None))
            elif isinstance(node, ast.ImportFrom):
                base = resolve_from(mod, node)
                mod.imports.append((base, node.lineno, [a.name for a in node.names]))
            elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                  and node.func.attr == "import_module" and node.args
                  and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)):
                # importlib.import_module("a.b"): an import all the same (flight-analyze's bag dispatch)
                mod.imports.append((node.args[0].value, node.lineno, None))
        for target, line, names in mod.imports:
            if target.split(".")[0] not in PACKAGES:
                continue
            if names is None:
                if target in modules:
                    edges[mod.name].setdefault(target, line)
                continue
            for n in names:
                sub = f"{target}.{n}"
                dest = sub if sub in modules else target
                if dest in modules and dest != mod.name:
                    edges[mod.name].setdefault(dest, line)
    return edges


@pytest.fixture(scope="module")
def graph():
    modules = discover()
    return modules, collect(modules)


def is_ros(top):
    return top in ROS_MODULES or bool(ROS_PATTERN.match(top))


def in_package(module, pkg):
    return module == pkg or module.startswith(pkg + ".")


# -- the checks -----------------------------------------------------------------------------------------

def layer_violations(modules, edges):
    out = []
    for src, dests in sorted(edges.items()):
        n_src, name_src = layer_of(src)
        for dst, line in sorted(dests.items()):
            n_dst, name_dst = layer_of(dst)
            if n_dst > n_src:
                out.append(f"upward: {src} ({n_src} {name_src}) imports {dst} ({n_dst} {name_dst}) "
                           f"at {modules[src].rel}:{line}")
            if in_package(src, "flight_ros") and any(in_package(dst, p) for p in NODE_PACKAGES):
                out.append(f"adapter: {src} imports the node module {dst} "
                           f"at {modules[src].rel}:{line}")
    return out


def ros_violations(modules):
    out = []
    for mod in modules.values():
        if layer_of(mod.name)[0] not in CORE_LAYERS:
            continue
        for target, line, _names in mod.imports:
            if is_ros(target.split(".")[0]):
                out.append(f"ros: {mod.name} imports {target} at {mod.rel}:{line}")
    return out


def strongly_connected(edges, nodes):
    """Tarjan's strongly connected components of the graph (iterative), each a sorted list."""
    index, low, on_stack, stack, comps = {}, {}, set(), [], []
    counter = [0]
    for root in sorted(nodes):
        if root in index:
            continue
        work = [(root, iter(sorted(edges.get(root, {}))))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges.get(w, {})))))
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on_stack.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        comps.append(sorted(comp))
    return comps


def cycle_path(edges, comp):
    """One cycle through the first module of ``comp``, as 'a -> b -> a' (breadth-first, inside comp)."""
    start = comp[0]
    members = set(comp)
    prev = {start: None}
    queue = [start]
    while queue:
        v = queue.pop(0)
        for w in sorted(edges.get(v, {})):
            if w == start:
                path = [v]
                while prev[path[-1]] is not None:
                    path.append(prev[path[-1]])
                return " -> ".join(reversed(path)) + f" -> {start}"
            if w in members and w not in prev:
                prev[w] = v
                queue.append(w)
    return " ".join(comp)


def cycle_violations(modules, edges):
    return [(f"cycle: {' '.join(comp)}", cycle_path(edges, comp)) for comp in strongly_connected(edges, modules)]


def private_violations(modules):
    """``from x import _y``, ``x._y`` on a project module ``x``, and ``obj._y`` where ``_y`` is defined only
    in other project modules (a private attribute reached from outside the module that owns it)."""
    defined_in = defaultdict(set)
    for mod in modules.values():
        for name in mod.defined:
            if name.startswith("_") and not name.startswith("__"):
                defined_in[name].add(mod.name)
    out = set()

    def private(name):
        return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))

    def private_module_outside(module):
        """The first private component of ``module`` whose package does not hold ``mod``, or None."""
        parts = module.split(".")
        for i, part in enumerate(parts):
            if private(part) and not in_package(mod.name, ".".join(parts[:i])):
                return ".".join(parts[:i + 1])
        return None

    for mod in modules.values():
        aliases = {}               # local name -> project module it is bound to
        for node in ast.walk(mod.tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.split(".")[0] in PACKAGES:
                        aliases[a.asname or a.name.split(".")[0]] = a.name if a.asname else a.name.split(".")[0]
                        if private_module_outside(a.name):
                            out.add(f"private: {mod.name} imports the private module {private_module_outside(a.name)}")
            elif isinstance(node, ast.ImportFrom):
                base = resolve_from(mod, node)
                if base.split(".")[0] not in PACKAGES:
                    continue
                if private_module_outside(base):
                    out.add(f"private: {mod.name} imports the private module {private_module_outside(base)}")
                for a in node.names:
                    sub = f"{base}.{a.name}"
                    if sub in modules:
                        aliases[a.asname or a.name] = sub
                        if private_module_outside(sub):
                            out.add(f"private: {mod.name} imports the private module {sub}")
                    elif private(a.name):
                        out.add(f"private: {mod.name} uses {base}.{a.name}")
        for node in ast.walk(mod.tree):
            if not (isinstance(node, ast.Attribute) and private(node.attr)):
                continue
            dotted = dotted_name(node.value)
            if dotted is not None:
                head, _, rest = dotted.partition(".")
                if head in aliases:
                    target = aliases[head] + ("." + rest if rest else "")
                    if target in modules:
                        if target != mod.name:
                            out.add(f"private: {mod.name} uses {target}.{node.attr}")
                        continue
            if isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"):
                continue
            owners = defined_in.get(node.attr, set())
            if owners and mod.name not in owners:
                out.add(f"private: {mod.name} uses .{node.attr} (defined in {', '.join(sorted(owners))})")
    return sorted(out)


def dotted_name(node):
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if not isinstance(node, ast.Name):
        return None
    return ".".join([node.id] + list(reversed(parts)))


def key(violation):
    """The part of a violation's text that KNOWN_VIOLATIONS lists (without line numbers and owners)."""
    return violation.split(" at ")[0].split(" (defined in")[0]


def all_violations(modules, edges):
    found = layer_violations(modules, edges) + ros_violations(modules) + private_violations(modules)
    cycles = cycle_violations(modules, edges)
    return found, cycles


# -- tests ------------------------------------------------------------------------------------------------

def test_every_project_module_has_a_layer(graph):
    modules, _edges = graph
    assert len(modules) > 50
    for name in modules:
        layer_of(name)


def test_no_import_goes_up_a_layer(graph):
    modules, edges = graph
    bad = [v for v in layer_violations(modules, edges) if key(v) not in KNOWN_VIOLATIONS]
    assert not bad, "imports against the layer table (docs/ARCHITECTURE.md):\n" + "\n".join(bad)


def test_cores_import_no_ros_module(graph):
    modules, _edges = graph
    bad = ros_violations(modules)
    assert not bad, "\n".join(bad)


def test_no_import_cycle(graph):
    modules, edges = graph
    bad = [f"{k}: {path}" for k, path in cycle_violations(modules, edges) if k not in KNOWN_VIOLATIONS]
    assert not bad, "import cycles among project modules:\n" + "\n".join(bad)


def test_no_private_name_used_outside_its_module(graph):
    modules, _edges = graph
    bad = [v for v in private_violations(modules) if key(v) not in KNOWN_VIOLATIONS]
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
    assert table in doc, f"docs/ARCHITECTURE.md must show the layer table of test/test_layers.py:\n{table}"


def test_the_checks_catch_what_they_are_for(tmp_path):
    """Negative cases on a synthetic tree: an upward import (also through importlib), a ROS import in a core,
    flight_ros importing a node module, a cycle and a private name (imported, or read on the module) are
    each reported."""
    files = {
        "flight_sim/__init__.py": "",
        "flight_sim/a.py": "from flight_sim import b\nimport rclpy\n",
        "flight_sim/b.py": "def f():\n    from . import a\n    from flight_control.x import _hidden\n",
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
    modules = {}
    for rel in files:
        parts = list(Path(rel).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        modules[".".join(parts)] = Module(".".join(parts), tmp_path / rel, tmp_path)
    found, cycles = all_violations(modules, collect(modules))
    text = "\n".join(found)
    assert "upward: flight_sim.b (1 plant core) imports flight_control.x (2 control core)" in text
    assert "ros: flight_sim.a imports rclpy" in text
    assert "adapter: flight_ros.r imports the node module flight_sim.nodes.n" in text
    assert "private: flight_sim.b uses flight_control.x._hidden" in text
    assert "upward: flight_control.y (2 control core) imports flight_ros.r (3 ROS adapters)" in text
    assert "private: flight_control.y uses flight_control.x._hidden" in text
    assert cycles == [("cycle: flight_sim.a flight_sim.b", "flight_sim.a -> flight_sim.b -> flight_sim.a")]
