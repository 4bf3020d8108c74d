"""The ``pfnav`` strategy: roles, each an intermediate goal and an approach direction,
each robot driven there by a :class:`pfnav.Navigator` among the other five robots.

In the team's own view (its goal at x = 0, attacking +x):

- **attacker**: the ball, met along its line to the opponent goal's centre (the
  Navigator's approach direction, staged: it arrives behind the ball facing the goal;
  along the wall where the ball lies against one). Lined up behind the ball, within
  ``strike`` of it and about 17° of the line, a face within ``STRIKE_FACE`` of the ball,
  it drives at the ball at full speed (with ``guard``, through its Navigator's dynamic
  window, so that the run does not ram a robot beside its way); once begun, the run
  holds on in a wider cone (a run begun facing away, or ended as it turned, took turns
  with the approach, and the robot rocked short of the ball). Within ``push`` of the
  ball, with the ball ahead of it (nearer the opponent end) and no opponent in the way
  (``LANE`` beyond the ball, a robot's width), it pushes the ball at once, the way it
  stands, through the window: a ball sent on past the opponents is one they chase
  toward their own goal. Opponents within ``contest`` of the ball are contested, not
  avoided (the default, 0, contests none: 0.12 m gave twice the touches and no more
  goals); teammates always are avoided; on the wrong side of the ball the ball is an
  obstacle too, so that it goes round rather than push it back. More than ``far`` from
  the ball it runs to the place behind it by the paper's field alone.
- **goalkeeper**: on its goal line between the posts, where the ball would cross it (its
  path if it rolls at the goal, else level with it); there, facing along the line, it
  slides with either face, stopping short of a teammate in its way; it clears a slow
  ball in its goal area outward.
- **defender**: on the line from its goal to the ball (the shot lane), 0.35 m out or half
  way, whichever is nearer the goal; in its own half (``clear``), behind the ball and the
  team's nearest to it, it attacks the ball instead.
- A robot with the ball against it in its own half **spins** so that the face meeting the
  ball sweeps it toward the other end (``spin``).
- **The deflection** (``deflect``): the attacker and the defender meet a rolling ball in
  its way, where it will be, and stand there with a face set to send it on at the
  opponent goal (the face's normal halfway between the ball's way back and the goal). A
  chaser dribbles: it runs behind the ball, pushes it wherever it rolls and turns after
  it when it glances off, so a dribble turned toward the opponent goal is pushed on
  there by the opponent that was dribbling it. The robot stands still, so a dribbler
  that runs into it is the one that drove (the touch is laid on the dribbler).
- **Set plays** at a restart, run by the robot beside the ball: a short script of wheel
  speeds, open loop, then open play. At its own kick-off (``kickoff``, ``KICK_OFF_PLAY``,
  0.25 s) the kicker turns sharply right, catching the ball with its front corner, then
  arcs left: the ball goes back into the kicker's own left corner, beside its goal, and
  chasers that follow it there stand on the wrong side of it and bring it out along the
  wall toward their own end. At a free ball in its own half (``free_ball``,
  ``FREE_BALL_PLAY``, 0.35 s, written for the mark on its left and mirrored on its
  right) the robot beside the ball turns toward the near wall, then runs on: the chasers
  carry the ball out of that corner in the same way. Both were found by a random search
  of two-phase scripts against ``chaser``, then cut short where the rest only ran into
  the opponent (see the README): set pieces against that kind of opponent. The other
  side's kick-off and a free ball in the opponent half are played as open play (no
  script found better there).
- **A late camera** (``lead``): each frame is brought ``lead`` ticks ahead before it is
  played (``soccer/lead``: own robots along the commands sent, the rest along their
  velocities); set it to the camera's delay in frames, plus one. 0, the default, plays
  the frame as it is.

Roles are assigned each tick by the cheapest of the six assignments (each robot's distance
to its role's place; the attacker's counted longer from ahead of the ball), with
hysteresis: the assignment changes only when another is cheaper by ``switch_m`` and the
last has held ``hold_s``. The goalkeeper keeps its role while within ``keeper_r`` of its
goal's centre: only the other two swap (a keeper sent out of its goal by the sum of
distances let in the ball it had been about to meet).
"""

from __future__ import annotations

import itertools
import math

from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.geometry import flat
from pfnav.robot import Approach, Control, Escape, Navigator
from pfnav.robot.drive import DiffDrive, held, wheels
from pfnav.soccer.field import (
    BALL_RADIUS,
    FREE_BALL_X,
    FREE_BALL_Y,
    LENGTH,
    POST_HIGH,
    POST_LOW,
    WIDTH,
    in_goal_area,
)
from pfnav.soccer.lead import Lead
from pfnav.soccer.strategy import TeamFrame, drive_at, strategy
from pfnav.units import wrap

ROLES = ("goalkeeper", "defender", "attacker")
_ORDERS = list(itertools.permutations(range(3)))
#: The assignments that keep robot k the goalkeeper (role 0), for each k.
_KEEPING = [[o for o in _ORDERS if o[k] == 0] for k in range(3)]
#: The goalkeeper's line, its centre's x (m): just in front of the goal line.
KEEPER_X = 0.04
#: The defender's distance from its goal centre (m), at most.
DEFENDER_R = 0.35
#: How far beyond the ball a push's way must be clear of opponents, and how near to its
#: line (m): a robot's half and the ball's radius, and 1 cm.
LANE = 0.3
LANE_HALF = 0.07
#: A push is made only under pressure: an opponent within ``PRESSURE`` of the ball (m),
#: or one coming at it that would be there within ``PRESSURE_S`` (s). With none, there
#: is time to line up on the goal.
PRESSURE = 0.5
PRESSURE_S = 2.0
#: A ball is deflected when it rolls faster than ``DEFLECT_V`` (m/s), not within about 37°
#: of straight at the opponent end (its direction's x at most ``DEFLECT_X``) nor on its way
#: into the opponent goal, with an opponent behind it; it is met at the first of
#: ``DEFLECT_AHEAD`` (m ahead of it) that the robot reaches in time: a straight run at the
#: top speed and ``DEFLECT_S`` (s) to turn, within ``DEFLECT_F`` of the ball's time there
#: at its speed now (more than that time: the ball slows on its way).
DEFLECT_V = 0.3
DEFLECT_X = 0.8
DEFLECT_AHEAD = (0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
DEFLECT_S = 0.15
DEFLECT_F = 1.2
#: Within this of its place (m) the deflecting robot stops and turns its face; the place
#: where the ball is met is at least ``DEFLECT_WALL`` inside the walls (m): nearer, the
#: ball meets the wall first.
DEFLECT_AT = 0.03
DEFLECT_WALL = 0.08
#: A strike begins with either face within this of the ball, then holds on within
#: ``STRIKE_HOLD`` of the ball's line (m, and a share of the way back) and as far back.
STRIKE_FACE, STRIKE_HOLD = math.radians(15.0), (0.05, 0.5, 0.05)
#: Set plays: (left, right) wheel speeds (m/s) held for so many ticks at 60 Hz (scaled to
#: the rate). The kick-off play is run at the team's own kick-off by its robot within
#: ``KICKER_R`` of the ball, still on the centre mark (within ``MARK_R``); the free-ball
#: play at a free ball on a mark in its own half, by its robot within ``BESIDE_R`` (the
#: referee puts one 0.2 m beside it), as written on the mark on its left (+y), mirrored
#: (the wheels swapped) on its right.
KICK_OFF_PLAY = ((1.2, -0.6, 5), (0.15, 0.85, 10))
FREE_BALL_PLAY = ((-0.4, 1.2, 16), (1.1, 0.95, 5))
KICKER_R = 0.13
BESIDE_R = 0.23
MARK_R = 0.02
#: A ball slower than this (m/s) counts as put down: with 2 mm of the camera's noise, a
#: still ball reads about 0.1 m/s once there are frames to take its velocity from.
STILL = 0.25


@strategy("pfnav")
class Roles:
    """Goalkeeper, defender and attacker, each a Navigator (see the module); the
    Navigators cruise at ``cruise`` of the top speed, with their dynamic window, without
    the dodge (robots at the ball are met, not fled) or the escape (a goal that moves
    every frame is no trap), and ask the walls for ``run_up`` behind the ball (a robot
    that meets it having run along the line pushes it along; none asked: −0.04 against
    +0.38 goals a match over 100 matches). Each tick's frame is brought ``lead`` ticks
    ahead (``soccer/lead``: the camera's delay in frames, plus one). The settings are
    checked here: a bad one is a one-line error naming it."""

    def __init__(self, rate_hz: float = 60.0, robot: DiffDrive | None = None,
                 switch_m: float = 0.1, hold_s: float = 0.5, far: float = 1.0,
                 contest: float = 0.0, cruise: float = 1.0, dodge: bool = False,
                 strike: float = 0.25, clear: float = 0.5, spin: bool = True,
                 guard: bool = True, run_up: float = 0.1, push: float = 0.3,
                 keeper_r: float = 0.4, deflect: bool = True, kickoff: bool = True,
                 free_ball: bool = True, lead: float = 0):
        self.robot = DiffDrive() if robot is None else robot
        ahead = checks.number(lead, "lead", ge=0.0, le=60.0)
        if ahead != int(ahead):
            raise ScenarioError(f"expected a whole number of frames (got {lead})", key="lead")
        self.lead = Lead(self.robot, rate_hz, int(ahead))
        self.navigators, self.runners = ([Navigator(
            self.robot, rate_hz, escape=Escape(plan=False, dodge=dodge), control=Control(cruise),
            approach=Approach(run_up=run_up)) for _ in range(3)] for _ in range(2))
        self.far = checks.number(far, "far", ge=0.0, le=10.0)
        self.strike = checks.number(strike, "strike", ge=0.0, le=LENGTH)
        self.spin, self.guard, self.deflect = bool(spin), bool(guard), bool(deflect)
        #: The set plays as one command a tick (empty where turned off).
        def ticks(play, on: bool) -> list[tuple[float, float]]:
            return [(left, right) for left, right, n in play
                    for _ in range(max(1, int(round(n * rate_hz / 60.0))))] if on else []

        self.kick_off_play = ticks(KICK_OFF_PLAY, kickoff)
        self.free_ball_play = ticks(FREE_BALL_PLAY, free_ball)
        self.free_ball_mirrored = [(right, left) for left, right in self.free_ball_play]
        self.clear = checks.number(clear, "clear", ge=0.0, le=1.0) * LENGTH
        self.contest = checks.number(contest, "contest", ge=0.0, le=LENGTH)
        self.push = checks.number(push, "push", ge=0.0, le=LENGTH)
        self.keeper_r = checks.number(keeper_r, "keeper_r", ge=0.0, le=LENGTH)
        self.switch_m = checks.number(switch_m, "switch_m", ge=0.0, le=10.0)
        hold_s = checks.number(hold_s, "hold_s", ge=0.0, le=60.0)
        self.hold = max(1, int(round(hold_s * rate_hz)))
        self.reset()

    def reset(self) -> None:
        """A new play: roles by robot order (as at kick-off) and fresh Navigators."""
        self.roles = [0, 1, 2]  # robot k plays ROLES[self.roles[k]]
        self.held = self.hold
        self.kicker: int | None = None  # the set play's robot; −1: none this play
        self.striking = [False] * 3  # robot k's strike begun
        self.script: list[tuple[float, float]] = []
        self.played = 0  # the set play's ticks run
        self.lead.reset()
        for nav in self.navigators:
            nav.reset()
        for nav in self.runners:
            nav.reset()

    def places(self, frame: TeamFrame) -> tuple[tuple[float, float], ...]:
        """The goalkeeper's, the defender's and the attacker's places now."""
        bx, by = frame.ball
        vx, vy = frame.ball_velocity
        if vx < -0.05 and -vx > 0.5 * math.hypot(vx, vy) and bx > KEEPER_X + 0.05:
            # Rolling at our end, within 60° of straight: where it crosses our line (a
            # ball rolling along the line, or at it already, is met level with it: its
            # crossing, far off or ill defined, sent the keeper to the other post).
            ky = by + vy * (KEEPER_X - bx) / vx
        else:
            ky = by
        margin = 0.5 * self.robot.half
        ky = min(max(ky, POST_LOW + margin), POST_HIGH - margin)
        gx, gy = 0.0, 0.5 * WIDTH
        dx, dy = bx - gx, by - gy
        dist = math.hypot(dx, dy) or 1.0
        r = min(DEFENDER_R, 0.5 * dist)
        ax, ay = self._behind(bx, by)
        return (KEEPER_X, ky), (gx + r * dx / dist, gy + r * dy / dist), (ax, ay)

    def aim(self, bx: float, by: float) -> tuple[float, float]:
        """The unit direction to push the ball in: at the opponent goal's centre, or, with
        the ball against a side wall (nearer it than a robot's half side), along the wall
        toward the other end, since the place behind it on the line to the goal would be
        inside the wall."""
        ux, uy = LENGTH - bx, 0.5 * WIDTH - by
        wall = self.robot.half + BALL_RADIUS
        if (by < wall and uy > 0.0) or (by > WIDTH - wall and uy < 0.0):
            return 1.0, 0.0
        n = math.hypot(ux, uy) or 1.0
        return ux / n, uy / n

    def _behind(self, bx: float, by: float) -> tuple[float, float]:
        """Behind the ball on the line it is to be pushed along, a body's reach back."""
        ux, uy = self.aim(bx, by)
        back = self.robot.half + BALL_RADIUS
        return bx - back * ux, by - back * uy

    def assign(self, frame: TeamFrame, places=None) -> list[int]:
        """Each robot's role (an index into ROLES), with hysteresis (``places``: this
        frame's, where the caller has them)."""
        places = self.places(frame) if places is None else places
        own = frame.own
        cost = [[math.hypot(p[0] - q[0], p[1] - q[1]) for q in places] for p in own]
        bx = frame.ball[0]
        for k, p in enumerate(own):  # ahead of the ball: the way round it is longer
            if p[0] > bx:
                cost[k][2] += 2.0 * (p[0] - bx)

        def total(order) -> float:
            return sum(cost[k][order[k]] for k in range(3))

        keeper = self.roles.index(0)
        kx, ky = own[keeper][0], own[keeper][1] - 0.5 * WIDTH
        orders = _ORDERS if kx * kx + ky * ky > self.keeper_r ** 2 else _KEEPING[keeper]
        best = min(orders, key=total)
        self.held += 1
        if (list(best) != self.roles and self.held >= self.hold
                and total(best) < total(self.roles) - self.switch_m):
            self.roles = list(best)
            self.held = 0
        return self.roles

    def act(self, frame: TeamFrame) -> list[tuple[float, float]]:
        """The wheel speeds of the three robots, each by its role, played on the frame
        brought ``lead`` ticks ahead."""
        frame = self.lead.ahead(frame)
        places = self.places(frame)
        roles = self.assign(frame, places)
        out = []
        everyone = [(p[0], p[1]) for p in frame.own + frame.opponents]
        speeds = frame.own_velocities + frame.opponent_velocities
        for k, pose in enumerate(frame.own):
            others = everyone[:k] + everyone[k + 1:]  # the centres: the Navigator takes (x, y)
            velocities = speeds[:k] + speeds[k + 1:]
            role = ROLES[roles[k]]
            out.append(self._play(k, role, pose, places[roles[k]], frame, others, velocities))
        if self.kicker is None:
            self.kicker, self.script = self._set_play(frame)
        if self.played < len(self.script):
            out[self.kicker] = self.script[self.played]
            self.played += 1
        self.lead.sent_now(out)
        return out

    def _set_play(self, frame: TeamFrame) -> tuple[int, list[tuple[float, float]]]:
        """At the first frame of a play, the set play to run and its robot: the kick-off
        play at our kick-off, the free-ball play at a free ball in our half (see
        ``KICK_OFF_PLAY``), or (−1, [])."""
        bx, by = frame.ball
        vx, vy = frame.ball_velocity
        cx, cy = 0.5 * LENGTH, 0.5 * WIDTH
        none: tuple[int, list[tuple[float, float]]] = (-1, [])
        if vx * vx + vy * vy > STILL ** 2:
            return none
        if math.hypot(bx - cx, by - cy) <= MARK_R:
            script, reach = self.kick_off_play, KICKER_R
        elif math.hypot(bx - (cx - FREE_BALL_X), abs(by - cy) - FREE_BALL_Y) <= MARK_R:
            script = self.free_ball_play if by > cy else self.free_ball_mirrored
            reach = BESIDE_R
        else:
            return none
        if script:  # none where turned off
            for k, p in enumerate(frame.own):
                if (p[0] - bx) ** 2 + (p[1] - by) ** 2 < reach * reach:
                    return k, script
        return none

    def _play(self, k, role, pose, place, frame, others, velocities):
        """Robot k's wheel speeds in its role."""
        nav = self.navigators[k]
        bx, by = frame.ball
        robot = self.robot
        if self.deflect and role != "goalkeeper":
            way = self.deflection(pose, frame)
            if way is not None:
                return self._stand_in(nav, pose, way, others, velocities)
        if self.spin and (role != "attacker" or bx < self.clear):
            rx, ry = bx - pose[0], by - pose[1]
            if rx * rx + ry * ry < (robot.reach + BALL_RADIUS + 0.01) ** 2 and rx > -0.02 \
                    and not self._mate_near(k, frame, 2.0 * robot.reach + 0.01):
                # The ball against it in its own half: spin, so that the face that meets
                # the ball sweeps it toward the other end (ω × r along +x).
                top = robot.max_speed
                return (top, -top) if ry > 0.0 else (-top, top)
        if role == "attacker" or (role == "defender" and self.clear and bx < self.clear
                                  and pose[0] < bx and not in_goal_area(bx, by, left=True)
                                  and self._nearest_to_ball(k, frame)):
            return self._attack(k, pose, frame, others, velocities)
        if role == "goalkeeper" and in_goal_area(bx, by, left=True) and bx > pose[0] \
                and math.hypot(*frame.ball_velocity) < 0.3:
            # Clear the ball out of the goal area, away from the goal.
            cmd = nav.step(pose, frame.ball, others, velocities, frame.ball_velocity,
                           approach=math.atan2(by - 0.5 * WIDTH, bx))
            return cmd.left, cmd.right
        if role == "goalkeeper" and abs(pose[0] - place[0]) < 0.03 \
                and abs(math.cos(pose[2])) < 0.5:
            nav.reset()
            return self._keep_line(pose, self._short_of_mates(k, pose, place[1], frame.own))
        cmd = nav.step(pose, place, others, velocities)
        return cmd.left, cmd.right

    def deflection(self, pose, frame: TeamFrame) -> tuple[float, float, float] | None:
        """Where a robot at ``pose`` stands to deflect the rolling ball at the opponent
        goal, and the normal of the face to meet it with: (x, y, angle), or None where
        the ball is not to be deflected or the robot would not get there in time (see
        ``DEFLECT_V``)."""
        bx, by = frame.ball
        vx, vy = frame.ball_velocity
        speed = math.hypot(vx, vy)
        if speed < DEFLECT_V:
            return None
        ux, uy = vx / speed, vy / speed
        if ux > DEFLECT_X or (ux > 0.0 and POST_LOW < by + uy * (LENGTH - bx) / ux < POST_HIGH):
            return None  # on its way there already
        if not any((o[0] - bx) * ux + (o[1] - by) * uy < 0.0 for o in frame.opponents):
            return None  # nobody to push it on
        robot = self.robot
        off = robot.half + BALL_RADIUS
        for ahead in DEFLECT_AHEAD:
            px, py = bx + ux * ahead, by + uy * ahead
            if not (DEFLECT_WALL < px < LENGTH - DEFLECT_WALL
                    and DEFLECT_WALL < py < WIDTH - DEFLECT_WALL):
                return None  # it meets a wall first
            gx, gy = LENGTH - px, 0.5 * WIDTH - py
            g = math.hypot(gx, gy)
            nx, ny = gx / g - ux, gy / g - uy
            n = math.hypot(nx, ny)
            if n < 1e-6:
                return None
            nx, ny = nx / n, ny / n
            cx, cy = px - off * nx, py - off * ny
            run = math.hypot(cx - pose[0], cy - pose[1]) / robot.max_speed + DEFLECT_S
            if run < DEFLECT_F * ahead / speed:
                return cx, cy, math.atan2(ny, nx)
        return None

    def _stand_in(self, nav: Navigator, pose, way, others, velocities) -> tuple[float, float]:
        """To the deflection's place (``way``: x, y and the face's normal) by the
        Navigator; there, still, turning the nearer face (front or back) to the
        normal."""
        x, y, normal = way
        if math.hypot(x - pose[0], y - pose[1]) > DEFLECT_AT:
            cmd = nav.step(pose, (x, y), others, velocities)
            return cmd.left, cmd.right
        nav.reset()
        error = wrap(normal - pose[2])
        if abs(error) > 0.5 * math.pi:  # the back face is the nearer
            error -= math.copysign(math.pi, error)
        return wheels(0.0, max(-20.0, min(20.0, 12.0 * error)), self.robot.track)

    def _mate_near(self, k: int, frame: TeamFrame, r: float) -> bool:
        """Whether a teammate of robot k is within r of it (centres)."""
        x, y = frame.own[k][0], frame.own[k][1]
        return any((p[0] - x) ** 2 + (p[1] - y) ** 2 < r * r
                   for j, p in enumerate(frame.own) if j != k)

    def _nearest_to_ball(self, k: int, frame: TeamFrame) -> bool:
        """Whether robot k is the team's nearest to the ball."""
        bx, by = frame.ball
        d = [(p[0] - bx) ** 2 + (p[1] - by) ** 2 for p in frame.own]
        return d[k] <= min(d)

    def _attack(self, k, pose, frame, others, velocities):
        """The attacker's play: through the ball when lined up behind it, else round to
        behind it by the Navigator's approach."""
        nav, runner = self.navigators[k], self.runners[k]
        bx, by = frame.ball
        ux, uy = self.aim(bx, by)
        ex, ey = pose[0] - bx, pose[1] - by
        along, across = ex * ux + ey * uy, -ex * uy + ey * ux
        # Opponents at the ball are contested, not avoided; teammates (the first two of
        # ``others``) and the rest are obstacles.
        near = self.contest * self.contest
        keep = [j for j, o in enumerate(others)
                if j < 2 or (o[0] - bx) ** 2 + (o[1] - by) ** 2 > near]
        others = [others[j] for j in keep]
        velocities = [velocities[j] for j in keep]
        dx, dy = -ex, -ey
        if 0.0 < dx and dx * dx + dy * dy < self.push * self.push \
                and self._pushing(bx, by, dx, dy, frame.opponents, frame.opponent_velocities):
            return self._through(nav, pose, frame, others, velocities)
        # Behind the ball, within about 17° of its line to the goal, facing it: at the
        # ball at full speed, so that it goes on toward the goal.
        held_on = self.striking[k]
        cone = STRIKE_HOLD[0] - STRIKE_HOLD[1] * along if held_on else 0.02 - 0.3 * along
        self.striking[k] = (-self.strike - (STRIKE_HOLD[2] if held_on else 0.0) < along < 0.0
                            and abs(across) < cone and (held_on or abs(math.sin(
                                math.atan2(-ey, -ex) - pose[2])) < math.sin(STRIKE_FACE)))
        if self.striking[k]:
            return self._through(nav, pose, frame, others, velocities)
        if along > -0.02:  # on the wrong side: go round the ball, not through it
            others = others + [frame.ball]
            velocities = velocities + [frame.ball_velocity]
        behind = self._behind(bx, by)
        if math.hypot(pose[0] - behind[0], pose[1] - behind[1]) > self.far:
            # Far from the ball: straight to where it can be met, at full speed.
            cmd = runner.step(pose, behind, others, velocities, frame.ball_velocity)
            nav.reset()
        else:
            cmd = nav.step(pose, frame.ball, others, velocities, frame.ball_velocity,
                           approach=math.atan2(uy, ux))
        return cmd.left, cmd.right

    def _through(self, nav, pose, frame, others, velocities) -> tuple[float, float]:
        """At the ball at full speed; with ``guard``, through the Navigator's window (the
        ball met), so that the run does not ram a robot beside it."""
        robot = self.robot
        bx, by = frame.ball
        left, right = drive_at(pose, frame.ball, robot.max_speed, robot)
        if self.guard and nav.safety:
            left, right = nav.window.wheels(
                pose[0], pose[1], pose[2], nav.last.left, nav.last.right, left, right,
                bx - pose[0], by - pose[1], flat(others), flat(velocities),
                (bx, by, frame.ball_velocity[0], frame.ball_velocity[1],
                 robot.half + BALL_RADIUS, True))
        return left, right

    @staticmethod
    def _pushing(bx: float, by: float, dx: float, dy: float, opponents, speeds) -> bool:
        """Whether to push along (dx, dy) through the ball: under pressure (an opponent
        within ``PRESSURE`` of it, or coming at it to be there within ``PRESSURE_S``),
        and no opponent in the way, from just behind it to ``LANE`` beyond, within
        ``LANE_HALF`` of the line."""
        n = math.hypot(dx, dy)
        cx, cy = dx / n, dy / n
        pressed = False
        for o, (u, v) in zip(opponents, speeds):
            ox, oy = o[0] - bx, o[1] - by
            if -0.05 < ox * cx + oy * cy < LANE and abs(oy * cx - ox * cy) < LANE_HALF:
                return False
            d2 = ox * ox + oy * oy
            closing = -(ox * u + oy * v)  # the speed at the ball times the distance
            pressed = pressed or d2 < PRESSURE * PRESSURE or closing * PRESSURE_S > d2
        return pressed

    def _short_of_mates(self, k: int, pose, y: float, own) -> float:
        """``y`` on the keeper's line, or short of a teammate that stands on its way
        there (a slide along the line does not look, and drove into teammates)."""
        robot = self.robot
        gap = robot.half + robot.reach + 0.005
        for j, p in enumerate(own):
            if j != k and abs(p[0] - pose[0]) < gap:
                if pose[1] <= p[1] < y + gap:
                    y = min(y, p[1] - gap)
                elif y - gap < p[1] < pose[1]:
                    y = max(y, p[1] + gap)
        return y

    def _keep_line(self, pose, y: float) -> tuple[float, float]:
        """On its line and facing along it: slide to ``y`` with either face, turning
        back to face along the line (a proportional control on both)."""
        robot = self.robot
        sign = 1.0 if math.sin(pose[2]) >= 0.0 else -1.0  # the face along +y or −y
        v = max(-robot.max_speed, min(robot.max_speed, 12.0 * (y - pose[1]))) * sign
        error = wrap(0.5 * math.pi * sign - pose[2])
        # Back onto the line: steer by the x offset while sliding.
        error += max(-0.5, min(0.5, 8.0 * (pose[0] - KEEPER_X))) * (1.0 if v > 0.0
                                                                  else -1.0) * sign
        left, right = wheels(v, 10.0 * error, robot.track)
        return held(left, right, robot.max_speed)
