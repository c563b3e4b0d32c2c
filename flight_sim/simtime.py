"""Simulation time as integer nanoseconds (the simulator's clock and every lockstep stamp).

Integer nanoseconds make a frame stamp ``t_k = k * frame_ns`` exact, so two lockstep runs produce
bit-identical stamps; the float view in seconds is only handed to the plant.
"""

#: Nanoseconds per second (definition of the SI prefix).
NS_PER_S = 1_000_000_000


def ns_from_s(t_s: float) -> int:
    """Seconds -> integer nanoseconds (rounded to the nearest)."""
    return int(round(t_s * NS_PER_S))
