"""``replay``'s options (issue 18, item 12) and progress line (issue 17, item 6), in process.

Every numeric option must be finite and in range; a bad one ends with exit 2 and one line naming
it (``--start-offset nan`` was a traceback, "cannot convert float NaN to integer").  The progress
line is checked with a fake clock: in place on a terminal every 0.25 s, a plain line every 10 s
otherwise.
"""

import io

import pytest

from flight_sim.nodes.replay_options import parse_args
from flight_sim.nodes.replay_progress import LINE_PERIOD_S, TTY_PERIOD_S, Progress

BAD = [
    ("--start-offset", "nan", "--start-offset must be a finite number, got nan"),
    ("--start-offset", "-1", "--start-offset must be >= 0, got -1"),
    ("--start-offset", "inf", "--start-offset must be a finite number, got inf"),
    ("--rate", "nan", "--rate must be a finite number, got nan"),
    ("--rate", "0", "--rate must be > 0, got 0"),
    ("--rate", "-inf", "--rate must be a finite number, got -inf"),
    ("--duration", "nan", "--duration must be a finite number, got nan"),
    ("--duration", "0", "--duration must be > 0, got 0"),
    ("--clock-lead-ms", "nan", "--clock-lead-ms must be a finite number, got nan"),
    ("--clock-lead-ms", "101", "--clock-lead-ms must be <= 100, got 101"),
    ("--clock-group-ms", "-1", "--clock-group-ms must be >= 0, got -1"),
    ("--wait-for-subscribers", "nan", "--wait-for-subscribers must be a finite number, got nan"),
    ("--wait-for-subscribers", "-2", "--wait-for-subscribers must be >= 0, got -2"),
    ("--tolerance", "nan", "--tolerance must be a finite number, got nan"),
    ("--tolerance", "-1e-3", "--tolerance must be >= 0, got -0.001"),
    ("--lockstep-timeout", "inf", "--lockstep-timeout must be a finite number, got inf"),
    ("--lockstep-timeout", "0", "--lockstep-timeout must be > 0, got 0"),
    ("--settle", "nan", "--settle must be a finite number, got nan"),
    ("--settle", "1e9", "--settle must be <= 86400, got 1e+09"),
    ("--rate", "fast", "argument --rate: invalid float value: 'fast'"),
]


@pytest.mark.parametrize(("flag", "value", "message"), BAD, ids=[f"{f}={v}" for f, v, _ in BAD])
def test_bad_option_is_one_line_naming_it_exit_2(capsys, flag, value, message):
    with pytest.raises(SystemExit) as exit_:
        parse_args(["bag", f"{flag}={value}"])  # "=": argparse takes -1e-3 for an option
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err == f"replay: {message} (see replay --help)\n"


def test_option_dependencies_are_checked(capsys):
    for argv, message in (
        (["bag", "--lockstep", "/odom"], "--lockstep needs --compare-command"),
        (["bag", "--wait-for", "/odom"], "--wait-for needs --wait-for-subscribers"),
        (["bag", "--remap", "odom=/x"], "--remap expects /OLD=/NEW, got 'odom=/x'"),
    ):
        with pytest.raises(SystemExit):
            parse_args(argv)
        assert capsys.readouterr().err == f"replay: {message} (see replay --help)\n"


def test_good_options_pass_through():
    args = parse_args(["bag", "--rate", "2", "--start-offset", "0.5", "--progress", "never"])
    assert (args.rate, args.start_offset, args.duration, args.progress) == (
        2.0,
        0.5,
        None,
        "never",
    )
    assert parse_args(["bag"]).progress in ("tty", "lines")  # auto: stderr decides


class FakeClock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_progress_in_place_on_a_terminal():
    clock, out = FakeClock(), io.StringIO()
    p = Progress("tty", out, clock)
    p.update(0.0, 0)
    assert out.getvalue() == ""  # nothing before the first period
    clock.t += TTY_PERIOD_S
    p.update(0.5, 10)
    clock.t += TTY_PERIOD_S / 2
    p.update(0.6, 11)  # within the period: not shown
    clock.t += TTY_PERIOD_S
    p.update(1.0, 20)
    p.finish(1.25, 25)
    assert out.getvalue() == (
        "\rreplay: log 0.500 s  wall 0.2 s  sent 10 messages  (2.00x)\x1b[K"
        "\rreplay: log 1.000 s  wall 0.6 s  sent 20 messages  (1.60x)\x1b[K"
        "\rreplay: log 1.250 s  wall 0.6 s  sent 25 messages  (2.00x)\x1b[K\n"
    )


def test_progress_lines_when_not_a_terminal_and_never():
    clock, out = FakeClock(), io.StringIO()
    p = Progress("lines", out, clock)
    for _ in range(25):  # 25 s of wall time in 1 s steps
        clock.t += 1.0
        p.update(clock.t - 100.0, int(clock.t - 100.0))
    assert out.getvalue().count("\n") == int(25 // LINE_PERIOD_S)
    assert "\r" not in out.getvalue()
    quiet = io.StringIO()
    q = Progress("never", quiet, clock)
    clock.t += 100
    q.update(1.0, 1)
    assert quiet.getvalue() == ""


def test_progress_survives_a_closed_stderr():
    out = io.StringIO()
    out.close()
    clock = FakeClock()
    p = Progress("tty", out, clock)
    clock.t += 1
    p.update(1.0, 1)  # ValueError on a closed file: swallowed, progress off
    p.finish(1.0, 1)
    assert p.mode == "never"
