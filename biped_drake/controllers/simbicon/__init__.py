"""SIMBICON on its own clock: a walker that needs no hand on the HAT.

The recipe is SIMBICON's (Yin, Loken & van de Panne 2007, "SIMBICON: simple biped
locomotion control", ACM Trans. Graph. 26(3)), in 3-D as in Coros, Beaudoin & van de
Panne 2010 ("Generalized biped walking control", ACM Trans. Graph. 29(4)):

- **Its own clock.** A step is a state: one leg stands, the other swings. The swing
  lasts at least `step_time_min` and ends at the swing foot's contact (once it has lifted)
  or at `step_time_max`; the legs then swap (`step_update`). The schedule's 1.85 s cycle
  plays no part: the cadence is the walk's own.
- **Swing leg in the world.** The swing thigh's angle from vertical follows a target
  with SIMBICON's balance feedback θ = θ0 + cd·d + cv·v, where d and v are the centre of
  mass's position over the stance ankle and its velocity along the heading, less
  `speed_reference` (a larger one places the foot less far ahead, and the walk settles
  faster; not at that speed: docs/hand_free.md measures the map); sideways the
  same law, plus a step width (`foot_placement`), and with `lateral_cv_push` a gain on
  the sideways velocity beyond ±`lateral_push_band` (`beyond_band`), a push's and not
  the walk's own sway. The world angles become hip angles through the pelvis's tilt
  (`swing_hip_angles`).
- **Speed.** With `speed_target` set, an integral loop over strides moves the law's
  speed reference until the centre of mass's mean speed over each stride is the goal
  (`speed_loop`, `travel_speed`; each stride's error cut to `speed_error_max` if set, so
  a push that stops the walk does not wind it up), the goal ramping from the start's speed
  (`speed_goal`);
  `gaits` lists the params that differ by speed, interpolated at the goal (`gait_at`),
  since a cadence and stride fit for one speed walk only near it.
- **A line.** With `line_gain` > 0, at each swap the trunk's heading target turns toward
  the start's line by that gain times the centre of mass's sideways offset from it
  (`line_heading`), and the walk steers back as a person does; without it nothing in the
  laws refers to where the walk started, and its sideways position wanders.
- **Trunk through the stance hip.** The HAT's world orientation error is servoed by a
  moment on the pelvis that only the stance hip gives: it takes the swing hip's reaction
  too: its thigh gets M = -(m_trunk + M_swing), and each joint gives M's part along its
  axis (`hip_moment`, `stance_hip_moments`). The lumbar holds the HAT on the pelvis;
  with `trunk_counter_rotation` its axial rotation turns the HAT against the legs, as a
  person's shoulders turn against the pelvis (`trunk_counter_rotation`).
- **Or the leg holds its rotation** (`stance_hip_yaw` leg): an ellipsoid foot holds a
  moment about the vertical only by its torsional friction, and given the servo's yaw it
  spins (the hand-free walkers' did, about 100° a stance). Then the stance hip's rotation
  holds the hip at 0, its flexion and adduction give the servo's pitch and roll
  (`stance_hip_moments_holding_rotation`), and the swing foot's toes steer: the swing hip
  rotates toward the heading target less the pelvis's yaw (`swing_hip_rotation_target`;
  not bounded: a yaw error past the hip's range asks more than it has).
- **Or the thigh gets no twist but the hold's** (`stance_hip_yaw` vertical): as leg, but
  the thigh gets about the world vertical only the hold's moment
  (`stance_hip_moments_holding_vertical`): the rotation axis runs along the thigh, so
  holding the rotation joint's moment leaves a flexed or abducted thigh, about the
  vertical, the part of the pitch and roll moments that its tilted axis takes up, and the
  foot's friction must hold that too.
- **Feet apart** (`foot_clearance`): the swing thigh's sideways target is kept where a
  straight leg would land its ankle that far outward of the stance ankle; the knee's
  flexion in the swing and the hip's rotation are not counted, so it holds at landing.
- **Everything else in joint space**: knees and ankles by PD toward their targets.

Each moment reaches the body only through the paper's actuators (section 2.1): at the
stiffness K = `stiffness` of every joint, `walker.moment_activation` puts the set-point
where the actuator gives the asked moment, cut to the actuator's published peak
(`actuation.strength`); its solve can miss where the set-point would pass the passive
curve's saturation (its docstring says how often), and the actuator's own cut holds
every joint moment within the caps.

What a point per foot cannot do: a foot that touches the ground at one point has no
torsional friction at all; the shipped scenario (`scripts/hand_free/simbicon.yaml`, the
leg holding its rotation) walks the 100 s on hydroelastic feet and falls at 1.58 s on
points.
"""

from biped_drake.controllers.simbicon.laws import (beyond_band, foot_clearance, foot_placement, hip_moment,
                                                   line_heading, pd, speed_goal, speed_loop, stance_hip_moments,
                                                   stance_hip_moments_holding_rotation,
                                                   stance_hip_moments_holding_vertical, step_update, swing_hip_angles,
                                                   swing_hip_rotation_target, travel_speed, trunk_counter_rotation)
from biped_drake.controllers.simbicon.params import (GAIT_PARAMS, SIDES, STANCE_HIP_YAW, Gait, SimbiconParams, gait_at,
                                                     load_params)
from biped_drake.controllers.simbicon.system import SimbiconController, make

__all__ = ["GAIT_PARAMS", "SIDES", "STANCE_HIP_YAW", "Gait", "SimbiconController", "SimbiconParams", "beyond_band",
           "foot_clearance", "foot_placement", "gait_at", "hip_moment", "line_heading", "load_params", "make", "pd",
           "speed_goal", "speed_loop", "stance_hip_moments", "stance_hip_moments_holding_rotation",
           "stance_hip_moments_holding_vertical", "step_update", "swing_hip_angles", "swing_hip_rotation_target",
           "travel_speed", "trunk_counter_rotation"]
