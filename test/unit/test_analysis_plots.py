"""The analysis plots read well (issue 15): titles inside the figure, phasors grouped so that no
arrow hides the others.  The PNGs themselves were looked at; these tests hold what was fixed."""

import struct

import numpy as np

from flight_control.analysis import plots


def _png_size(path):
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_long_title_stays_inside_the_figure(tmp_path, monkeypatch):
    # regression: the 747 pole map's title ("Poles: b747_cruise linearized at V = 235.90 m/s,
    # ...") ran past both edges of the 6-inch figure.  The figure is kept from closing so that
    # the title's drawn extent can be compared with the figure's.
    import matplotlib.pyplot as plt

    kept = []
    monkeypatch.setattr(plt, "close", kept.append)
    title = (
        "Poles: b747_cruise linearized at V = 235.90 m/s, h = 12192 m, gamma = 0.00 deg "
        "(rho override 0.3045 kg/m^3)"
    )
    out = plots.pole_zero_plot([-0.37 + 0.89j, -0.37 - 0.89j], [], tmp_path / "p.png", title=title)
    (fig,) = kept
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    for ax in fig.axes:
        t = ax.title.get_window_extent(renderer)
        assert box.x0 <= t.x0 and t.x1 <= box.x1 and t.y1 <= box.y1, (t, box)
    width, _ = _png_size(out)
    assert width <= 600 + 2 * 15 + 2
    monkeypatch.undo()
    plt.close(fig)


def test_phasor_positions_are_drawn_apart_from_angles():
    # regression: the 12-state 747 dutch roll phasor was dominated by y_e (7 m) against φ = 1 rad
    # and p = 0.95 rad/s, all on one scale with labels on top of each other
    units = ["m", "m", "m", "rad", "rad", "rad", "-", "-", "-", "rad/s", "rad/s", "rad/s"]
    vec = np.array([0, 7.07, 0, 1.0, 0, 0.307, 0, 0.327, 0, 0.947, 0, 0.291], complex)
    groups = dict(plots.phasor_groups(units, vec))
    assert groups["positions"] == [0, 1, 2]
    assert groups["angles and normalized speeds"] == [3, 4, 5, 6, 7, 8]
    assert groups["angular rates"] == [9, 10, 11]
    for idx in groups.values():  # within a panel the largest is at most ~25x the next
        mags = sorted((abs(vec[i]) for i in idx if abs(vec[i]) > 0), reverse=True)
        assert len(mags) < 2 or mags[0] / mags[1] < 25
