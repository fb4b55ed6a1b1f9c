import dataclasses
import functools
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
PAGES = [ROOT / "README.md", *sorted(DOCS.rglob("*.md"))]
EXAMPLE_DURATION = 2.0  # s: every controller example runs this long


def test_model_reference_matches_the_shipped_defaults(tmp_path):
    out = tmp_path / "constants.md"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "model_reference.py"), "--out", str(out)], check=True,
                   capture_output=True)
    assert out.read_text() == (ROOT / "docs" / "constants.md").read_text(), "run scripts/model_reference.py"


def test_model_reference_names_every_constant_group():
    text = (ROOT / "docs" / "constants.md").read_text()
    for heading in ("## Segments", "## Passive joint moments", "## Actuators", "### Activation blocks",
                    "## HAT controller", "## Contact"):
        assert heading in text
    for dof in ("lumbar_extension", "hip_flexion", "knee", "ankle"):
        assert dof in text
    assert "estimated" in text and "Winter" in text and "Anderson & Pandy" in text


# ---------------------------------------------------------------- the python examples


def python_blocks(path):
    """The ```python blocks of the Markdown file at `path`, in order."""
    return re.findall(r"^```python\n(.*?)^```", Path(path).read_text(), re.S | re.M)


def run_example(code):
    """Runs a controller example on a namespace of its own, its walk shortened to
    EXAMPLE_DURATION; returns the namespace."""
    assert not re.search(r"\[\d+\]", code)  # names only: no index literals
    assert code.count("load_scenario()") == 1
    namespace = {"dataclasses": dataclasses, "__name__": "docs_example"}
    exec(code.replace("load_scenario()", f"dataclasses.replace(load_scenario(), duration={EXAMPLE_DURATION})"),
         namespace)
    return namespace


@functools.cache
def open_loop_log(duration):
    """The log of the shipped scenario's open-loop walk of `duration` s."""
    from biped_drake import load_scenario, simulate

    return simulate(dataclasses.replace(load_scenario(), duration=duration)).log


def check_knee_stiffener(namespace):
    """It co-contracts the right knee by its 40 N·m exactly while the right foot is loaded."""
    log, plain = namespace["result"].log, open_loop_log(namespace["scenario"].duration)
    joints = list(log["actuated_joints"])
    knee = joints.index("right_knee")
    extra = log["activation"][:, knee] - plain["activation"][:, knee]
    assert set(np.round(np.unique(extra), 9)) <= {0.0, 40.0} and (extra == 40.0).any() and (extra == 0.0).any()


def test_readme_controller_example_runs_and_acts():
    """The "Writing a controller" example, names only, run for 2 s: it co-contracts the
    right knee by its 40 N·m exactly while the right foot is loaded."""
    text = (ROOT / "README.md").read_text()
    code = re.search(r"## Writing a controller.*?```python\n(.*?)```", text, re.S).group(1)
    check_knee_stiffener(run_example(code))


def test_controllers_page_first_example_is_the_readme_one_and_acts():
    first = python_blocks(DOCS / "controllers.md")[0]
    assert first == python_blocks(ROOT / "README.md")[0]
    check_knee_stiffener(run_example(first))


def test_controllers_page_torso_servo_shifts_only_the_stance_hips():
    """The torso servo, run for 2 s: its activation is the open loop's but at the two hip
    flexions, and each of those differs exactly on the samples where the gait phase
    estimator had that foot on the ground; it takes a share of the HAT's pitch moment."""
    from biped_drake.gait_phase import track_gait

    namespace = run_example(python_blocks(DOCS / "controllers.md")[1])
    log, plain = namespace["result"].log, open_loop_log(namespace["scenario"].duration)
    joints = list(log["actuated_joints"])
    n = len(joints)
    changed = log["activation"] != plain["activation"]
    hips = {side: joints.index(f"{side}_hip_flexion") for side in ("right", "left")}
    assert set(np.flatnonzero(changed.any(axis=0))) <= {i + k * n for i in hips.values() for k in (0, 1)}
    force_z = np.stack([log["right_foot_force"][:, 2], log["left_foot_force"][:, 2]], axis=1)
    contact = track_gait(log["t"], force_z, np.zeros_like(force_z))["contact"] > 0.5
    for column, (side, hip) in enumerate(hips.items()):
        shifted = changed[:, hip] | changed[:, hip + n]
        assert shifted.any() and not shifted.all(), side
        # The controller's output at sample k sees the estimator's update of sample k - 1.
        np.testing.assert_array_equal(shifted[1:], contact[:-1, column], err_msg=side)

    def rms(x):
        return float(np.sqrt(np.mean(np.square(x))))

    assert rms(log["hat_wrench"][:, 1]) < 0.8 * rms(plain["hat_wrench"][:, 1])


def test_gym_page_example_runs():
    pytest.importorskip("gymnasium")
    code = python_blocks(DOCS / "gym.md")[0]
    namespace = {"__name__": "docs_example"}
    exec(code, namespace)
    env, observation = namespace["env"], namespace["observation"]
    try:
        assert observation.shape == env.observation_space.shape == (41,)
        assert np.all(np.isfinite(observation)) and np.isfinite(namespace["reward"])
        assert {"progress", "time", "fell"} <= set(namespace["info"])
    finally:
        env.close()


def test_gym_page_policy_example_walks_the_open_loop():
    """A zero policy in relative mode, run for 2 s: the open-loop walk, bit for bit."""
    namespace = run_example(python_blocks(DOCS / "gym.md")[1])
    log, plain = namespace["result"].log, open_loop_log(namespace["scenario"].duration)
    for key in ("q", "v", "activation"):
        np.testing.assert_array_equal(log[key], plain[key], err_msg=key)


def test_every_python_block_in_the_docs_is_run():
    """A ```python block is an example that a test above runs; a fragment is a plain block."""
    run = {ROOT / "README.md": 1, DOCS / "controllers.md": 2, DOCS / "gym.md": 2}
    for page in PAGES:
        assert len(python_blocks(page)) == run.get(page, 0), page.relative_to(ROOT)


# ---------------------------------------------------------------- the pages say what the code does


def test_controllers_page_names_the_state_and_every_input(walker):
    from biped_drake import control

    text = (DOCS / "controllers.md").read_text()
    section = re.search(r"## The state's names\n(.*?)\n## ", text, re.S).group(1)
    listed = re.search(r"\n\n((?:    \S.*\n)+)", section).group(1).split()
    assert tuple(listed) == walker.StateView.get_fields()
    section = re.search(r"## The inputs the builder connects\n(.*?)\n## ", text, re.S).group(1)
    rows = re.findall(r"^\| *(`.*?) *\|", section, re.M)
    assert [name for row in rows for name in re.findall(r"`([^`]+)`", row)] == list(control.CONTROLLER_INPUTS)


def test_gym_page_tables_the_observation_in_order(plant):
    pytest.importorskip("gymnasium")
    from biped_drake.gym.observation import observation_names

    names = observation_names(plant)
    section = re.search(r"## Observation\n(.*?)\n## ", (DOCS / "gym.md").read_text(), re.S).group(1)
    rows = re.findall(r"^\| *\d+(?:[–-]\d+)? *\| *`([^`]+)`(?: … `([^`]+)`)?", section, re.M)
    # The joints are grouped: their first and last entries, then every other entry by name.
    assert rows[:2] == [(names[0], names[12]), (names[13], names[25])]
    assert [first for first, _ in rows[2:]] == names[26:]


def test_scenario_page_yaml_blocks_load():
    from biped_drake.config import load_scenario_text

    blocks = re.findall(r"^```yaml\n(.*?)^```", (DOCS / "scenario.md").read_text(), re.S | re.M)
    assert len(blocks) == 5
    for block in blocks:
        load_scenario_text(block)


# ---------------------------------------------------------------- the pages and their links


def test_readme_is_a_landing_page():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 220


def _prose(text):
    """`text` without its fenced code blocks and inline code, which hold no links."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    return re.sub(r"`[^`\n]*`", "", text)


def anchors(path):
    """The anchors of the headings of the Markdown file at `path`, as GitHub makes them."""
    seen, out = {}, set()
    for heading in re.findall(r"^#+ +(.*)$", re.sub(r"^```.*?^```", "", path.read_text(), flags=re.S | re.M),
                              re.M):
        slug = re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
        count = seen.get(slug, 0)
        seen[slug] = count + 1
        out.add(slug if count == 0 else f"{slug}-{count}")
    return out


def test_every_relative_link_points_to_an_existing_file():
    broken = []
    for page in PAGES:
        for target in re.findall(r"\]\(([^)\s]+)\)", _prose(page.read_text())):
            if re.match(r"[a-z]+:", target):  # https:, mailto:
                continue
            file, _, anchor = target.partition("#")
            path = (page.parent / file).resolve() if file else page
            where = f"{page.relative_to(ROOT)}: {target}"
            if not path.is_file():
                broken.append(f"{where} (no such file)")
            elif anchor and path.suffix == ".md" and anchor not in anchors(path):
                broken.append(f"{where} (no such heading)")
    assert not broken, "\n".join(broken)


# ---------------------------------------------------------------- the figures the pages quote

PAPER_RESULTS = DOCS / "results" / "paper.json"  # scripts/reproduce_paper.py's results.json of the full run


def _minus(x, digits):
    """`x` as the pages print it: a real minus sign."""
    return f"{x:.{digits}f}".replace("-", "−")


def _stride_list(r, sep=", "):
    return sep.join(f"{x:.3f}" for x in r["sweep"]["stride_length_m"])


def _walk_sentence(r):
    c, w = r["checked"], r["walk"]
    return (f"{c['strides']} strides of {c['cycle_time_s']:.3f} s, stride {c['stride_length_m']:.2f} m, "
            f"CV {c['stride_cv_percent']:.1f} %, {w['speed_m_per_s']:.2f} m/s, the HAT braking at "
            f"{_minus(w['hat_force_x_mean_N'], 0)} N")


def _sweep_sentence(r):
    s = r["sweep"]
    return (f"mean stride {s['stride_length_m'][0]:.3f} to {s['stride_length_m'][-1]:.3f} m from "
            f"{s['levels_N_m'][0]:.0f} to {s['levels_N_m'][-1]:.0f} N·m, {s['stride_slope_m_per_N_m']:.4f} m per N·m")


QUOTED = [  # (page, what it must say, from the results)
    ("README.md", _walk_sentence),
    ("README.md", _sweep_sentence),
    ("docs/model.md", lambda r: (
        f"{r['checked']['strides']} complete strides of {r['checked']['cycle_time_s']:.3f} s, stride "
        f"{r['checked']['stride_length_m']:.2f} m (CV {r['checked']['stride_cv_percent']:.1f} %), "
        f"{r['walk']['speed_m_per_s']:.2f} m/s, {r['walk']['forward_progress_m']:.0f} m forward, "
        f"{r['walk']['lateral_drift_m']:.2f} m lateral drift")),
    ("docs/model.md", lambda r: f"mean HAT x force {_minus(r['walk']['hat_force_x_mean_N'], 0)} N"),
    ("docs/model.md", lambda r: "RMS difference hip {hip:.1f}°, knee {knee:.1f}°, ankle {ankle:.1f}°".format(
        **r["walk"]["rms_to_normal_deg"])),
    ("docs/model.md", lambda r: f"pelvic tilt mean {r['walk']['pelvic_tilt_mean_deg']:.1f}°"),
    ("docs/model.md", lambda r: f"excursion {r['walk']['pelvic_tilt_excursion_deg']:.1f}°"),
    ("docs/model.md", lambda r: f"mean stride {_stride_list(r)} m at "
                                f"{', '.join(f'{x:.0f}' for x in r['sweep']['levels_N_m'])} N·m"),
    ("docs/model.md", lambda r: f"a slope of {r['sweep']['stride_slope_m_per_N_m']:.4f} m per N·m"),
]


def test_the_pages_quote_the_paper_runs_figures():
    """The README's and docs/model.md's figures of the 100 s walk and the sweep are those of
    the full run of scripts/reproduce_paper.py kept in docs/results/paper.json (rounded as
    printed), so a change that moves them fails here until the run is redone."""
    import json

    results = json.loads(PAPER_RESULTS.read_text())
    assert results["walk"]["simulated_s"] == 100.0 and not results["walk"]["fell"]
    assert results["checked"]["every_check_passes"]
    missing = []
    for page, quote in QUOTED:
        text = " ".join((ROOT / page).read_text().split())
        if quote(results) not in text:
            missing.append(f"{page}: {quote(results)!r}")
    assert not missing, "\n".join(missing)


# Scorecards of `biped-drake evaluate` runs of the shipped defaults, kept whole:
# open_loop_suite.json (no controller), balance_suite.json (--controller balance), both on
# the shipped suite, balance_heldout.json (--suite scripts/heldout_suite.yaml) and
# linear_policy_suite.json and linear_policy_heldout.json (--config
# scripts/linear_policy/median_best.yaml), open_loop_four_way.json and
# balance_four_way.json (--suite four_way), simbicon_*.json (--config
# scripts/hand_free/simbicon.yaml) and speeds_*_suite.json (--config
# scripts/hand_free/speeds.yaml, at its 1.3 m/s and --set controller.params.speed_target=0.9; _heldout: --suite
# scripts/heldout_suite.yaml; _mesh4_: with --set contact.hydroelastic_resolution_hint=0.04 too), robust_*.json
# (--config scripts/hand_free/robust.yaml), narrow_*.json and forward_*.json (--config
# scripts/hand_free/narrow.yaml, forward.yaml), speeds_slow_*.json (as speeds_*, with
# --config scripts/hand_free/speeds_slow.yaml), speeds_soft_sideways_*.json (as speeds_*, with --config
# scripts/hand_free/speeds_soft_sideways.yaml; _no_push_: with controller.params.lateral_cv_push 0),
# speeds_quick_*.json (as speeds_*, with --config scripts/hand_free/speeds_quick.yaml; _ramp_0.1_: with
# controller.params.speed_ramp 0.1).
SCORECARDS = {name: DOCS / "results" / f"{name}.json"
              for name in ("open_loop_suite", "balance_suite", "balance_heldout", "linear_policy_suite",
                           "linear_policy_heldout", "open_loop_four_way", "balance_four_way", "simbicon_suite",
                           "simbicon_heldout", "speeds_0.9_suite", "speeds_1.3_suite", "speeds_0.9_heldout",
                           "speeds_1.3_heldout", "speeds_0.9_mesh4_suite", "speeds_0.9_mesh4_heldout", "robust_suite",
                           "robust_heldout", "open_loop_heldout", "robust_four_way", "narrow_suite", "narrow_heldout",
                           "narrow_four_way", "forward_suite", "forward_heldout", "forward_four_way",
                           "speeds_slow_0.9_suite", "speeds_slow_1.3_suite", "speeds_slow_0.9_heldout",
                           "speeds_slow_1.3_heldout", "speeds_soft_sideways_0.9_suite",
                           "speeds_soft_sideways_1.3_suite", "speeds_soft_sideways_0.9_heldout",
                           "speeds_soft_sideways_1.3_heldout", "speeds_soft_sideways_no_push_0.9_suite",
                           "speeds_soft_sideways_no_push_1.3_suite", "speeds_soft_sideways_no_push_0.9_heldout",
                           "speeds_soft_sideways_no_push_1.3_heldout", "speeds_quick_0.9_suite",
                           "speeds_quick_1.3_suite", "speeds_quick_0.9_heldout", "speeds_quick_1.3_heldout",
                           "speeds_quick_ramp_0.1_0.9_suite", "speeds_quick_ramp_0.1_1.3_suite",
                           "speeds_quick_ramp_0.1_0.9_heldout", "speeds_quick_ramp_0.1_1.3_heldout")}


FOUR = ("forward", "backward", "left", "right")  # the four-way suite's push directions
# (the pages' name, the kept scorecards' key, its trials, the suite `evaluate` loads, its push directions)
THREE_SUITES = (("shipped", "suite", 45, "default", FOUR[:3]),
                ("held-out", "heldout", 43, ROOT / "scripts" / "heldout_suite.yaml", FOUR[:3]),
                ("four-way", "four_way", 105, "four_way", FOUR))


def _card(name):
    import json

    return json.loads(SCORECARDS[name].read_text())


def _tried(card, direction):
    survived = card["largest_impulse_survived_N_s"][direction]
    return f"{survived:g}" + (" (all tried)" if survived >= card["largest_impulse_tried_N_s"][direction] else "")


def _as_body(trial):
    """A scorecard row survived with its legs apart and its feet gripping (`biped-drake check`'s bounds)."""
    from biped_drake.walk_checks import LEG_OVERLAP_M, STANCE_FOOT_TURN_DEG

    return bool(trial["survived"] and trial["leg_overlap_m"] <= LEG_OVERLAP_M
                and trial["stance_foot_turn_deg"] <= STANCE_FOOT_TURN_DEG)


def _as_a_body(card):
    """Survived trials whose legs stayed apart and feet gripped."""
    return sum(_as_body(t) for t in card["trials"])


def _pressed_less(before, after):
    """(least, most) of `before`'s legs' overlaps (mm) among the survivors that press the
    legs more than the check allows in `before` and not in `after`."""
    from biped_drake.walk_checks import LEG_OVERLAP_M

    pressed = [1000 * b["leg_overlap_m"] for b, a in zip(before["trials"], after["trials"])
               if b["survived"] and a["survived"] and b["leg_overlap_m"] > LEG_OVERLAP_M >= a["leg_overlap_m"]]
    return min(pressed), max(pressed)


def _pushes(card):
    return " / ".join(_tried(card, d) for d in ("forward", "backward", "left")) + " N·s"


SCORECARD_QUOTES = [  # (page, what it must say, from the scorecards)
    ("README.md", lambda: "open loop survives {}, its largest push survived at both phases {:g} N·s forward, {:g} N·s "
                          "backward".format(_card("open_loop_suite")["survived"],
                                            *(_card("open_loop_suite")["largest_impulse_survived_N_s"][d]
                                              for d in ("forward", "backward")))),
    ("README.md", lambda: "survives {} of the {} trials (largest pushes {:g} N·s forward and backward, {:g} N·s to the "
                          "left)".format(_card("balance_suite")["survived"], len(_card("balance_suite")["trials"]),
                                         _card("balance_suite")["largest_impulse_survived_N_s"]["forward"],
                                         _card("balance_suite")["largest_impulse_survived_N_s"]["left"])),
    ("docs/evaluate.md", lambda: f"{_card('open_loop_suite')['survived']} of 45 trials survived"),
    ("docs/shipped_controllers.md",
     lambda: f"| shipped suite: survived | {_card('open_loop_suite')['survived']} of 45 |"),
    ("docs/shipped_controllers.md",
     lambda: f"| {_card('balance_suite')['survived']} of 45 (falls: left 80 N·s at 50 %) |"),
    ("docs/shipped_controllers.md", lambda: f"| largest push forward / backward / left | "
                                            f"{_pushes(_card('open_loop_suite'))} |"),
    ("docs/shipped_controllers.md", lambda: f"| {_pushes(_card('balance_suite'))} |"),
    ("docs/shipped_controllers.md",
     lambda: f"| {_card('balance_heldout')['survived']} of 43 (falls: left 60 and 80 N·s at 70 %) |"),
    ("docs/shipped_controllers.md", lambda: f"| {_pushes(_card('balance_heldout'))} |"),
    ("docs/shipped_controllers.md",
     lambda: "| shipped suite: survived; of them as a body (legs apart, feet within 20°) | {} of 45; {} |".format(
         _card("balance_suite")["survived"], _as_a_body(_card("balance_suite")))),
    ("docs/shipped_controllers.md", lambda: "| held-out suite: survived; as a body | {} of 43; {} |".format(
        _card("balance_heldout")["survived"], _as_a_body(_card("balance_heldout")))),
    ("docs/shipped_controllers.md", lambda: "every one of its {} survivors does ({:.0f}–{:.0f} mm)".format(
        _card("balance_suite")["survived"],
        *(f(1000 * t["leg_overlap_m"] for t in _card("balance_suite")["trials"] if t["survived"])
          for f in (min, max)))),
    ("README.md", lambda: "the same policy survives all {} (the balance controller {})".format(
        _card("linear_policy_heldout")["survived"], _card("balance_heldout")["survived"])),
    ("docs/evaluate.md", lambda: "the open loop survives {} of 105, its largest push survived at all four phases {}; "
                                 "the balance controller {} of 105, {}".format(
                                     _card("open_loop_four_way")["survived"], _four_ways(_card("open_loop_four_way")),
                                     _card("balance_four_way")["survived"], _four_ways(_card("balance_four_way")))),
    ("README.md", lambda: "| open loop | {} of 45 | {} | {:.0f}, {:.1f} k, {:.2f}, {:.2f} |".format(
        _card("open_loop_suite")["survived"], _largest(_card("open_loop_suite")),
        *_nominal(_card("open_loop_suite"), 1000.0))),
    ("README.md", lambda: "| linear policy | {} of 45 (falls: the 20 kg backpack) | {} (every push tried) | "
                          "{:.1f}, {:.0f}, {:.2f}, {:.2f} |".format(
                              _card("linear_policy_suite")["survived"], _largest(_card("linear_policy_suite")),
                              *_nominal(_card("linear_policy_suite"), 1.0))),
    ("README.md", lambda: "| simbicon, no hand | {} of 45 ({} with the legs apart and the feet gripping) | {} | "
                          "{:.0f}, {:.0f}, {:.2f}, {:.2f} |".format(
        _card("simbicon_suite")["survived"], _as_a_body(_card("simbicon_suite")), _largest(_card("simbicon_suite")),
        *_nominal(_card("simbicon_suite"), 1.0))),
    ("docs/hand_free.md", lambda: "| shipped (45) | {} (the open loop with the hand: {}) | {} (open loop: {}) |".format(
        _card("simbicon_suite")["survived"], _card("open_loop_suite")["survived"], _largest(_card("simbicon_suite")),
        _largest(_card("open_loop_suite")))),
    ("docs/hand_free.md", lambda: "In {} of the {} recoveries on the shipped suite and {} of the {} on the held-out "
                                  "one".format(
        *(n for card in (_card("simbicon_suite"), _card("simbicon_heldout"))
          for n in (card["survived"] - _as_a_body(card), card["survived"])))),
    ("docs/hand_free.md", lambda: "| held-out (43) | {} (the open loop with the full hand: {}) | {} |".format(
        _card("simbicon_heldout")["survived"], _card("open_loop_heldout")["survived"],
        _largest(_card("simbicon_heldout")))),
    ("docs/hand_free.md", lambda: "| shipped (45), 0.9 m/s | {} | {} |".format(
        _card("speeds_0.9_suite")["survived"], _largest(_card("speeds_0.9_suite")))),
    ("docs/hand_free.md", lambda: "| shipped (45), 1.3 m/s | {} | {} |".format(
        _card("speeds_1.3_suite")["survived"], _largest(_card("speeds_1.3_suite")))),
    ("docs/hand_free.md", lambda: "| held-out (43), 0.9 m/s | {} | {} |".format(
        _card("speeds_0.9_heldout")["survived"], _largest(_card("speeds_0.9_heldout")))),
    ("README.md", lambda: "and {} and {} of the held-out suite's 43 (the 1.0 m/s walker: {})".format(
        _card("speeds_0.9_heldout")["survived"], _card("speeds_1.3_heldout")["survived"],
        _card("simbicon_heldout")["survived"])),
    ("docs/hand_free.md", lambda: "On the shipped suite it survives {} of 45 at 0.9 m/s and {} at 1.3 m/s "
                                  "(`speeds.yaml`: {} and {};".format(
        *(_card(f"speeds{slow}_{v}_suite")["survived"] for slow in ("_slow", "") for v in ("0.9", "1.3")))),
    ("docs/hand_free.md", lambda: "| held-out (43), 1.3 m/s | {} | {} |".format(
        _card("speeds_1.3_heldout")["survived"], _largest(_card("speeds_1.3_heldout")))),
    ("README.md", lambda: "it survives {} of the shipped suite's 45 trials at 0.9 m/s and {} at 1.3 m/s (the 1.0 m/s "
                          "walker: {})".format(_card("speeds_0.9_suite")["survived"],
                                               _card("speeds_1.3_suite")["survived"],
                                               _card("simbicon_suite")["survived"])),
    *(("docs/hand_free.md", lambda suite=suite, key=key: "| {} ({}) | {} → {} | {} → {} |".format(
        suite, len(_card(f"speeds_0.9_{key}")["trials"]), _card(f"speeds_0.9_{key}")["survived"],
        _card(f"speeds_0.9_mesh4_{key}")["survived"], _as_a_body(_card(f"speeds_0.9_{key}")),
        _as_a_body(_card(f"speeds_0.9_mesh4_{key}"))))
      for suite, key in (("shipped", "suite"), ("held-out", "heldout"))),
    *(("docs/hand_free.md", lambda key=key: "press the legs under 5 mm where they pressed {:.1f}–{:.1f} |".format(
        *_pressed_less(_card(f"speeds_0.9_{key}"), _card(f"speeds_0.9_mesh4_{key}"))))
      for key in ("suite", "heldout")),
    *(("docs/hand_free.md", lambda suite=suite, key=key, n=n, path=path: (
        "| {} ({}) | {} (the open loop with the full hand: {}) | {} (open loop: {}) "
        "| {}; {} (open loop: {}; {}) |").format(
        suite, n, _card(f"robust_{key}")["survived"], _card(f"open_loop_{key}")["survived"],
        _largest(_card(f"robust_{key}")), _largest(_card(f"open_loop_{key}")), _as_a_body(_card(f"robust_{key}")),
        _as_a_body_pushes(_card(f"robust_{key}"), path), _as_a_body(_card(f"open_loop_{key}")),
        _as_a_body_pushes(_card(f"open_loop_{key}"), path)))
      for suite, key, n, path in (("shipped", "suite", 45, "default"),
                                  ("held-out", "heldout", 43, ROOT / "scripts" / "heldout_suite.yaml"))),
    ("docs/hand_free.md", lambda: "| {} (open loop: {}) | {}; {} (open loop: {}; {}) |".format(
        _largest(_card("robust_four_way"), FOUR), _largest(_card("open_loop_four_way"), FOUR),
        _as_a_body(_card("robust_four_way")), _as_a_body_pushes(_card("robust_four_way"), "four_way", FOUR),
        _as_a_body(_card("open_loop_four_way")), _as_a_body_pushes(_card("open_loop_four_way"), "four_way", FOUR))),
    ("docs/hand_free.md", lambda: "the open loop survives {} and the robust walker {}; as a body {} ({} of its "
                                  "recoveries cross the legs, up to {:.0f} mm) and {}".format(
        _card("open_loop_four_way")["survived"], _card("robust_four_way")["survived"],
        _as_a_body(_card("open_loop_four_way")), *_crossed(_card("open_loop_four_way"))[:1],
        _crossed(_card("open_loop_four_way"))[3], _as_a_body(_card("robust_four_way")))),
    ("docs/hand_free.md", lambda: "and {} of the held-out suite's 43 (the open loop: {}); but a foot turns".format(
        _card("robust_heldout")["survived"], _card("open_loop_heldout")["survived"])),
    ("docs/hand_free.md", lambda: "and as a body could it survives {} and {}, where the open loop with the full hand, "
                                  "whose legs pass through each other, survives {} and {}".format(
        *(_as_a_body(_card(f"{walker}_{key}")) for walker in ("robust", "open_loop") for key in ("suite", "heldout")))),
    ("docs/hand_free.md", lambda: "meets the bar's count on the shipped suite ({} against {}, though it falls to the "
                                  "0.4 friction, which the open loop survives) and not on the held-out ({} against {}) "
                                  "or the four-way one ({} against {}; {} of its {} falls are sideways pushes".format(
        *(_card(f"{walker}_{key}")["survived"] for key in ("suite", "heldout", "four_way")
          for walker in ("robust", "open_loop")),
        *_sideways_falls(_card("robust_four_way")))),
    ("docs/hand_free.md", lambda: "as a body it survives more than the open loop with the full hand on all three "
                                  "({} against {}, {} against {}, {} against {})".format(
        *(_as_a_body(_card(f"{walker}_{key}")) for key in ("suite", "heldout", "four_way")
          for walker in ("robust", "open_loop")))),
    *(("docs/hand_free.md", lambda suite=suite, key=key, n=n, path=path, directions=directions: (
        "| {} ({}) | {} ({}; {}) | {} | {}; {} ({}; {}) |").format(
        suite, n, _card(f"narrow_{key}")["survived"], _card(f"robust_{key}")["survived"],
        _card(f"open_loop_{key}")["survived"], _largest(_card(f"narrow_{key}"), directions),
        _as_a_body(_card(f"narrow_{key}")), _as_a_body_pushes(_card(f"narrow_{key}"), path, directions),
        _as_a_body(_card(f"robust_{key}")), _as_a_body_pushes(_card(f"robust_{key}"), path, directions)))
      for suite, key, n, path, directions in THREE_SUITES),
    *(("docs/hand_free.md", lambda suite=suite, key=key, n=n, path=path, directions=directions: (
        "| {} ({}) | {} ({}; {}; {}) | {} | {}; {} |").format(
        suite, n, *(_card(f"{walker}_{key}")["survived"] for walker in ("forward", "robust", "narrow", "open_loop")),
        _largest(_card(f"forward_{key}"), directions), _as_a_body(_card(f"forward_{key}")),
        _as_a_body_pushes(_card(f"forward_{key}"), path, directions)))
      for suite, key, n, path, directions in THREE_SUITES),
    ("docs/hand_free.md", lambda: "survives more than `robust.yaml` and `narrow.yaml` ({} and {}), and as a body {} "
                                  "and {}, more than `robust.yaml`'s {} and {} and fewer than `narrow.yaml`'s {} and "
                                  "{}".format(
        *(_card(f"forward_{key}")["survived"] for key in ("heldout", "four_way")),
        *(_as_a_body(_card(f"{walker}_{key}")) for walker in ("forward", "robust", "narrow")
          for key in ("heldout", "four_way")))),
    ("docs/hand_free.md", lambda: "{} against {}, still over the open loop's {}.".format(
        *(_card(f"{walker}_suite")["survived"] for walker in ("forward", "robust", "open_loop")))),
    ("docs/hand_free.md", lambda: "Its gain on forward pushes is one a suite: {} of the held-out suite's {} and {} of "
                                  "the four-way suite's {} (`robust.yaml` {} and {}, `narrow.yaml`, never searched "
                                  "with one, {} and {})".format(
        *_forward_pushes(_card("forward_heldout")), *_forward_pushes(_card("forward_four_way")),
        *(_forward_pushes(_card(f"{walker}_{key}"))[0] for walker in ("robust", "narrow")
          for key in ("heldout", "four_way")))),
    ("docs/hand_free.md", lambda: "`forward.yaml` stays short of the open loop's {} and {}, and most of its falls "
                                  "there are sideways ({} of {} and {} of {})".format(
        _card("open_loop_heldout")["survived"], _card("open_loop_four_way")["survived"],
        *_sideways_falls(_card("forward_heldout")), *_sideways_falls(_card("forward_four_way")))),
    ("docs/hand_free.md", lambda: "searched again with forward pushes (`forward.yaml`) survives {} and {} of the "
                                  "held-out and four-way suites ({} of the shipped one); {} of its {} four-way falls "
                                  "are sideways".format(
        *(_card(f"forward_{key}")["survived"] for key in ("heldout", "four_way", "suite")),
        *_sideways_falls(_card("forward_four_way")))),
    ("CHANGELOG.md", lambda: "it survives {} / {} / {} of the shipped, held-out and four-way suites (robust.yaml "
                             "{} / {} / {}) and {} / {} / {} as a body ({} / {} / {})".format(
        *(_card(f"{walker}_{key}")["survived"] for walker in ("forward", "robust")
          for key in ("suite", "heldout", "four_way")),
        *(_as_a_body(_card(f"{walker}_{key}")) for walker in ("forward", "robust")
          for key in ("suite", "heldout", "four_way")))),
    ("README.md", lambda: "Searched again with forward pushes (`scripts/hand_free/forward.yaml`) it survives {} of "
                          "45, {} held-out and {} of the four-way suite's 105 (`robust.yaml`: {}, {}, {}; the open "
                          "loop with the hand: {}, {}, {};".format(
        *(_card(f"{walker}_{key}")["survived"] for walker in ("forward", "robust", "open_loop")
          for key in ("suite", "heldout", "four_way")))),
    ("docs/hand_free.md", lambda: "survives fewer trials than `robust.yaml` on the shipped suite ({} against {}) "
                                  "and the four-way one ({} against {}) and as many on the held-out one ({})".format(
        _card("narrow_suite")["survived"], _card("robust_suite")["survived"], _card("narrow_four_way")["survived"],
        _card("robust_four_way")["survived"],
        _as_many(_card("narrow_heldout")["survived"], _card("robust_heldout")["survived"]))),
    ("docs/hand_free.md", lambda: "it survives {} and {}, {} and {} as a body; searched again with forward pushes "
                                  "(`scripts/hand_free/forward.yaml`) {} and {}, and {} of the four-way suite's 105 "
                                  "(the open loop: {})".format(
        _card("narrow_suite")["survived"], _card("narrow_heldout")["survived"],
        _as_a_body(_card("narrow_suite")), _as_a_body(_card("narrow_heldout")),
        *(_card(f"forward_{key}")["survived"] for key in ("suite", "heldout", "four_way")),
        _card("open_loop_four_way")["survived"])),
    ("docs/hand_free.md", lambda: "the open loop survives {} of its 43 (`docs/results/open_loop_heldout.json`; "
                                  "it falls only to the forward 80 N·s at 70 %)".format(
        _card("open_loop_heldout")["survived"])),
    ("docs/hand_free.md", lambda: "and {} of its {} recoveries pass one leg {:.0f}–{:.0f} mm into the other "
                                  "({} of its {} on the shipped suite, {:.0f}–{:.0f} mm); as a body could, "
                                  "it survives {} and {}".format(
        *_crossed(_card("open_loop_heldout")), *_crossed(_card("open_loop_suite")),
        _as_a_body(_card("open_loop_heldout")), _as_a_body(_card("open_loop_suite")))),
    ("docs/hand_free.md", lambda: "in {} of the shipped suite's {} recoveries a foot turns {:.1f}–{:.0f}°".format(
        *_not_a_body(_card("robust_suite"))[:1], _card("robust_suite")["survived"],
        *_not_a_body(_card("robust_suite"))[1:])),
    ("docs/hand_free.md", lambda: "in {} of the held-out suite's {} a foot turns {:.0f}–{:.0f}°".format(
        *_not_a_body(_card("robust_heldout"))[:1], _card("robust_heldout")["survived"],
        *_not_a_body(_card("robust_heldout"))[1:])),
    ("docs/hand_free.md", lambda: "every push is survived up to {} N·s forward / backward / left on the shipped "
                                  "suite (the goal: 30 / 80 / 45) and {} on the held-out one".format(
        _as_a_body_pushes(_card("robust_suite"), "default"),
        _as_a_body_pushes(_card("robust_heldout"), ROOT / "scripts" / "heldout_suite.yaml"))),
    ("README.md", lambda: "`scripts/hand_free/robust.yaml`) survives {} of 45 ({} as a body),".format(
        _card("robust_suite")["survived"], _as_a_body(_card("robust_suite")))),
    ("README.md", lambda: "every payload and slope, pushes up to {} N·s, and {} of 43".format(
        _largest(_card("robust_suite")), _card("robust_heldout")["survived"])),
    ("README.md", lambda: "On the held-out suite it survives {} of 43 (the open loop with the hand: "
                          "{})".format(_card("simbicon_heldout")["survived"], _card("open_loop_heldout")["survived"])),
    ("README.md", lambda: "and {} of 43 held-out (the open loop with the hand: {})".format(
        _card("robust_heldout")["survived"], _card("open_loop_heldout")["survived"])),
]


def _not_a_body(card):
    """(how many, the least and the most a foot turned (deg)) of the survivors that do not
    count as a body."""
    turns = [t["stance_foot_turn_deg"] for t in card["trials"] if t["survived"] and not _as_body(t)]
    return len(turns), min(turns), max(turns)


def _as_many(a, b):
    """`a` if it is `b`, else what the page would have to say instead."""
    return a if a == b else f"{a} against {b}"


def _sideways_falls(card):
    """(sideways pushes that fell it, all its falls)."""
    falls = [t["trial"] for t in card["trials"] if not t["survived"]]
    return sum(("_left_" in f or "_right_" in f) for f in falls), len(falls)


def _survived_by_trial(card):
    """{trial name: survived} of a scorecard."""
    return {t["trial"]: t["survived"] for t in card["trials"]}


def _trades(card, other):
    """(the trials `card` survives that `other` falls to, the other way), in trial order."""
    ours, theirs = _survived_by_trial(card), _survived_by_trial(other)
    return [n for n in ours if ours[n] and not theirs[n]], [n for n in ours if theirs[n] and not ours[n]]


def _forward_pushes(card):
    """(forward pushes survived, forward pushes tried)."""
    forward = [t["survived"] for t in card["trials"] if "_forward_" in t["trial"]]
    return sum(forward), len(forward)


def _crossed(card):
    """(how many, of how many survivors, the least and the most overlap (mm)) of the
    survivors whose legs pass more than the check allows into each other."""
    from biped_drake.walk_checks import LEG_OVERLAP_M

    survivors = [t for t in card["trials"] if t["survived"]]
    mm = [1000 * t["leg_overlap_m"] for t in survivors if t["leg_overlap_m"] > LEG_OVERLAP_M]
    return len(mm), len(survivors), min(mm), max(mm)


def _as_a_body_pushes(card, suite, directions=("forward", "backward", "left")):
    """`evaluate`'s headline of `suite`'s scorecard `card`, in `directions`, with survival
    read as surviving as a body."""
    from biped_drake import evaluate

    suite = evaluate.load_suite(suite)
    rows = {t["trial"]: t for t in card["trials"]}
    results = [{"ok": True, "row": {**rows[t.name], "survived": _as_body(rows[t.name])}} for t in suite.trials]
    headline = evaluate.headline(suite, results)
    return " / ".join(f"{headline[d]:g}" for d in directions)


def _four_ways(card):
    return "{:g} N·s forward, {:g} backward, {:g} to the left and {:g} to the right".format(
        *(card["largest_impulse_survived_N_s"][d] for d in ("forward", "backward", "left", "right")))


def _largest(card, directions=("forward", "backward", "left")):
    return " / ".join(f"{card['largest_impulse_survived_N_s'][d]:g}" for d in directions)


def _nominal(card, work_unit):
    row = next(r for r in card["trials"] if r["trial"] == "nominal")
    return (row["hat_moment_y_rms"], row["hat_work_J"] / work_unit, row["speed_m_per_s"], row["cost_of_transport"])


def test_the_robust_walkers_falls_are_the_pages():
    """docs/hand_free.md's table lists, for each suite, the falls of the robust walker's
    kept scorecard."""
    page = (DOCS / "hand_free.md").read_text()
    for key, falls, said in (
            ("suite", ["push_left_60Ns_at_50pct", "push_left_80Ns_at_10pct", "push_left_80Ns_at_50pct",
                       "friction_0.4"],
             "| left 60 N·s at 50 % and 80 N·s at both phases; the 0.4 friction |"),
            ("heldout", ["push_forward_60Ns_at_70pct", "push_forward_80Ns_at_30pct", "push_forward_80Ns_at_70pct",
                         "push_left_60Ns_at_30pct", "push_left_80Ns_at_30pct", "push_left_80Ns_at_70pct"],
             "| forward 60 N·s at 70 % and 80 N·s at both phases; left 60 N·s at 30 % and 80 N·s at both |"),
            ("four_way", ["push_forward_60Ns_at_25pct", "push_forward_80Ns_at_25pct", "push_forward_80Ns_at_75pct",
                          "push_left_60Ns_at_0pct", "push_left_60Ns_at_50pct",
                          *(f"push_left_80Ns_at_{p}pct" for p in (0, 25, 50, 75)), "push_right_60Ns_at_50pct",
                          *(f"push_right_80Ns_at_{p}pct" for p in (0, 25, 50, 75)), "friction_0.4"],
             "| forward 60 N·s at 25 % and 80 N·s at 25 and 75 %; left 60 N·s at 0 and 50 % and 80 N·s at all four; "
             "right 60 N·s at 50 % and 80 N·s at all four; the 0.4 friction |")):
        assert [t["trial"] for t in _card(f"robust_{key}")["trials"] if not t["survived"]] == falls
        assert said in page


def test_the_forward_walkers_trades_with_the_robust_one_are_the_pages():
    """docs/hand_free.md's "Searched with forward pushes": the trials forward.yaml survives
    that robust.yaml falls to, and the other way, on each suite; and the orderings it states."""
    page = " ".join((DOCS / "hand_free.md").read_text().split())
    for key, saved, lost, said in (
            ("heldout", ["push_forward_60Ns_at_70pct", "push_forward_80Ns_at_70pct"], ["push_forward_60Ns_at_30pct"],
             "on the held-out suite it survives the forward 60 and 80 N·s at 70 % and falls to the forward 60 at 30 %"),
            ("four_way", ["push_forward_60Ns_at_25pct", "push_left_60Ns_at_0pct", "push_right_60Ns_at_50pct",
                          "push_right_80Ns_at_75pct"], ["push_left_45Ns_at_50pct", "push_right_60Ns_at_0pct"],
             "(the forward 60 N·s at 25 %, the left 60 at 0 %, the right 60 at 50 % and 80 at 75 %) and falls to "
             "two that `robust.yaml` survives (the left 45 N·s at 50 %, the right 60 at 0 %)"),
            ("suite", [], ["push_left_45Ns_at_50pct", "push_left_60Ns_at_10pct"],
             "falls to two left pushes that `robust.yaml` survives (45 N·s at 50 %, 60 at 10 %)")):
        assert _trades(_card(f"forward_{key}"), _card(f"robust_{key}")) == (saved, lost), key
        assert said in page
    survived = {(w, k): _card(f"{w}_{k}")["survived"] for w in ("forward", "robust", "narrow", "open_loop")
                for k in ("suite", "heldout", "four_way")}
    for key in ("heldout", "four_way"):  # more than the other two, short of the open loop
        assert survived["robust", key] < survived["forward", key] < survived["open_loop", key]
        assert survived["narrow", key] < survived["forward", key]
        sideways, falls = _sideways_falls(_card(f"forward_{key}"))
        assert sideways > falls / 2  # "most of its falls there are sideways"
    assert survived["open_loop", "suite"] < survived["forward", "suite"] < survived["robust", "suite"]


def test_the_slow_walkers_trades_with_the_speeds_one_are_the_pages():
    """docs/hand_free.md's speeds_slow.yaml paragraph: on the shipped and held-out suites,
    the trials it survives that speeds.yaml falls to and the other way at each speed, the
    held-out counts, and the frictions' fall times it gives."""
    page = " ".join((DOCS / "hand_free.md").read_text().split())
    for speed, key, saved, lost in (("0.9", "suite", ["slope_down_4deg"], ["friction_0.6"]),
                                    ("1.3", "suite", [], ["slope_up_2deg", "friction_0.6"]),
                                    ("0.9", "heldout", [], ["push_forward_80Ns_at_30pct", "slope_down_3deg"]),
                                    ("1.3", "heldout", [], [])):
        assert _trades(_card(f"speeds_slow_{speed}_{key}"), _card(f"speeds_{speed}_{key}")) == (saved, lost), \
            (speed, key)
    for speed in ("0.9", "1.3"):
        fall = {r["trial"]: r["time_to_fall_s"] for r in _card(f"speeds_slow_{speed}_suite")["trials"]}
        assert (fall["friction_0.6"], fall["friction_0.4"]) == (5.28, 2.18), speed
    shipped = [next(r["time_to_fall_s"] for r in _card(f"speeds_{v}_suite")["trials"] if r["trial"] == "friction_0.4")
               for v in ("0.9", "1.3")]
    assert shipped == [5.07, 5.155]
    assert "Of the held-out suite's 43 it survives {} at 0.9 m/s and {} at 1.3 m/s (`speeds.yaml`: {} and {};".format(
        *(_card(f"speeds{w}_{v}_heldout")["survived"] for w in ("_slow", "") for v in ("0.9", "1.3"))) in page
    assert ("fells it at 5.28 s (its two walks are the same until their goals part at 4 s), and the 0.4 friction "
            "at 2.18 s (`speeds.yaml`: 5.07 and 5.155 s); at 0.9 m/s it walks the 4° downhill that fells "
            "`speeds.yaml`, and at 1.3 m/s it falls to the 2° uphill") in page
    assert ("at 0.9 m/s it falls to the forward 80 N·s at 30 % and the 3° downhill, which `speeds.yaml` walks, and "
            "at 1.3 m/s it survives the same trials") in page


def test_the_slow_walkers_hand_table_is_the_pages():
    """docs/hand_free.md's speeds_slow.yaml with the hand, from the kept
    docs/results/speeds_slow_hand_table.csv: its 0.5 m/s walks fall when the page says (and the
    status paragraph, CHANGELOG, README and its header), and each sideways force is within
    0.02 % BW of speeds.yaml's on the page's table with the hand from 0.9 m/s up, within 0.2
    at 0.7, over 2 % at 1× as theirs, the 1× ones quoted beside them."""
    text = (DOCS / "hand_free.md").read_text()
    page = " ".join(text.split())
    rows = {(r["speed_target_m_per_s"], float(r["hat_scale"])): r for r in _csv_rows("speeds_slow_hand_table")}
    speeds = ("0.5", "0.7", "0.9", "1.1", "1.3")
    assert sorted(rows) == sorted((v, scale) for v in speeds for scale in (1.0, 0.5))
    assert "it falls {}, and {} with half the hand, where with no hand it walks the 100 s".format(
        rows["0.5", 1.0]["fell"], rows["0.5", 0.5]["fell"]) in page
    table = text.split("**The hand back on, at a speed.**")[1].split('("walks 100 s"')[0]
    theirs = {}
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 10 and cells[0] in speeds:
            theirs[cells[0], float(cells[1])] = float(cells[7].split(" / ")[1])
    for v in speeds[1:]:
        for scale in (1.0, 0.5):
            assert rows[v, scale]["fell"] == "no"
            close = 0.2 if v == "0.7" else 0.02  # % BW; the page: "to 0.02 % BW, and at 0.7 m/s close"
            assert abs(float(rows[v, scale]["hat_force_y_percent_bw"]) - theirs[v, scale]) <= close, (v, scale)
        assert float(rows[v, 1.0]["hat_force_y_percent_bw"]) > 2.0 and theirs[v, 1.0] > 2.0, v
    fall = rows["0.5", 1.0]["fell"].removeprefix("at ")
    header = (ROOT / "scripts" / "hand_free" / "speeds_slow.yaml").read_text().split("\nplant:")[0]
    for name, quoted in (("status", text.split("\n\n")[1]), ("CHANGELOG", (ROOT / "CHANGELOG.md").read_text()),
                         ("README", (ROOT / "README.md").read_text()), ("header", header.replace("# ", ""))):
        quoted = " ".join(quoted.split())
        assert any(f"0.5 m/s walk falls {at}" in quoted for at in (f"(at {fall})", f"at {fall}", f"({fall})")), name
    assert "at 1× {}, {}, {} and {} % BW at 0.7, 0.9, 1.1 and 1.3 m/s (`speeds.yaml`'s in that table: {}, {}, {} " \
        "and {})".format(*(f"{float(rows[v, 1.0]['hat_force_y_percent_bw']):.3g}" for v in speeds[1:]),
                     *(f"{theirs[v, 1.0]:g}" for v in speeds[1:])) in page


# The speeds walkers' kept scorecards in the order their pages list them: shipped then
# held-out suite, each at 0.9 then 1.3 m/s.
SPEEDS_CARDS = [(v, k) for k in ("suite", "heldout") for v in ("0.9", "1.3")]


def _speeds_cards(walker=""):
    """speeds{walker}'s kept scorecards in SPEEDS_CARDS' order ("": speeds.yaml's)."""
    return [_card(f"speeds{walker}_{v}_{k}") for v, k in SPEEDS_CARDS]


def _csv_rows(name):
    """The rows of docs/results/{name}.csv."""
    import csv

    return list(csv.DictReader((DOCS / "results" / f"{name}.csv").open()))


def test_the_soft_sideways_walkers_trades_with_the_speeds_one_are_the_pages():
    """docs/hand_free.md's speeds_soft_sideways.yaml paragraphs: its survived counts and as a
    body on the shipped and held-out suites against speeds.yaml's, the trials it survives
    that speeds.yaml falls to and the other way at each speed, and without the push's term
    the left pushes it fell to and its counts."""
    page = " ".join((DOCS / "hand_free.md").read_text().split())
    for speed, key, saved, lost in (
            ("0.9", "suite", ["push_left_30Ns_at_50pct"], []),
            ("1.3", "suite", ["push_left_30Ns_at_50pct"], ["slope_up_2deg"]),
            ("0.9", "heldout", ["push_forward_80Ns_at_70pct", "push_backward_60Ns_at_30pct"], []),
            ("1.3", "heldout", ["push_forward_80Ns_at_30pct", "push_forward_80Ns_at_70pct",
                                "push_backward_60Ns_at_70pct"], [])):
        assert _trades(_card(f"speeds_soft_sideways_{speed}_{key}"), _card(f"speeds_{speed}_{key}")) == \
            (saved, lost), (speed, key)
    assert ("It survives every trial that `speeds.yaml` survives but the 2° uphill at 1.3 m/s, and more: the left "
            "30 N·s at 50 % of the shipped suite at both speeds, and of the held-out one at 0.9 m/s the forward 80 "
            "N·s at 70 % and the backward 60 at 30 %, at 1.3 m/s the forward 80 N·s at both phases and the backward "
            "60 at 70 %.") in page
    ours, theirs, without = map(_speeds_cards, ("_soft_sideways", "", "_soft_sideways_no_push"))
    assert ("With no hand it survives {} of the shipped suite's 45 at 0.9 m/s and {} at 1.3 (`speeds.yaml`: {} and {}) "
            "and {} and {} of the held-out suite's 43 ({} and {};").format(
        *(c["survived"] for c in ours[:2]), *(c["survived"] for c in theirs[:2]),
        *(c["survived"] for c in ours[2:]), *(c["survived"] for c in theirs[2:])) in page
    assert ("As a body could it survives {} and {} of the shipped suite and {} and {} of the held-out one "
            "(`speeds.yaml`: {}, {}, {} and {}):").format(*map(_as_a_body, ours), *map(_as_a_body, theirs)) in page
    assert "Without the push's term it survived {}, {}, {} and {}, as a body {}, {}, {} and {}".format(
        *(c["survived"] for c in without), *map(_as_a_body, without)) in page
    left = {"suite": ["push_left_45Ns_at_10pct", "push_left_60Ns_at_10pct"],
            "heldout": ["push_left_45Ns_at_70pct", "push_left_60Ns_at_70pct"]}
    for (speed, key), card in zip(SPEEDS_CARDS, without):
        falls = _trades(card, _card(f"speeds_{speed}_{key}"))[1]
        assert set(left[key]) <= set(falls), (speed, key)
        assert all(_survived_by_trial(c)[t] for c in (_card(f"speeds_soft_sideways_{speed}_{key}"),
                                                      _card(f"speeds_{speed}_{key}")) for t in left[key])
    assert ("So softened, it fell to left pushes that `speeds.yaml` survives (the 45 and 60 N·s at 10 % of the shipped "
            "suite and at 70 % of the held-out one, at both speeds)") in page


def _hand_table_row(r):
    """A row of a kept hand_scale_table CSV as the page's tables with the hand print it."""
    def g(x):
        return f"{float(x):.3g}"

    hand = float(r["hat_scale"]) > 0
    return "| {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
        r["speed_target_m_per_s"], g(r["hat_scale"]), r["checks_failed"].replace("<=", "≤").replace(">=", "≥"),
        g(r["speed_m_per_s"]), round(float(r["cadence_steps_per_min"])),
        " / ".join(g(r[f"hat_moment_{a}_rms"]) for a in "xyz") if hand else "–",
        f"{g(r['hat_force_x_percent_bw'])} / {g(r['hat_force_y_percent_bw'])}" if hand else "–",
        round(float(r["hat_work_J"])), g(r["cost_of_transport"]))


def test_the_soft_sideways_walkers_hand_table_is_the_pages():
    """docs/hand_free.md's table of speeds_soft_sideways.yaml with the hand: each row of the
    kept docs/results/speeds_soft_sideways_hand_table.csv, as the page prints it, and the
    ranges its sentence gives for the shipped gains."""
    page = (DOCS / "hand_free.md").read_text()
    rows = _csv_rows("speeds_soft_sideways_hand_table")
    assert [(r["speed_target_m_per_s"], float(r["hat_scale"]), r["fell"]) for r in rows] == \
        [(v, scale, "no") for v in ("0.9", "1.1", "1.3") for scale in (1.0, 0.5, 0.0)]

    for r in rows:
        assert _hand_table_row(r) in page
    shipped = [r for r in rows if float(r["hat_scale"]) == 1.0]
    ranges = [(min(float(r[c]) for r in shipped), max(float(r[c]) for r in shipped))
              for c in ("hat_moment_y_rms", "hat_force_x_percent_bw", "hat_force_y_percent_bw")]
    assert "the pitch moment {:.3g}–{:.3g} N·m RMS, the forces {:.2f}–{:.2f} % BW forward and {:.3g}–{:.3g} % " \
        "sideways".format(*ranges[0], *ranges[1], *ranges[2]) in " ".join(page.split())
    assert all(float(r["hat_force_y_percent_bw"]) <= 2.0 and float(r["hat_moment_y_rms"]) <= 20.0 for r in shipped)


def test_the_quick_walkers_hand_table_is_the_pages():
    """docs/hand_free.md's table of speeds_quick.yaml with the hand: each row of the kept
    docs/results/speeds_quick_hand_table.csv as the page prints it, the ranges and speeds its
    sentence gives for the shipped gains, and its walks with no hand: the shuffle's cadences
    and strides at 0.5 and 0.7 m/s, every check passed from 0.9 m/s up; its scorecards, with
    the goal's ramp at 0.12 m/s² and at 0.1, against the soft walker's."""
    page = (DOCS / "hand_free.md").read_text()
    flat = " ".join(page.split())
    rows = _csv_rows("speeds_quick_hand_table")
    speeds = ("0.5", "0.7", "0.9", "1.1", "1.3")
    assert [(r["speed_target_m_per_s"], float(r["hat_scale"]), r["fell"]) for r in rows] == \
        [(v, scale, "no") for v in speeds for scale in (1.0, 0.5, 0.0)]
    for r in rows:
        assert _hand_table_row(r) in page
    shipped = [r for r in rows if float(r["hat_scale"]) == 1.0]
    ranges = [(min(float(r[c]) for r in shipped), max(float(r[c]) for r in shipped))
              for c in ("hat_moment_y_rms", "hat_force_x_percent_bw", "hat_force_y_percent_bw")]
    assert all(float(r["hat_force_y_percent_bw"]) <= 2.0 and float(r["hat_moment_y_rms"]) <= 20.0 for r in shipped)
    off = max(abs(float(r["speed_m_per_s"]) / float(r["speed_target_m_per_s"]) - 1) for r in shipped)
    assert ("its forces and pitch moment are within goal 3's limits at every speed from 0.5 to 1.3 m/s: the pitch "
            "moment {:.3g}–{:.3g} N·m RMS, the forces {:.2f}–{:.2f} % BW forward and {:.3g}–{:.3g} % sideways, each "
            "walk within {:.1f} % of its target").format(*ranges[0], *ranges[1], *ranges[2],
                                                         math.ceil(1000 * off) / 10) in flat
    alone = {r["speed_target_m_per_s"]: r for r in rows if float(r["hat_scale"]) == 0.0}
    assert [alone[v]["checks_failed"] for v in speeds] == ["mean stride >= 0.6 m"] * 2 + ["none"] * 3
    assert "with no hand it steps {} and {} times a minute, strides of {:.3f} and {:.3f} m".format(
        *(round(float(alone[v]["cadence_steps_per_min"])) for v in ("0.5", "0.7")),
        *(float(alone[v]["stride_m"]) for v in ("0.5", "0.7"))) in flat
    span = "{:.3g}–{:.3g} %".format(*ranges[2])
    strides = "{:.3f} and {:.3f} m".format(*(float(alone[v]["stride_m"]) for v in ("0.5", "0.7")))
    header = " ".join((ROOT / "scripts" / "hand_free" / "speeds_quick.yaml").read_text().split("\nplant:")[0]
                      .replace("# ", "").split())
    for name, text in (("status", page.split("\n\n")[1]), ("README", (ROOT / "README.md").read_text()),
                       ("CHANGELOG", (ROOT / "CHANGELOG.md").read_text())):
        text = " ".join(text.split())
        assert span in text and strides in text, name
    assert "{}, {}, {}, {} and {} % BW RMS".format(
        *(f"{float(r['hat_force_y_percent_bw']):.3g}" for r in shipped)) in header
    assert all(float(r["hat_force_x_percent_bw"]) <= 2.0 for r in shipped)
    cadences = "{} and {}".format(*(round(float(alone[v]["cadence_steps_per_min"])) for v in ("0.5", "0.7")))
    not_done = flat.split("## Not done yet")[1]
    for name, text in (("header", header), ("CHANGELOG", " ".join((ROOT / "CHANGELOG.md").read_text().split())),
                       ("Not done yet", not_done)):
        assert f"{cadences} steps/min of {strides}" in text, name
    ours, soft = _speeds_cards("_quick"), _speeds_cards("_soft_sideways")
    assert ("With no hand it survives {} of the shipped suite's 45 at 0.9 m/s and {} at 1.3 and {} and {} of the "
            "held-out suite's 43 (the soft walker: {}, {}, {} and {};").format(
        *(c["survived"] for c in ours), *(c["survived"] for c in soft)) in flat
    assert "as a body {}, {}, {} and {} ({}, {}, {} and {})".format(*map(_as_a_body, ours), *map(_as_a_body, soft)) \
        in flat
    counts = ("{} and {} of the shipped suite", "{} and {} of the held-out", "(the soft walker: {}, {}, {} and {})")
    for name, text in (("header", header), ("CHANGELOG", " ".join((ROOT / "CHANGELOG.md").read_text().split()))):
        assert counts[0].format(*(c["survived"] for c in ours[:2])) in text, name
        assert counts[1].format(*(c["survived"] for c in ours[2:])) in text, name
        assert counts[2].format(*(c["survived"] for c in soft)) in text, name
        assert "{}, {}, {} and {} ({}, {}, {} and {})".format(*map(_as_a_body, ours), *map(_as_a_body, soft)) in text, \
            name
    for speed, key, saved, lost in (
            ("0.9", "suite", ["payload_20kg"], ["push_left_45Ns_at_10pct"]),
            ("1.3", "suite", ["friction_0.4"], ["push_forward_80Ns_at_50pct", "push_left_45Ns_at_10pct"]),
            ("0.9", "heldout", [], ["push_left_60Ns_at_70pct"]),
            ("1.3", "heldout", ["push_backward_60Ns_at_30pct"], ["push_left_60Ns_at_70pct", "slope_up_1deg"])):
        assert _trades(_card(f"speeds_quick_{speed}_{key}"), _card(f"speeds_soft_sideways_{speed}_{key}")) == \
            (saved, lost), (speed, key)
    friction = [t for t in _card("speeds_quick_1.3_suite")["trials"] if t["trial"] == "friction_0.4"]
    assert _as_body(friction[0]) and not any(_survived_by_trial(_card(f"speeds{w}_{v}_suite"))["friction_0.4"]
                                             for w in ("", "_soft_sideways") for v in ("0.9", "1.3"))
    ramp = [_card(f"speeds_quick_ramp_0.1_{v}_{k}") for v, k in SPEEDS_CARDS]
    assert ("With the goal's ramp at 0.1 m/s² it survived {}, {}, {} and {}, as a body {}, {}, {} and {}").format(
        *(c["survived"] for c in ramp), *map(_as_a_body, ramp)) in flat
    costs = [_as_a_body(r) - _as_a_body(o) for r, o in zip(ramp[1::2], ours[1::2])]
    lost = [r["survived"] - o["survived"] for r, o in zip(ramp[2:], ours[2:])]
    assert ("the quicker ramp costs it {} and {} of its recoveries at 1.3 m/s as a body, below the soft walker's "
            "there, and {} and {} of the held-out suite's trials").format(*costs, *lost) in flat
    assert all(_as_a_body(o) < _as_a_body(t) for o, t in zip(ours[1::2], soft[1::2]))


def test_the_sideways_gains_table_at_05_is_the_pages():
    """docs/hand_free.md's table of speeds.yaml at 0.5 m/s with every gait's sideways gains
    times f: each f's sideways force and hand's work with the shipped hand and its fall with
    no hand, from the kept docs/results/speeds_sideways_gains_0.5.csv."""
    page = (DOCS / "hand_free.md").read_text()
    rows = {(r["lateral_gain_scale"], float(r["hat_scale"])): r for r in _csv_rows("speeds_sideways_gains_0.5")}
    assert sorted(rows) == sorted((f, s) for f in ("0.6", "0.3", "0") for s in (1.0, 0.0))
    for f in ("0.6", "0.3", "0"):
        hand, alone = rows[f, 1.0], rows[f, 0.0]
        assert hand["fell"] == "no" and alone["fell"].startswith("at ")
        assert "| {} | {:.3g}, {} | falls {} |".format(f, float(hand["hat_force_y_percent_bw"]),
                                                      round(float(hand["hat_work_J"])), alone["fell"]) in page


def test_the_soft_sideways_walkers_figures_elsewhere_are_its_kept_ones():
    """The status paragraph, the README, the CHANGELOG and the walker's header quote
    speeds_soft_sideways.yaml's kept figures: the shipped hand's sideways range, the survived
    and as-a-body counts against speeds.yaml's; and the band the pages give is
    simbicon.yaml's."""
    from biped_drake.controllers import simbicon

    rows = _csv_rows("speeds_soft_sideways_hand_table")
    sideways = sorted(float(r["hat_force_y_percent_bw"]) for r in rows if float(r["hat_scale"]) == 1.0)
    span = f"{sideways[0]:.3g}–{sideways[-1]:.3g} %"
    ours, theirs = _speeds_cards("_soft_sideways"), _speeds_cards()
    survived = "{}, {}, {} and {}".format(*(c["survived"] for c in theirs))
    bodies = "{}, {}, {} and {}".format(*map(_as_a_body, ours)), "{}, {}, {} and {}".format(*map(_as_a_body, theirs))
    header = (ROOT / "scripts" / "hand_free" / "speeds_soft_sideways.yaml").read_text().split("\nplant:")[0]
    texts = {name: " ".join(text.replace("# ", "").split()) for name, text in (
        ("status", (DOCS / "hand_free.md").read_text().split("\n\n")[1]), ("README", (ROOT / "README.md").read_text()),
        ("CHANGELOG", (ROOT / "CHANGELOG.md").read_text()), ("header", header))}
    for name, text in texts.items():
        assert f"{ours[0]['survived']} and {ours[1]['survived']} of the shipped suite" in text, name
        assert survived in text and bodies[0] in text and bodies[1] in text, name
    for name in ("status", "README", "CHANGELOG"):
        assert span in texts[name], name
    assert "{:.3g}, {:.3g} and {:.3g} % BW RMS".format(
        *(float(r["hat_force_y_percent_bw"]) for r in rows if float(r["hat_scale"]) == 1.0)) in texts["header"]
    band = simbicon.load_params({}).lateral_push_band
    assert f"±{band:g} m/s" in texts["header"]
    assert f"beyond ±{band:g} m/s (`lateral_push_band`; `simbicon.beyond_band`)" in \
        " ".join((DOCS / "hand_free.md").read_text().split())


def test_which_walkers_fall_to_the_0_4_friction_is_the_pages():
    """docs/hand_free.md's "Slippery ground": of the kept shipped-suite scorecards, the three
    robust walkers and the speeds walker on 8 cm meshes fall to the 0.4 friction, and the
    open loop, simbicon.yaml and the speeds walker at 0.9 m/s on 4 cm meshes survive it."""
    page = " ".join((DOCS / "hand_free.md").read_text().split())
    assert ("The three robust walkers (`robust.yaml`, `narrow.yaml` and `forward.yaml`) fall to the shipped suite's "
            "0.4 friction, which the open loop with the full hand survives, as do `simbicon.yaml` and the speeds "
            "walker at 0.9 m/s on 4 cm meshes (on the default 8 cm meshes the speeds walker falls to it, at 0.9 and "
            "at 1.3 m/s)") in page
    walks = {card: _survived_by_trial(_card(f"{card}_suite"))["friction_0.4"]
             for card in ("robust", "narrow", "forward", "open_loop", "simbicon", "speeds_0.9_mesh4", "speeds_0.9",
                          "speeds_1.3")}
    assert walks == {"robust": False, "narrow": False, "forward": False, "open_loop": True, "simbicon": True,
                     "speeds_0.9_mesh4": True, "speeds_0.9": False, "speeds_1.3": False}


def test_the_pages_quote_the_kept_scorecards():
    """The scorecard figures the README, evaluate.md and shipped_controllers.md quote are
    those of the kept `evaluate` runs, which are scorecards of today's format."""
    from biped_drake import evaluate

    for name in SCORECARDS:
        card = _card(name)
        assert set(card["trials"][0]) <= {"trial", "ok", *evaluate.CSV_FIELDS}, name
    balance = _card("balance_suite")
    assert [r["trial"] for r in balance["trials"] if not r["survived"]] == ["push_left_80Ns_at_50pct"]
    assert sorted(r["trial"] for r in _card("balance_heldout")["trials"] if not r["survived"]) == [
        "push_left_60Ns_at_70pct", "push_left_80Ns_at_70pct"]
    assert _card("linear_policy_heldout")["survived"] == len(_card("linear_policy_heldout")["trials"]) == 43
    policy = _card("linear_policy_suite")
    assert [r["trial"] for r in policy["trials"] if not r["survived"]] == ["payload_20kg"]
    assert policy["largest_impulse_survived_N_s"] == policy["largest_impulse_tried_N_s"]
    missing = []
    for page, quote in SCORECARD_QUOTES:
        text = " ".join((ROOT / page).read_text().split())
        if quote() not in text:
            missing.append(f"{page}: {quote()!r}")
    assert not missing, "\n".join(missing)
