"""Static stability: neutral point, static margin, sign checks and verdicts.

References: seed 001 "Longitudinal stability" (h_n = h_nwb + (a_t/a) V̄_H (1 − ∂ε/∂α) − (1/a)
∂C_mp/∂α, C_mα = C_Lα (h − h_n), K_n = h_n − h > 0 stable; signs C_mα < 0, C_nβ > 0, C_lβ < 0, C_mq
< 0, C_nr < 0); seed 000 table: static margin X/ℓ_ref = −1.697 cal (stable if negative), X = −0.696
m, x_G = −4.10 m; Etkin & Reid 747 (C_mα = −1.023, C_zα = −4.920, C_D0 = 0.043 → C_Lα = 4.877).
"""

import pytest

from flight_control.analysis import stability as S
from flight_sim.vehicle import load_vehicle


def _tail(**kw):
    base = dict(
        h_cg=0.30,
        h_nwb=0.25,
        a_wb=4.5,
        a_t=3.5,
        s_ref_m2=16.0,
        s_t_m2=3.0,
        cbar_m=1.6,
        l_t_m=4.8,
        deps_dalpha=0.4,
        dcmp_dalpha=0.02,
    )
    base.update(kw)
    return S.TailData(**base)


def test_neutral_point_formula_is_the_root_of_the_component_build_up():
    """Analytic check (seed 001): C_mα = a (h − h_nwb) − V̄_H a_t (1 − ∂ε/∂α) + ∂C_mp/∂α equals
    a (h − h_n), and vanishes with the CG at h_n."""
    t = _tail()
    vh = 4.8 * 3.0 / (1.6 * 16.0)
    a = 4.5 * (1 + 3.5 * 3.0 / (4.5 * 16.0) * (1 - 0.4))
    assert t.tail_volume == pytest.approx(vh, rel=1e-12)
    assert t.cl_alpha == pytest.approx(a, rel=1e-12)
    build_up = a * (0.30 - 0.25) - vh * 3.5 * (1 - 0.4) + 0.02
    assert t.cm_alpha == pytest.approx(build_up, rel=1e-12)
    at_np = _tail(h_cg=t.neutral_point)
    assert abs(at_np.cm_alpha) < 1e-12
    r = S.analyze_tail(t, cn_beta=0.1, cl_beta=-0.1, cm_q=-10.0, cn_r=-0.2)
    assert r.static_margin == pytest.approx(t.neutral_point - 0.30)
    assert r.verdict == "statically stable"


def test_aft_cg_is_unstable_in_pitch():
    t = _tail(h_cg=0.9)
    r = S.analyze_tail(t, cn_beta=0.1, cl_beta=-0.1, cm_q=-10.0, cn_r=-0.2)
    assert r.static_margin < 0 and r.verdict == "statically unstable in pitch"


def test_missile_static_margin_matches_seed_table():
    plant = load_vehicle("missile_m08")
    r = S.analyze_plant(plant)
    assert r.margin_unit == "cal"
    assert r.static_margin == pytest.approx(
        1.697, abs=1e-3
    )  # seed: X/l_ref = -1.697 cal (0.696/0.41 = 1.6976, printed truncated)
    assert r.neutral_point == pytest.approx(-4.10 - 0.696, abs=1e-9)  # x_F = x_G + X
    assert r.verdict == "statically stable"
    assert all(c.ok for c in r.checks)
    # C_mα = X/l ∂C_N/∂α at α = δm = 0, where ∂C_N/∂α = C_zα + C_x0 (C_N = C_x sin α + C_z cos α)
    assert r.cm_alpha == pytest.approx(-0.696 / 0.41 * (37.34 + 0.35), rel=1e-6)
    assert "x_G > -4.796" in r.cg_range


def test_missile_cg_at_and_behind_the_aerodynamic_centre():
    plant = load_vehicle("missile_m08")
    at_f = S.analyze_coefficient_model(plant.aero.with_cg(-4.796))
    assert abs(at_f.cm_alpha) < 1e-6 and abs(at_f.static_margin) < 1e-9
    aft = S.analyze_coefficient_model(plant.aero.with_cg(-5.0))
    # cruciform vehicle: the side force acts at the same centre, so yaw goes unstable too
    assert aft.verdict == "statically unstable in pitch and yaw"


def test_747_margin_from_derivatives():
    plant = load_vehicle("b747_cruise")
    r = S.analyze_plant(plant)
    assert r.static_margin == pytest.approx(1.023 / 4.877, rel=1e-3)
    assert r.verdict == "statically stable"
    names = {c.name: c.ok for c in r.checks}
    assert names == {
        "Cm_alpha": True,
        "Cn_beta": True,
        "Cl_beta": True,
        "Cm_q": True,
        "Cn_r": True,
    }


def test_bad_tail_data_is_refused():
    with pytest.raises(ValueError, match="deps_dalpha"):
        _tail(deps_dalpha=1.2)
    with pytest.raises(ValueError, match="a_t must be > 0"):
        _tail(a_t=0.0)


def test_tail_data_from_a_vehicle_file(tmp_path):
    """A vehicle file's ``static_stability`` section feeds the neutral-point formula; bad keys name
    file and key."""
    from pathlib import Path

    import yaml

    from flight_sim.config import ConfigError
    from flight_sim.vehicle import vehicle_path

    data = yaml.safe_load(Path(vehicle_path("b747_cruise")).read_text())
    data["static_stability"] = dict(
        h_cg=0.30,
        h_nwb=0.25,
        a_wb=4.5,
        a_t=3.5,
        s_ref_m2=16.0,
        s_t_m2=3.0,
        cbar_m=1.6,
        l_t_m=4.8,
        deps_dalpha=0.4,
        dcmp_dalpha=0.02,
        source="test values",
    )
    path = tmp_path / "with_tail.yaml"
    path.write_text(yaml.safe_dump(data))
    plant = load_vehicle(str(path))
    tail = S.tail_data_from_file(path)
    r = S.analyze_plant(plant, tail=tail)
    assert r.neutral_point == pytest.approx(_tail().neutral_point, rel=1e-12)
    assert r.static_margin == pytest.approx(_tail().neutral_point - 0.30, rel=1e-12)
    data["static_stability"]["a_tail"] = 3.5
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as exc:
        S.tail_data_from_file(path)
    assert exc.value.key == "static_stability.a_tail"
