"""Make the example bags under ``bags/`` by flying the project's own scenarios.

For each scenario (default: ``b747_bank_turn`` — the 747's 30° bank turn with the yaw damper — and
``quad_hover_step``) this runs ``fly <scenario> --log-dir <tmp>`` (engineer F's launcher:
simulator, controller nodes and the setpoint schedule in lockstep, with the ``analysis`` node
recording the simulator's topics, ``/actuator_cmd`` and the setpoints in deterministic mode,
docs/bags.md; the scenarios fly at the same time), then moves the recorded bag to
``bags/<scenario>/`` (files renamed after it) and prints its size.  The bags together must stay
under 5 MB (``--max-total-mb``).

Usage: ``.venv/bin/python tools/make_example_bags.py [--scenarios a b] [--out bags] [--force]``.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent


def run_scenario(name, out_dir, env, timeout_s):
    """Fly ``name`` with logging; returns the bag directory under ``out_dir``."""
    with tempfile.TemporaryDirectory(prefix="example_bag_") as tmp:
        fly = subprocess.run(
            # a generous stop timeout: the recorder's canonical close (docs/bags.md) must not be
            # cut short by SIGTERM on a loaded machine
            [str(VENV_BIN / "fly"), name, "--log-dir", tmp, "--stop-timeout", "30"],
            env=env,
            timeout=timeout_s,
            capture_output=True,
            text=True,
        )
        sys.stdout.write(fly.stdout)  # in one piece: the scenarios fly in parallel threads
        if fly.returncode != 0:
            sys.stderr.write(fly.stderr[-3000:])
            raise SystemExit(f"make_example_bags: fly {name} exited with {fly.returncode}")
        bags = sorted(Path(tmp).glob("*/bag"))
        if len(bags) != 1:
            raise SystemExit(f"make_example_bags: expected one bag under {tmp}, found {bags}")
        target = out_dir / name
        target.mkdir()
        src = bags[0]
        # rosbag2 names the files after the directory: bag_0.mcap -> <name>_0.mcap
        meta = (src / "metadata.yaml").read_text()
        for f in sorted(src.glob("*.mcap")):
            new = f.name.replace("bag_", f"{name}_", 1)
            shutil.copy2(f, target / new)
            meta = meta.replace(f.name, new)
        (target / "metadata.yaml").write_text(meta)
    return target


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", nargs="+", default=["b747_bank_turn", "quad_hover_step"])
    ap.add_argument("--out", default=str(REPO / "bags"))
    ap.add_argument("--force", action="store_true", help="replace existing bags")
    ap.add_argument("--max-total-mb", type=float, default=5.0)
    ap.add_argument("--timeout", type=float, default=600.0, help="per scenario [s]")
    args = ap.parse_args(argv)
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    env = dict(
        os.environ,
        ROS_DOMAIN_ID=str(150 + os.getpid() % 50),
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
        PATH=f"{VENV_BIN}{os.pathsep}{os.environ.get('PATH', '')}",
    )
    env.pop("ROS_LOCALHOST_ONLY", None)
    total = 0
    for name in args.scenarios:
        if (out_dir / name).exists() and not args.force:
            raise SystemExit(f"make_example_bags: {out_dir / name} exists (use --force)")
    # made beside the old ones, which are replaced only once every new one is complete; the
    # scenarios fly at the same time (fly gives each run a private domain; lockstep makes each
    # bag independent of the other's load)
    staging = {n: Path(tempfile.mkdtemp(prefix=f".{n}_", dir=out_dir)) for n in args.scenarios}
    try:
        with ThreadPoolExecutor(max_workers=len(args.scenarios)) as pool:
            runs = {
                n: pool.submit(run_scenario, n, staging[n], env, args.timeout)
                for n in args.scenarios
            }
        made = {n: run.result() for n, run in runs.items()}  # the first failure raises here
        for name in args.scenarios:
            if (out_dir / name).exists():
                shutil.rmtree(out_dir / name)
            made[name].rename(out_dir / name)
    finally:
        for tmp in staging.values():
            shutil.rmtree(tmp, ignore_errors=True)
    for name in args.scenarios:
        bag = out_dir / name
        size = sum(f.stat().st_size for f in bag.iterdir())
        total += size
        print(f"{bag}: {size / 1e6:.2f} MB")
    if total > args.max_total_mb * 1e6:
        raise SystemExit(
            f"make_example_bags: {total / 1e6:.2f} MB in total, over {args.max_total_mb} MB"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
