"""Rate-limited logging of refused inputs, shared by the simulator and the controller nodes.

A flood of bad messages must not flood the log, nor starve the node: the limit is checked here,
before the logger, because rclpy's ``throttle_duration_sec`` inspects the caller's stack on every
call (~1 ms).
"""

import math
import time


class LogRateLimiter:
    """At most one log line per cause per period, reporting how many refusals it stands for."""

    def __init__(self):
        self._log = {}  # cause -> (monotonic time of its last log line [s], refusals since)

    def admit(self, cause, period_s):
        """Count one refusal under ``cause``; the number of refusals since the previous line (this
        one included) when a line is due now, else None (counted, to be reported by the next
        line)."""
        now = time.monotonic()
        last, count = self._log.get(cause, (-math.inf, 0))
        count += 1
        if now - last < period_s:
            self._log[cause] = (last, count)
            return None
        self._log[cause] = (now, 0)
        return count
