"""The shipped example bags are what ``tools/make_example_bags.py`` makes today (issue 17
deliverable 3): the tool is run into a temporary directory and each new bag is compared with the
shipped one by its measured facts (``test/bag_checks.py``, the ``mcap`` reader): the same topics
and types, the same message count per topic and per command sender, frame 0 once, no stamp twice,
and both free of every problem the checks know.  Not byte equality: a controller change elsewhere
in the tree changes the payloads, and then the bags must be re-made (docs/bags.md, "Example bags").

Runs both scenarios through ``fly`` (about 2 min of wall time on the loaded 2-core machine).
"""

import subprocess
import sys
from pathlib import Path

import pytest

from bag_checks import facts, problems

REPO = Path(__file__).resolve().parents[2]
FRAME_NS = 10_000_000
SCENARIOS = ("b747_bank_turn", "quad_hover_step")


@pytest.fixture(scope="module")
def fresh_bags(tmp_path_factory):
    out = tmp_path_factory.mktemp("example_bags")
    p = subprocess.run(
        [sys.executable, str(REPO / "tools" / "make_example_bags.py"), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return out


@pytest.mark.parametrize("name", SCENARIOS)
def test_shipped_bag_matches_what_the_tool_makes_now(fresh_bags, name):
    shipped = REPO / "bags" / name
    if not (shipped / "metadata.yaml").is_file():
        pytest.skip(f"no shipped bag {shipped}: run tools/make_example_bags.py")
    new, old = facts(fresh_bags / name), facts(shipped)
    assert problems(new, FRAME_NS) == []
    assert problems(old, FRAME_NS) == []
    assert new.topics == old.topics
    assert new.counts == old.counts
    assert new.senders == old.senders
    assert new.frame0 == old.frame0
    assert new.duration_ns == old.duration_ns
