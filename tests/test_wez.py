"""coning wez: hit probability against range, the linearised estimate beside it, the error budget and the
MV and drag SDs a trued profile's covariance gives (issue 24)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.special import erf

from coning import montecarlo as M
from coning import profile as P
from coning import table as T
from coning import wez as W
from coning.constants import GROUP_ES_PER_SD, INCH, MOA, YARD

BUNDLED = Path(P.__file__).parent / "profiles" / "6.5cm-140-eldm.toml"
RECT = M.Target(18 * INCH, 30 * INCH, circle=False)


def _errors(**kw) -> W.Errors:
    cant = kw.pop("cant", 0.0)
    zero = kw.pop("zero", 0.0)
    rho = kw.pop("correlation", 0.0)
    return W.Errors(M.Uncertainty(**kw), cant=cant, zero=zero, correlation=rho)


def test_the_group_factors_are_the_mean_extreme_spread_of_a_circular_normal():
    rng = np.random.default_rng(7)
    for n, factor in GROUP_ES_PER_SD.items():
        p = rng.standard_normal((100_000, n, 2))
        d = p[:, :, None, :] - p[:, None, :, :]
        es = np.sqrt((d * d).sum(-1)).max(axis=(1, 2))
        assert es.mean() == pytest.approx(factor, abs=4 * es.std() / math.sqrt(len(es)) + 0.0005)


@pytest.mark.parametrize("yards, sigma_moa, size", [(600, 1.0, (12, 18)), (1000, 0.5, (6, 10)), (300, 2.0, (8, 4))])
def test_precision_alone_is_the_product_of_two_error_functions(yards, sigma_moa, size):
    prof = P.load(str(BUNDLED))
    d = yards * YARD
    target = M.Target(size[0] * INCH, size[1] * INCH, circle=False)
    rp = W.prepare(prof, d, _errors(aim=sigma_moa * MOA), [target])
    (hit,) = W.run(rp, [target], seed=3, width=0.01)
    s = d * math.tan(sigma_moa * MOA)  # the aim moves the impact by d tan(angle)
    exact = erf(target.width / (2 * math.sqrt(2) * s)) * erf(target.height / (2 * math.sqrt(2) * s))
    lo, hi = hit.interval
    assert hi - lo <= 0.01
    assert lo <= exact <= hi
    assert W.linearised(rp).hit_probability(target) == pytest.approx(exact, abs=2e-4)


def test_the_gaussian_circle_is_the_rayleigh_distribution():
    r, s = 0.1, 0.07
    circle = M.Target(2 * r, 2 * r, circle=True)
    exact = 1 - math.exp(-(r * r) / (2 * s * s))
    assert W.gaussian_hit(circle, (0.0, 0.0), ((s * s, 0.0), (0.0, s * s))) == pytest.approx(exact, abs=1e-6)
    # a correlated rectangle: the bivariate normal against a brute-force grid integral
    cov = np.array([[0.04, 0.018], [0.018, 0.02]])
    rect = M.Target(0.3, 0.2, circle=False)
    xs, ys = np.meshgrid(np.linspace(-0.15, 0.15, 1201), np.linspace(-0.1, 0.1, 801))
    pts = np.stack([xs - 0.02, ys + 0.01], axis=-1)
    inv = np.linalg.inv(cov)
    dens = np.exp(-0.5 * np.einsum("...i,ij,...j", pts, inv, pts)) / (2 * math.pi * math.sqrt(np.linalg.det(cov)))
    grid = np.trapezoid(np.trapezoid(dens, dx=0.2 / 800, axis=0), dx=0.3 / 1200)
    assert W.gaussian_hit(rect, (0.02, -0.01), cov) == pytest.approx(grid, abs=1e-5)


def test_mv_sd_alone_the_monte_carlo_and_the_linearised_estimate_agree_within_two_points():
    prof = P.load(str(BUNDLED))
    strip = M.Target(18 * INCH, 6 * INCH, circle=False)
    for yards in (800, 1000, 1200):
        rp = W.prepare(prof, yards * YARD, _errors(muzzle_velocity=15 * 0.3048), [strip])
        (hit,) = W.run(rp, [strip], seed=5, width=0.01)
        lin = W.linearised(rp)
        assert 0.1 < hit.probability < 0.99
        assert abs(hit.probability - lin.hit_probability(strip)) < 0.02
        assert lin.share("mv") == pytest.approx(1.0)


def _trued(tmp_path, covariance: str) -> str:
    text = BUNDLED.read_text(encoding="utf-8")
    text += '\n[truing]\nmethod = "drag"\ndrag_scale = [[0.9, 1.05]]\n' + covariance
    path = tmp_path / "trued.toml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_a_trued_covariance_widens_the_drag_share_by_what_it_implies(tmp_path):
    """The covariance's drag SD, the drag at that SD either side flown by ``coning table`` (its drop from the
    bore, so each flies the same bore angle), gives the vertical variance the drag adds."""
    var = 0.02**2
    ref = _trued(tmp_path, f'[truing.covariance]\nparameters = ["drag_scale"]\nmatrix = [[{var}]]\n')
    prof = P.load(ref)
    d = 1000 * YARD
    base = dict(muzzle_velocity=3.0, wind_speed=0.5, range=2.0, aim=0.2 * MOA)
    exact = W.prepare(prof, d, _errors(**base), [RECT])  # drag held exact
    given = W.Errors(M.Uncertainty(**base), truing_drag=True)
    trued = W.prepare(prof, d, given, [RECT])
    assert trued.errors.uncertainty.bc == pytest.approx(math.sqrt(var) / 1.05)
    assert trued.errors.sources["bc"] == "[truing.covariance] drag_scale"
    lin0, lin1 = W.linearised(exact), W.linearised(trued)
    assert lin0.share("bc") == 0.0

    sd = math.sqrt(var)  # of the multiplier itself: the drag moves by sd / 1.05 of itself
    drops = []
    for f in (1.05 - sd, 1.05 + sd):
        (tmp_path / "k.toml").write_text(
            BUNDLED.read_text(encoding="utf-8") + f'\n[truing]\nmethod = "drag"\ndrag_scale = [[0.9, {f}]]\n',
            encoding="utf-8",
        )
        drops.append(T.build(P.load(str(tmp_path / "k.toml")), [d]).rows[0].drop_bore)
    implied = ((drops[1] - drops[0]) / 2) ** 2
    assert lin1.parts["bc"][1] == pytest.approx(implied, rel=0.02)
    total0 = lin0.covariance[0][0] + lin0.covariance[1][1]
    assert lin1.share("bc") == pytest.approx(implied / (total0 + implied), rel=0.02)


def test_the_covariance_correlation_is_kept_and_the_mv_comes_from_it(tmp_path):
    mv_var, drag_var, cov = 3.0**2, 0.015**2, 0.8 * 3.0 * 0.015
    ref = _trued(
        tmp_path,
        '[truing.covariance]\nparameters = ["muzzle_velocity", "drag_scale@0.90"]\n'
        f"matrix = [[{mv_var}, {cov}], [{cov}, {drag_var}]]\n",
    )
    prof = P.load(ref)
    e = W.Errors(M.Uncertainty(), truing_mv=True, truing_drag=True)
    rp = W.prepare(prof, 900 * YARD, e, [RECT])
    assert rp.errors.uncertainty.muzzle_velocity == pytest.approx(3.0)
    assert rp.errors.correlation == pytest.approx(-0.8)  # a larger drag is a smaller BC
    lin = W.linearised(rp)
    # faster and more drag nearly cancel on the vertical: the pair's variance is below the two apart
    apart = W.linearised(W.prepare(prof, 900 * YARD, W.Errors(rp.errors.uncertainty), [RECT]))
    assert lin.covariance[1][1] < apart.covariance[1][1]
    draws = W._draws(rp, 1)(20_000)
    assert np.corrcoef(draws["mv"], draws["bc"])[0, 1] == pytest.approx(-0.8, abs=0.01)


def test_the_command_json_names_each_sd_and_its_source(coning_json, tmp_path):
    ref = _trued(tmp_path, '[truing.covariance]\nparameters = ["muzzle_velocity"]\nmatrix = [[4.0]]\n')
    doc = coning_json("wez", ref, "--range", "500,1000", "--target", "18x30in", "--target", "10in", "--bc-sd", "1%")
    assert doc["schema"] == "coning.wez"
    u = doc["uncertainty"]
    assert u["mv_sd_source"] == "[truing.covariance]" and u["mv_sd_fps"] == pytest.approx(2.0 / 0.3048, abs=1e-3)
    assert u["drag_sd_source"] == "--bc-sd" and u["drag_sd_pct"] == 1.0
    assert u["precision_sd_moa"] == pytest.approx(0.5 / GROUP_ES_PER_SD[5], abs=1e-4)
    rows = doc["rows"]
    assert [r["range_yd"] for r in rows] == [500, 1000, 500, 1000] and [r["target"] for r in rows] == [0, 0, 1, 1]
    for r in rows:
        assert r["hit_probability_high"] - r["hit_probability_low"] <= 0.02
        assert sum(r["budget"].values()) == pytest.approx(1.0, abs=1e-4)
    assert rows[0]["hit_probability"] > rows[1]["hit_probability"]


def test_bad_flags_are_one_line_and_exit_2(coning):
    for args, flag in (
        (["--precision", "fast"], "--precision"),
        (["--target", "0in"], "--target"),
        (["--interval", "90%"], "--interval"),
        (["--group-shots", "4"], "--group-shots"),
        (["--cant-sd", "45deg"], "--cant-sd"),
    ):
        r = coning("wez", "--range", "500", *args)
        assert r.returncode == 2, r.stderr
        assert r.stderr.count("\n") == 1 and flag in r.stderr


def test_the_plot_is_written_and_named(coning_json, tmp_path):
    out = tmp_path / "wez.svg"
    doc = coning_json("wez", "--range", "300,600,900", "--max-shots", "2000", "--plot", str(out))
    assert doc["plot"] == str(out)
    text = out.read_text(encoding="utf-8")
    assert text.startswith("<?xml") and "<svg" in text


def test_an_outline_integrates_as_the_rectangle_it_draws_and_the_silhouette_agrees_with_the_monte_carlo():
    w, h = 0.4, 0.7
    box = W.Polygon(((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)), w, h)
    cov = ((0.03, 0.004), (0.004, 0.05))
    assert W.gaussian_hit(box, (0.01, -0.02), cov) == pytest.approx(
        W.gaussian_hit(M.Target(w, h, circle=False), (0.01, -0.02), cov), abs=1e-4
    )
    sil = W.silhouette(18 * INCH, 30 * INCH)
    inside = sil.hits(np.array([0.0, 0.2 * 18 * INCH, 0.45 * 18 * INCH]), np.array([0.0, 0.45 * 30 * INCH, 0.0]))
    assert inside.tolist() == [True, False, True]  # the centre; beside the head; the side of the torso
    prof = P.load(str(BUNDLED))
    rp = W.prepare(prof, 800 * YARD, _errors(aim=1.0 * MOA), [sil])
    (hit,) = W.run(rp, [sil], seed=11, width=0.01)
    lo, hi = hit.interval
    assert lo <= W.linearised(rp).hit_probability(sil) <= hi


def test_without_a_covariance_the_fits_standard_errors_give_the_sds(tmp_path):
    ref = _trued(
        tmp_path, '[truing.standard_errors]\nmuzzle_velocity = "9.0 ft/s"\ndrag_scale = 0.021\ncorrelation = 0.5\n'
    )
    rp = W.prepare(P.load(ref), 900 * YARD, W.Errors(M.Uncertainty(), truing_mv=True, truing_drag=True), [RECT])
    assert rp.errors.uncertainty.muzzle_velocity == pytest.approx(9.0 * 0.3048)
    assert rp.errors.uncertainty.bc == pytest.approx(0.021 / 1.05)
    assert rp.errors.correlation == pytest.approx(-0.5)
    assert rp.errors.sources["mv"] == "[truing.standard_errors]"


def test_only_the_precision_from_the_command_line_is_the_erf_product_within_the_stated_interval(coning_json):
    doc = coning_json(
        "wez", "--range", "500,900", "--only", "precision", "--precision-sd", "0.6moa", "--target", "10x16in",
        "--interval", "1%",
    )  # fmt: skip
    u = doc["uncertainty"]
    assert u["precision_source"] == "--precision-sd" and u["mv_sd_fps"] == 0 and u["zero_sd_moa"] == 0
    for r in doc["rows"]:
        s = r["range_yd"] * YARD * math.tan(u["precision_sd_moa"] * MOA)
        exact = erf(10 * INCH / (2 * math.sqrt(2) * s)) * erf(16 * INCH / (2 * math.sqrt(2) * s))
        assert r["hit_probability_low"] <= exact <= r["hit_probability_high"]
        assert r["budget"]["precision"] == 1.0


# --- issue 24 item 2: a chronograph import's MV SD feeds the WEZ and the Monte Carlo ---------------------------

CHRONO = Path(__file__).parent / "data" / "chrono" / "labradar-sr0007.csv"
STRING_SD_FPS = 9.18  # the file's own "Stats - Std. Dev" line (the five shots' sample SD), printed to 0.01


def _chrono_imported(coning, tmp_path) -> Path:
    ref = tmp_path / "chrono.toml"
    p = coning("profile", "new", "chrono", "--from", "6.5cm-140-eldm", "--out", ref)
    assert p.returncode == 0, p.stderr
    p = coning("chrono", "import", CHRONO, "--write", ref)
    assert p.returncode == 0, p.stderr
    return ref


def test_chrono_import_stores_the_strings_sd_in_truing(coning, coning_json, tmp_path):
    ref = _chrono_imported(coning, tmp_path)
    assert 'muzzle_velocity_sd = "9.183 ft/s"' in ref.read_text(encoding="utf-8")
    shown = coning_json("profile", "show", ref)["values"]["truing.muzzle_velocity_sd"]
    assert shown["value"] == pytest.approx(STRING_SD_FPS, abs=0.006) and shown["unit"] == "ft/s"
    t = P.load(str(ref)).truing
    assert t.muzzle_velocity_sd / 0.3048 == pytest.approx(STRING_SD_FPS, abs=0.006)
    # the covariance holds the standard error of the mean, SD / sqrt(5): not the shot-to-shot SD
    assert math.sqrt(t.covariance[0][0]) == pytest.approx(t.muzzle_velocity_sd / math.sqrt(5), rel=1e-3)
    # a later drag truing keeps the MV, and the string's SD with it
    p = coning("true", "drag", ref, "--at", "1600yd", "--observed", "22.5mil", "--write", "--force")
    assert p.returncode == 0, p.stderr
    assert P.load(str(ref)).truing.muzzle_velocity_sd == t.muzzle_velocity_sd


def test_wez_takes_the_chronograph_strings_sd_unless_mv_sd_is_given(coning, coning_json, tmp_path):
    ref = _chrono_imported(coning, tmp_path)
    sd = P.load(str(ref)).truing.muzzle_velocity_sd / 0.3048
    run = ("wez", ref, "--range", "800", "--max-shots", "500", "--seed", "4")
    u = coning_json(*run)["uncertainty"]
    assert u["mv_sd_source"] == "chronograph string SD from [truing]"
    assert u["mv_sd_fps"] == pytest.approx(sd, abs=1e-3)
    # shot-to-shot: independent of the fit's drag error, so no MV-drag correlation is taken
    assert u["mv_drag_correlation"] == 0.0 and u["correlation_source"] == "none"
    assert "MV 9.18 ft/s (chronograph string SD from [truing])" in coning(*run).stdout
    u = coning_json(*run, "--mv-sd", "15")["uncertainty"]
    assert u["mv_sd_source"] == "--mv-sd" and u["mv_sd_fps"] == 15.0


def test_montecarlo_takes_the_chronograph_strings_sd_as_its_mv_sd(coning, coning_json, tmp_path):
    ref = _chrono_imported(coning, tmp_path)
    sd = P.load(str(ref)).truing.muzzle_velocity_sd / 0.3048
    run = ("montecarlo", ref, "--range", "1000", "--shots", "2000", "--seed", "7", "--no-sources")
    doc = coning_json(*run)
    assert doc["uncertainty"]["mv_sd_source"] == "chronograph string SD from [truing]"
    assert doc["uncertainty"]["mv_sd_fps"] == pytest.approx(sd, abs=1e-3)
    assert doc["sd_vertical_mil"] > 0  # without it (no --mv-sd, no other source) the shots would not spread
    # the same draws as that SD given by the flag: the same shots
    flagged = coning_json(*run, "--mv-sd", f"{sd:.6f}")
    assert flagged["uncertainty"]["mv_sd_source"] == "--mv-sd"
    assert flagged["sd_vertical_mil"] == pytest.approx(doc["sd_vertical_mil"], rel=1e-4)
    text = coning(*run).stdout
    assert "MV SD 9.18 ft/s: chronograph string SD from [truing] (--mv-sd overrides)" in text
    plain = coning_json("montecarlo", "6.5cm-140-eldm", "--range", "1000", "--shots", "200", "--seed", "7")
    assert plain["uncertainty"]["mv_sd_source"] == "none" and plain["uncertainty"]["mv_sd_fps"] == 0.0


def test_a_fit_s_drag_sd_is_relative_to_its_own_parameter():
    """The trued curve is s k(M) (truing.uncertainty.perturbed): a global-scale SD is relative to s, a knot's
    to that knot's k, whatever the other factor is."""
    from coning.model import Truing
    from coning.wez import from_truing

    s, k = 1.05, 1.10
    curve = ((0.9, s * k), (1.2, s))
    both = Truing(
        drag_scale=curve,
        covariance_parameters=("drag_scale", "drag_scale@0.90"),
        covariance=((0.01**2, 0.0), (0.0, 0.02**2)),
    )
    assert from_truing(both, 0.9)["drag"] == pytest.approx(0.01 / s)
    knot = Truing(drag_scale=curve, covariance_parameters=("drag_scale@0.90",), covariance=((0.02**2,),))
    assert from_truing(knot, 0.9)["drag"] == pytest.approx(0.02 / k)


def test_knots_say_nothing_of_the_drag_at_or_above_the_top_knot():
    """Review E, item 3: the fit holds k = 1 from the curve's top knot up, so without a global "drag_scale"
    a target flown there takes the default drag SD (and says so), not the nearest knot's."""
    from coning.model import Truing
    from coning.wez import from_truing

    curve = ((0.9, 1.08), (1.1, 1.03), (1.2, 1.0))
    knots = Truing(
        drag_scale=curve,
        covariance_parameters=("muzzle_velocity", "drag_scale@0.90", "drag_scale@1.10"),
        covariance=((9.0, 0.0, 0.0), (0.0, 0.02**2, 0.0), (0.0, 0.0, 0.03**2)),
    )
    below = from_truing(knots, 1.12)
    assert below["drag_parameter"] == "drag_scale@1.10" and below["drag"] == pytest.approx(0.03 / 1.03)
    above = from_truing(knots, 1.35)
    assert "drag" not in above and "rho" not in above and above["drag_beyond"] == (1.35, 1.2)
    assert above["mv"] == pytest.approx(3.0)
    assert "drag" not in from_truing(knots, 1.2)  # at the top knot too
    top = Truing(drag_scale=curve, covariance_parameters=("drag_scale@1.20",), covariance=((0.01**2,),))
    assert from_truing(top, 1.35)["drag_parameter"] == "drag_scale@1.20"  # a parameter at the top knot itself
    glob = Truing(drag_scale=curve, covariance_parameters=("drag_scale",), covariance=((0.01**2,),))
    assert from_truing(glob, 1.35)["drag"] == pytest.approx(0.01)  # a global scale covers every Mach


def test_a_range_sd_over_its_limit_is_refused_before_solving(coning):
    """Review E, item 4: the limit is checked first, not answered by the range the SD would have flown to."""
    p = coning("wez", "m118lr-175", "--range", "800", "--range-sd", "1000yd")
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.strip().splitlines() == [
        "coning: error: --range-sd: an SD over 20 % of the range is not a range estimate"
    ]


def test_the_summary_says_a_level_never_reached_in_a_sentence_that_reads(coning):
    """Review E, item 7: not "below 50 % from not within these ranges"."""
    text = " ".join(coning("wez", "m118lr-175", "--range", "200,300", "--max-shots", "300", "--quiet").stdout.split())
    assert "from not within" not in text
    assert "hit probability not below 90 % at any range given, not below 50 % at any range given" in text


@pytest.mark.parametrize(
    "flags, line",
    [
        (["--only", "foo"], "--only: expected a list of mv, drag, wind-speed, wind-direction, range, precision,"),
        (["--cant-sd", "90"], "--cant-sd: expected an SD from 0 to 30 deg, got 90"),
        (["--zero-sd", "100mil"], "--zero-sd: expected an SD from 0 to 50 mil (172 MOA), got 100mil"),
        (["--precision", "0.5", "--precision-sd", "0.15moa"], "--precision, --precision-sd: expected one of them"),
    ],
)
def test_bad_error_flags_are_named_in_their_own_words(coning, flags, line):
    """Review E, item 7: the --only names as the help spells them, the cant limit in degrees, and a group size
    and an SD given together refused (the SD silently won)."""
    p = coning("wez", "m118lr-175", "--range", "500", *flags)
    assert p.returncode == 2 and "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert p.stderr.startswith("coning: error: " + line)


def test_force_help_names_the_plot_file(coning):
    for cmd in ("wez", "compare"):
        text = " ".join(coning(cmd, "--help").stdout.split())
        assert "Replace an existing --plot file." in text and "existing --out file" not in text
