"""Decimate the NESC atmospheric check-case data into test/data/nesc_atmos_01_10.csv.

Source: the participating simulations' time histories of NASA/TM-2015-218675 (Murri et al.,
"Check-Cases for Verification of 6-Degree-of-Freedom Flight Vehicle Simulations", 2015), as
published by the NESC and carried in github.com/nasa/simupy-flight, directory
NESC_data/Atmospheric_checkcases/ (commit given on the command line; the test data were made from
70754e6, whose files are those of commit 85e50874dd7ec7e7cae889b308cffddd92b79683).

Kept: every 5 s from 0 to 30 s, the columns that every participant prints (the Earth-relative
velocity in local NED, geodetic height, latitude, longitude) and the attitude and body rates
where printed (empty otherwise); units as in the source (ft, ft/s, deg, deg/s).

    python tools/nesc_reference.py /work/.mirror/nasa+simupy-flight/repo 70754e6
"""

import csv
import io
import subprocess
import sys
from pathlib import Path

DIR = "NESC_data/Atmospheric_checkcases"
COLUMNS = (
    "altitudeMsl_ft",
    "latitude_deg",
    "longitude_deg",
    "feVelocity_ft_s_X",
    "feVelocity_ft_s_Y",
    "feVelocity_ft_s_Z",
    "eulerAngle_deg_Roll",
    "eulerAngle_deg_Pitch",
    "eulerAngle_deg_Yaw",
    "bodyAngularRateWrtEi_deg_s_Roll",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Yaw",
)
TIMES_S = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
OUT = Path(__file__).resolve().parents[1] / "test" / "data" / "nesc_atmos_01_10.csv"


def git(repo, *args):
    return subprocess.run(
        ["git", "-C", repo, *args], check=True, capture_output=True, text=True
    ).stdout


def main(repo, commit):
    names = [
        p
        for p in git(repo, "ls-tree", "-r", "--name-only", commit, DIR).split()
        if p.endswith(".csv")
    ]
    rows = []
    for path in sorted(names):
        stem = Path(path).stem  # Atmos_01_sim_01
        case = stem.split("_")[1]
        if not case.isdigit() or not 1 <= int(case) <= 10:
            continue
        sim = stem.split("_")[-1]
        reader = csv.reader(io.StringIO(git(repo, "show", f"{commit}:{path}")))
        header = [h.strip() for h in next(reader)]
        # first occurrence of each name (one file repeats a column)
        index = {}
        for i, h in enumerate(header):
            index.setdefault(h, i)
        for rec in reader:
            if not rec:
                continue
            t = float(rec[index["time"]])
            if not any(abs(t - ts) < 1e-6 for ts in TIMES_S):
                continue
            rows.append(
                [case, sim, f"{round(t, 6):g}"]
                + [rec[index[c]].strip() if c in index else "" for c in COLUMNS]
            )
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with OUT.open("w", newline="") as f:
        f.write(
            "# NESC atmospheric check cases 1-10 (NASA/TM-2015-218675), participants' data"
            " every 5 s;\n"
            f"# from github.com/nasa/simupy-flight@{commit} {DIR}/ by tools/nesc_reference.py\n"
        )
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["case", "sim", "time_s", *COLUMNS])
        w.writerows(rows)
    print(f"{OUT}: {len(rows)} rows")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
