"""`biped-drake compare DIR [DIR ...]`: several `evaluate` scorecards side by side on one
page, each column a scorecard (a controller, or a setting of one): the headline per push
direction, the trials survived, and each trial's row per scorecard."""

import csv
import html
import io
import json
from pathlib import Path

from biped_drake import scorecard_metrics
from biped_drake.config import ConfigError

# The columns each trial shows per scorecard.
TRIAL_METRICS = ("survived", "time_to_fall_s", "stride_mean_m", "speed_m_per_s", "hat_moment_y_rms",
                 "cost_of_transport")


def load_scorecard(folder):
    """The scorecard.json of an `evaluate` output folder, with its folder's name."""
    path = Path(folder) / "scorecard.json"
    if not path.is_file():
        raise ConfigError(f"{folder} holds no scorecard.json (an `evaluate` output folder has one)")
    try:
        card = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise ConfigError(f"cannot read {path}: {e}") from None
    if not (isinstance(card, dict) and isinstance(card.get("trials"), list)
            and isinstance(card.get("largest_impulse_survived_N_s"), dict)):
        raise ConfigError(f"{path} is not a scorecard (no trials or headline)")
    return {**card, "name": Path(folder).name or str(folder)}


def check_names(cards):
    names = [c["name"] for c in cards]
    if len(set(names)) != len(names):
        raise ConfigError(f"two scorecards share a folder name ({', '.join(names)}): compare folders of other names")


def _metric(name):
    return next(m for m in scorecard_metrics.METRICS if m.name == name)


def _cell(row, name):
    if row is None:
        return "", "absent"
    if not row.get("ok", True):
        return "crashed", "fell"
    value = row.get(name)
    if name == "survived":
        return ("survived" if value else "fell"), ("survived" if value else "fell")
    return scorecard_metrics.format_value(value), ""


def compare_table(cards):
    """(header, rows): one row per trial of any scorecard, the TRIAL_METRICS per scorecard."""
    trials = list(dict.fromkeys(row["trial"] for card in cards for row in card["trials"]))
    by_trial = [{row["trial"]: row for row in card["trials"]} for card in cards]
    header = ["trial"] + [f"{card['name']}: {_label(name)}" for card in cards for name in TRIAL_METRICS]
    rows = [[trial] + [_cell(rows.get(trial), name)[0] for rows in by_trial for name in TRIAL_METRICS]
            for trial in trials]
    return header, rows


def _label(name):
    m = _metric(name)
    return f"{m.label} ({m.unit})" if m.unit else m.label


def compare_csv(cards):
    header, rows = compare_table(cards)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return buffer.getvalue()


def compare_html(cards):
    """A self-contained page: the headline per direction, survival counts, every trial."""
    e = html.escape
    directions = list(dict.fromkeys(d for c in cards for d in c["largest_impulse_survived_N_s"]))
    heads = "".join(f"<th>{e(c['name'])}</th>" for c in cards)
    headline = "".join(
        f"<tr><td>{e(d)}</td>" + "".join(
            f"<td>{c['largest_impulse_survived_N_s'].get(d, 0):.3g}"
            + (" (all tried)" if c['largest_impulse_survived_N_s'].get(d, 0) > 0
               and c['largest_impulse_survived_N_s'].get(d, 0) >= c.get('largest_impulse_tried_N_s', {}).get(d, 0)
               else "") + "</td>" for c in cards) + "</tr>" for d in directions)
    survived = "".join(f"<td>{c['survived']} of {len(c['trials'])}</td>" for c in cards)
    by_trial = [{row["trial"]: row for row in card["trials"]} for card in cards]
    trials = list(dict.fromkeys(row["trial"] for card in cards for row in card["trials"]))
    sub = "".join(f"<th>{e(_label(n))}</th>" for _ in cards for n in TRIAL_METRICS)
    body = ""
    for trial in trials:
        cells = ""
        for rows in by_trial:
            for name in TRIAL_METRICS:
                text, cls = _cell(rows.get(trial), name)
                cells += f"<td class='{cls}'>{e(text)}</td>"
        body += f"<tr><td>{e(trial)}</td>{cells}</tr>"
    style = "td.survived{background:#d7f2d7}td.fell{background:#f6d3d3}td,th{padding:2px 6px}"
    groups = "".join(f"<th colspan='{len(TRIAL_METRICS)}'>{e(c['name'])} ({e(c.get('controller', ''))})</th>"
                     for c in cards)
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>biped-drake compare</title>"
            f"<style>{style}</style></head><body><h1>Scorecards side by side</h1>"
            f"<h2>Largest push impulse survived at every phase tried (N·s)</h2><table border='1'>"
            f"<tr><th>direction</th>{heads}</tr>{headline}<tr><td>trials survived</td>{survived}</tr></table>"
            f"<h2>Trials</h2><table border='1'><tr><th></th>{groups}</tr><tr><th>trial</th>{sub}</tr>{body}"
            "</table></body></html>")


def write_comparison(cards, folder):
    folder = Path(folder)
    (folder / "compare.csv").write_text(compare_csv(cards))
    (folder / "index.html").write_text(compare_html(cards))
