"""Gait analysis: pure functions over the run's log.

Events come from the vertical foot contact force with hysteresis thresholds (a strike
when it rises above `on_N` after having been below `off_N`), by `gait_phase`'s definitions,
which the GaitPhaseEstimator applies while the walk runs; cycles run from one right heel
strike to the next. Lengths are in m, times in s, angles in degrees.
"""

import numpy as np

from biped_drake.gait_phase import ContactThresholds, contact_update

_THRESHOLDS = ContactThresholds()


def in_contact(force_z, on_N=_THRESHOLDS.on_N, off_N=_THRESHOLDS.off_N):
    """Boolean per sample: the foot is loaded (`gait_phase.contact_update`'s hysteresis;
    the first sample sets the starting state)."""
    thresholds = ContactThresholds(on_N=on_N, off_N=off_N)
    contact = np.zeros(len(force_z), dtype=bool)
    loaded = contact_update(False, force_z[0], thresholds)
    for i, f in enumerate(force_z):
        loaded = contact_update(loaded, f, thresholds)
        contact[i] = loaded
    return contact


def contact_events(force_z, on_N=_THRESHOLDS.on_N, off_N=_THRESHOLDS.off_N):
    """(strikes, offs): sample indices where the foot lands and leaves the ground (where
    `in_contact` rises and falls; never at the first sample)."""
    contact = in_contact(force_z, on_N, off_N).astype(int)
    change = np.diff(contact, prepend=contact[:1])
    return np.flatnonzero(change > 0), np.flatnonzero(change < 0)


def strides(t, strikes, heel_x, skip=0):
    """Per complete cycle of one foot: (start index, end index, cycle time s, stride
    length m), skipping the first `skip` cycles as transient."""
    out = []
    for a, b in zip(strikes[:-1], strikes[1:]):
        out.append((a, b, t[b] - t[a], heel_x[b] - heel_x[a]))
    return out[skip:]


def step_lengths(strikes, heel_x_self, heel_x_other):
    """At each strike of a foot: its heel's distance ahead of the other foot's (m)."""
    return heel_x_self[strikes] - heel_x_other[strikes]


def double_support_percent(right_contact, left_contact):
    return 100.0 * np.mean(right_contact & left_contact)


def rms_per_cycle(signal, cycles):
    """RMS of each column of `signal` over each (start, end) index pair: (n, columns)."""
    return np.array([np.sqrt(np.mean(signal[a:b] ** 2, axis=0)) for a, b in cycles])


def per_cycle_range(angle, cycles):
    """(mean, excursion = max - min) of `angle` over each cycle."""
    return np.array([(np.mean(angle[a:b]), np.ptp(angle[a:b])) for a, b in cycles])


def resample_cycle(signal, a, b, n=101):
    """`signal[a:b+1]` resampled on n points from 0 to 100 % of the cycle."""
    x = np.linspace(0.0, 1.0, b - a + 1)
    return np.interp(np.linspace(0.0, 1.0, n), x, signal[a : b + 1])


def summarize(values):
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return {"mean": None, "sd": None, "count": 0}
    return {"mean": float(values.mean()), "sd": float(values.std()), "count": int(len(values))}


def event_percent(events, cycles):
    """Where in each (start, end) cycle the first of `events` falls, in % of the cycle
    (NaN for a cycle without one): e.g. toe-off, normally near 60-68 %."""
    out = []
    for a, b in cycles:
        inside = events[(events > a) & (events < b)]
        out.append(100.0 * (inside[0] - a) / (b - a) if len(inside) else float("nan"))
    return np.array(out)
