"""The overhead camera: what the strategies see of the field, a few frames late and with
Gaussian noise on the positions, and the velocities they can tell from it.

Each frame is captured with its noise (seeded), kept ``delay`` frames, then shown; the
velocities are the differences of what is shown over ``span`` frames, so they carry the
noise and the delay as a team's own estimate would.

``robot.simulate`` models its camera apart, on purpose: it jitters the frame it shows
(afresh each tick, so a delayed frame shown twice is jittered twice) and tells the true
velocities. Its seeded runs are pinned to those rules, so the two are not one class.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from pfnav import checks


class Camera:
    """Frames of six poses and a ball, late by ``delay`` frames, each position with
    Gaussian noise of ``noise_m`` (m, per axis); headings are left exact."""

    def __init__(self, rate_hz: float = 60.0, noise_m: float = 0.0, delay: int = 0,
                 seed: int = 0, span: int = 3):
        self.dt = 1.0 / checks.number(rate_hz, "rate_hz", gt=0.0, le=10_000.0)
        self.noise = checks.number(noise_m, "noise_m", ge=0.0, le=1.0)
        self.delay = checks.integer(delay, "delay_ticks", ge=0, le=600)
        self.span = span
        self._rng = np.random.default_rng(seed)
        self._frames: deque = deque(maxlen=self.delay + span + 1)

    def reset(self) -> None:
        """Forget the frames (a restart: the robots were carried, not driven)."""
        self._frames.clear()

    def see(self, poses, ball):
        """Capture this frame and show the one ``delay`` frames old: (poses, ball,
        velocities of the six robots, ball velocity), plain floats. Until enough frames
        are held, the oldest is shown and the velocities are 0."""
        if self.noise > 0.0:
            jitter = (self._rng.standard_normal(2 * len(poses) + 2) * self.noise).tolist()
            poses = [(p[0] + jitter[2 * k], p[1] + jitter[2 * k + 1], p[2])
                     for k, p in enumerate(poses)]
            ball = (ball[0] + jitter[-2], ball[1] + jitter[-1])
        else:
            poses = [tuple(p) for p in poses]
            ball = tuple(ball)
        frames = self._frames
        frames.append((poses, ball))
        held = len(frames)
        shown = max(0, held - 1 - self.delay)
        now_poses, now_ball = frames[shown]
        back = shown - self.span
        if back < 0:
            return now_poses, now_ball, [(0.0, 0.0)] * len(now_poses), (0.0, 0.0)
        old_poses, old_ball = frames[back]
        inv = 1.0 / (self.span * self.dt)
        speeds = [((p[0] - q[0]) * inv, (p[1] - q[1]) * inv)
                  for p, q in zip(now_poses, old_poses)]
        ball_speed = ((now_ball[0] - old_ball[0]) * inv, (now_ball[1] - old_ball[1]) * inv)
        return now_poses, now_ball, speeds, ball_speed
