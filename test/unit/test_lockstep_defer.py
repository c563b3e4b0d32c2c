"""A lockstep participant that names its next due frame (flight_sim.lockstep, "Deferring"), and
the frames ``fly`` answers (flight_apps.fly.participant: the frame before each setpoint change and
every ANSWER_EVERY_FRAMES frames).

The reference is the protocol as docs/topics.md states it, frame by frame by hand: which
participants the barrier awaits at each frame; no timing is involved.
"""

import math

import numpy as np
import pytest

from flight_sim import rigid_body
from flight_sim.commands import ACCEPTED, DUPLICATE_CHANNEL, NOT_FINITE, STALE, UNKNOWN_CHANNEL
from flight_sim.limits import ChannelLimits
from flight_sim.lockstep import NEXT_DUE_ENTRY, parse_participants
from flight_sim.plant import ConstantForcePlant
from flight_sim.scenario import load_scenario
from flight_sim.simulation import Simulation

FRAME_NS = 10_000_000


class _OneInputPlant(ConstantForcePlant):
    """The constant-force rigid body with one input channel ``fx`` (held, not applied: these
    tests are about the barrier)."""

    INPUT_NAMES = ("fx",)
    INPUT_UNITS = ("N",)


def _sim(names=("pitch", "fly")):
    mass = rigid_body.MassProperties(2.0, rigid_body.inertia_tensor(1.0, 1.0, 1.0))
    plant = _OneInputPlant(mass)
    x0 = np.zeros(13)
    x0[3] = 1.0
    limits = [ChannelLimits(n, -1.0, 1.0, 0.0) for n in plant.INPUT_NAMES]
    return Simulation(plant, x0, limits=limits, participants=parse_participants(names, FRAME_NS))


def _answer_all(sim, k):
    for name in sim.barrier.waiting:
        assert sim.command(name, [], [], k * FRAME_NS) == ACCEPTED
    assert sim.can_advance()
    sim.advance_frame()


def test_a_participant_is_not_awaited_before_the_frame_its_answer_names():
    sim = _sim()
    assert sim.barrier.waiting == ("fly", "pitch")
    assert sim.command("fly", [NEXT_DUE_ENTRY], [3.0 * FRAME_NS], 0) == ACCEPTED
    assert sim.command("pitch", [], [], 0) == ACCEPTED
    sim.advance_frame()
    for k in (1, 2):  # deferred: only pitch holds these frames
        assert sim.barrier.waiting == ("pitch",)
        assert not sim.barrier.due("fly")
        _answer_all(sim, k)
    assert sim.barrier.waiting == ("fly", "pitch")  # frame 3, the one named
    # an answer without the entry ends the deferral: due every frame again
    assert sim.command("fly", [], [], 3 * FRAME_NS) == ACCEPTED
    sim.command("pitch", [], [], 3 * FRAME_NS)
    sim.advance_frame()
    assert sim.barrier.waiting == ("fly", "pitch")


def test_a_named_stamp_between_frames_makes_the_next_frame_due():
    sim = _sim()
    sim.command("fly", [NEXT_DUE_ENTRY], [1.5 * FRAME_NS], 0)
    _answer_all(sim, 0)
    assert sim.barrier.waiting == ("pitch",)  # frame 1 (10 ms) is before 15 ms
    _answer_all(sim, 1)
    assert sim.barrier.waiting == ("fly", "pitch")  # frame 2 (20 ms) is the first after it


def test_the_entry_may_come_with_channels():
    sim = _sim()
    assert sim.command("fly", ["fx", NEXT_DUE_ENTRY], [0.5, 2.0 * FRAME_NS], 0) == ACCEPTED
    assert sim.channels[0].value == 0.5 and sim.channels[0].source == "fly"
    _answer_all(sim, 0)
    assert sim.barrier.waiting == ("pitch",)


@pytest.mark.parametrize(
    ("source", "names", "values", "result"),
    [
        ("someone", [NEXT_DUE_ENTRY], [5.0 * FRAME_NS], UNKNOWN_CHANNEL),  # no participant
        ("fly", [NEXT_DUE_ENTRY], [math.nan], NOT_FINITE),
        ("fly", [NEXT_DUE_ENTRY, NEXT_DUE_ENTRY], [5.0 * FRAME_NS] * 2, DUPLICATE_CHANNEL),
        ("fly", [NEXT_DUE_ENTRY, "nope"], [5.0 * FRAME_NS, 0.0], UNKNOWN_CHANNEL),
    ],
)
def test_a_bad_entry_is_refused_and_changes_nothing(source, names, values, result):
    sim = _sim()
    assert sim.command(source, names, values, 0) == result
    assert sim.rejections.get((source, result), 0) == 1
    assert sim.barrier.waiting == ("fly", "pitch")  # fly's answer did not count
    sim.command("fly", [], [], 0)
    _answer_all(sim, 0)
    assert sim.barrier.waiting == ("fly", "pitch")  # and nothing was deferred


def test_a_stale_answer_defers_nothing():
    sim = _sim()
    _answer_all(sim, 0)
    assert sim.command("fly", [NEXT_DUE_ENTRY], [9.0 * FRAME_NS], 0) == STALE
    assert sim.barrier.waiting == ("fly", "pitch")


def test_reset_ends_a_deferral():
    sim = _sim()
    sim.command("fly", [NEXT_DUE_ENTRY], [100.0 * FRAME_NS], 0)
    _answer_all(sim, 0)
    assert sim.barrier.waiting == ("pitch",)
    sim.reset()
    assert sim.barrier.waiting == ("fly", "pitch")


def test_a_deferred_participant_is_not_timed_out():
    sim = _sim()
    sim.command("fly", [NEXT_DUE_ENTRY], [5.0 * FRAME_NS], 0)
    _answer_all(sim, 0)
    sim.barrier.open(1, FRAME_NS, wall_s=100.0)
    sim.command("pitch", [], [], FRAME_NS)
    assert sim.barrier.expire(200.0, 1.0) == ()
    assert sim.barrier.timeout_counts["fly"] == 0


class _Changes:
    """The part of flight_apps.fly.setpoints.SetpointPublisher that _next_due_ns uses: a value
    changes at the given frames."""

    def __init__(self, frames):
        self.stamps = {k * FRAME_NS for k in frames}

    def changes(self, t_ns):
        return ["changed"] if t_ns in self.stamps else []


def _launcher(change_frames):
    from flight_apps.fly.participant import LockstepParticipant

    scenario = load_scenario("b747_bank_turn")
    p = LockstepParticipant(scenario, [], None, None, None, 30.0, 60.0, expect_recorder=False)
    assert p.frame_ns == FRAME_NS
    p.setpoints = _Changes(change_frames)
    return p


def test_fly_answers_every_eighth_frame_and_the_frame_before_each_change():
    from flight_apps.fly.participant import ANSWER_EVERY_FRAMES

    assert ANSWER_EVERY_FRAMES == 8
    p = _launcher([100, 103, 2100])
    due, k = [], 0
    while k < 2120:
        due.append(k)
        k = p._next_due_ns(k * FRAME_NS) // FRAME_NS
    # the bank turn's steps at 1.0 s and 21.0 s (frames 100, 2100) and one at 103 s for a change
    # two frames after another
    assert due[12:16] == [96, 99, 102, 104]
    assert [k for k in due if k % 8] == [99, 102, 2099]
    assert all(b - a <= ANSWER_EVERY_FRAMES for a, b in zip(due, due[1:], strict=False))
    assert set(range(0, 2120, 8)) <= set(due)


def test_fly_answers_the_next_frame_when_a_change_follows_it_at_once():
    p = _launcher([2])
    assert p._next_due_ns(0) == 1 * FRAME_NS  # change at frame 2: frame 1 holds the simulator
    p = _launcher([1])
    # a change at frame 1 is published with the answer to frame 0 (the pending path of
    # _answer), so the next due frame is the grid's
    assert p._next_due_ns(0) == 8 * FRAME_NS
