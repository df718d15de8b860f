"""What tables, cards and Monte Carlo add to the point mass (issue 12): the default jump, the default spin
drift, and the zero convention."""

import math

import pytest

from coning import profile, solution, table
from coning.units import INCH, YARD

MPH = 0.44704
PRODAS_M118_1000 = 9.54  # in, from the bore line


def _m118(**over):
    keys = {
        "zero": ("rifle.zero_range", "--zero"),
        "wind": ("wind.speed", "--wind"),
        "mv": ("rifle.muzzle_velocity", "--mv"),
        "look": ("table.look_angle", "--look-angle"),
    }
    return profile.load("m118lr-175", {keys[k][0]: (keys[k][1], v) for k, v in over.items()})


@pytest.mark.parametrize("method", ["scf", "mpm", "paper", "litz"])
def test_zero_puts_the_impact_on_the_aim_point(method):
    """A 300 yd zero: windage 0.00 in at 300 yd in calm air, whatever the spin-drift method."""
    rt = table.build(_m118(zero="300 yd"), [100 * YARD, 300 * YARD, 1000 * YARD], drift_method=method)
    near, zero, far = rt.rows
    assert abs(zero.windage) < 1e-9, f"{method}: windage {zero.windage / INCH:.6f} in at the zero"
    assert far.spin_drift > 0 and near.spin_drift < 0, "right of the aim point beyond the zero, left inside it"
    dr = solution.drift(_m118(zero="300 yd"), [300 * YARD, 1000 * YARD], elevation=rt.elevation)
    sd300, sd1000 = (dr.value(r, method) for r in dr.rows)
    assert far.spin_drift == pytest.approx(sd1000 - sd300 * 1000 / 300, rel=1e-9)


def test_zero_at_a_look_angle_is_the_level_zero():
    """Zeroed on a flat range: at a 30° look angle the zero range no longer shows exactly 0 (the drift there is
    smaller than at the zeroing), but the sight correction is the level one."""
    flat = table.build(_m118(zero="300 yd"), [300 * YARD, 1000 * YARD], drift_method="mpm")
    up = table.build(_m118(zero="300 yd", look="30 deg"), [300 * YARD, 1000 * YARD], drift_method="mpm")
    assert up.rows[0].spin_drift < 0 < up.rows[1].spin_drift < flat.rows[1].spin_drift


def test_coning_drift_default_against_prodas():
    dr = solution.drift(_m118(), [1000 * YARD])
    sd = dr.rows[-1].scf / INCH
    assert dr.scf_source == "mpm"
    assert sd == pytest.approx(PRODAS_M118_1000, rel=0.10), (
        f"default ScF SD {sd:.2f} in vs PRODAS 9.54 ({sd / PRODAS_M118_1000 - 1:+.1%})"
    )


def test_default_table_drift_at_1000_yd():
    """The table's drift is referenced to the 100 yd zero: PRODAS's bore-line 9.54 in less about 0.5 in."""
    rt = table.build(_m118(), [1000 * YARD])
    sd = rt.rows[-1].spin_drift / INCH
    assert rt.spin_drift.method == "scf" and "modified point mass" in rt.spin_drift.detail
    assert "referenced to the zero" in rt.spin_drift.detail
    assert sd == pytest.approx(PRODAS_M118_1000, rel=0.10), (
        f"table SD {sd:.2f} in vs PRODAS 9.54 (bore line) ({sd / PRODAS_M118_1000 - 1:+.1%})"
    )


def test_firing_point_scf_is_an_option():
    rt = table.build(_m118(), [1000 * YARD], scf="firing-point")
    assert "firing-point" in rt.spin_drift.detail
    given = table.build(_m118(), [1000 * YARD], scf=0.0156)
    dr = solution.drift(_m118(), [100 * YARD, 1000 * YARD], scf=0.0156)
    assert given.rows[-1].spin_drift == pytest.approx(dr.rows[1].scf - 10 * dr.rows[0].scf, rel=1e-9)


@pytest.mark.parametrize("mv", ["1050 ft/s", "1343 ft/s"])
def test_slow_loads_get_spin_drift(mv):
    """Below Mach 1.2 at the muzzle the firing-point ScF does not apply; the default (MPM-fitted) one does.
    Before issue 12 these got 0 in at every range."""
    rt = table.build(_m118(mv=mv, zero="50 yd"), [100 * YARD, 300 * YARD])
    assert rt.spin_drift.applied
    assert 0 < rt.rows[0].spin_drift < rt.rows[1].spin_drift, (
        f"{mv}: SD {[round(r.spin_drift / INCH, 3) for r in rt.rows]} in"
    )


def test_default_jump_is_mccoy_and_says_so():
    rt = table.build(_m118(wind="10 mph"), [1000 * YARD])
    assert rt.jump.method == "mccoy" and "12.98" in rt.jump.detail
    gap = rt.jump.angle * 1e3 / -0.106 - 1
    assert abs(gap) < 0.05, f"M118LR 10 mph jump {rt.jump.angle * 1e3:.4f} mrad vs 6-DoF/McCoy -0.106 ({gap:+.1%})"
    assert rt.rows[-1].jump / INCH == pytest.approx(-3.8, abs=0.1), "about -3.8 in at 1000 yd"


def test_default_jump_is_continuous_across_eq_33s_step():
    """Sg 1.80 is R = 5, where the coning jump doubles; the default does not."""
    p = profile.load(None)
    lo, hi = (table.build(p, [1000 * YARD], sg=sg).jump.angle for sg in (1.799, 1.801))
    assert hi == pytest.approx(lo, rel=0.02), f"default jump {lo * 1e3:.4f} / {hi * 1e3:.4f} mrad at Sg 1.799 / 1.801"
    coning = [table.build(p, [1000 * YARD], sg=sg, jump_method="coning").jump.angle for sg in (1.799, 1.801)]
    assert coning[1] / coning[0] == pytest.approx(2.0, rel=1e-3), "the coning theory's step, still available"


def test_coning_jump_window_and_warning():
    m118 = solution.jump(_m118(), 10 * MPH, math.radians(270))
    assert m118.coning_window_n == 2 and m118.stability.ratio == pytest.approx(5.07, abs=0.01)
    assert "x2" in m118.window_warning, m118.window_warning
    hyper = solution.jump(profile.load(None), 10 * MPH, math.radians(270), sg=2.2)
    assert hyper.window_warning is None and hyper.coning_window_n == 2
    assert "twice" in solution.JUMP_DETAILS["mccoy-adjusted"]


def test_papers_jump_numbers_unchanged():
    j = solution.jump(profile.load(None), 10 * MPH, math.radians(270))
    assert j.coning.vertical * 1e3 == pytest.approx(-0.1233, abs=0.0005)
    assert j.mccoy * 1e3 == pytest.approx(-0.1020, abs=0.0005)


# --- the command line (in process) ---------------------------------------------------------------


def _cli(*argv):
    import contextlib
    import io
    import json

    from coning import cli

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main(list(argv))
        except SystemExit as exc:
            code = exc.code
    text = out.getvalue()
    return code, (json.loads(text) if "--format" in argv and code == 0 else text), err.getvalue()


def test_cli_zero_convention():
    code, doc, err = _cli("table", "m118lr-175", "--zero", "300yd", "--wind", "0", "--range", "300", "--format", "json")
    assert code == 0, err
    assert doc["rows"][0]["windage_in"] == 0.0, doc["rows"][0]


def test_cli_drift_methods_and_scf():
    code, doc, err = _cli("drift", "m118lr-175", "--method", "mpm", "--range", "1000", "--format", "json")
    assert code == 0, err
    sd = doc["rows"][0]["spin_drift_mpm_in"]
    assert sd == pytest.approx(PRODAS_M118_1000, rel=0.05), f"coning drift --method mpm {sd} in vs PRODAS 9.54"
    assert doc["methods"] == ["mpm"] and doc["scf_source"] == "mpm"
    code, old, _ = _cli("drift", "--method", "coning", "--range", "1000", "--format", "json")
    assert code == 0 and old["methods"] == ["paper"]
    assert old["rows"][0]["spin_drift_coning_in"] == old["rows"][0]["spin_drift_paper_in"]
    for args in (
        ("table", "--drift-method", "mpm"),
        ("table", "--drift-method", "coning"),
        ("table", "--scf", "firing-point"),
        ("table", "--scf", "0.02"),
        ("drift", "--scf", "0.02"),
    ):
        code, _, err = _cli(*args, "--range", "500", "--format", "json")
        assert code == 0, (args, err)


@pytest.mark.parametrize(
    "args",
    [
        ("table", "--scf", "lots"),
        ("table", "--scf", "-0.1"),
        ("drift", "--scf", "nan"),
        ("table", "--drift-method", "prodas"),
        ("table", "--jump-method", "guess"),
        ("drift", "--method", "mccoy"),
    ],
)
def test_cli_bad_methods_are_one_line(args):
    code, _, err = _cli(*args)
    assert code == 2 and err.startswith("coning: error: ") and err.count("\n") == 1, err
    assert args[1] in err


def test_profile_chooses_the_methods(tmp_path):
    source, text = profile.read_text("m118lr-175")
    path = tmp_path / "coning-jump.toml"
    path.write_text(text + '\n[corrections]\njump_method = "coning"\ndrift_method = "mpm"\n')
    code, doc, err = _cli(
        "table", str(path), "--wind", "10", "--wind-from", "9oclock", "--range", "1000", "--format", "json"
    )
    assert code == 0, err
    assert doc["corrections"]["jump"]["method"] == "coning" and doc["corrections"]["spin_drift"]["method"] == "mpm"
    code, doc, err = _cli(
        "table",
        str(path),
        "--wind",
        "10",
        "--wind-from",
        "9oclock",
        "--range",
        "1000",
        "--jump-method",
        "mccoy",
        "--format",
        "json",
    )
    assert doc["corrections"]["jump"]["method"] == "mccoy", "the flag beats the profile"
    bad = tmp_path / "bad.toml"
    bad.write_text(text + '\n[corrections]\nscf = "prodas"\n')
    code, _, err = _cli("table", str(bad))
    assert code == 2 and "corrections.scf" in err


def test_cli_jump_shows_the_window():
    code, doc, err = _cli("jump", "m118lr-175", "--wind", "10", "--format", "json")
    assert code == 0, err
    assert [r["coning_window_n"] for r in doc["rows"]] == [2, 2]
    assert doc["warnings"] and "within 5 %" in doc["warnings"][0]
    code, text, _ = _cli("jump", "m118lr-175", "--wind", "10")
    assert "warning: R = 5.069" in text and "-v/--verbose" in text  # the explanations are under -v
    code, text, _ = _cli("jump", "m118lr-175", "--wind", "10", "-v")
    assert "warning: R = 5.069" in text and "counts the drag twice" in text


def test_an_scf_given_with_another_drift_method_is_said_to_be_unused():
    from coning import profile as P
    from coning import table as T

    prof = P.load("m118lr-175")
    from coning import units as U
    from coning.output.notes import texts

    notes = T.corrections(prof, drift_method="litz", scf=0.01).notes
    assert [n.code for n in notes] == ["corrections.scf_unused"]
    assert any("ScF choice (0.01) is not used" in n for n in texts(notes, U.System("imperial"))), notes
    assert not T.corrections(prof, scf=0.01).notes
