"""`biped-drake optimize`: a controller's (or any scenario's) parameters searched by CMA-ES
(the `cma` package) against an objective over a suite of trials.

- The space (`search_space.py`): the parameters, their bounds and steps.
- The objective (`objective.py`): weighted terms over the scorecard's rows, lower is
  better. Every preset counts the HAT controller's effort, and a space names the HAT's
  gains only if the user puts them there: no preset buys survival with the external hand.
- A generation is one batch on the shared executor (`batch.py`): every candidate's every
  trial is a job. A candidate with a crashed trial scores `objective.CRASH_SCORE` and is
  recorded.
  The same seed gives the same history on any executor: results come back in job order
  and only the main process draws random numbers.
- After every generation the output folder is committed whole (`outputs.OutputFolder`):
  `checkpoint.json` (every candidate's point and score), `history.csv`, `best.yaml`,
  `convergence.png`, `index.html`; at the end, with a held-out suite, `validation/`: the
  start's and the best's scorecards on it, side by side. An interrupted search keeps the last one, and
  `--resume` continues it to the same result as an uninterrupted run: it replays the
  search from its seed, telling CMA-ES the recorded scores (no pickle is ever read).
"""

import csv
import dataclasses as dc
import io
import json
import math
import time
from pathlib import Path

import numpy as np

from biped_drake.batch import run_jobs
from biped_drake.config import ConfigError, dump_scenario
from biped_drake.objective import CRASH_SCORE, Objective, score
from biped_drake.search_space import Space, candidate_scenario, values_of, x_bounds

CHECKPOINT = "checkpoint.json"


def search_inputs(scenario, space: Space, goal, suite, *, seed, popsize, sigma):
    """What a resumed search must share with the one it continues: the scenario's, space's,
    objective's and suite's text and the settings; the design's too where the space has one."""
    parts = [dump_scenario(scenario), repr(space), repr(goal), repr(suite),
             f"seed {seed} popsize {popsize} sigma {sigma}"]
    if space.design is not None:
        parts.append(repr(space.design))
    return "\n---\n".join(parts)


# ---------------------------------------------------------------- the search


@dc.dataclass
class State:
    """A search under way: CMA-ES and what it has done."""

    es: object  # cma.CMAEvolutionStrategy
    random_state: tuple  # numpy's global random state, which CMA-ES draws from
    generation: int  # generations done
    history: list  # one dict per candidate, its normalised point "x" among them
    best: dict  # the best candidate so far: {"score", "values", "generation", "candidate"}
    inputs: str  # the scenario's, space's, objective's and suite's YAML and the search's settings


def new_state(space: Space, *, seed, popsize, sigma, inputs):
    import cma

    lo, hi = x_bounds(space)
    options = {"seed": seed, "verbose": -9, "bounds": [list(lo), list(hi)]}
    if popsize:
        options["popsize"] = popsize
    es = cma.CMAEvolutionStrategy(np.zeros(len(space.parameters)), sigma, options)
    return State(es, np.random.get_state(), 0, [], {"score": math.inf}, inputs)


def _cma(state: State, call):
    """`call()` of CMA-ES, on its random state; an error of its own is one line."""
    np.random.set_state(state.random_state)
    try:
        out = call()
    except (ValueError, ArithmeticError) as e:  # cma's own limits (one bounded parameter and a large sigma, say)
        raise ConfigError(f"CMA-ES cannot go on at generation {state.generation}: {type(e).__name__}: {e}; "
                          "a smaller --sigma may help") from None
    state.random_state = np.random.get_state()
    return out


def _ask(state: State):
    return _cma(state, state.es.ask)


def _tell(state: State, xs, scores):
    _cma(state, lambda: state.es.tell(xs, scores))


def run_generation(state: State, executor, scenario, space: Space, objective: Objective, suite, progress=None):
    """One generation: every candidate's every trial on `executor`, told to CMA-ES; the
    state is updated in place."""
    from biped_drake import evaluate

    xs = _ask(state)
    candidates, jobs = [], []
    for x in xs:
        values = values_of(x, space)
        try:
            base = candidate_scenario(scenario, space, values)
            cjobs = [(t.name, dump_scenario(evaluate.trial_scenario(base, t, suite.duration)), False)
                     for t in suite.trials]
        except ConfigError as e:  # a candidate the scenario's bounds refuse scores as a crash
            candidates.append((values, None, str(e)))
            continue
        candidates.append((values, len(jobs), None))
        jobs += cjobs
    start = time.perf_counter()
    results = run_jobs(executor, evaluate.run_trial, jobs, progress=progress)
    wall = time.perf_counter() - start
    n = len(suite.trials)
    scores = []
    for i, (values, first, error) in enumerate(candidates):
        if first is None:
            rows, value, parts = [], CRASH_SCORE, {}
        else:
            rows = [{"trial": t.name, "ok": r["ok"], **(r["row"] if r["ok"] else {"error": r["error"]})}
                    for t, r in zip(suite.trials, results[first:first + n])]
            value, parts = score(rows, objective, suite.duration)
            error = next((r["error"] for r in rows if not r["ok"]), None)
        scores.append(value)
        entry = {"generation": state.generation, "candidate": i, "score": value, "x": [float(v) for v in xs[i]],
                 **{d.path: v for d, v in zip(space.parameters, values)}, **parts,
                 "survived": sum(bool(r.get("survived")) for r in rows), "trials": n,
                 "wall_s": wall / max(len(candidates), 1), "error": error or ""}
        state.history.append(entry)
        if value < state.best["score"]:
            state.best = {"score": value, "values": values, "generation": state.generation, "candidate": i}
    _tell(state, xs, scores)
    state.generation += 1


def history_csv(history, space: Space):
    names = ["generation", "candidate", "score", *(d.path for d in space.parameters)]
    names += sorted({k for h in history for k in h} - set(names) - {"survived", "trials", "wall_s", "error", "x"})
    names += ["survived", "trials", "wall_s", "error"]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=names, lineterminator="\n")
    writer.writeheader()
    for h in history:
        writer.writerow({k: (f"{v:.9g}" if isinstance(v, float) else v) for k, v in h.items() if k != "x"})
    return buffer.getvalue()


def convergence(history):
    """(generations, best score so far, median score) per generation."""
    generations = sorted({h["generation"] for h in history})
    best, running = [], math.inf
    median = []
    for g in generations:
        scores = [h["score"] for h in history if h["generation"] == g]
        running = min(running, min(scores))
        best.append(running)
        median.append(float(np.median(scores)))
    return generations, best, median


def best_replay(scenario, state: State, space: Space, suite):
    """The Meshcat replay (HTML) of the best candidate's walk of the suite's first trial."""
    from biped_drake import evaluate, run

    trial = evaluate.trial_scenario(best_scenario(state, scenario, space), suite.trials[0], suite.duration)
    return run.simulate(trial, replay=True).replay_html


def write_outputs(state: State, scenario, space: Space, folder: Path, replay_html=None, validated=False):
    """checkpoint.json, history.csv, best.yaml, convergence.png and index.html; at the end of
    a search also best_replay.html (`best_replay`), and index.html links it and, if
    `validated`, validation/index.html (the start's and the best's held-out scorecards)."""
    import html

    from matplotlib.figure import Figure

    folder = Path(folder)
    (folder / CHECKPOINT).write_text(json.dumps({"inputs": state.inputs, "generation": state.generation,
                                                  "best": state.best, "history": state.history}, indent=1))
    (folder / "history.csv").write_text(history_csv(state.history, space))
    (folder / "best.yaml").write_text(dump_scenario(best_scenario(state, scenario, space)))
    generations, best_scores, median = convergence(state.history)
    fig = Figure(figsize=(6, 4))
    ax = fig.subplots()
    ax.plot(generations, best_scores, "o-", label="best so far")
    ax.plot(generations, median, "s--", label="median of the generation")
    ax.set_xlabel("generation")
    ax.set_ylabel("score (lower is better)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(folder / "convergence.png", dpi=100)
    rows = "".join(f"<tr><td>{html.escape(d.path)}</td><td>{d.start:.4g}</td><td>{v:.4g}</td></tr>"
                   for d, v in zip(space.parameters, state.best.get("values", [d.start for d in space.parameters])))
    links = ""
    if replay_html is not None:
        (folder / "best_replay.html").write_text(replay_html)
        links += "<p><a href='best_replay.html'>The best's walk of the suite's first trial (Meshcat replay)</a></p>"
    if validated:
        links += ("<p><a href='validation/index.html'>The start and the best on the held-out suite, side by "
                  "side</a></p>")
    (folder / "index.html").write_text(
        "<!doctype html><html><head><meta charset='utf-8'><title>biped-drake optimize</title></head><body>"
        f"<h1>Search: {state.generation} generations, {len(state.history)} candidates</h1>"
        f"<p>Best score {state.best['score']:.4g} (generation {state.best.get('generation', '-')}, candidate "
        f"{state.best.get('candidate', '-')}); <a href='best.yaml'>best.yaml</a>, "
        f"<a href='history.csv'>history.csv</a>.</p>{links}<img src='convergence.png' alt='convergence'>"
        f"<table border='1'><tr><th>parameter</th><th>start</th><th>best</th></tr>{rows}</table></body></html>")


def best_scenario(state: State, scenario, space: Space):
    """The best candidate's complete scenario (the start's before any generation)."""
    return candidate_scenario(scenario, space, state.best["values"]) if "values" in state.best else scenario


def validate(executor, scenario, state: State, space: Space, suite, progress=None):
    """{"start": (card, results), "best": (card, results)}: the start's and the best
    candidate's scorecards on `suite`, a held-out suite no candidate was scored on."""
    from biped_drake import evaluate

    start = candidate_scenario(scenario, space, [d.start for d in space.parameters])
    out = {}
    for name, s in (("start", start), ("best", best_scenario(state, scenario, space))):
        results = evaluate.evaluate(s, suite, executor, progress=progress)
        out[name] = (evaluate.scorecard(suite, results, f"{s.controller.factory or 'open loop'} ({name})"), results)
    return out


def write_validation(validation, suite, folder: Path):
    """validation/start/ and validation/best/ (each an `evaluate` scorecard folder) and
    validation/index.html, compare.csv: the two side by side."""
    from biped_drake import compare, evaluate

    root = Path(folder) / "validation"
    cards = []
    for name, (card, results) in validation.items():
        (root / name).mkdir(parents=True)
        evaluate.write_scorecard(card, suite, results, root / name)
        cards.append({**card, "name": name})
    compare.write_comparison(cards, root)


def resume(state: State, folder: Path):
    """`state` (new, of this search's seed and settings) brought to where the search whose
    checkpoint is in `folder` stopped: each recorded generation asked again and told its
    recorded scores, which puts CMA-ES exactly where it was."""
    path = Path(folder) / CHECKPOINT
    if not path.is_file():
        raise ConfigError(f"--resume: {folder} holds no checkpoint of a search ({CHECKPOINT})")
    try:
        saved = json.loads(path.read_text())
        inputs, history = saved["inputs"], saved["history"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ConfigError(f"--resume: cannot read {path}: {e}") from None
    if inputs != state.inputs:
        raise ConfigError(f"--resume: {folder} holds a search of another scenario, space, objective, suite or "
                          "settings")
    for generation in range(saved["generation"]):
        mine = [h for h in history if h["generation"] == generation]
        xs = _ask(state)
        if len(mine) != len(xs) or not np.allclose([h["x"] for h in mine], xs, rtol=0, atol=1e-12):
            raise ConfigError(f"--resume: {path} does not replay from its seed (generation {generation})")
        _tell(state, xs, [h["score"] for h in mine])
        state.generation += 1
    state.history, state.best = history, saved["best"]
    if state.best.get("score") is None:
        state.best["score"] = math.inf
    return state
