import csv
import dataclasses
import io
import json
from concurrent.futures import Future
from concurrent.futures.process import BrokenProcessPool

import pytest

from biped_drake import batch, sweep
from biped_drake.cli import main
from biped_drake.config import ConfigError, with_field

LEVELS = (150.0, 180.0)


def test_dotted_path_override(scenario):
    s = with_field(scenario, sweep.DEFAULT_PARAMETER, 185.0)
    assert s.actuation.dofs["hip_flexion"].extensor[2].level == 185.0
    assert scenario.actuation.dofs["hip_flexion"].extensor[2].level == 165.0  # the original is untouched
    assert with_field(scenario, "hat_controller.forward_kv", 50).hat_controller.forward_kv == 50.0
    assert with_field(scenario, "passive.dofs.knee.a1", 7).passive.dofs["knee"].a1 == 7.0
    # A controller's parameters sweep like any field: they travel in the scenario's YAML.
    tuned = dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, params={"kp": 1.0}))
    assert with_field(tuned, "controller.params.kp", 2.5).controller.params == {"kp": 2.5}


@pytest.mark.parametrize(
    "path, needle",
    [
        ("actuation.dofs.elbow.extensor[2].level", "actuation.dofs.elbow"),
        ("hat_controller.gain", "hat_controller.gain"),
        ("actuation.dofs.hip_flexion.extensor[9].level", "no such item"),
        ("plant.contact_model", "takes str"),
        ("duration..x", "cannot parse"),
    ],
)
def test_bad_paths_are_named(scenario, path, needle):
    with pytest.raises(ConfigError, match=needle.replace("[", r"\[").replace("]", r"\]")):
        with_field(scenario, path, 1.0)


def test_cli_reports_an_unknown_path(tmp_path, capsys):
    assert main(["sweep", "--parameter", "hat_controller.gain", "--out", str(tmp_path), "--quiet"]) == 2
    assert "hat_controller.gain" in capsys.readouterr().err
    assert not (tmp_path / "sweep.csv").exists()


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    args = ["sweep", "--levels", ",".join(map(str, LEVELS)), "--duration", "12", "--workers", "2", "--quiet"]
    assert main([*args, "--replays", "--out", str(out / "a")]) == 0
    assert main([*args, "--out", str(out / "b")]) == 0
    return out


def test_outputs_schema(tiny):
    rows = list(csv.DictReader(io.StringIO((tiny / "a" / "sweep.csv").read_text())))
    assert rows and set(rows[0]) == set(sweep.CSV_FIELDS)
    assert {float(r["level"]) for r in rows} == set(LEVELS)
    assert {r["side"] for r in rows} == {"right", "left"}
    # 12 s hold 7 right heel strikes (0.11 s, then every 1.85 s), so 6 strides; 3 are transient.
    for level in LEVELS:
        assert len([r for r in rows if float(r["level"]) == level and r["side"] == "right"]) == 6 - 3
    summary = json.loads((tiny / "a" / "sweep.json").read_text())
    assert summary["transient_cycles_skipped"] == sweep.TRANSIENT_CYCLES
    assert [e["level"] for e in summary["levels"]] == list(LEVELS)
    for e in summary["levels"]:
        assert e["ok"] and not e["fell"]
        for key in ("stride_length_m", "right_step_length_m", "left_step_length_m"):
            assert set(e[key]) == {"mean", "sd", "count"}
        assert "hat_effort_rms" in e and "fall_time_s" in e
    for name in ("stride_vs_hip_extensor.png", "step_vs_hip_extensor.png"):
        assert (tiny / "a" / name).read_bytes()[:4] == b"\x89PNG"
    for level in LEVELS:
        assert (tiny / "a" / f"level_{level:g}" / "replay.html").stat().st_size > 0
    assert not list((tiny / "b").glob("level_*"))  # replays only when asked


def test_deterministic(tiny):
    assert (tiny / "a" / "sweep.csv").read_text() == (tiny / "b" / "sweep.csv").read_text()


class DyingWorkerExecutor:
    """Runs jobs in this process, except that the worker for one level dies."""

    def __init__(self, dying_level):
        self._dying = dying_level

    def submit(self, fn, *args):
        future = Future()
        if args[-1][1] == self._dying:
            future.set_exception(BrokenProcessPool("worker killed"))
        else:
            future.set_result(fn(*args))
        return future


def test_a_dead_worker_is_reported_and_the_other_levels_kept(scenario, tmp_path):
    import dataclasses

    short = dataclasses.replace(scenario, duration=0.3)
    results = sweep.sweep(short, DyingWorkerExecutor(170.0), levels=[160.0, 170.0])
    summary = sweep.summarize(results, sweep.DEFAULT_PARAMETER, 0.3)
    assert [e["ok"] for e in summary["levels"]] == [True, False]
    assert "worker crashed" in summary["levels"][1]["error"]


def test_a_failing_run_never_raises():
    result = batch.guarded(sweep.run_level, ("duration: -1\n", 1.0, False))
    assert not result["ok"] and "duration" in result["error"]


def test_a_drake_abort_is_an_error_result():
    def abort(job):
        raise SystemExit("Failure at contact_properties.cc:136")

    result = batch.guarded(abort, None)
    assert not result["ok"] and "contact_properties" in result["error"]


def test_dask_cluster_gives_the_pool_result(tiny, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  host="127.0.0.1") as cluster:
        args = ["sweep", "--levels", ",".join(map(str, LEVELS)), "--duration", "12", "--quiet"]
        assert main([*args, "--scheduler", cluster.scheduler_address, "--out", str(tmp_path)]) == 0
    assert (tmp_path / "sweep.csv").read_text() == (tiny / "a" / "sweep.csv").read_text()


def test_a_typed_controllers_params_are_fields_with_defaults():
    """`controller.params.ki` is a field of a stride scenario that never names ki: the
    stride controller declares its params, so loading completes them."""
    from biped_drake.config import load_scenario_text
    from biped_drake.controllers.stride import StrideParams

    s = load_scenario_text("controller: {factory: stride}\n")
    assert s.controller.params["ki"] == StrideParams().ki
    sweep.check_levels(s, "controller.params.ki", [100.0, 200.0])
    assert with_field(s, "controller.params.ki", 120).controller.params["ki"] == 120.0
    with pytest.raises(ConfigError, match="scenario text:3: controller.params.ki: expected a number"):
        load_scenario_text("controller:\n  factory: stride\n  params: {ki: fast}\n")


def test_an_unset_optional_controller_param_is_a_number_too():
    """simbicon's speed_target is unset (None: no speed loop) by default; --set gives it one."""
    from biped_drake.config import load_scenario

    s = with_field(load_scenario(), "controller.factory", "simbicon")
    assert s.controller.params["speed_target"] is None
    assert with_field(s, "controller.params.speed_target", 0.9).controller.params["speed_target"] == 0.9
    with pytest.raises(ConfigError, match="takes a number, got 'fast'"):
        with_field(s, "controller.params.speed_target", "fast")
    with_target = with_field(s, "controller.params.speed_target", 0.9)
    assert with_field(with_target, "controller.params.speed_target", None).controller.params["speed_target"] is None


def test_null_unsets_only_an_optional_field(scenario):
    """`--set ground.friction=null` gives the contact's friction back; a field that must hold
    a number refuses null."""
    rough = with_field(scenario, "ground.friction", 0.4)
    assert with_field(rough, "ground.friction", None).ground.friction is None
    with pytest.raises(ConfigError, match=r"parameter 'duration' cannot be null \(only an Optional field can\); "
                                          "it takes a number"):
        with_field(scenario, "duration", None)
    with pytest.raises(ConfigError, match="parameter 'hat_controller.reference_rpy' cannot be null"):
        with_field(scenario, "hat_controller.reference_rpy", None)


def test_an_unset_optional_number_is_a_field_too(tmp_path):
    """The default ground leaves its friction unset (None: the contact's): it still takes a
    number, by --set, a sweep and an optimizer's space, which must give its start."""
    from biped_drake import search_space
    from biped_drake.config import load_scenario

    s = load_scenario()
    assert s.ground.friction is None
    assert with_field(s, "ground.friction", 0.4).ground.friction == 0.4
    sweep.check_levels(s, "ground.friction", [0.5, 0.8])
    with pytest.raises(ConfigError, match="takes a number, got 'icy'"):
        with_field(s, "ground.friction", "icy")
    space = tmp_path / "space.yaml"
    space.write_text("parameters:\n  - {path: ground.friction, lower: 0.3, upper: 1.0}\n")
    with pytest.raises(ConfigError, match="leaves it unset: give a start"):
        search_space.load_space(space, s)
    space.write_text("parameters:\n  - {path: ground.friction, lower: 0.3, upper: 1.0, start: 0.6}\n")
    assert search_space.load_space(space, s).parameters[0].start == 0.6


@pytest.mark.parametrize("path, value, needle", [
    ("controller.sensor_noise.seed", float("nan"), "takes an integer"),
    ("controller.sensor_noise.seed", 1e30, "takes an integer"),
    ("duration", 10**400, "takes a number"),
    ("hat_controller.reference_rpy", ["a", "b", "c"], "is not what the field holds"),
    ("duration", float("nan"), "duration must be finite"),
])
def test_a_value_the_saved_config_could_not_hold_is_refused(scenario, path, value, needle):
    with pytest.raises(ConfigError, match=needle):
        with_field(scenario, path, value)


def test_an_exponent_is_a_number(scenario):
    assert with_field(scenario, "plant.time_step", "1e-3").plant.time_step == 0.001  # YAML reads 1e-3 as text
