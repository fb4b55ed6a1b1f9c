"""`biped-drake evaluate`: the scorecard of a controller over a suite of trials."""

import json

import pytest

from biped_drake import evaluate, scorecard_metrics
from biped_drake.cli import main
from biped_drake.config import ConfigError, Push

SUITE = """duration: 5.0
trials:
  - {name: nominal}
  - {name: shove, disturbances: [!Push {body: pelvis, force: [0, 250, 0], duration: 0.1, start_time: 2.0}]}
"""


@pytest.fixture(scope="module")
def two_trials(tmp_path_factory):
    folder = tmp_path_factory.mktemp("evaluate")
    (folder / "suite.yaml").write_text(SUITE)
    assert main(["evaluate", "--suite", str(folder / "suite.yaml"), "--workers", "2", "--quiet",
                 "--out", str(folder / "pool")]) == 0
    return folder


def test_scorecard_outputs(two_trials):
    card = json.loads((two_trials / "pool" / "scorecard.json").read_text())
    assert [row["trial"] for row in card["trials"]] == ["nominal", "shove"]
    nominal = card["trials"][0]
    assert nominal["ok"] and nominal["survived"] and nominal["distance_m"] > 2.0
    assert 0 < nominal["cost_of_transport"] < 5 and nominal["positive_work_J_per_m"] > 0
    assert card["largest_impulse_survived_N_s"] == {"left": 25.0}
    csv_text = (two_trials / "pool" / "scorecard.csv").read_text()
    assert csv_text.splitlines()[0].split(",") == list(evaluate.CSV_FIELDS) and len(csv_text.splitlines()) == 3
    page = (two_trials / "pool" / "index.html").read_text()
    assert "push_recovery.png" in page and "<li>left 25 N·s (all tried)</li>" in page
    # Headers with units, survival at a glance, three significant digits.
    assert "<th>distance (m)</th>" in page and "<th>HAT moment y RMS (N·m)</th>" in page
    assert page.count("<td class='survived'>survived</td>") == 2
    assert f"<td class=''>{nominal['distance_m']:.3g}</td>" in page
    assert (two_trials / "pool" / "push_recovery.png").read_bytes()[:4] == b"\x89PNG"


def test_dask_cluster_gives_the_pool_scorecard(two_trials):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  host="127.0.0.1") as cluster:
        assert main(["evaluate", "--suite", str(two_trials / "suite.yaml"), "--scheduler", cluster.scheduler_address,
                     "--quiet", "--out", str(two_trials / "dask")]) == 0
    assert (two_trials / "dask" / "scorecard.csv").read_text() == (two_trials / "pool" / "scorecard.csv").read_text()


def push(name, force, ok, applied=True):
    trial = evaluate.Trial(name, [Push(force=force, duration=0.1, start_time=1.0)])
    return trial, {"ok": True, "row": {"survived": ok, "push_applied": applied}}


def test_headline_is_the_largest_impulse_survived_at_every_phase():
    pairs = [push("a", [100, 0, 0], True), push("b", [200, 0, 0], True), push("c", [200, 0, 0], False),
             push("d", [-300, 0, 0], True), push("e", [0, -150, 0], False), push("f", [400, 0, 0], True)]
    suite = evaluate.Suite(5.0, [t for t, _ in pairs])
    # Forward: 20 N·s fell at one phase, so 10 N·s is the largest survived at every phase (40 N·s is past a fall).
    results = [r for _, r in pairs]
    assert evaluate.headline(suite, results) == {"forward": 10.0, "backward": 30.0, "right": 0.0}
    assert evaluate.impulses_tried(suite, results) == {"forward": 40.0, "backward": 30.0, "right": 15.0}
    card = evaluate.scorecard(suite, [{"trial": t.name, **r} for t, r in pairs], None)
    assert evaluate.headline_text(card) == "forward 10 N·s, backward 30 N·s (all tried), right 0 N·s"


def test_a_push_that_never_acted_is_left_out_of_the_headline():
    """A trial too short for its push "survives" it: that is no push survived."""
    pairs = [push("a", [100, 0, 0], True), push("b", [800, 0, 0], True, applied=False),
             push("c", [0, 300, 0], True, applied=False)]
    suite = evaluate.Suite(5.0, [t for t, _ in pairs])
    results = [r for _, r in pairs]
    assert evaluate.headline(suite, results) == {"forward": 10.0}
    assert evaluate.impulses_tried(suite, results) == {"forward": 10.0}
    card = evaluate.scorecard(suite, [{"trial": t.name, **r} for t, r in pairs], None)
    assert card["pushes_not_applied"] == ["b", "c"]
    assert evaluate.headline_text(card) == "forward 10 N·s (all tried), 2 pushes not applied (left out)"


def test_recovery_cycles_by_hand():
    import numpy as np

    t = np.arange(0.0, 10.0, 0.5)
    push = np.zeros((len(t), 3))
    push[8] = [100.0, 0.0, 0.0]  # at 4 s
    ends = [2, 4, 6, 8, 10, 12, 14]  # cycle ends at 1, 2, 3 (before) and 4, 5, 6, 7 s (from the push on)
    # The first cycle (1.3 m) is still settling: the reference is the last two, 1.0 m.
    gait = {"cycles": [[e - 2, e] for e in ends], "stride_length_m": [1.3, 1.02, 0.98, 0.8, 0.9, 1.01, 1.0]}
    assert scorecard_metrics.recovery_cycles({"t": t, "push_force": push}, gait) == 3  # 1.01 is within 3 % of 1.0
    assert scorecard_metrics.recovery_cycles({"t": t, "push_force": np.zeros((len(t), 3))}, gait) is None
    never = dict(gait, stride_length_m=[1.0, 1.0, 1.0, 0.5, 0.5, 0.5, 0.5])
    assert scorecard_metrics.recovery_cycles({"t": t, "push_force": push}, never) is None


def test_positive_work_by_hand():
    import numpy as np

    log = {"t": np.array([0.0, 1.0, 2.0]), "actuator_moment": np.array([[2.0, 1.0], [2.0, -1.0], [0.0, 0.0]]),
           "v": np.array([[1.0, 3.0], [1.0, 3.0], [5.0, 5.0]])}
    # Power 2 + 3 = 5 W, then 2 W (the negative -3 W is not work done), then 0: trapezoids 3.5 + 1.
    assert scorecard_metrics.positive_work(log) == pytest.approx(4.5)


@pytest.mark.parametrize("text, needle", [
    ("duration: 5.0\ntrials: []\n", "no trials"),
    ("trials:\n  - {disturbances: []}\n", "needs a name"),
    ("trials:\n  - {name: a, shove: 3}\n", "unknown field 'trials[0].shove'"),
    ("duration: -1\ntrials:\n  - {name: a}\n", "duration must be a positive number"),
])
def test_bad_suites(tmp_path, text, needle):
    path = tmp_path / "suite.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=needle.replace("[", r"\[").replace("]", r"\]")):
        evaluate.load_suite(path)


def test_an_empty_suite_is_one_line(tmp_path, capsys):
    path = tmp_path / "suite.yaml"
    path.write_text("duration: 5.0\n")
    assert main(["evaluate", "--suite", str(path), "--quiet", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no trials" in err and not (tmp_path / "o").exists()


def test_a_bad_trial_fails_before_any_run(tmp_path, capsys):
    path = tmp_path / "suite.yaml"
    path.write_text("trials:\n  - {name: steep, ground: {pitch_deg: 40}}\n")
    assert main(["evaluate", "--suite", str(path), "--quiet", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "trial 'steep': ground.pitch_deg must be within" in err and not (tmp_path / "o").exists()


def test_shipped_suite_covers_every_kind_of_trial():
    suite = evaluate.load_suite()
    pushes = [evaluate.push_impulses(t) for t in suite.trials if evaluate.push_impulses(t)]
    for direction in ("forward", "backward", "left"):
        assert len({i for d, i in pushes if d == direction}) >= 4
    names = [t.name for t in suite.trials]
    assert {"nominal", "payload_10kg", "payload_20kg", "slope_up_2deg", "slope_down_4deg", "friction_0.4"} <= set(names)


def test_every_metric_is_a_column_with_a_unit_and_a_label():
    names = [m.name for m in scorecard_metrics.METRICS]
    assert len(set(names)) == len(names) and evaluate.CSV_FIELDS == ("trial", "ok", *names, "error")
    assert all(m.label for m in scorecard_metrics.METRICS)
    assert scorecard_metrics.format_value(1234.5678) == "1.23e+03"
    assert scorecard_metrics.format_value(0.71234) == "0.712"
    assert scorecard_metrics.format_value(True) == "yes" and scorecard_metrics.format_value(None) == ""


def test_compare_puts_scorecards_side_by_side(two_trials, tmp_path):
    import shutil

    other = tmp_path / "other"
    shutil.copytree(two_trials / "pool", other)
    card = json.loads((other / "scorecard.json").read_text())
    card["trials"][1]["survived"] = False  # as if another controller fell to the shove
    (other / "scorecard.json").write_text(json.dumps(card))
    out = tmp_path / "cmp"
    assert main(["compare", str(two_trials / "pool"), str(other), "--quiet", "--out", str(out)]) == 0
    page = (out / "index.html").read_text()
    assert "<th>pool</th><th>other</th>" in page and page.count("<td class='fell'>fell</td>") == 1
    assert "<td>2 of 2</td>" in page
    rows = (out / "compare.csv").read_text().splitlines()
    assert rows[0].startswith("trial,pool: survived,pool: fell at (s)") and rows[2].split(",")[7] == "fell"


def test_compare_refuses_what_is_no_scorecard(tmp_path, capsys):
    assert main(["compare", str(tmp_path), "--quiet", "--out", str(tmp_path / "c")]) == 2
    assert "holds no scorecard.json" in capsys.readouterr().err
