"""Stride-length control through the paper's terminal-stance hip-extensor level.

Skelly & Chizeck's Figures 6 and 7 vary one block of the pattern, the hip extensor over
33-50 % of each leg's own cycle (the paper's asterisk; the push, 165 N·m in the shipped
pattern), and the stride follows it: the open-loop sweep on the defaults (docs/model.md, "Sweep
results") walked from 95 to 225 N·m and measured mean strides of 1.164, 1.257, 1.316,
1.393 and 1.482 m at 125, 145, 165, 185 and 205 N·m, a slope of 0.0039 m per N·m.

This controller closes that loop. Once per gait cycle, at the right heel strike, it takes
the right foot's stride just ended, s_k (m), and the target r_k = `target_at(t)` (m), and
sets one level for both legs' push blocks:

    level_ff(r) = level_0 + (r − stride_0) / slope        the sweep's line (feed-forward)
    e_k         = r_{k−1} − s_k                           m: s_k answers the level set for r_{k−1}
    ê_k         = minmod(e_k, e_{k−1}), 0 for a split cycle   `law_error`
    Σ_k         = Σ_{k−1} + ê_k                           summed only up to a level limit
    level_k     = clip(level_ff(r_k) + kp·ê_k + ki·Σ_k, lo, hi)

`pi_update` is the last two lines; minmod(a, b) is the smaller of a and b if they have the
same sign, else 0. The level acts on the right push at 33-50 % and the left push at
83-100 % of the cycle that the strike begins, and the stride that the next right strike
ends is the first to show it. To the law the walker is then a one-cycle delay with the
sweep's gain g = slope, s_{k+1} ≈ s_ol + g·(level_k − level_0) + d_k, and with ê = e the
loop's characteristic polynomial is z² + (a + b − 1)·z − a with a = g·kp, b = g·ki:

- kp = 0 puts the roots at 0 and 1 − b: a model error (the feed-forward line's, or a
  persistent disturbance's, such as a payload or a slope) shrinks by 1 − b per cycle, and
  b = 1 is deadbeat. Any kp > 0 adds a root at negative z (an alternation from cycle to
  cycle) and moves the other one toward 1, so on this plant it only slows the loop.
- minmod passes a persistent error from its second cycle on, and while it shrinks (e_k
  smaller than e_{k−1}, same sign) it passes e_k in full: a model error waits one cycle,
  then shrinks by 1 − b as above.
- A push is not a model error. The walker recovers from one by itself, and whatever the
  level: after 45 N·s backward at 50 % of a cycle the open-loop walk took pieces of 0.56
  and 0.05 m, then 0.92 m, then its 1.35 m strides; with the level at 202 N·m instead of
  165 the third was about the same, 0.94 m. The law without minmod summed those errors (0.68 m,
  0.26 m: the level went to 225 N·m), the next strides overshot to 1.59 m, and 9 cycles
  passed before one was back within ±3 % of 1.20 m. With minmod a single far cycle (a push
  that splits no cycle: 0.65 m against 1.20 m after 60 N·s back at 10 %) is summed not at
  all; a split cycle is summed not at all and counts as 0 for the next one's minmod.

The defaults (`StrideParams`) are kp = 0 and ki = 150 N·m/m (b = 0.59): a model error of
10 % is passed from its second cycle and within 3 % at its fourth. Without minmod the law
had b <= 0.4, to keep the cycle after a push within ±3 % (b times the push cycle's error
comes back); minmod sums no one-cycle error, and b stays below 1 (no alternation, which
minmod would stop summing) for a local slope up to 1.7 times the line's (the sweep's
ranged 0.0030-0.0047 m/(N·m)). The feed-forward line alone is within 1 % of every default
target on the shipped scenario, so there the loop trims; with a 10 kg backpack the line
misses by 2.5-7 %, and the loop closes that gap. docs/shipped_controllers.md gives the measured tracking.
kp stays in the law for patterns whose stride carries over from cycle to cycle (a plant
pole that a PI zero cancels).

The output is the feed-forward activation (`feedforward_activation`, the schedule's) with
the push block's level replaced by the controller's, in that block only: everything else
passes through unchanged.

Split cycles: a strike is counted from the GaitPhaseEstimator's `heel_strikes` rising, and
the estimator counts strikes by force thresholds, so a toe scuff or a foot that lifts and
touches again just after toe-off counts as one (a step of the level from 135 to 199 N·m
did the latter), and a large push makes the feet take short pieces of steps. A measured
stride shorter than `min_stride` (0.5 m) or a cycle shorter than `min_cycle_time` (1 s) is
not a cycle: it is carried to the next strike and summed with it (`complete_cycle`), and
the strike that completes no cycle sets the level by `split_level`:

- a piece that took a cycle's time for less than a stride (the walker slowed down) raises
  the level to at least `recovery_level` (165 N·m, the open-loop level) until the cycle
  completes. After 60 N·s backward at 50 % of a cycle, the level over those pieces decided
  whether the walker walked on forward or took up a stable backward walk (−0.6 m strides,
  at the schedule's period): at 110, 134 (the line's for 1.20 m) or 150 N·m it walked
  backward, at 165, 199 or 225 N·m forward. A piece soon after a strike (a scuff) leaves
  the level as it is.
- a piece more than `backward_stride` (0.2 m) back is a step backward: the level goes to
  the top of the range, and the carry starts again. Walking backward at 134 N·m after
  that push, the walker took up forward walking again within four strikes at 225 N·m, and
  not at 95 N·m.

The estimator's first strike has no stride before it and leaves the level as it is.

The package reads as the controller does: `params` (the typed params and their checks),
`laws` (every rule as a pure function) and `system` (the LeafSystem that applies them).
"""

from biped_drake.controllers.stride.laws import (complete_cycle, feedforward_level, law_error, modulate, pi_update,
                                                 push_active, push_indices, push_rows, split_level, target_at)
from biped_drake.controllers.stride.params import (DEFAULT_TARGETS, OPEN_LOOP_LEVEL, OPEN_LOOP_STRIDE, PUSH_BLOCK,
                                                   PUSH_DOF, PUSH_OUTPUTS, STRIDE_PER_LEVEL, WALKABLE_LEVELS,
                                                   StrideParams, stride_params)
from biped_drake.controllers.stride.system import StrideController, make

__all__ = ["DEFAULT_TARGETS", "OPEN_LOOP_LEVEL", "OPEN_LOOP_STRIDE", "PUSH_BLOCK", "PUSH_DOF", "PUSH_OUTPUTS",
           "STRIDE_PER_LEVEL", "WALKABLE_LEVELS", "StrideController", "StrideParams", "complete_cycle",
           "feedforward_level", "law_error", "make", "modulate", "pi_update", "push_active", "push_indices",
           "push_rows", "split_level", "stride_params", "target_at"]
