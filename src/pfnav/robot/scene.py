"""The world a run of ``simulate`` drives in, besides the robot: the other robots, at
constant velocities bouncing off the field's edges or driving a loop of waypoints, and the
ball rolling on, slowed by its deceleration and bounced off the edges."""

from __future__ import annotations

import math

import numpy as np

from pfnav.geometry import ObstacleArrays, World


def toward(a, b, speed: float) -> np.ndarray:
    """The velocity from point a toward point b at ``speed`` (0 where they coincide)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    d = math.hypot(dx, dy)
    return np.array([speed * dx / d, speed * dy / d]) if d > 0.0 else np.zeros(2)


def drive_route(loop, target: int, at: np.ndarray, speed: float, dt: float):
    """A routed robot's move for one frame from ``at``: ``speed · dt`` along its loop,
    on past a waypoint it reaches. Returns (position, velocity now, next waypoint)."""
    left = speed * dt
    x, y = float(at[0]), float(at[1])
    for _ in range(len(loop) + 1):  # a frame passes a whole loop at most
        tx, ty = loop[target]
        d = math.hypot(tx - x, ty - y)
        if d > left:
            x += (tx - x) * left / d
            y += (ty - y) * left / d
            break
        x, y, left = tx, ty, left - d
        target = (target + 1) % len(loop)
    return np.array([x, y]), toward((x, y), loop[target], speed), target


def bounce(x: float, y: float, vx: float, vy: float, length: float, width: float):
    """A point moved on by its velocity, reflected off the field's edges."""
    if x < 0.0 or x > length:
        vx = -vx
        x = min(max(x, 0.0), length)
    if y < 0.0 or y > width:
        vy = -vy
        y = min(max(y, 0.0), width)
    return x, y, vx, vy


class Robots:
    """The other robots of a run: their centres, velocities and routes (a routed robot
    drives its loop, from its centre through its waypoints and back), and the world they
    make for the judge."""

    def __init__(self, scenario, obstacle_velocities):
        self.world = scenario.world()
        centers = np.array([o.center for o in scenario.obstacles],
                           dtype=float).reshape(-1, 2)
        if obstacle_velocities is None and scenario.obstacle_velocities:
            obstacle_velocities = scenario.obstacle_velocities
        self.routes = routes = scenario.obstacle_routes
        self.moving = obstacle_velocities is not None or bool(routes)
        self.halves = np.array([o.half for o in scenario.obstacles], dtype=float)
        self.speeds = speeds = (
            np.zeros_like(centers) if obstacle_velocities is None
            else np.array(obstacle_velocities, dtype=float).reshape(centers.shape))
        self.loops = [[tuple(c)] + list(points) if points else []
                      for c, (points, _) in zip(centers.tolist(), routes)]
        self.heading_for = [1] * len(self.loops)
        for j, loop in enumerate(self.loops):
            if loop:
                speeds[j] = toward(loop[0], loop[1 % len(loop)], routes[j][1])
        self.centers = centers
        self.length, self.width = scenario.field_size

    def move(self, dt: float) -> None:
        """One frame on: each robot's body bounces off the walls; a routed one drives on.
        The centres are made anew (a frame seen keeps its own), the velocities changed in
        place."""
        speeds, halves, routes, heading_for = self.speeds, self.halves, self.routes, \
            self.heading_for
        centers = self.centers + speeds * dt
        for j, loop in enumerate(self.loops):
            if loop:
                centers[j], speeds[j], heading_for[j] = drive_route(
                    loop, heading_for[j], centers[j] - speeds[j] * dt, routes[j][1], dt)
        for axis, top in ((0, self.length), (1, self.width)):
            out = (centers[:, axis] < halves) | (centers[:, axis] > top - halves)
            speeds[out, axis] *= -1.0
            centers[:, axis] = np.clip(centers[:, axis], halves, top - halves)
        # The bodies as they were, at their new centres (no objects made per robot).
        world = self.world
        bodies = world.obstacles
        self.world = World(world.size, ObstacleArrays(centers.copy(), bodies.kinds,
                                                      bodies.half, bodies.cos, bodies.sin),
                           world.robot_size)
        self.centers = centers


def roll(x: float, y: float, vx: float, vy: float, deceleration: float, dt: float,
          length: float, width: float):
    """The ball one frame on: slowed by ``deceleration``, moved, bounced off the edges."""
    speed = math.hypot(vx, vy)
    if speed > 0.0:
        slower = max(0.0, speed - deceleration * dt) / speed
        vx, vy = vx * slower, vy * slower
    return bounce(x + vx * dt, y + vy * dt, vx, vy, length, width)
