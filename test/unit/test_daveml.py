"""The DAVE-ML reader (flight_sim.aero.daveml) against hand-evaluated tables and expressions, and
the NESC F-16 files' own check cases (their ``checkData`` staticShots: an independent published
reference, asserted within each signal's stated tolerance)."""

import math

import pytest

from flight_sim.aero import daveml
from flight_sim.aero.nesc_f16 import load_nesc_f16, model_file

HEAD = '<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">'
M = '<math xmlns="http://www.w3.org/1998/Math/MathML">'


def model(body):
    return daveml.parse(f"{HEAD}{body}</DAVEfunc>", "test.dml")


def var(vid, extra="", calc=None, attrs=""):
    c = f"<calculation>{M}{calc}</math></calculation>" if calc else ""
    return (
        f'<variableDef name="{vid}_name" varID="{vid}" units="nd" {attrs}>{c}{extra}</variableDef>'
    )


TABLE_2D = (
    var("x", "<isInput/>")
    + var("y", "<isInput/>")
    + var("z")
    + '<breakpointDef bpID="BX"><bpVals>0, 1, 3</bpVals></breakpointDef>'
    + '<breakpointDef bpID="BY"><bpVals>10 20</bpVals></breakpointDef>'
    + '<function name="f"><independentVarRef varID="x" extrapolate="neither"/>'
    + '<independentVarRef varID="y" min="12" extrapolate="max"/><dependentVarRef varID="z"/>'
    + '<functionDefn><griddedTableDef gtID="t"><breakpointRefs>'
    + '<bpRef bpID="BX"/><bpRef bpID="BY"/></breakpointRefs>'
    + "<dataTable>1, 2,  3, 5,  7, 11</dataTable></griddedTableDef></functionDefn>"
    + "</function>"
)


def z_of(x, y):
    return model(TABLE_2D).evaluate({"x": x, "y": y})["z"]


def test_gridded_table_is_bilinear_with_the_last_breakpoint_fastest():
    # rows x = 0, 1, 3; columns y = 10, 20: z(0, ·) = 1, 2; z(1, ·) = 3, 5; z(3, ·) = 7, 11
    assert z_of(1.0, 15.0) == pytest.approx(4.0)  # (3 + 5) / 2
    assert z_of(2.0, 15.0) == pytest.approx(6.5)  # between x = 1 (4) and 3 (9)
    assert z_of(0.5, 20.0) == pytest.approx(3.5)  # (2 + 5) / 2


def test_gridded_table_holds_its_ends_and_limits_and_extrapolates_where_told():
    assert z_of(-5.0, 15.0) == pytest.approx(z_of(0.0, 15.0))  # extrapolate="neither": held
    assert z_of(9.0, 15.0) == pytest.approx(z_of(3.0, 15.0))
    assert z_of(0.0, 0.0) == pytest.approx(1.2)  # min="12": y limited to 12 -> 1 + 0.2 (2 - 1)
    assert z_of(0.0, 30.0) == pytest.approx(3.0)  # extrapolate="max": 1 + 2 (2 - 1)


def test_mathml_expressions_hand_evaluated():
    calc = (
        "<apply><plus/><apply><times/><cn>2</cn><ci>a</ci><ci>b</ci></apply>"
        "<apply><divide/><ci>a</ci><cn>4</cn></apply><apply><minus/><ci>b</ci></apply>"
        "<apply><power/><ci>a</ci><cn>2</cn></apply><apply><abs/><cn>-1.5</cn></apply>"
        "<apply><cos/><pi/></apply>"
        '<apply><csymbol definitionURL="http://daveml.org/function_spaces.html#atan2">atan2'
        "</csymbol><cn>1</cn><cn>-1</cn></apply>"
        '<cn type="e-notation">2.5<sep/>-1</cn></apply>'
    )
    m = model(var("a", "<isInput/>") + var("b", "<isInput/>") + var("c", calc=calc))
    a, b = 3.0, -2.0
    expected = 2 * a * b + a / 4 - b + a**2 + 1.5 - 1.0 + 3 * math.pi / 4 + 0.25
    assert m.evaluate({"a": a, "b": b})["c"] == pytest.approx(expected, rel=1e-15)


def test_piecewise_relations_and_variable_limits():
    calc = (
        "<piecewise><piece><cn>1</cn><apply><lt/><ci>a</ci><cn>0</cn></apply></piece>"
        "<piece><cn>2</cn><apply><and/><apply><geq/><ci>a</ci><cn>0</cn></apply>"
        "<apply><leq/><ci>a</ci><cn>1</cn></apply></apply></piece>"
        "<otherwise><apply><times/><cn>10</cn><ci>a</ci></apply></otherwise></piecewise>"
    )
    m = model(var("a", "<isInput/>") + var("c", calc=calc, attrs='minValue="0" maxValue="25"'))
    assert [m.evaluate({"a": a})["c"] for a in (-1.0, 0.0, 1.0, 2.0, 3.0)] == [1, 2, 2, 20, 25]


def test_constants_and_dependency_order():
    m = model(
        var("d", calc="<apply><plus/><ci>k</ci><ci>e</ci></apply>")
        + var("e", calc="<apply><times/><cn>2</cn><ci>k</ci></apply>")
        + '<variableDef name="k" varID="k" units="nd" initialValue="1.5"/>'
    )
    assert m.evaluate({})["d"] == pytest.approx(4.5)
    assert m.evaluate({"k": 2.0})["d"] == pytest.approx(6.0)  # a constant can be overridden


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (var("c", calc="<apply><sec/><cn>1</cn></apply>"), "operator <sec>"),
        (var("c", calc="<ci>nowhere</ci>"), "reads undefined 'nowhere'"),
        (var("a", calc="<ci>b</ci>") + var("b", calc="<ci>a</ci>"), "circular definition"),
        (var("a") + var("a"), "repeated varID"),
        (TABLE_2D.replace("1, 2,  3, 5,  7, 11", "1, 2, 3"), "dataTable has 3 values"),
        (
            TABLE_2D.replace('varID="x" extrapolate', 'varID="x" interpolate="cubic" extrapolate'),
            "interpolate='cubic'",
        ),
    ],
)
def test_bad_files_refused_with_one_line_naming_the_place(body, message):
    with pytest.raises(daveml.DaveMLError, match="test.dml") as err:
        model(body)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_undefined_value_named_at_evaluation():
    m = model(var("a") + var("c", calc="<ci>a</ci>"))
    with pytest.raises(daveml.DaveMLError, match="'a' has no value"):
        m.evaluate({})


@pytest.mark.parametrize("name", ["aero", "prop"])
def test_nesc_f16_files_pass_their_own_check_cases(name):
    m = daveml.load(model_file(name))
    assert len(m.check_cases) == {"aero": 16, "prop": 9}[name]
    checked = 0
    for shot in m.check_cases:
        values = m.evaluate(shot.inputs)
        for vid, (expected, tol) in shot.outputs.items():
            assert tol > 0.0
            assert abs(values[vid] - expected) <= tol, (shot.name, vid, values[vid], expected)
            checked += 1
        for vid, expected in shot.internal.items():  # printed to 2-4 significant digits
            assert values[vid] == pytest.approx(expected, rel=5e-3, abs=1e-6), (shot.name, vid)
    assert checked == {"aero": 144, "prop": 54}[name]


def test_nesc_f16_mass_properties_and_cg_transfer():
    f = load_nesc_f16(25.0)
    slug_ft2 = 14.593902937 * 0.3048**2
    j = f.mass_props.inertia_frd_kgm2 / slug_ft2
    assert (j[0, 0], j[1, 1], j[2, 2], j[0, 2]) == pytest.approx(
        (9496.0, 55814.0, 63100.0, -982.0)
    )
    assert f.mass_props.mass_kg / 14.593902937 == pytest.approx(637.1595)
    # CG 10 % of c̄ ahead of the 35 % MAC reference: DXCG = 0.1 · 11.32 ft
    assert f.aero.dxcg_m == pytest.approx(1.132 * 0.3048)
