"""Import graph of a Python source tree, for test/test_layers.py: every ``import`` / ``from ...
import`` (module level or inside a function, relative imports resolved,
``importlib.import_module("literal")``), strongly connected components (cycles), ROS imports,
private names used across modules.  The layer table itself is data in test/test_layers.py; the
functions here take it as an argument (``layer_of``)."""

import ast
import re
from collections import defaultdict

#: Top-level modules that are ROS (the cores must not import them); besides these, every
#: ``*_msgs``/``*_srvs``/``*_interfaces`` package.  ``mcap_ros2`` (the MCAP file library) is not
#: ROS.
ROS_MODULES = {
    "rclpy",
    "rcl_interfaces",
    "builtin_interfaces",
    "rosidl_runtime_py",
    "rosidl_parser",
    "rosbag2_py",
    "ament_index_python",
    "launch",
    "launch_ros",
    "rosgraph_msgs",
    "rpyutils",
}
ROS_PATTERN = re.compile(r".+_(msgs|srvs|interfaces)$")


# -- the graph
# ------------------------------------------------------------------------------------------


class Module:
    """One parsed source file: dotted name, path, syntax tree; :func:`collect` fills ``imports``
    and ``defined``."""

    def __init__(self, name, path, root):
        self.name = name
        self.path = path
        self.rel = path.relative_to(root)  # for messages
        self.is_package = path.name == "__init__.py"
        self.tree = ast.parse(path.read_text(), filename=str(path))
        self.imports = []  # (target module or top-level external name, line, imported names)
        self.defined = set()  # names defined here: top level, class bodies, self.<attr> targets


def discover(root, packages):
    """{dotted name: Module} of every ``.py`` file under ``root/<package>`` for each of
    ``packages``."""
    modules = {}
    for pkg in packages:
        for path in sorted((root / pkg).rglob("*.py")):
            parts = list(path.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            name = ".".join(parts)
            modules[name] = Module(name, path, root)
    return modules


def resolve_from(mod, node):
    """Absolute module name of ``from <node.module> import ...`` in ``mod`` (relative levels
    resolved)."""
    if not node.level:
        return node.module
    base = mod.name.split(".") if mod.is_package else mod.name.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def collect(modules, packages):
    """Fill ``imports`` and ``defined`` of every module; returns the edges {importer: {imported:
    line}} between project modules (those whose top-level package is one of ``packages``)."""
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
            elif (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr == "import_module"
                and node.args
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)
            ):
                # importlib.import_module("a.b"): an import all the same (flight-analyze's bag
                # dispatch)
                mod.imports.append((node.args[0].value, node.lineno, None))
        for target, line, names in mod.imports:
            if target.split(".")[0] not in packages:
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


def is_ros(top):
    """Is the top-level module ``top`` part of ROS (rclpy, rcl_*, message and service packages)?"""
    return top in ROS_MODULES or bool(ROS_PATTERN.match(top))


def in_package(module, pkg):
    return module == pkg or module.startswith(pkg + ".")


# -- the checks
# -----------------------------------------------------------------------------------------


def layer_violations(modules, edges, layer_of, node_packages, adapter_package):
    """Arrows up a layer (``layer_of(name) -> (number, name)``), and ``adapter_package`` importing
    a module of ``node_packages``."""
    out = []
    for src, dests in sorted(edges.items()):
        n_src, name_src = layer_of(src)
        for dst, line in sorted(dests.items()):
            n_dst, name_dst = layer_of(dst)
            if n_dst > n_src:
                out.append(
                    f"upward: {src} ({n_src} {name_src}) imports {dst} ({n_dst} {name_dst}) "
                    f"at {modules[src].rel}:{line}"
                )
            if in_package(src, adapter_package) and any(in_package(dst, p) for p in node_packages):
                out.append(
                    f"adapter: {src} imports the node module {dst} at {modules[src].rel}:{line}"
                )
    return out


def ros_violations(modules, layer_of, core_layers):
    """ROS imports of the modules whose layer number is in ``core_layers``."""
    out = []
    for mod in modules.values():
        if layer_of(mod.name)[0] not in core_layers:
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
    """One cycle through the first module of ``comp``, as 'a -> b -> a' (breadth-first, inside
    comp)."""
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
    """[(key 'cycle: <sorted members>', one cycle 'a -> b -> a')] for every strongly connected
    component."""
    return [
        (f"cycle: {' '.join(comp)}", cycle_path(edges, comp))
        for comp in strongly_connected(edges, modules)
    ]


def private_violations(modules, packages):
    """``from x import _y``, ``x._y`` on a project module ``x``, and ``obj._y`` where ``_y`` is
    defined only in other project modules (a private attribute reached from outside the module that
    owns it)."""
    defined_in = defaultdict(set)
    for mod in modules.values():
        for name in mod.defined:
            if name.startswith("_") and not name.startswith("__"):
                defined_in[name].add(mod.name)
    out = set()

    def private(name):
        return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))

    def private_module_outside(module):
        """The first private component of ``module`` whose package does not hold ``mod``, or
        None."""
        parts = module.split(".")
        for i, part in enumerate(parts):
            if private(part) and not in_package(mod.name, ".".join(parts[:i])):
                return ".".join(parts[: i + 1])
        return None

    for mod in modules.values():
        aliases = {}  # local name -> project module it is bound to
        for node in ast.walk(mod.tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.split(".")[0] in packages:
                        aliases[a.asname or a.name.split(".")[0]] = (
                            a.name if a.asname else a.name.split(".")[0]
                        )
                        if private_module_outside(a.name):
                            out.add(
                                f"private: {mod.name} imports the private module "
                                f"{private_module_outside(a.name)}"
                            )
            elif isinstance(node, ast.ImportFrom):
                base = resolve_from(mod, node)
                if base.split(".")[0] not in packages:
                    continue
                if private_module_outside(base):
                    out.add(
                        f"private: {mod.name} imports the private module "
                        f"{private_module_outside(base)}"
                    )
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
                out.add(
                    f"private: {mod.name} uses .{node.attr} (defined in "
                    f"{', '.join(sorted(owners))})"
                )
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
    """The part of a violation's text that KNOWN_VIOLATIONS lists (without line numbers and
    owners)."""
    return violation.split(" at ")[0].split(" (defined in")[0]
