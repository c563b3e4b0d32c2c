"""Give the venv the ament layout that ``ros2 run`` relies on.

``ros2 run flight_stack <exe>`` resolves ``get_package_prefix('flight_stack')`` through the
ament index marker ``<prefix>/share/ament_index/resource_index/packages/flight_stack`` and then
runs ``<prefix>/lib/flight_stack/<exe>``.  pip puts console scripts in ``<venv>/bin``; this script
links each of them into ``<venv>/lib/flight_stack`` and installs the marker, ``package.xml`` and
links to ``config/`` and ``bags/`` under ``<venv>/share``.  Idempotent.

Usage: python tools/venv_ament.py <venv-prefix>
"""

import shutil
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGE = "flight_stack"


def console_script_names():
    """Executable names declared in setup.py (read without importing setuptools)."""
    sys.path.insert(0, str(REPO))
    text = (REPO / "setup.py").read_text()
    start = text.index("CONSOLE_SCRIPTS = [")
    block = text[start : text.index("]", start)]
    return [
        line.split("=")[0].strip().strip('"') for line in block.splitlines()[1:] if "=" in line
    ]


def link(target: Path, link_path: Path):
    if link_path.is_symlink() or link_path.is_file():
        link_path.unlink()
    elif link_path.is_dir():
        shutil.rmtree(link_path)
    link_path.symlink_to(target)


def main(prefix: str):
    prefix = Path(prefix).resolve()
    marker_dir = prefix / "share" / "ament_index" / "resource_index" / "packages"
    marker_dir.mkdir(parents=True, exist_ok=True)
    (marker_dir / PACKAGE).write_text("")
    share = prefix / "share" / PACKAGE
    share.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(REPO / "package.xml", share / "package.xml")
    for data in ("config", "bags"):
        link(REPO / data, share / data)
    lib = prefix / "lib" / PACKAGE
    lib.mkdir(parents=True, exist_ok=True)
    for name in console_script_names():
        exe = prefix / "bin" / name
        if not exe.exists():
            raise SystemExit(
                f"venv_ament: console script {exe} is missing; is the package installed?"
            )
        link(exe, lib / name)
    print(f"venv_ament: ament index for {PACKAGE} under {prefix}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    main(sys.argv[1])
