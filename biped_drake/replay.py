"""The replay's camera: it follows the walker from its right side through the recording.

`camera_poses(log, frames_per_second=...)` is the view at each recorded frame, in the
world; `follow_walker(meshcat, log)` puts it into a Meshcat recording.
"""

import numpy as np
from pydrake.math import RigidTransform

# m, camera from its target: on the walker's right (the walk runs along +x), a little
# ahead and above, as the replay's fixed camera was.
P_TC_W = np.array([1.0, -4.0, 0.6])
# s: a moving average over one gait cycle (the default activation.period) cancels the
# stride's swings in speed and sway, so the view glides instead of rocking with the pelvis.
SMOOTHING_S = 1.85
# Everything drawn in the world; the cameras, lights and background stay out.
_WORLD_PATHS = ("/drake", "/Grid", "/Axes")


def camera_poses(log, *, frames_per_second, smoothing_s=SMOOTHING_S):
    """(p_WC, p_WT), each (frames, 3) m: the camera's position and its target at frame k,
    time k / frames_per_second, for every frame up to the log's last time.

    The target is the pelvis's smoothed position (its height too, which climbs on a
    slope); the camera sits at P_TC_W from it."""
    names = list(log["position_names"])
    t = log["t"]
    pelvis = log["q"][:, [names.index(f"pelvis_{axis}") for axis in "xyz"]]
    frame_times = np.arange(int(np.floor(t[-1] * frames_per_second)) + 1) / frames_per_second
    xyz = np.column_stack([np.interp(frame_times, t, pelvis[:, i]) for i in range(3)])
    half = round(smoothing_s * frames_per_second / 2)
    padded = np.pad(xyz, ((half, half), (0, 0)), mode="edge")  # holds the ends still
    kernel = np.full(2 * half + 1, 1.0 / (2 * half + 1))
    p_WT = np.column_stack([np.convolve(padded[:, i], kernel, mode="valid") for i in range(3)])
    return p_WT + P_TC_W, p_WT


def follow_walker(meshcat, log):
    """Makes `meshcat`'s recording watch the walker at every frame, and its current view
    show the walker's last pose. Call it before PublishRecording()."""
    recording = meshcat.get_mutable_recording()
    p_WC, p_WT = camera_poses(log, frames_per_second=recording.frames_per_second())
    # Meshcat's orbit controls turn the camera to one fixed target at every render, so a
    # moving camera would look back at where the walk began. The world moves instead,
    # under a still camera whose target stays on the body (a user orbits the body, too)
    # and lights that stay on it however far it walks. V is the world as drawn.
    height = np.median(p_WT[:, 2])  # where the target stays in V, however the ground climbs
    X_VW = [RigidTransform([-x, -y, height - z]) for x, y, z in p_WT]
    for frame, X in enumerate(X_VW):
        for path in _WORLD_PATHS:
            recording.SetTransform(frame, path, X)
    for path in _WORLD_PATHS:
        meshcat.SetTransform(path, X_VW[-1])
    meshcat.SetCameraPose(camera_in_world=X_VW[-1] @ p_WC[-1], target_in_world=X_VW[-1] @ p_WT[-1])
