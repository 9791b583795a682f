"""esail-ocp escape | distance | resonance: JSON fields, unreachable targets and bad input.

Reference values are the third paper's (Mengali, Quarta & Aliasi 2012), at kappa = 1.
"""

from __future__ import annotations

import json

import pytest

from esail_ocp.cli import main


def _json(capsys, *argv):
    code = main(list(argv) + ["--json"])
    return code, json.loads(capsys.readouterr().out)


def test_distance_json_with_direct(capsys, tmp_path):
    png = tmp_path / "d.png"
    code, out = _json(capsys, "distance", "--distance-au", "1.524", "--kappa", "1", "--direct", "--plot", str(png))
    assert code == 0
    assert out["case"] == "a"
    assert out["beta_min"] == pytest.approx(0.140291, rel=1e-5)  # section 4.1
    assert out["a0_min_mm_s2"] == pytest.approx(0.832, abs=5e-4)
    assert out["jettison_au"] == pytest.approx(1.524, rel=1e-9)
    assert out["direct"]["status"] == "optimal"
    assert abs(out["direct"]["relative_difference_beta"]) < 1e-5
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize("ratio", ["3:2", "1.5"])
def test_resonance_ratio_forms(capsys, ratio):
    code, out = _json(capsys, "resonance", "--ratio", ratio, "--kappa", "1")
    assert code == 0
    assert out["beta_min"] == pytest.approx(0.1776, abs=5.1e-5)  # Table 1, row 3:2
    assert out["case"] == "a"


def test_escape_elliptic_and_min_time(capsys):
    code, out = _json(
        capsys, "escape", "--kappa", "1", "--a-au", "0.3870989", "--e0", "0.2056307", "--a0-mm-s2", "3", "--alpha-max-deg", "20"
    )
    assert code == 0
    assert out["beta_min"] == pytest.approx(0.449, abs=5e-4)  # section 3.2, Mercury
    assert out["attained"] is False
    m = out["min_time"]
    assert m["status"] == "optimal" and abs(m["relative_difference_tf"]) < 1e-4


def test_infimum_case_has_a_jettison_and_says_so(capsys):
    code, out = _json(capsys, "distance", "--distance-au", "0.55", "--kappa", "1")
    assert code == 0
    assert out["case"] == "c (r_a > r_t)" and out["attained"] is False
    assert out["jettison_au"] == pytest.approx(5.174, abs=5e-4)  # Eq. (33) example


@pytest.mark.parametrize(
    "argv",
    [
        ["distance", "--distance-au", "0.45"],
        ["resonance", "--ratio", "1"],
        ["resonance", "--ratio", "2:3"],
        ["escape", "--a0-mm-s2", "1.0", "--alpha-max-deg", "0"],
    ],
)
def test_unreachable_is_an_answer_not_a_number(capsys, argv):
    code, out = _json(capsys, *argv)
    assert code == 1
    if "min_time" in out:
        assert out["min_time"]["status"] == "unreachable" and "beta*" in out["min_time"]["reason"]
    else:
        assert out["case"] == "unreachable" and out["beta_min"] is None and out["jettison_au"] is None
        assert "unreachable" in out["reason"]


@pytest.mark.parametrize(
    "argv, name",
    [
        (["escape", "--e0", "1.0"], "e0"),
        (["escape", "--e0", "-0.5"], "e0"),
        (["distance", "--distance-au", "-2"], "--distance-au"),
        (["distance", "--distance-au", "nan"], "--distance-au"),
        (["distance", "--distance-au", "2", "--e0", "0.1"], "e0"),
        (["resonance", "--ratio", "x:2"], "ratio"),
        (["escape", "--kappa", "inf"], "kappa"),
        (["escape", "--a-au", "0"], "--a-au"),
        (["escape", "--theta0-deg", "nan"], "--theta0-deg"),
        (["distance", "--distance-au", "2", "--a0-mm-s2", "-1"], "--a0-mm-s2"),
        (["distance", "--distance-au", "1e17"], "--distance-au"),
        (["distance", "--distance-au", "1.000000000001"], "--distance-au"),
        (["resonance", "--ratio", "1e25"], "ratio"),
        (["escape", "--v-inf-km-s", "1e200", "--json"], "--v-inf-km-s"),
        (["escape", "--a-au", "1e-300"], "--a-au"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, argv, name):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert name in err and err.count("\n") == 1


def test_the_steered_missions_fly_the_attitude_model(capsys):
    """--propulsion esail-huo on distance and resonance: the minimum-time version with the
    attitude model (Huo et al. 2018), JSON alpha_max_deg null, direct against indirect to 1e-4
    (docs/method.md, section 10; measured 1.8e-8 and 4.5e-8), refined to 1e-7 (docs/refinement.md;
    measured 7.5e-11); a radial thrust closed form unchanged (the model's zero pitch is the cone
    model's, tests/test_esail_huo.py)."""
    code, cone = _json(capsys, "distance", "--distance-au", "1.524", "--a0-mm-s2", "1")
    assert code == 0
    code, out = _json(capsys, "distance", "--distance-au", "1.524", "--a0-mm-s2", "1", "--propulsion", "esail-huo", "--refine")
    assert code == 0 and out["beta_min"] == cone["beta_min"]
    m = out["min_time"]
    assert m["propulsion"] == "esail-huo" and m["alpha_max_deg"] is None and m["pitch_max_deg"] is None
    assert abs(m["relative_difference_tf"]) <= 1e-4 and abs(m["refinement"]["relative_difference_tf"]) <= 1e-7
    assert m["direct"]["tf_days"] > cone["min_time"]["direct"]["tf_days"]  # inside the 20-deg cone's set: slower
    code, out = _json(
        capsys, "resonance", "--ratio", "3:2", "--a0-mm-s2", "1", "--propulsion", "esail-huo", "--pitch-max-deg", "45"
    )
    assert code == 0 and out["min_time"]["pitch_max_deg"] == 45.0
    assert abs(out["min_time"]["relative_difference_tf"]) <= 1e-4


@pytest.mark.parametrize(
    "argv, name",
    [
        (["escape", "--a0-mm-s2", "1", "--propulsion", "esail-huo", "--alpha-max-deg", "20"], "--alpha-max-deg = 20.0"),
        (["escape", "--propulsion", "esail-huo"], "--propulsion = 'esail-huo'"),
        (["escape", "--a0-mm-s2", "1", "--pitch-max-deg", "30"], "--pitch-max-deg = 30.0"),
        (["escape", "--a0-mm-s2", "1", "--propulsion", "solar-ideal", "--kappa", "1"], "--kappa = 1.0"),
    ],
)
def test_the_steered_missions_refuse_a_sail_that_does_not_add_up(capsys, argv, name):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert name in err and err.count("\n") == 1
