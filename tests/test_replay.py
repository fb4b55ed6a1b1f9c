import numpy as np
import pytest

from biped_drake import replay

PERIOD, SPEED = 1.85, 0.7  # s, m/s: the default gait's cycle and about its speed
FPS = 30.0


def walk_log(duration=10.0):
    """A pelvis that walks along +x with a surge, sway and bob at the gait's period."""
    t = np.arange(0.0, duration + 1e-9, 0.005)
    phase = 2 * np.pi * t / PERIOD
    names = [f"pelvis_q{c}" for c in "wxyz"] + [f"pelvis_{c}" for c in "xyz"] + ["right_knee_q"]
    q = np.zeros((len(t), len(names)))
    q[:, 0] = 1.0
    q[:, 4] = SPEED * t + 0.05 * np.sin(2 * phase)
    q[:, 5] = 0.05 * np.sin(phase)
    q[:, 6] = 0.9 + 0.02 * np.sin(2 * phase)
    return {"t": t, "q": q, "position_names": np.array(names)}


@pytest.fixture(scope="module")
def log():
    return walk_log()


@pytest.fixture(scope="module")
def poses(log):
    return replay.camera_poses(log, frames_per_second=FPS)


def test_one_pose_per_recorded_frame(poses):
    p_WC, p_WT = poses
    assert p_WC.shape == p_WT.shape == (301, 3)  # frames 0..300 of 10 s at 30 fps


def test_target_follows_the_pelvis(log, poses):
    _, p_WT = poses
    frame_times = np.arange(len(p_WT)) / FPS
    pelvis_x = np.interp(frame_times, log["t"], log["q"][:, 4])
    # The moving average lags nowhere at a steady speed; at the ends it holds still a
    # little (SPEED * window / 8 = 0.16 m).
    np.testing.assert_allclose(p_WT[:, 0], pelvis_x, atol=0.2)
    middle = slice(30, -30)
    np.testing.assert_allclose(p_WT[middle, 0], SPEED * frame_times[middle], atol=0.02)
    np.testing.assert_allclose(p_WT[middle, 1], 0.0, atol=0.005)  # the 5 cm sway averaged out


def test_target_at_body_height(poses):
    _, p_WT = poses
    np.testing.assert_allclose(p_WT[:, 2], 0.9, atol=0.01)  # the 2 cm bob averaged out (but at the held ends)


def test_target_climbs_a_slope_with_the_pelvis():
    log = walk_log()
    log["q"][:, 6] += np.tan(np.radians(4.0)) * log["q"][:, 4]  # 0.5 m up over the walk
    _, p_WT = replay.camera_poses(log, frames_per_second=FPS)
    frame_times = np.arange(len(p_WT)) / FPS
    middle = slice(30, -30)
    climb = 0.9 + np.tan(np.radians(4.0)) * SPEED * frame_times  # the bob averaged out
    np.testing.assert_allclose(p_WT[middle, 2], climb[middle], atol=0.01)


def test_camera_on_the_walkers_right_looking_across_the_walk(poses):
    p_WC, p_WT = poses
    p_TC = p_WC - p_WT
    np.testing.assert_allclose(p_TC, np.broadcast_to(replay.P_TC_W, p_TC.shape))
    # Within 15 deg of straight across the +x walk, from -y (the right), a little above.
    assert np.degrees(np.arctan2(p_TC[0, 0], -p_TC[0, 1])) == pytest.approx(0, abs=15)
    assert 3.0 < -p_TC[0, 1] < 6.0 and 0.0 < p_TC[0, 2] < 1.0


def test_view_glides_without_the_strides_surge(log, poses):
    _, p_WT = poses
    frame_times = np.arange(len(p_WT)) / FPS
    pelvis_speed = np.diff(np.interp(frame_times, log["t"], log["q"][:, 4])) * FPS
    camera_speed = np.diff(p_WT[:, 0]) * FPS
    middle = slice(30, -30)
    assert np.std(camera_speed[middle]) < 0.1 * np.std(pelvis_speed[middle])


def test_frames_end_at_the_logs_last_time():  # as when a fall ends the run early
    p_WC, p_WT = replay.camera_poses(walk_log(duration=2.51), frames_per_second=FPS)
    assert len(p_WT) == 76  # floor(2.51 s * 30) + 1
    assert np.all(np.isfinite(p_WC))
