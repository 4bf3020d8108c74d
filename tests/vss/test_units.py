"""FIRASim's units and frames (issue 30 item 1): the wheel radius, the ball's height, the
step in milliseconds, and both generations of its messages."""

import math
import select
import socket
import threading
from pathlib import Path

import pytest
from google.protobuf import json_format
from typer.testing import CliRunner

from pfnav.cli import app
from pfnav.errors import PfnavError
from pfnav.net import free_port
from pfnav.soccer.match import MatchConfig
from pfnav.vss import messages as m
from pfnav.vss.client import LATE, MAX_PACKET, VssClient
from pfnav.vss.fake import FakeSimulator
from pfnav.vss.frames import (
    BALL_RADIUS,
    FIRASIM_WHEEL_RADIUS,
    RSOCCER_WHEEL_RADIUS,
    step_ms,
    to_view,
    wheel_radius,
)

PROTO_2020 = Path(__file__).parent / "proto2020"


def _classes_2020() -> dict:
    """FIRASim's 2020 messages, built from tests/vss/proto2020 in a pool of their own
    (with the package's reader of the .proto files)."""
    return m.build({name: (PROTO_2020 / name).read_text("utf-8")
                    for name in ("common.proto", "packet.proto")})


OLD = _classes_2020()


class Recorder:
    """A strategy that keeps the frames it is shown and stands still."""

    def __init__(self):
        self.frames = []
        self.resets = 0

    def act(self, frame):
        self.frames.append(frame)
        return [(0.0, 0.0)] * 3

    def reset(self):
        self.resets += 1


def _recording(team="blue", **kw):
    client = VssClient(team, "idle", **kw)
    client.strategy = Recorder()
    return client


# -- the wheel radius ---------------------------------------------------------------------

def test_the_wheel_radii_by_name_and_number():
    assert FIRASIM_WHEEL_RADIUS == 0.02 and RSOCCER_WHEEL_RADIUS == 0.026
    assert wheel_radius("firasim") == 0.02 and wheel_radius("RSoccer") == 0.026
    assert wheel_radius("0.022") == 0.022 and wheel_radius(0.03) == 0.03
    for bad in ("0", "-0.02", "nan", "inf", "0.2", "wheel", "", True, None, math.nan):
        with pytest.raises(PfnavError, match="^--wheel-radius: expected a wheel radius"):
            wheel_radius(bad)
    with pytest.raises(PfnavError, match="--wheel-radius"):
        VssClient("blue", "idle", wheel_radius=0.0)
    with pytest.raises(PfnavError, match="--wheel-radius"):
        FakeSimulator(MatchConfig(seconds=0.1), wheel_radius="big")


@pytest.mark.parametrize("radius,metres", [(None, 0.02), ("firasim", 0.02),
                                           ("rsoccer", 0.026), (0.03, 0.03)])
def test_the_client_sends_m_s_over_the_wheel_radius(radius, metres):
    client = VssClient("blue", "idle") if radius is None else \
        VssClient("blue", "idle", wheel_radius=radius)
    out = m.Packet.FromString(client.packet([(0.6, -0.3)] * 3))
    for c in out.cmd.robot_commands:
        assert c.wheel_left == pytest.approx(0.6 / metres)
        assert c.wheel_right == pytest.approx(-0.3 / metres)


def _drive(remote: str, omega: float, **kw) -> list:
    """A fake simulator's match of 0.5 s with a team on the sockets that answers every
    frame with ``omega`` rad/s on both wheels of its robot 0 (the others still); the
    frames it was sent."""
    vision, commands = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(vision)
    config = MatchConfig(seconds=0.5, blue="idle", yellow="idle")
    fake = FakeSimulator(config, remote, vision, commands, wait_s=2.0, **kw)
    seen = []
    stop = threading.Event()
    reply = m.Packet()
    for k in range(3):
        w = omega if k == 0 else 0.0
        reply.cmd.robot_commands.add(id=k, yellowteam=remote == "yellow", wheel_left=w,
                                     wheel_right=w)

    def team():
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        while not stop.is_set():
            ready, _, _ = select.select([listener], [], [], 0.05)
            if ready:
                seen.append(m.Environment.FromString(listener.recv(MAX_PACKET)))
                out.sendto(reply.SerializeToString(), commands)
        out.close()

    worker = threading.Thread(target=team, daemon=True)
    worker.start()
    try:
        fake.play()
    finally:
        stop.set()
        worker.join()
        fake.close()
        listener.close()
    assert fake.stats["frames"] == 30 and fake.stats["waits"] == 0
    assert fake.stats["refused"] == 0
    return seen


@pytest.mark.parametrize("remote", ["blue", "yellow"])
@pytest.mark.parametrize("radius,metres", [(None, 0.02), ("rsoccer", 0.026), ("0.022", 0.022)])
def test_a_wheel_command_in_rad_s_drives_the_fake_robot_at_omega_times_the_radius(
        remote, radius, metres):
    omega = 15.0  # 0.3 m/s on FIRASim's wheel: under the top speed, 1.2 m/s
    kw = {} if radius is None else {"wheel_radius": radius}
    frames = _drive(remote, omega, **kw)
    robot = [(e.step, (e.frame.robots_blue if remote == "blue" else
                       e.frame.robots_yellow)[0]) for e in frames]
    # Up to speed (7.6 m/s² reaches 0.39 m/s in 0.05 s) and before robot 0 meets its
    # neighbour (0.19 m ahead): frames 8 to 25, over the steps' milliseconds.
    (t0, a), (t1, b) = robot[8], robot[25]
    speed = math.hypot(b.x - a.x, b.y - a.y) / ((t1 - t0) * 1e-3)
    assert speed == pytest.approx(omega * metres, rel=0.01)
    assert math.hypot(b.vx, b.vy) == pytest.approx(omega * metres, rel=0.01)  # as it says
    # Forward: along the robot's heading, towards the other goal.
    assert (b.x - a.x) * (1 if remote == "blue" else -1) > 0


def test_the_fake_takes_a_league_teams_wheel_speeds():
    # League team code sends up to about 190 rad/s (FIRASim's motors' target speed): taken,
    # and held by the physics to the top speed, not refused.
    fake = FakeSimulator(MatchConfig(seconds=1.0), "blue", commands=("127.0.0.1", free_port()))
    try:
        p = m.Packet()
        p.cmd.robot_commands.add(id=1, wheel_left=190.0, wheel_right=-190.0)
        assert fake._take(p.SerializeToString())
        assert fake.stats["refused"] == 0 and fake.held[1] == pytest.approx((3.8, -3.8))
    finally:
        fake.close()


# -- the ball's height, the step in milliseconds ---------------------------------------------

def _first_frame(**kw) -> bytes:
    vision = ("127.0.0.1", free_port())
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(vision)
    fake = FakeSimulator(MatchConfig(seconds=1 / 60), "blue", vision,
                         ("127.0.0.1", free_port()), wait_s=0.01, **kw)
    try:
        fake.play()
        ready, _, _ = select.select([listener], [], [], 1.0)
        assert ready
        return listener.recv(MAX_PACKET)
    finally:
        fake.close()
        listener.close()


def test_the_fakes_ball_is_at_its_radius_and_seen_through_json():
    env = m.Environment.FromString(_first_frame())  # through a socket on 127.0.0.1
    assert env.frame.ball.z == BALL_RADIUS == 0.0215
    # The kick-off: the ball still, on the centre mark. protobuf's JSON conversion drops
    # the fields at their defaults: the ball's z is what is left of it.
    assert (env.frame.ball.x, env.frame.ball.y, env.frame.ball.vx) == (0.0, 0.0, 0.0)
    ball = json_format.MessageToDict(env)["frame"]["ball"]
    assert ball == {"z": 0.0215}


def test_the_fakes_step_is_its_simulated_time_in_milliseconds():
    assert [step_ms(k, 60.0) for k in range(5)] == [0, 17, 33, 50, 67]
    assert step_ms(60, 60.0) == 1000 and step_ms(3600, 60.0) == 60_000
    assert step_ms(40, 40.0) == 1000
    fake = FakeSimulator(MatchConfig(seconds=2.0), "blue", commands=("127.0.0.1", free_port()))
    try:
        steps = []
        for _ in range(61):
            steps.append(m.Environment.FromString(fake.environment()).step)
            fake.game.settle(fake.game.tick(dict(fake.held)))
        assert steps[:4] == [0, 17, 33, 50] and steps[60] == 1000
    finally:
        fake.close()
    # A match's rate is at most 1000 Hz: each frame's step is its own millisecond.
    assert len({step_ms(k, 1000.0) for k in range(5000)}) == 5000
    with pytest.raises(PfnavError, match="rate_hz"):
        MatchConfig(seconds=0.1, rate_hz=1001.0)


def _env(step, x=0.1, vx=0.0, robots_vx=0.0, generation=2021, ball=True):
    """A vision packet: the ball at (x, -0.2), blue's robots at -0.5 + 0.2 k and yellow's
    at 0.5 - 0.2 k, each moved by ``x`` - 0.1 too; velocities only in the 2021 kind."""
    if generation == 2020:
        e = OLD["Environment"](step=step)
    else:
        e = m.Environment(step=step)
    if ball:
        e.frame.ball.x, e.frame.ball.y, e.frame.ball.z = x, -0.2, BALL_RADIUS
        if generation == 2021:
            e.frame.ball.vx = vx
    shift = x - 0.1
    for k in range(3):
        blue = e.frame.robots_blue.add(robot_id=k, x=-0.5 + 0.2 * k + shift, y=0.1,
                                       orientation=0.3)
        yellow = e.frame.robots_yellow.add(robot_id=k, x=0.5 - 0.2 * k + shift, y=-0.1,
                                           orientation=3.0)
        if generation == 2021:
            blue.vx = yellow.vx = robots_vx
    return e.SerializeToString()


def test_the_client_reads_the_step_as_milliseconds():
    client = _recording()
    for k in range(61):
        assert client.handle(_env(step_ms(k, 60.0))) is not None
    times = [f.t for f in client.strategy.frames]
    assert times[0] == 0.0 and times[60] == 1.0 and times[1] == 0.017
    # A frame 200 ms old is late (dropped), not a restart; at 60 Hz that is 12 frames.
    assert LATE == 250
    assert client.handle(_env(800)) is None and client.stats["resyncs"] == 0


def test_the_client_follows_firasim_back_to_zero():
    client = _recording()
    for step in range(0, 5001, 16):
        client.handle(_env(step))
    assert client.stats["resyncs"] == 0 and client.strategy.frames[-1].t == 4.992
    assert client.handle(_env(16)) is not None  # FIRASim restarted: its clock from 0
    assert client.stats["resyncs"] == 1 and client.strategy.frames[-1].t == 0.016
    assert client.strategy.resets == 1
    assert all(client.handle(_env(s)) is not None for s in (32, 48, 64))
    assert client.strategy.frames[-1].t == 0.064 and client.stats["resyncs"] == 1


def test_a_restart_within_the_late_window_costs_one_frame():
    # FIRASim restarted 200 ms after its start: its next frames (16, 32, ...) are behind
    # the last by less than LATE. The first is dropped as late; the second, after it, is
    # the restart.
    client = _recording()
    for step in range(0, 201, 16):
        client.handle(_env(step))
    dropped = client.stats["dropped"]
    assert client.handle(_env(16)) is None
    assert client.handle(_env(32)) is not None
    assert client.stats["resyncs"] == 1 and client.stats["dropped"] == dropped + 1
    assert client.strategy.frames[-1].t == 0.032
    assert client.handle(_env(48)) is not None and client.stats["resyncs"] == 1
    # A late frame and then the one before the last again is not a restart.
    client.handle(_env(64))
    assert client.handle(_env(48)) is None and client.handle(_env(64)) is None
    assert client.stats["resyncs"] == 1


# -- both generations of the messages ---------------------------------------------------------

def test_the_two_generations_read_each_other():
    old = OLD["Environment"].FromString(_env(1000, vx=0.4, robots_vx=0.3))  # 2021 → 2020
    assert old.step == 1000 and old.frame.ball.x == 0.1 and len(old.frame.robots_blue) == 3
    assert old.frame.robots_yellow[2].x == pytest.approx(0.1)
    new = m.Environment.FromString(_env(1000, generation=2020))  # 2020 → 2021
    assert new.step == 1000 and new.frame.ball.z == BALL_RADIUS
    assert new.frame.robots_blue[1].x == pytest.approx(-0.3)
    assert new.frame.robots_blue[1].vx == 0.0 and new.goals_blue == 0


@pytest.mark.parametrize("team", ["blue", "yellow"])
def test_a_2020_frames_velocities_are_told_from_the_positions(team):
    # Everything moves along +x at 0.6 m/s: 0.01 m a frame of 1/60 s.
    client = _recording(team)
    sign = 1.0 if team == "blue" else -1.0  # yellow's view is turned half round
    for k in range(8):
        assert client.handle(_env(step_ms(k, 60.0), x=0.1 + 0.01 * k, generation=2020))
    frames = client.strategy.frames
    assert frames[0].ball_velocity == (0.0, 0.0)  # nothing to tell it from yet
    for f in frames[3:]:
        # Over the steps' milliseconds (50 or 51 a 3 frames): 0.6 m/s to 2 %.
        assert f.ball_velocity[0] == pytest.approx(sign * 0.6, rel=0.02)
        for v in f.own_velocities + f.opponent_velocities:
            assert v[0] == pytest.approx(sign * 0.6, rel=0.02) and v[1] == pytest.approx(0.0)
    assert client.stats["dropped"] == 0 and client.stats["restarts"] == 0


def test_a_2021_frames_velocities_are_taken_as_sent():
    client = _recording()
    for k in range(5):
        client.handle(_env(step_ms(k, 60.0), x=0.1 + 0.01 * k, vx=0.25, robots_vx=-0.1))
    f = client.strategy.frames[-1]
    assert f.ball_velocity == (0.25, 0.0)
    assert all(v == (-0.1, 0.0) for v in f.own_velocities + f.opponent_velocities)


def test_a_2020_restart_starts_the_velocities_again():
    client = _recording()
    for k in range(5):
        client.handle(_env(step_ms(k, 60.0), x=0.1 + 0.01 * k, generation=2020))
    client.handle(_env(step_ms(5, 60.0), x=0.5, generation=2020))  # carried 0.35 m
    assert client.stats["restarts"] == 1
    assert client.strategy.frames[-1].ball_velocity == (0.0, 0.0)
    client.handle(_env(step_ms(6, 60.0), x=0.51, generation=2020))
    assert client.strategy.frames[-1].ball_velocity[0] == pytest.approx(0.6, rel=0.02)


def test_a_ball_missing_from_a_frame_stays_where_it_was():
    # FIRASim's vanishing ball: the frame has no ball; it is where it was last seen, not at
    # the centre, and its disappearance is no restart.
    client = _recording()
    client.handle(_env(0, x=0.3))
    client.handle(_env(17, x=0.3, ball=False))
    f = client.strategy.frames[-1]
    assert f.ball == pytest.approx(to_view(0.3, -0.2, 0.0, False)[:2])
    assert client.stats["restarts"] == 0 and client.stats["dropped"] == 0


def test_a_client_plays_a_2020_simulator_through_the_sockets():
    vision, commands = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(commands)
    client = _recording("yellow", vision=vision, commands=commands)
    client.open()
    replies = []

    def simulator():  # FIRASim of 2020: no velocities, no goals
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for k in range(20):
            out.sendto(_env(step_ms(k, 60.0), x=0.1 + 0.01 * k, generation=2020), vision)
            ready, _, _ = select.select([listener], [], [], 2.0)
            if ready:
                replies.append(m.Packet.FromString(listener.recv(MAX_PACKET)))
        out.close()

    worker = threading.Thread(target=simulator, daemon=True)
    worker.start()
    try:
        client.run(seconds=10.0, until=lambda: not worker.is_alive())
    finally:
        worker.join()
        client.close()
        listener.close()
    assert len(replies) == 20 and all(len(p.cmd.robot_commands) == 3 for p in replies)
    assert all(c.yellowteam for p in replies for c in p.cmd.robot_commands)
    assert client.strategy.frames[-1].ball_velocity[0] == pytest.approx(-0.6, rel=0.02)


# -- the commands ---------------------------------------------------------------------------

@pytest.mark.parametrize("command", ["vss", "fake-sim"])
@pytest.mark.parametrize("value", ["0", "-0.02", "nan", "inf", "1", "wheel", ""])
def test_a_bad_wheel_radius_is_one_line_and_exit_2(command, value):
    r = CliRunner().invoke(app, [command, "--wheel-radius", value, "--seconds", "0.1"])
    assert r.exit_code == 2, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("pfnav: error: --wheel-radius: expected")


@pytest.mark.parametrize("value,said", [(None, "0.02 m wheel"), ("rsoccer", "0.026 m wheel"),
                                        ("0.025", "0.025 m wheel")])
def test_the_commands_say_the_wheel_radius_they_use(value, said):
    extra = [] if value is None else ["--wheel-radius", value]
    vision, commands = free_port(), free_port()
    where = ["--vision", f"127.0.0.1:{vision}", "--commands", f"127.0.0.1:{commands}"]
    r = CliRunner().invoke(app, ["vss", "--seconds", "0.1", *where, *extra])
    assert r.exit_code == 0, r.output
    assert said in r.stderr
    r = CliRunner().invoke(app, ["fake-sim", "--seconds", "0.05", "--wait", "0.01", *where,
                                 *extra])
    assert r.exit_code == 0, r.output
    assert said in r.stderr
