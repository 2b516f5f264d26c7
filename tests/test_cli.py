"""The simlemma command line: output, JSON, and usage errors (exit status 2)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from simlemma import bounds, witnesses
from simlemma_app.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_witness_tight_json_gap_is_theorem_1_independently(capsys):
    """The done-when check of the foundation issue.

    The pair emitted as JSON is solved here with plain numpy (no simlemma code), and the gap is
    compared with Eq. 4.11 written out by hand: 1/(1-g) - (1-er)/(1-g(1-et/2)).
    """
    code, out, _ = run(
        capsys, "witness", "tight", "--gamma", "0.9", "--eps-t", "0.2", "--eps-r", "0.1", "--json"
    )
    assert code == 0
    d = json.loads(out)
    values = []
    for key in ("mdp", "mdp_hat"):
        P = np.array(d[key]["P"])[:, 0, :]
        R = np.array(d[key]["R"])[:, 0]
        g = d[key]["gamma"]
        values.append(np.linalg.solve(np.eye(len(R)) - g * P, R))
        np.testing.assert_allclose(P.sum(1), 1.0, atol=1e-12)
        assert R.min() >= 0.0 and R.max() <= 1.0
    gap = values[0][d["start"]] - values[1][d["start"]]
    g, et, er = 0.9, 0.2, 0.1
    theorem_1 = 1 / (1 - g) - (1 - er) / (1 - g * (1 - et / 2))
    np.testing.assert_allclose(gap, theorem_1, rtol=1e-12)
    np.testing.assert_allclose(d["gap"], theorem_1, rtol=1e-12)
    l1 = np.abs(np.array(d["mdp"]["P"]) - np.array(d["mdp_hat"]["P"])).sum(-1).max()
    np.testing.assert_allclose(l1, et, rtol=1e-12)


@pytest.mark.parametrize(
    "argv",
    [
        ["tight-vmax", "--gamma", "0.9", "--eps-t", "0.3", "--eps-r", "0.1", "--v-max", "2"],
        ["tight-finite", "--horizon", "10", "--eps-t", "0.3", "--eps-r", "0.1"],
        ["options-tight", "--gamma", "0.9", "--eps-t", "0.05", "--eps-r", "0.1", "--n-states", "4"],
        ["sharp", "--gamma", "0.9", "--eps-t", "0.3", "--eps-r", "0.1", "--n-states", "1"],
        ["sharp-vmax", "--gamma", "0.9", "--eps-t", "0.3", "--eps-r", "0.5", "--v-max", "2"],
        ["sharp-finite", "--horizon", "10", "--eps-t", "0.3", "--eps-r", "0.1"],
        ["options-sharp", "--gamma", "0.5", "--eps-t", "0.4", "--eps-r", "0", "--n-states", "3"],
        ["optimal-policy-loss-sharp", "--gamma", "0.9", "--eps-t", "1", "--eps-r", "0.5"],
        ["optimal-policy-loss-sharp", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "0.05",
         "--v-max", "3"],
        ["l1-drift-sharp", "--eps-t", "0.3", "--t", "6"],
    ],
)
def test_every_witness_kind_attains_its_bound_via_cli(capsys, argv):
    code, out, _ = run(capsys, "witness", *argv, "--json")
    assert code == 0
    d = json.loads(out)
    assert d["relative_error"] <= 1e-12
    assert d["bound"] == pytest.approx(bounds.BOUNDS[d["witness"]](**d["params"]), rel=1e-15)


def test_sharp_witnesses_print_as_text(capsys):
    for argv in (
        ["sharp-vmax", "--gamma", "0.9", "--eps-t", "0.3", "--eps-r", "0.5", "--v-max", "2"],
        ["optimal-policy-loss-sharp", "--gamma", "0.9", "--eps-t", "1", "--eps-r", "0.5"],
        ["l1-drift-sharp", "--eps-t", "0.3", "--t", "6"],
    ):
        code, out, _ = run(capsys, "witness", *argv)
        assert code == 0 and "bound" in out and "(as given)" in out


def test_bounds_show_the_sharp_column(capsys):
    code, out, _ = run(capsys, "bounds", "--gamma", "0.9", "--eps-t", "1", "--eps-r", "0.5",
                       "--v-max", "2", "--n-states", "3", "--json")
    assert code == 0
    rows = {r["bound"]: r for r in json.loads(out) if r["value"] is not None}
    loss = rows["optimal_policy_loss"]
    assert loss["value"] == pytest.approx(2 * bounds.tight(0.9, 1, 0.5))
    assert loss["sharp"] == pytest.approx(10.0) and loss["over_sharp"] > 1.8
    assert rows["tight_vmax"]["sharp"] == 2.0  # eps_r > (1 - gamma) v_max: capped at v_max
    assert rows["tight"]["over_sharp"] == pytest.approx(1.0)
    for r in rows.values():
        assert r["sharp"] <= r["value"] * (1 + 1e-15)
        assert r["sharp"] == bounds.BOUNDS[r["sharp_bound"]](**r["params"])
    code, out, _ = run(capsys, "bounds", "--gamma", "0.9", "--eps-t", "1", "--eps-r", "0.5")
    assert "sharp" in out.splitlines()[0] and "value/sharp" in out


def test_compare_reports_slack_against_the_sharp_bound(capsys, tmp_path):
    w = witnesses.tight(0.9, 0.2, 0.1)
    a, b = tmp_path / "m.npz", tmp_path / "m_hat.npz"
    np.savez(a, P=w.mdp.P, R=w.mdp.R, gamma=0.9)
    np.savez(b, P=w.mdp_hat.P, R=w.mdp_hat.R, gamma=0.9)
    code, out, _ = run(capsys, "compare", str(a), str(b), "--json")
    checks = {(c["name"], c["premises"]): c for c in json.loads(out)["checks"]}
    classic = checks[("classic", "uniform")]
    assert classic["sharp"] == pytest.approx(bounds.tight(0.9, 0.2, 0.1), rel=1e-12)
    assert abs(classic["sharp_slack"]) <= 1e-12  # the witness is the worst pair
    assert classic["slack"] > 4
    code, out, _ = run(capsys, "compare", str(a), str(b))
    head = next(line for line in out.splitlines() if line.startswith("bound"))
    assert "sharp slack" in head


def test_witness_text_output(capsys):
    code, out, _ = run(capsys, "witness", "tight", "--gamma", "0.5", "--eps-t", "1", "--eps-r", "0")
    assert code == 0
    assert "exact gap" in out and "Theorem 1" in out


def test_bounds_table_has_every_requested_bound(capsys):
    code, out, _ = run(
        capsys,
        "bounds",
        "--gamma",
        "0.9",
        "--eps-t",
        "0.1",
        "--eps-r",
        "0.01",
        "--v-max",
        "5",
        "--horizon",
        "20",
        "--n-states",
        "4",
    )
    assert code == 0
    for name in (
        "classic",
        "tight",
        "classic_vmax",
        "tight_vmax",
        "classic_finite",
        "tight_finite",
        "options_classic",
        "options_tight",
    ):
        assert name in out


def test_bounds_sweep_json_covers_the_product(capsys):
    code, out, _ = run(
        capsys, "bounds", "--gamma", "0.5,0.9,0.99", "--eps-t", "0.1,1", "--eps-r", "0.1", "--json"
    )
    assert code == 0
    rows = json.loads(out)
    tight_rows = [r for r in rows if r["bound"] == "tight"]
    assert len(tight_rows) == 6
    for r in tight_rows:
        p = r["params"]
        assert r["value"] == pytest.approx(bounds.tight(p["gamma"], p["eps_t"], p["eps_r"]))
        assert r["ratio"] <= 1.0 + 1e-12


def test_bounds_options_row_is_na_when_eps_t_exceeds_gamma(capsys):
    code, out, _ = run(
        capsys, "bounds", "--gamma", "0.5", "--eps-t", "0.7", "--eps-r", "0.1", "--n-states", "3"
    )
    assert code == 0
    assert "n/a" in out


def _save(path, P, R, gamma):
    np.savez(path, P=P, R=R, gamma=gamma)
    return str(path)


def test_compare_from_files(tmp_path, capsys):
    w = witnesses.tight(0.9, 0.2, 0.1)
    a = _save(tmp_path / "m.npz", w.mdp.P, w.mdp.R, w.mdp.gamma)
    b = _save(tmp_path / "m_hat.npz", w.mdp_hat.P, w.mdp_hat.R, w.mdp_hat.gamma)
    np.save(tmp_path / "pi.npy", np.zeros(2, dtype=int))
    code, out, _ = run(
        capsys, "compare", a, b, "--policy", str(tmp_path / "pi.npy"), "--r-max", "1", "--json"
    )
    assert code == 0
    d = json.loads(out)
    np.testing.assert_allclose(d["max_gap"], w.gap, rtol=1e-12)
    assert all(c["holds"] for c in d["checks"])
    code, out, _ = run(capsys, "compare", a, b)
    assert code == 0 and "tight" in out


@pytest.mark.parametrize(
    "argv, match",
    [
        (["bounds", "--gamma", "1.0", "--eps-t", "0.1", "--eps-r", "0.1"], "gamma"),
        (["bounds", "--gamma", "0.9", "--eps-t", "3", "--eps-r", "0.1"], "eps_t"),
        (["bounds", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "-1"], "eps_r"),
        (["bounds", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "2"], "eps_r"),
        (["bounds", "--gamma", "nan", "--eps-t", "0.1", "--eps-r", "0.1"], "gamma"),
        (["bounds", "--eps-t", "0.1", "--eps-r", "0.1", "--horizon", "0"], "horizon"),
        (
            ["bounds", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "0.1", "--n-states", "1"],
            "n_states",
        ),
        (["bounds", "--eps-t", "0.1", "--eps-r", "0.1"], "gamma"),
        (["witness", "tight", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "5"], "eps_r"),
        (
            [
                "witness",
                "tight-vmax",
                "--gamma",
                "0.9",
                "--eps-t",
                "0.1",
                "--eps-r",
                "0.5",
                "--v-max",
                "1",
            ],
            "eps_r",
        ),
        (["compare", "/nonexistent/a.npz", "/nonexistent/b.npz"], "no such file"),
    ],
)
def test_bad_input_is_a_usage_error(capsys, argv, match):
    code, _, err = run(capsys, *argv)
    assert code == 2
    assert match in err


def test_unparseable_number_exits_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["bounds", "--gamma", "abc", "--eps-t", "0.1", "--eps-r", "0.1"])
    assert exc.value.code == 2


def test_compare_rejects_bad_model_file(tmp_path, capsys):
    bad = _save(tmp_path / "bad.npz", np.array([[[0.5, 0.4]], [[0.0, 1.0]]]), np.zeros((2, 1)), 0.9)
    good = _save(tmp_path / "good.npz", np.full((2, 1, 2), 0.5), np.zeros((2, 1)), 0.9)
    code, _, err = run(capsys, "compare", bad, good)
    assert code == 2 and "sums to 0.9" in err and "P[0, 0]" in err
    np.savez(tmp_path / "missing.npz", P=np.full((2, 1, 2), 0.5))
    code, _, err = run(capsys, "compare", str(tmp_path / "missing.npz"), good)
    assert code == 2 and "lacks" in err


def test_help_explains_notation_once_and_subcommands_point_to_it():
    def helptext(*argv):
        return subprocess.run([sys.executable, "-m", "simlemma_app", *argv, "--help"],
                              capture_output=True, text=True, check=True).stdout  # fmt: skip

    top = helptext()
    assert "L1" in top and "total variation" in top
    for cmd in (["bounds"], ["compare"], ["witness", "tight"]):
        out = helptext(*cmd)
        assert "total variation" not in out and "see simlemma --help" in out


def test_compare_finite_and_options_files(tmp_path, capsys):
    w = witnesses.tight_finite(5, 0.5, 0.1)
    a, b = tmp_path / "f.npz", tmp_path / "f_hat.npz"
    np.savez(a, P=w.mdp.P, R=w.mdp.R, horizon=5)
    np.savez(b, P=w.mdp_hat.P, R=w.mdp_hat.R, horizon=5)
    code, out, _ = run(capsys, "compare", str(a), str(b), "--r-max", "1")
    assert code == 0 and "tight_finite" in out and "finite_horizon" in out
    w = witnesses.options_tight(0.8, 0.1, 0.1, 3)
    a, b = tmp_path / "o.npz", tmp_path / "o_hat.npz"
    np.savez(a, P=w.mdp.P, R=w.mdp.R, gamma=0.8, kind="options")
    np.savez(b, P=w.mdp_hat.P, R=w.mdp_hat.R, gamma=0.8, kind="options")
    code, out, _ = run(capsys, "compare", str(a), str(b), "--json")
    assert code == 0
    d = json.loads(out)
    assert d["setting"] == "options"
    tight = [c for c in d["checks"] if c["name"] == "options_tight" and c["premises"] == "uniform"]
    assert tight[0]["ratio"] == pytest.approx(1.0, rel=1e-12)
