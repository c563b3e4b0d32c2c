"""The progress line of ``replay`` (issue 17, item 6): log time played, wall time, messages sent,
and the achieved rate (log time per wall time), on stderr.

On a terminal the line is rewritten in place (carriage return, erase to end of line) at most every
:data:`TTY_PERIOD_S`; otherwise (a log file, a pipe) a plain line every :data:`LINE_PERIOD_S`, so a
long replay is never silent and a log holds no carriage returns.
"""

import sys
import time

#: In-place refresh period on a terminal [s wall].
TTY_PERIOD_S = 0.25
#: Period of plain progress lines when stderr is not a terminal [s wall].
LINE_PERIOD_S = 10.0


class Progress:
    """Progress reporting for one replay.

    Parameters
    ----------
    mode : {"tty", "lines", "never"}
        In place, plain lines, or nothing but :meth:`finish`'s line.
    stream : file, optional
        Where to write (default ``sys.stderr``).
    clock : callable, optional
        Monotonic time [s] (default ``time.monotonic``; a test passes its own).
    """

    def __init__(self, mode, stream=None, clock=time.monotonic):
        self.mode = mode
        self.stream = stream if stream is not None else sys.stderr
        self.clock = clock
        self.start_s = clock()
        self.next_s = self.start_s + (TTY_PERIOD_S if mode == "tty" else LINE_PERIOD_S)
        self.shown = False

    def text(self, log_s, sent):
        """``replay: log 12.340 s  wall 6.2 s  sent 1234 messages  (2.00x)`` for ``log_s`` of
        bag time played [s] and ``sent`` messages published."""
        wall_s = self.clock() - self.start_s
        rate = f"  ({log_s / wall_s:.2f}x)" if wall_s > 0.05 else ""
        return f"replay: log {log_s:.3f} s  wall {wall_s:.1f} s  sent {sent} messages{rate}"

    def update(self, log_s, sent):
        """Show the line if its period has passed (cheap otherwise: one clock read)."""
        now = self.clock()
        if self.mode == "never" or now < self.next_s:
            return
        self.next_s = now + (TTY_PERIOD_S if self.mode == "tty" else LINE_PERIOD_S)
        self._write(self.text(log_s, sent))

    def _write(self, line):
        try:
            if self.mode == "tty":
                self.stream.write("\r" + line + "\x1b[K")
                self.shown = True
            else:
                self.stream.write(line + "\n")
            self.stream.flush()
        except (OSError, ValueError):  # a closed or broken stderr must not stop the replay
            self.mode = "never"

    def finish(self, log_s, sent):
        """The last line (always shown; ends the in-place line)."""
        line = self.text(log_s, sent)
        try:
            self.stream.write(
                ("\r" if self.shown else "") + line + ("\x1b[K\n" if self.shown else "\n")
            )
            self.stream.flush()
        except (OSError, ValueError):
            self.mode = "never"  # a closed or broken stderr: no more progress lines
