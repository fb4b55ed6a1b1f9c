"""A (1+1) random search over the balance controller's gains for robustness.

    python scripts/balance_search.py [--seed 1] [--start PARAMS.json] [--iterations 100]
                                     [--robust-weight 2] [--workers 2] [--out out/balance_search.jsonl]

Each candidate is scored on trials of the shipped evaluation suite (`TRIALS`, 15 s each)
with the walking bars (`walk_checks.WALKING_BARS`) as constraints, measured on a 30 s nominal walk:

    score = Σ over survived trials of its weight (payloads and slopes `--robust-weight`,
            pushes 1) − 5 · Σ over bars of how far the nominal walk misses it (in units of
            the bar)

A candidate moves one to three of `KEYS` from the best so far by a factor exp(N(0, 0.35));
one that scores at least as well becomes the best. A candidate whose nominal walk falls
has no score and never becomes the best; a trial that crashes counts as a fall and is
named in its line. Every candidate is a line appended to the output (JSON: params,
score, survived and crashed trials, the bars as fractions of their limits), so a search
can be read or plotted, and continued from a line's params (`--start`, with another
seed). Runs are deterministic, so a seed and a start give the same search.

The shipped defaults in `controllers/balance/balance.yaml` came from two runs of this search's
first version (the same trials, steps and score, before the lateral placement measured
the hip's height above a slope): seed 1 from the earlier defaults with every trial
weighted 1 (26 candidates), then seed 2 from its best with a robust weight of 2 (82
candidates; docs/shipped_controllers.md, "The balance controller"). Those runs cannot be replayed from the
shipped defaults, which are now their result. A trial's survival changes with a change
of 1 % in a gain, so a score is a point's, not its neighbourhood's: check a result on
the whole suite and on trials the search did not see.
"""

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

from biped_drake import batch, evaluate, load_scenario, run, walk_checks
from biped_drake.config import ConfigError, dump_scenario, load_scenario_text
from biped_drake.controllers import balance

TRIALS = ("payload_10kg", "payload_20kg", "slope_up_2deg", "slope_down_2deg", "slope_up_4deg", "slope_down_4deg",
          "push_forward_30Ns_at_10pct", "push_forward_30Ns_at_50pct", "push_forward_45Ns_at_10pct",
          "push_forward_45Ns_at_50pct", "push_backward_60Ns_at_10pct", "push_backward_60Ns_at_50pct",
          "push_backward_80Ns_at_10pct", "push_backward_80Ns_at_50pct", "push_left_60Ns_at_10pct",
          "push_left_60Ns_at_50pct")
KEYS = ("pitch_kp", "pitch_kd", "pitch_p_limit", "roll_kd", "push_off", "push_kv", "push_max", "sagittal_kv",
        "step_kv", "step_deadband", "lateral_gain", "max_shift", "speed_target", "ramp_in_percent", "max_adduction")
TRIAL_S, NOMINAL_S = 15.0, 30.0
STEP_SD = 0.35  # of the log of a gain
CONSTRAINT_WEIGHT = 5.0


def bar_fractions(summary):
    """The walking bars (`walk_checks.WALKING_BARS`) as fractions of their edges (<= 1
    meets the bar, `walk_checks.bar_fraction`), from a walk's gait summary."""
    return [walk_checks.bar_fraction(value(summary), low, high) for _, value, low, high in walk_checks.WALKING_BARS]


def trial_job(job):
    """Worker: (trial name, scenario YAML) -> the fall, and the bars for the nominal walk;
    run by `batch.run_jobs`, which returns a crash as an error."""
    name, text = job
    metrics = run.simulate(load_scenario_text(text)).metrics
    out = {"fell": metrics["fell"]}
    if name == "nominal" and not metrics["fell"]:
        out["bars"] = bar_fractions(metrics["gait"]["summary"])
    return out


def score(survived, bars, robust_weight):
    """The search's score from the survived trial names and the nominal walk's bars."""
    gained = sum(robust_weight if n.startswith(("payload", "slope")) else 1.0 for n in survived)
    return gained - CONSTRAINT_WEIGHT * sum(max(b - 1.0, 0.0) for b in bars)


def evaluate_params(params, executor, scenario, suite, trials, robust_weight):
    """{"params", "score", "survived", "crashed", "bars"} of one candidate; its score is
    None if the nominal walk falls (or crashes)."""
    candidate = dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, factory="balance",
                                                                             params=params))
    by_name = {t.name: t for t in suite.trials}
    jobs = [("nominal", dump_scenario(evaluate.trial_scenario(candidate, by_name["nominal"], NOMINAL_S)))]
    jobs += [(n, dump_scenario(evaluate.trial_scenario(candidate, by_name[n], TRIAL_S))) for n in trials]
    results = batch.run_jobs(executor, trial_job, jobs)
    crashed = [n for (n, _), r in zip(jobs, results) if not r["ok"]]
    walked = [n for (n, _), r in zip(jobs, results) if r["ok"] and not r["fell"]]
    if "nominal" not in walked:
        return {"params": params, "score": None, "survived": [], "crashed": crashed, "bars": None}
    bars = results[0]["bars"]
    survived = walked[1:]
    return {"params": params, "score": score(survived, bars, robust_weight), "survived": survived,
            "crashed": crashed, "bars": [round(b, 3) for b in bars]}


def better_or_equal(candidate, best):
    """Whether `candidate` replaces `best`: it walks, and scores at least as well."""
    return candidate["score"] is not None and (best["score"] is None or candidate["score"] >= best["score"])


def mutate(params, rng, defaults):
    """A copy of `params` with one to three KEYS scaled by exp(N(0, STEP_SD)); a key at 0
    starts from a small value."""
    out = dict(params)
    for key in map(str, rng.choice(KEYS, size=rng.integers(1, 4), replace=False)):
        current = out.get(key, defaults[key]) or {"pitch_p_limit": 5.0}.get(key, 0.05)
        out[key] = float(round(current * np.exp(rng.normal(0.0, STEP_SD)), 4))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--start", help="JSON file of controller.params to start from (default: the shipped)")
    parser.add_argument("--iterations", type=int, default=100, help="candidates after the start (default 100)")
    parser.add_argument("--robust-weight", type=float, default=2.0, help="weight of a payload or slope trial")
    parser.add_argument("--trials", help="comma-separated suite trial names (default: TRIALS)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("out/balance_search.jsonl"),
                        help="JSON lines, appended to (default out/balance_search.jsonl)")
    args = parser.parse_args()
    try:
        try:
            start = json.loads(Path(args.start).read_text()) if args.start else {}
        except json.JSONDecodeError as e:
            raise ConfigError(f"--start {args.start}: not JSON ({e})") from None
        balance.load_params(start)
        suite = evaluate.load_suite()
        names = {t.name for t in suite.trials}
        trials = tuple(args.trials.split(",")) if args.trials is not None else TRIALS
        unknown = [n for n in trials if n not in names or n == "nominal"]
        if unknown:
            raise ConfigError(f"--trials: no trial {unknown[0]!r} of the shipped suite to score (nominal always runs)")
        if len(set(trials)) != len(trials):
            raise ConfigError("--trials: a trial named twice")
        if args.iterations < 0:
            raise ConfigError(f"--iterations must be >= 0, got {args.iterations}")
        if not args.robust_weight >= 0:
            raise ConfigError(f"--robust-weight must be >= 0, got {args.robust_weight}")
        if args.workers < 1:
            raise ConfigError(f"--workers must be >= 1, got {args.workers}")
    except (OSError, ConfigError) as e:
        print(f"balance_search: error: {e}", file=sys.stderr)
        return 2
    rng = np.random.default_rng(args.seed)
    defaults = dataclasses.asdict(balance.BalanceParams())
    scenario = load_scenario()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with batch.open_executor(workers=args.workers) as executor, open(args.out, "a") as log:
        best = evaluate_params(start, executor, scenario, suite, trials, args.robust_weight)
        log.write(json.dumps(best) + "\n")
        print(f"start: score {best['score']}, {len(best['survived'])} of {len(trials)} survived", flush=True)
        for i in range(args.iterations):
            candidate = evaluate_params(mutate(best["params"], rng, defaults), executor, scenario, suite, trials,
                                        args.robust_weight)
            log.write(json.dumps(candidate) + "\n")
            log.flush()
            if better_or_equal(candidate, best):
                best = candidate
                print(f"{i + 1}: score {best['score']:.2f}, {len(best['survived'])} survived: "
                      f"{json.dumps(best['params'])}", flush=True)
    print(f"best: score {best['score']}; {json.dumps(best['params'])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
