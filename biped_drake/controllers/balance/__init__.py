"""A balance controller that acts only through the paper's actuators.

The recipe is SIMBICON's (Yin, Loken & van de Panne 2007, "SIMBICON: simple biped
locomotion control", ACM Trans. Graph. 26(3)): the torso's world-frame orientation is
servoed through the stance hip, and the swing hip places the foot from the centre of
mass's state, with stance and swing switching at the feet's contact events. Laterally
the target is Hof's extrapolated centre of mass ξ = y + v/ω0 (Hof, Gazendam & Sinke
2005, J Biomech 38:1-8; Hof 2008, Hum Mov Sci 27:112-125), the capture point of the
linear inverted pendulum. Why this recipe: the model's timing belongs to the schedule
(a 1.85 s cycle the gait entrains to), so what is left to feedback is posture and
where the feet land, which is what SIMBICON's two rules do, each through one joint (and,
sagittally, the stance ankle's push and brake); a capture-point stepper (Pratt et al.
2006) would also choose the step time, which the schedule fixes, and Hof's law is
SIMBICON's lateral rule with its velocity gain taken from the pendulum (1/ω0) instead
of tuned.

Nothing but the actuators of section 2.1 acts: every rule is a shift of a joint's
set-point θ_ref at the base pattern's stiffness K, and `control.equilibrium_point_moments`
turns (θ_ref, K) into the flexor and extensor moments, so each joint gets
M_f - M_e + K(θ_ref - θ) - Bω with B = 2ζ√(K·J0), as from any other activation:

- **Base pattern**: the equilibrium-point design of `design.py` with `hip_push: false`
  (every block a set-point; the servo cannot act through the push block, whose K is
  16 N·m/rad), played on the schedule's clock; or the scenario's own schedule
  (`base_pattern: feedforward`).
- **Torso servo** (stance hips): from the HAT's orientation error e (the rotation vector
  of R_WH·R_WRefᵀ, world, the error the HAT controller acts on) and its angular
  velocity ω, a moment m = -(kp·e + kd·ω + ∫ki·e) on the pelvis, shared between the legs
  by `stance_weights` and turned into each stance leg's three hip moments through the
  hip joints' axes (`hip_moments_for`); each is a set-point shift τ/K. SIMBICON's other
  stance terms (cancelling the swing hip's reaction, a torque-only stance hip that
  `follow`s its own angle, gravity compensation) are there too, off by default.
- **Push-off** (stance ankle): the set-point moved toward plantarflexion in terminal
  stance, less when the walk is faster than `speed_target`. It is what lets the stance
  hip push less, and the hip's push is what pitches the trunk back.
- **Ankle brake** (stance ankle): before the push-off, a walk faster than `speed_target`
  moves the set-point toward plantarflexion too, which moves the centre of pressure
  toward the toes and slows the body vaulting over the foot, and a slower one toward
  dorsiflexion, the centre of pressure toward the heel: the ankle strategy (Horak
  & Nashner 1986, J Neurophysiol 55:1369-1381) that people use, with foot placement,
  against pushes on the pelvis while walking (Vlutters, van Asseldonk & van der Kooij
  2016, J Exp Biol 219:1514-1523). It acts once the walk has settled (`brake_after_strikes`).
- **Foot placement** (swing hip): sagittally the swing hip flexes less when the walk is
  fast (the cadence is the schedule's, so a shorter step is a slower walk); laterally
  the swing hip adduction points the leg at `lateral_foot_target`, which puts both feet
  near one line; the walk's contact lets the legs pass through each other, and with
  `foot_clearance` set each foot's target is kept that far outward of the other's ankle
  (`feet_apart`).

The parameters live in the scenario (`controller: {factory: balance, params: {...}}`);
their defaults, with the measurements behind them, in `balance.yaml`. The package reads
as the controller does: `params` (the typed params and their checks), `laws` (every rule
as a pure function) and `system` (the LeafSystem that applies them).
"""

from biped_drake.controllers.balance.laws import *  # noqa: F401,F403 - the rules, as the tests and users name them
from biped_drake.controllers.balance.params import BalanceParams, load_params  # noqa: F401
from biped_drake.controllers.balance.system import BalanceController, make  # noqa: F401
