"""The ``pfnav`` strategy: roles, each an intermediate goal and an approach direction,
each robot driven there by a :class:`pfnav.Navigator` among the other five robots.

In the team's own view (its goal at x = 0, attacking +x); each part in its module:

- **attacker** (``soccer/attack``, ``soccer/charge``): within ``charge`` of the ball,
  behind it (``cone``) or with an opponent pressing it, a charge on the univector field
  through it at full speed, no window, contesting opponents within ``contest`` of the ball
  and avoiding the rest (``shoot``: at the goal's open side; ``ahead_s``: the ball led).
  Else the ball, met along its line to the opponent goal's centre, staged behind it;
  lined up, a strike through it at full speed (with ``guard``, through its Navigator's
  window); a push at once, under pressure, with the way clear (``push``); more than
  ``far`` from the ball it runs to the place behind it by the paper's field alone.
  With ``support``, the defender stands that far behind an attack in the opponent half.
- **goalkeeper** (``soccer/keeper``): on its goal line between the posts, where the ball
  would cross it; there, facing along the line, it slides with either face, stopping short
  of a teammate in its way; it clears a slow ball in its goal area outward, and one slow
  there ``stuck_s`` even beside it, along its line (a still ball there is a penalty at 5 s).
- **a crowded area** (``crowd_s``, ``soccer/crowd``): the ball and two of the team in its
  goal area that long, the field players in it leave (3 s of it is a penalty).
- **defender** (``soccer/assign``): on the shot lane 0.35 m out or half way, whichever is
  nearer the goal (with ``keep_out``, never in its goal area); in its own half (``clear``),
  behind the ball and the team's nearest to it, it attacks the ball instead.
- A robot with the ball against it in its own half **spins** so that the face meeting the
  ball sweeps it toward the other end (``spin``, ``soccer/spin``).
- **The deflection** (``deflect``, ``soccer/deflection``): the attacker and the defender
  meet a rolling ball in its way, where it will be, and stand there with a face set to
  send it on at the opponent goal.
- **Set plays** at a restart (``soccer/setplay``), run by the robot beside the ball: at a
  kick-off and a free ball a script of wheel speeds (``kickoff``, ``free_ball``), at a
  penalty and a goal kick a steered strike or the keeper's slide; then open play.
- **A late camera** (``lead``): each frame is brought ``lead`` ticks ahead before it is
  played (``soccer/lead``: own robots along the commands sent, the rest along their
  velocities); set it to the camera's delay in frames, plus one. 0, the default, plays
  the frame as it is.

Roles are assigned each tick by the cheapest of the six assignments, with hysteresis
(``switch_m``, ``hold_s``); the goalkeeper keeps its role while within ``keeper_r`` of its
goal's centre (``soccer/assign``).

Each threshold lives in the module of the code that reads it (``PRESSURE`` in
``soccer/attack``, ``DEFLECT_V`` in ``soccer/deflection``, ...): a search that sets one
sets it there. ``ROLES``, ``KEEPER_X``, ``KICK_OFF_PLAY`` and ``FREE_BALL_PLAY`` are
importable from here as before (the set plays are read from here, at construction).
"""

from __future__ import annotations

import pfnav.soccer.assign as assign
import pfnav.soccer.attack as attack
import pfnav.soccer.charge as charge
import pfnav.soccer.deflection as deflection
import pfnav.soccer.keeper as keeper
import pfnav.soccer.setplay as setplay
import pfnav.soccer.spin as spin
from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.robot import Approach, Control, Escape, Navigator
from pfnav.robot.drive import DiffDrive
from pfnav.soccer.crowd import Crowd
from pfnav.soccer.field import (
    GOAL_WIDTH,
    LENGTH,
    in_goal_area,
)
from pfnav.soccer.keeper import KEEPER_X
from pfnav.soccer.lead import Lead
from pfnav.soccer.referee import STUCK_S
from pfnav.soccer.setplay import FREE_BALL_PLAY, KICK_OFF_PLAY
from pfnav.soccer.strategy import TeamFrame, strategy

__all__ = ["FREE_BALL_PLAY", "KEEPER_X", "KICK_OFF_PLAY", "ROLES", "Roles"]

#: The roles' names, by index (``soccer/assign``).
ROLES = assign.ROLES
#: The thresholds that were this module's and are read, each tick, from their own module
#: now: reading one here is an error that says where it went (setting one here would change
#: nothing).
MOVED = {**dict.fromkeys(("LANE", "LANE_HALF", "PRESSURE", "PRESSURE_S", "STRIKE_FACE",
                          "STRIKE_HOLD"), "attack"),
         **dict.fromkeys(("DEFLECT_V", "DEFLECT_X", "DEFLECT_AHEAD", "DEFLECT_S", "DEFLECT_F",
                          "DEFLECT_AT", "DEFLECT_WALL"), "deflection"),
         **dict.fromkeys(("KICKER_R", "BESIDE_R", "MARK_R", "STILL"), "setplay"),
         "DEFENDER_R": "assign", "SPIN_MARGIN": "spin", "SPIN_BEHIND": "spin"}


def __getattr__(name: str):
    """A moved threshold's new home, in the error (PEP 562: only for names not here)."""
    if name in MOVED:
        new = "BALL_STILL" if name == "STILL" else name
        raise AttributeError(f"pfnav.soccer.roles.{name} is pfnav.soccer.{MOVED[name]}.{new} "
                             "now: read and set it there")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
                 contest: float = 0.15, cruise: float = 1.0, dodge: bool = False,
                 strike: float = 0.25, clear: float = 0.5, spin: bool = True,
                 guard: bool = True, run_up: float = 0.1, push: float = 0.3,
                 keeper_r: float = 0.4, deflect: bool = True, kickoff: bool = True,
                 free_ball: bool = True, lead: float = 0,
                 stuck_s: float = 2.0, keep_out: bool = False,
                 charge: float = 0.6, shoot: float = 0.0, support: float = 0.0,
                 ahead_s: float = 0.0, cone: float = 0.5, crowd_s: float = 1.5):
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
        self.kick_off_play = setplay.ticks(KICK_OFF_PLAY, kickoff, rate_hz)
        self.free_ball_play = setplay.ticks(FREE_BALL_PLAY, free_ball, rate_hz)
        self.free_ball_mirrored = setplay.mirrored(self.free_ball_play)
        self.clear = checks.number(clear, "clear", ge=0.0, le=1.0) * LENGTH
        self.contest = checks.number(contest, "contest", ge=0.0, le=LENGTH)
        self.push = checks.number(push, "push", ge=0.0, le=LENGTH)
        self.keeper_r = checks.number(keeper_r, "keeper_r", ge=0.0, le=LENGTH)
        self.switch_m = checks.number(switch_m, "switch_m", ge=0.0, le=10.0)
        hold_s = checks.number(hold_s, "hold_s", ge=0.0, le=60.0)
        self.hold = max(1, int(round(hold_s * rate_hz)))
        self.seen: TeamFrame | None = None
        self.rate_hz = rate_hz
        self.restart: tuple | None = None  # the placement's (foul, ours, ball)
        self.stuck = max(1, round(checks.number(stuck_s, "stuck_s", ge=0.0, le=STUCK_S) * rate_hz))
        self.still = 0  # ticks the ball has been still in our goal area (``assign``)
        self.keep_out = bool(keep_out)
        self.charge = checks.number(charge, "charge", ge=0.0, le=10.0)
        self.shoot = checks.number(shoot, "shoot", ge=0.0, le=0.5 * GOAL_WIDTH)
        self.support = checks.number(support, "support", ge=0.0, le=LENGTH)
        self.ahead_s = checks.number(ahead_s, "ahead_s", ge=0.0, le=2.0)
        self.cone = checks.number(cone, "cone", ge=0.0, le=100.0)
        self.crowd = Crowd(crowd_s, rate_hz)
        self.reset()

    def reset(self) -> None:
        """A new play: roles by robot order (as at kick-off) and fresh Navigators."""
        self.roles = [0, 1, 2]  # robot k plays ROLES[self.roles[k]]
        self.held = self.hold
        self.kicker: int | None = None  # the set play's robot; −1: none this play
        self.striking = [False] * 3  # robot k's strike begun
        self.script: setplay.Play = []
        self.played = 0  # the set play's ticks run
        self.lead.reset()
        self.crowd.reset()
        for nav in self.navigators:
            nav.reset()
        for nav in self.runners:
            nav.reset()

    def placement(self, foul: str, ours: bool,
                  ball: tuple[float, float]) -> list[tuple[float, float, float]] | None:
        """Where the team stands for ``foul`` (``Strategy.placement``): the places its set
        plays are written for (``setplay.placement``; None, the referee's default, for the
        league's free kick), the foul kept for the restart's first frame."""
        self.restart = (foul, bool(ours), (float(ball[0]), float(ball[1])))
        return setplay.placement(foul, ours, ball, self.seen)

    def places(self, frame: TeamFrame) -> tuple[tuple[float, float], ...]:
        """The goalkeeper's, the defender's and the attacker's places now
        (``soccer/assign``)."""
        return assign.places(self.robot, frame, self.keep_out)

    def aim(self, bx: float, by: float) -> tuple[float, float]:
        """The unit direction the ball at (bx, by) is to be pushed in (``attack.aim``)."""
        return attack.aim(self.robot, bx, by)

    def deflection(self, pose, frame: TeamFrame) -> tuple[float, float, float] | None:
        """Where a robot at ``pose`` stands to deflect the rolling ball, and the normal of
        the face to meet it with, or None (``deflection.where``)."""
        return deflection.where(self.robot, pose, frame)

    def assign(self, frame: TeamFrame, places=None) -> list[int]:
        """Each robot's role (an index into ROLES), with hysteresis (``places``: this
        frame's, where the caller has them; ``soccer/assign``)."""
        places = self.places(frame) if places is None else places
        self.still = self.still + 1 if keeper.lies_in_area(frame) else 0
        cost = assign.costs(frame.own, places, frame.ball[0])

        def total(order) -> float:
            return sum(cost[k][order[k]] for k in range(3))

        best = min(assign.orders(frame.own, self.roles, self.keeper_r), key=total)
        self.held += 1
        if (list(best) != self.roles and self.held >= self.hold
                and total(best) < total(self.roles) - self.switch_m):
            self.roles = list(best)
            self.held = 0
        return self.roles

    def act(self, frame: TeamFrame) -> list[tuple[float, float]]:
        """The wheel speeds of the three robots, each by its role, played on the frame
        brought ``lead`` ticks ahead; a set play's robot by its script."""
        self.seen = frame  # for a placement: the last frame, as the camera showed it
        frame = self.lead.ahead(frame)
        where = self.places(frame)
        self.ahead, self.where = frame, where  # what it played on, for the viewer (intent)
        roles = self.assign(frame, where)
        out = []
        everyone = [(p[0], p[1]) for p in frame.own + frame.opponents]
        speeds = frame.own_velocities + frame.opponent_velocities
        for k, pose in enumerate(frame.own):
            others = everyone[:k] + everyone[k + 1:]  # the centres: the Navigator takes (x, y)
            velocities = speeds[:k] + speeds[k + 1:]
            role = roles[k]
            if role == assign.GOALKEEPER:
                out.append(self._goalkeeper(k, pose, where[role], frame, others, velocities))
            elif role == assign.DEFENDER and self.support and frame.ball[0] > 0.5 * LENGTH:
                out.append(charge.support(self.robot, self.navigators[k], self.support, pose,
                                          frame.ball, others, velocities))
            elif role == assign.DEFENDER:
                out.append(self._defender(k, pose, where[role], frame, others, velocities))
            else:
                out.append(self._attacker(k, pose, frame, others, velocities))
        self.crowd.leave(self.robot, frame, roles, out)
        self._run_set_play(frame, out)
        self.lead.sent_now(out)
        return out

    def _run_set_play(self, frame: TeamFrame, out: list[tuple[float, float]]) -> None:
        """At a play's first frame, the set play chosen (``soccer/setplay``); while it
        runs, its robot's command in ``out`` is the script's."""
        if self.kicker is None:
            self.kicker, self.script = setplay.choose(
                frame, self.kick_off_play, self.free_ball_play, self.free_ball_mirrored,
                self.restart, self.robot, self.rate_hz)
            self.restart = None  # asked again before the next restart
        if self.played < len(self.script):
            out[self.kicker] = setplay.command(self.script, self.played,
                                               frame.own[self.kicker], frame)
            self.played += 1

    def _goalkeeper(self, k, pose, place, frame, others, velocities) -> tuple[float, float]:
        """The goalkeeper: a spin, a clear, a slide along its line, or to its place."""
        nav = self.navigators[k]
        stuck = self.still >= self.stuck  # a spin that has not moved it will not
        if not stuck and self.spin and (spun := self._spun(k, pose, frame)) is not None:
            return spun
        if keeper.clears(pose, frame, stuck):
            return (keeper.unstick(self.robot, pose, frame) if stuck
                    else keeper.clear(nav, pose, frame, others, velocities))
        if keeper.on_line(pose, place):
            nav.reset()
            y = keeper.short_of_mates(self.robot, k, pose, place[1], frame.own)
            return keeper.keep_line(self.robot, pose, y)
        cmd = nav.step(pose, place, others, velocities)
        return cmd.left, cmd.right

    def _defender(self, k, pose, place, frame, others, velocities) -> tuple[float, float]:
        """The defender: a deflection, a spin, the attacker's play in its own half behind
        the ball (``clear``), or to its place."""
        if self.deflect and (met := self._deflect(k, pose, frame, others, velocities)) is not None:
            return met
        if self.spin and (spun := self._spun(k, pose, frame)) is not None:
            return spun
        bx, by = frame.ball
        if (self.clear and bx < self.clear and pose[0] < bx
                and not in_goal_area(bx, by, left=True) and self._nearest_to_ball(k, frame)):
            return self._attack(k, pose, frame, others, velocities)
        cmd = self.navigators[k].step(pose, place, others, velocities)
        return cmd.left, cmd.right

    def _attacker(self, k, pose, frame, others, velocities) -> tuple[float, float]:
        """The attacker: a deflection, a spin in its own half (``clear``), or its play at
        the ball."""
        if self.deflect and (met := self._deflect(k, pose, frame, others, velocities)) is not None:
            return met
        if (self.spin and frame.ball[0] < self.clear
                and (spun := self._spun(k, pose, frame)) is not None):
            return spun
        return self._attack(k, pose, frame, others, velocities)

    def _deflect(self, k, pose, frame, others, velocities) -> tuple[float, float] | None:
        """To the place where robot k deflects the rolling ball, and there still, turning
        its face (``soccer/deflection``); None where the ball is not to be deflected."""
        way = deflection.where(self.robot, pose, frame)
        if way is None:
            return None
        return deflection.stand_in(self.robot, self.navigators[k], pose, way, others,
                                   velocities)

    def _spun(self, k: int, pose, frame: TeamFrame) -> tuple[float, float] | None:
        """Robot k's spin with the ball against it, or None (``soccer/spin``)."""
        return spin.spun(self.robot, k, pose, frame)

    def _nearest_to_ball(self, k: int, frame: TeamFrame) -> bool:
        """Whether robot k is the team's nearest to the ball."""
        bx, by = frame.ball
        d = [(p[0] - bx) ** 2 + (p[1] - by) ** 2 for p in frame.own]
        return d[k] <= min(d)

    def _attack(self, k, pose, frame, others, velocities) -> tuple[float, float]:
        """The attacker's play (``soccer/attack``): through the ball when pushing or lined
        up behind it, else round to behind it by the Navigator's approach."""
        nav = self.navigators[k]
        bx, by = frame.ball
        ux, uy = attack.aim(self.robot, bx, by)
        ex, ey = pose[0] - bx, pose[1] - by
        along, across = ex * ux + ey * uy, -ex * uy + ey * ux
        if ex * ex + ey * ey < self.charge * self.charge and (charge.behind_ball(
                along, across, self.cone) or attack.pressed(bx, by, frame.opponents,
                                                            frame.opponent_velocities)):
            return charge.charge(self.robot, k, pose, frame, self.contest, self.shoot,
                                 self.ahead_s)
        # Opponents at the ball are contested, not avoided; teammates (the first two of
        # ``others``) and the rest are obstacles.
        keep = self._avoided(others, bx, by)
        others = [others[j] for j in keep]
        velocities = [velocities[j] for j in keep]
        if 0.0 < -ex and ex * ex + ey * ey < self.push * self.push and attack.pushing(
                bx, by, -ex, -ey, frame.opponents, frame.opponent_velocities):
            return attack.through(self.robot, nav, self.guard, pose, frame, others, velocities)
        self.striking[k] = attack.strikes(self.striking[k], self.strike, pose, ex, ey, along,
                                          across)
        if self.striking[k]:
            return attack.through(self.robot, nav, self.guard, pose, frame, others, velocities)
        if along > -attack.WRONG_SIDE:  # on the wrong side: go round the ball, not through it
            others = others + [frame.ball]
            velocities = velocities + [frame.ball_velocity]
        return attack.round_to(self.robot, nav, self.runners[k], self.far, pose, frame, others,
                               velocities, ux, uy)

    def _avoided(self, others, bx: float, by: float) -> list[int]:
        """Which of ``others`` the attacker avoids: its teammates (the first two) and the
        opponents farther than ``contest`` from the ball."""
        near = self.contest * self.contest
        return [j for j, o in enumerate(others)
                if j < 2 or (o[0] - bx) ** 2 + (o[1] - by) ** 2 > near]
