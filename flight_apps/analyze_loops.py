"""``flight-analyze locus`` and ``bode``: root locus and Bode plot of one autopilot loop."""


def add_parsers(sub):
    """``locus`` and ``bode`` (filled in below)."""
    del sub


COMMANDS: dict = {}
