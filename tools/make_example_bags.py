"""Make the example bags under ``bags/`` by flying the project's own scenarios.

For each scenario (default: ``b747_bank_turn`` — the 747 turn with the yaw damper — and
``quad_hover_step``) this runs, on a private ROS domain with localhost discovery:

* ``analysis`` (use_sim_time, recording every topic except ``/rosout``/``/parameter_events``,
  optionally only ``--topics``) into ``bags/<scenario>/``, and
* ``fly config/scenarios/<scenario>.yaml`` (engineer F's launcher: simulator, controllers and the
  setpoint schedule, in lockstep),

then stops the recorder with SIGINT once ``fly`` has exited and prints each bag's size.  The bags
together must stay under 5 MB (``--max-total-mb``); the script fails otherwise.

Usage: ``.venv/bin/python tools/make_example_bags.py [--scenarios a b] [--out bags] [--force]``.
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent


def run_scenario(name, out_dir, env, topics, timeout_s):
    scenario = REPO / "config" / "scenarios" / f"{name}.yaml"
    if not scenario.is_file():
        raise SystemExit(f"make_example_bags: no scenario {scenario}")
    bag = out_dir / name
    cmd = [str(VENV_BIN / "analysis"), "--ros-args", "-p", f"bag:={bag}", "-p", "use_sim_time:=true",
           "-p", "discovery_period_s:=0.1"]
    if topics:
        cmd += ["-p", "topics:=[" + ",".join(f"'{t}'" for t in topics) + "]"]
    logger = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(2.0)   # let the recorder join the graph before the first frame
    try:
        fly = subprocess.run([str(VENV_BIN / "fly"), str(scenario)], env=env, timeout=timeout_s,
                             capture_output=True, text=True)
    finally:
        logger.send_signal(signal.SIGINT)
        try:
            out, _ = logger.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            logger.kill()
            out, _ = logger.communicate()
    if fly.returncode != 0:
        sys.stderr.write(fly.stdout[-2000:] + fly.stderr[-2000:])
        raise SystemExit(f"make_example_bags: fly {name} exited with {fly.returncode}")
    if logger.returncode != 0:
        sys.stderr.write(out[-2000:])
        raise SystemExit(f"make_example_bags: the recorder exited with {logger.returncode}")
    return bag


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", nargs="+", default=["b747_bank_turn", "quad_hover_step"])
    ap.add_argument("--out", default=str(REPO / "bags"))
    ap.add_argument("--topics", nargs="*", default=None, help="record only these topics")
    ap.add_argument("--force", action="store_true", help="replace existing bags")
    ap.add_argument("--max-total-mb", type=float, default=5.0)
    ap.add_argument("--timeout", type=float, default=600.0, help="per scenario [s]")
    args = ap.parse_args(argv)
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, ROS_DOMAIN_ID=str(150 + os.getpid() % 50), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               PATH=f"{VENV_BIN}{os.pathsep}{os.environ.get('PATH', '')}")
    env.pop("ROS_LOCALHOST_ONLY", None)
    total = 0
    for name in args.scenarios:
        if (out_dir / name).exists():
            if not args.force:
                raise SystemExit(f"make_example_bags: {out_dir / name} exists (use --force)")
            shutil.rmtree(out_dir / name)
        bag = run_scenario(name, out_dir, env, args.topics, args.timeout)
        size = sum(f.stat().st_size for f in bag.iterdir())
        total += size
        print(f"{bag}: {size / 1e6:.2f} MB")
    if total > args.max_total_mb * 1e6:
        raise SystemExit(f"make_example_bags: {total / 1e6:.2f} MB in total, over {args.max_total_mb} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
