import ipaddress
import math
import select
import socket
import threading
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from pfnav.bench.vss import through_sockets
from pfnav.cli import app
from pfnav.errors import PfnavError
from pfnav.net import free_port
from pfnav.soccer.match import MatchConfig, play
from pfnav.vss import messages as m
from pfnav.vss.client import LATE, LATENCY_SAMPLES, LEAP, MAX_PACKET, Latency, VssClient, address
from pfnav.vss.fake import MAX_COMMAND, FakeSimulator
from pfnav.vss.frames import to_m_s, to_rad_s, to_view

# Packet{cmd{robot_commands{id 2, yellowteam, wheel_left 10, wheel_right -3.5}}}, encoded
# by hand from the wire format: field 1 (len 24) { field 1 (len 22) { 08 02, 10 01,
# 31 <10.0 as a little-endian double>, 39 <-3.5> } }.
PACKET = bytes.fromhex("0a18" "0a16" "0802" "1001" "31" "0000000000002440" "39" "0000000000000cc0")


def test_a_known_packet_round_trips():
    p = m.Packet()
    p.cmd.robot_commands.add(id=2, yellowteam=True, wheel_left=10.0, wheel_right=-3.5)
    assert p.SerializeToString() == PACKET
    back = m.Packet.FromString(PACKET)
    c = back.cmd.robot_commands[0]
    assert (c.id, c.yellowteam, c.wheel_left, c.wheel_right) == (2, True, 10.0, -3.5)


def test_the_messages_have_the_protocols_field_numbers():
    fields = {f.name: f.number for f in m.Environment.DESCRIPTOR.fields}
    assert fields == {"step": 1, "frame": 2, "field": 3, "goals_blue": 4, "goals_yellow": 5}
    robot = {f.name: f.number for f in m.Robot.DESCRIPTOR.fields}
    assert robot["robot_id"] == 1 and robot["orientation"] == 4 and robot["vorientation"] == 7
    command = {f.name: f.number for f in m.Command.DESCRIPTOR.fields}
    assert command == {"id": 1, "yellowteam": 2, "wheel_left": 6, "wheel_right": 7}
    assert m.Packet.DESCRIPTOR.full_name == "fira_message.sim_to_ref.Packet"
    assert m.Replacement.DESCRIPTOR.fields_by_name["robots"].message_type.full_name == \
        "fira_message.sim_to_ref.RobotReplacement"


def test_the_frame_conversion_for_both_teams():
    assert to_view(0.7, 0.0, 0.0, yellow=False) == pytest.approx((1.45, 0.65, 0.0))
    x, y, th = to_view(0.7, 0.0, 0.0, yellow=True)
    assert (x, y) == pytest.approx((0.05, 0.65)) and abs(th) == pytest.approx(math.pi)
    assert to_m_s(to_rad_s(1.2, 0.02), 0.02) == pytest.approx(1.2) and to_rad_s(0.02, 0.02) == 1.0


def _env(step=0, robots=3, **ball):
    e = m.Environment(step=step)
    e.frame.ball.x, e.frame.ball.y = ball.get("x", 0.1), ball.get("y", -0.2)
    for k in range(robots):
        e.frame.robots_blue.add(robot_id=k, x=-0.5 + 0.2 * k, y=0.1, orientation=0.3)
        e.frame.robots_yellow.add(robot_id=k, x=0.5 - 0.2 * k, y=-0.1, orientation=3.0)
    return e


def test_the_client_replies_with_three_commands_in_rad_s():
    client = VssClient("yellow", "chaser")
    out = m.Packet.FromString(client.handle(_env().SerializeToString()))
    cmds = out.cmd.robot_commands
    assert [c.id for c in cmds] == [0, 1, 2] and all(c.yellowteam for c in cmds)
    assert all(abs(c.wheel_left) <= 1.2 / 0.02 + 1e-9 for c in cmds)


@pytest.mark.parametrize("data", [
    b"", b"\xff\xff\xff garbage", _env().SerializeToString()[:7],  # truncated
    _env(x=math.nan).SerializeToString(),
])
def test_bad_packets_are_dropped_and_the_last_good_frame_kept(data):
    client = VssClient("blue", "chaser")
    assert client.handle(_env(step=5).SerializeToString()) is not None
    kept = client.own
    assert client.handle(data) is None
    assert client.own == kept and client.stats["dropped"] == 1


def test_a_late_packet_is_dropped_and_a_missing_robot_stays_where_it_was():
    client = VssClient("blue", "chaser")
    client.handle(_env(step=5).SerializeToString())
    assert client.handle(_env(step=4).SerializeToString()) is None  # late
    assert client.handle(_env(step=5).SerializeToString()) is None  # repeated
    partial = _env(step=6)
    del partial.frame.robots_blue[2]
    frame = client.frame(partial.SerializeToString())
    assert frame.own[2] == pytest.approx(to_view(-0.1, 0.1, 0.3, yellow=False))
    first = VssClient("blue", "chaser")
    assert first.handle(_env(robots=2).SerializeToString()) is None  # never seen: none kept


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=300))
def test_no_bytes_crash_the_client(data):
    client = VssClient("blue", "chaser")
    out = client.handle(data)
    assert out is None or m.Packet.FromString(out).cmd.robot_commands


def test_a_jump_is_a_restart_and_resets_the_strategy():
    client = VssClient("blue", "pfnav")
    client.handle(_env(step=1).SerializeToString())
    moved = _env(step=2, x=0.5)  # the ball carried 0.4 m in a frame
    client.handle(moved.SerializeToString())
    assert client.stats["restarts"] == 1


def test_silent_vision_stops_the_robots():
    commands = ("127.0.0.1", free_port())
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(commands)
    client = VssClient("blue", "chaser", ("127.0.0.1", free_port()), commands, silence_s=0.1)
    try:
        stats = client.run(seconds=0.4)
        ready, _, _ = select.select([listener], [], [], 1.0)
        assert ready and stats["stops"] == 1
        stop = m.Packet.FromString(listener.recv(4096))
        assert all(c.wheel_left == 0.0 == c.wheel_right for c in stop.cmd.robot_commands)
    finally:
        client.close()
        listener.close()


@pytest.mark.slow
def test_a_match_through_the_sockets_is_the_match_in_process():
    config = MatchConfig(seconds=10.0, seed=3, blue="pfnav", yellow="chaser")
    result, stats, client = through_sockets(config, "blue", "pfnav")
    local = play(config)
    assert stats["frames"] == 600 and stats["waits"] == 0 and client.stats["dropped"] == 0
    assert len(result.ticks) == len(local.ticks)
    # The frames' conversions (corner to centre and back, m/s to rad/s and back) round
    # the last bits; the same match to a micrometre for its first two seconds, until
    # play amplifies them (a choice of the Navigators' windows flips on a last bit, and
    # the match goes its own way: the score and the goals' times need not be the same).
    for a, b in zip(result.ticks[:120], local.ticks[:120]):
        assert max(math.hypot(p[0] - q[0], p[1] - q[1]) for p, q in zip(a[1], b[1])) < 1e-6
    assert sorted(client.latency)[len(client.latency) // 2] < 0.01


@pytest.mark.parametrize("text,words", [
    ("255.255.255.255:1", "not a unicast"),
    ("10002", "expected HOST:PORT"), ("127.0.0.1:0", "port"), ("host.example:20", "IPv4"),
])
def test_addresses_are_unicast_ipv4_only(text, words):
    with pytest.raises(PfnavError, match=words):
        address(text, "--vision")
    assert address("localhost:20011", "--commands") == ("127.0.0.1", 20011)


def test_only_unicast_addresses_are_taken():
    # An address in each /8 of IPv4, and its two ends, each made from its number and only
    # handed to the check (no socket is made): the multicast ones, the broadcast and the
    # all-interfaces address are refused, and the rest taken.
    refused = 0
    for n in [0, *((k << 24) + 1 for k in range(256)), 2 ** 32 - 1]:
        ip = ipaddress.IPv4Address(n)
        if ip.is_multicast or ip.is_unspecified or n == 2 ** 32 - 1:
            refused += 1
            with pytest.raises(PfnavError, match="not a unicast"):
                address(f"{ip}:10002", "--vision")
        else:
            assert address(f"{ip}:10002", "--vision") == (str(ip), 10002)
    assert refused == 2 + 16  # the two ends, and the 16 multicast /8s


def test_the_fake_refuses_what_it_cannot_play():
    with pytest.raises(PfnavError, match="--remote"):
        FakeSimulator(MatchConfig(), "red")
    # (yellow on the left it plays: FIRASim's frame turned, tests/vss/test_fake_league.py)


@pytest.mark.parametrize("args,words", [
    (["vss", "--team", "red"], "--team"), (["vss", "--vision", "255.255.255.255:10002"], "unicast"),
    (["vss", "--strategy", "nobody"], "--strategy: unknown strategy"),
    (["vss", "--seconds", "-1"], "--seconds"), (["fake-sim", "--remote", "x"], "--remote"),
    (["vss", "--rate", "0", "--seconds", "1"], "--rate"), (["vss", "--rate", "nan"], "--rate"),
    (["vss", "--rate", "-60"], "--rate"), (["vss", "--rate", "1e300"], "--rate"),
    (["vss", "--silence", "nan"], "--silence"), (["vss", "--seconds", "nan"], "--seconds"),
    (["fake-sim", "--seconds", "0"], "--seconds"),
])
def test_bad_input_is_one_line_and_exit_2(args, words):
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 2, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and words in lines[0]


def test_bench_vss_prints_its_latency():
    import json

    r = CliRunner().invoke(app, ["bench", "vss", "--seconds", "1", "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["frames"] == 60 and data["latency_median_ms"] > 0
    assert data["score_sockets"] == data["score_in_process"]


# -- issue 27: hostile packets, the step counter, bounded latency, the fake's commands ------

def _finite_commands(out: bytes | None) -> bool:
    if out is None:
        return True
    cmds = m.Packet.FromString(out).cmd.robot_commands
    return len(cmds) == 3 and all(math.isfinite(c.wheel_left) and math.isfinite(c.wheel_right)
                                  for c in cmds)


def _set_robot(e, team, k, **values):
    robot = (e.frame.robots_blue if team == "blue" else e.frame.robots_yellow)[k]
    for key, value in values.items():
        setattr(robot, key, value)
    return e


@pytest.mark.parametrize("strategy", ["pfnav", "chaser"])
@pytest.mark.parametrize("bad", [
    lambda e: setattr(e.frame.ball, "x", 1e300),  # the fuzz report's S6: OverflowError
    lambda e: setattr(e.frame.ball, "y", -10.5),
    lambda e: setattr(e.frame.ball, "vx", 1e300),
    lambda e: _set_robot(e, "blue", 1, x=1e300),
    lambda e: _set_robot(e, "yellow", 2, y=-3.4e38),
    lambda e: _set_robot(e, "yellow", 0, x=10.01),
    lambda e: _set_robot(e, "blue", 0, orientation=math.inf),
    lambda e: _set_robot(e, "blue", 2, orientation=math.nan),
    lambda e: _set_robot(e, "yellow", 1, vy=-math.inf),
])
def test_an_absurd_coordinate_is_a_bad_frame_dropped_and_counted(bad, strategy):
    client = VssClient("blue", strategy)
    assert client.handle(_env(step=1).SerializeToString()) is not None
    kept = client.own
    e = _env(step=2)
    bad(e)
    assert client.handle(e.SerializeToString()) is None
    assert client.stats["dropped"] == 1 and client.own == kept
    assert client.handle(_env(step=3).SerializeToString()) is not None  # and on it goes


def test_coordinates_up_to_ten_metres_are_frames():
    client = VssClient("blue", "pfnav")
    e = _env(step=1, x=-10.0, y=10.0)
    _set_robot(e, "yellow", 0, x=9.99, orientation=1e300)  # any finite angle: wrapped
    assert _finite_commands(client.handle(e.SerializeToString()))
    assert client.stats["dropped"] == 0


def _hostile():
    many = _env(step=7, robots=3)
    for k in range(2000):
        many.frame.robots_blue.add(robot_id=k, x=0.001 * k, y=0.0)
    huge_ids = _env(step=8, robots=3)
    huge_ids.frame.robots_yellow.add(robot_id=2 ** 32 - 1, x=1e300, y=math.nan)
    big = many.SerializeToString()
    return [big, big[:len(big) // 2], huge_ids.SerializeToString(),
            _env(step=9).SerializeToString() + b"\x00" * 65000,
            bytes(range(256)) * 256]


@pytest.mark.parametrize("strategy", ["pfnav", "chaser"])
@pytest.mark.parametrize("team", ["blue", "yellow"])
def test_the_fuzz_reports_hostile_packets_are_survived(team, strategy):
    client = VssClient(team, strategy)
    client.handle(_env(step=1).SerializeToString())
    for data in _hostile():
        assert len(data) <= 2 ** 17 and _finite_commands(client.handle(data))
    assert client.stats["bad_commands"] == 0


_NUMBER = st.one_of(
    st.floats(-1.0, 1.0),
    st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 3.4e38, 1e-300, 10.0,
                     -10.0, 9.999, 10.001, 100.0, -100.0, 101.0]),
    st.floats(allow_nan=True, allow_infinity=True))
_ROBOT = st.tuples(st.one_of(st.integers(0, 3), st.integers(0, 2 ** 32 - 1)),
                   _NUMBER, _NUMBER, _NUMBER, _NUMBER, _NUMBER)


@st.composite
def _environments(draw):
    e = m.Environment(step=draw(st.one_of(st.integers(0, 40), st.integers(0, 2 ** 32 - 1))))
    if draw(st.booleans()):
        for key in ("x", "y", "vx", "vy"):
            setattr(e.frame.ball, key, draw(_NUMBER))
    for team in (e.frame.robots_blue, e.frame.robots_yellow):
        for rid, x, y, th, vx, vy in draw(st.lists(_ROBOT, max_size=5)):
            team.add(robot_id=rid, x=x, y=y, orientation=th, vx=vx, vy=vy)
    e.goals_blue = draw(st.integers(0, 2 ** 32 - 1))
    return e.SerializeToString()


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(["blue", "yellow"]), st.sampled_from(["pfnav", "chaser"]),
       st.lists(st.one_of(_environments(), st.binary(max_size=200)), min_size=1,
                max_size=4))
def test_no_environment_makes_the_client_raise_or_send_a_non_finite_command(team, strategy,
                                                                            packets):
    client = VssClient(team, strategy)
    client.handle(_env(step=3).SerializeToString())
    for data in packets:
        assert _finite_commands(client.handle(data))
    # Finite because the frames were checked, not because NaN was masked on the way out.
    assert client.stats["bad_commands"] == 0


def test_a_strategys_non_finite_speeds_are_sent_as_a_stop_and_counted():
    client = VssClient("blue", "chaser")
    out = m.Packet.FromString(client.packet([(math.nan, 1.0), (0.5, 0.5), (math.inf, "x")]))
    wheels = [(c.wheel_left, c.wheel_right) for c in out.cmd.robot_commands]
    assert wheels == [(0.0, 0.0), (to_rad_s(0.5, 0.02), to_rad_s(0.5, 0.02)), (0.0, 0.0)]
    assert client.stats["bad_commands"] == 2


def test_a_hostile_step_is_a_resync_not_a_permanent_blind():
    # The fuzz report's S7 reproducer: one packet with step 2**32 - 1 blinded the client.
    client = VssClient("blue", "pfnav")
    client.handle(_env(step=1).SerializeToString())
    client.handle(_env(step=2 ** 32 - 1).SerializeToString())
    answered = sum(client.handle(_env(step=s).SerializeToString()) is not None
                   for s in range(2, 102))
    assert answered == 100 and client.stats["resyncs"] == 2


def test_a_simulator_restart_resynchronises_and_late_frames_are_still_dropped():
    client = VssClient("blue", "chaser")
    for s in range(1, 1001):
        client.handle(_env(step=s).SerializeToString())
    assert client.stats["dropped"] == 0
    late = 1000 - LATE
    assert client.handle(_env(step=late).SerializeToString()) is None  # late: dropped
    assert client.handle(_env(step=1000).SerializeToString()) is None  # repeated
    assert client.stats["resyncs"] == 0
    assert client.handle(_env(step=0).SerializeToString()) is not None  # FIRASim restarted
    assert client.stats["resyncs"] == 1 and client.step == 0
    assert all(client.handle(_env(step=s).SerializeToString()) is not None
               for s in range(1, 50))
    assert client.handle(_env(step=49 + LEAP).SerializeToString()) is not None  # a gap
    assert client.stats["resyncs"] == 1
    assert client.handle(_env(step=50 + 2 * LEAP).SerializeToString()) is not None  # a leap
    assert client.stats["resyncs"] == 2


def test_the_latency_keeps_bounded_memory_and_its_statistics():
    small = Latency(size=1000)  # samples in µs here, for exact numbers
    for k in range(1000):
        small.add(float(k))
    assert small.median == 499.5 and small.quantile(0.99) == 990.0  # exact: all kept
    lat = Latency(size=1000)
    for k in range(100_000):  # a long run: 100,000 frames
        lat.add(float(k % 1000))
    assert len(lat.samples) == 1000 and lat.count == 100_000
    assert lat.max == 999.0 and lat.mean == pytest.approx(499.5)  # of every sample
    assert lat.median == pytest.approx(500.0, abs=50.0)  # of a uniform sample of the run
    assert lat.quantile(0.99) == pytest.approx(990.0, abs=10.0)
    client = VssClient("blue", "chaser")
    assert isinstance(client.latency, Latency) and client.latency.size == LATENCY_SAMPLES


def test_the_clients_latency_stays_bounded_over_a_flood_of_frames():
    vision, commands = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    client = VssClient("blue", "chaser", vision, commands)
    client.latency = Latency(size=100)
    client.open()
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        def flood():
            for s in range(1, 1001):
                sender.sendto(_env(step=s).SerializeToString(), vision)
                if s % 50 == 0:
                    time.sleep(0.005)  # let the client keep up: UDP drops an overrun
        worker = threading.Thread(target=flood, daemon=True)
        worker.start()
        client.run(seconds=3.0, until=lambda: client.stats["received"] >= 1000)
        worker.join()
    finally:
        client.close()
        sender.close()
    assert client.latency.count > 500 and len(client.latency.samples) == 100


def _bad_commands(yellow: bool) -> bytes:
    p = m.Packet()
    for k, (left, right) in enumerate([(math.nan, 1.0), (math.inf, -math.inf), (1e300, 0.0)]):
        p.cmd.robot_commands.add(id=k, yellowteam=yellow, wheel_left=left, wheel_right=right)
    return p.SerializeToString()


@pytest.mark.parametrize("remote", ["blue", "yellow"])
def test_the_fake_refuses_non_finite_and_absurd_commands(remote):
    fake = FakeSimulator(MatchConfig(seconds=1.0), remote, commands=("127.0.0.1", free_port()))
    try:
        good = m.Packet()
        good.cmd.robot_commands.add(id=0, yellowteam=remote == "yellow",
                                    wheel_left=MAX_COMMAND, wheel_right=-MAX_COMMAND)
        assert fake._take(good.SerializeToString()) and fake.stats["refused"] == 0
        assert fake._take(_bad_commands(remote == "yellow"))
        assert fake.stats["refused"] == 3 and set(fake.held.values()) == {(0.0, 0.0)}
        for _ in range(30):
            fake.game.settle(fake.game.tick(dict(fake.held)))
        poses, ball, ball_v = fake.game.physics.state()
        assert all(math.isfinite(v) for v in [*sum(map(list, poses), []), *ball, *ball_v])
    finally:
        fake.close()


def test_the_fake_over_udp_keeps_nan_out_and_names_the_socket_team_remote():
    vision, commands = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(vision)
    fake = FakeSimulator(MatchConfig(seconds=0.5, blue="idle", yellow="chaser"), "blue",
                         vision, commands, wait_s=1.0)
    stop = threading.Event()

    def reply():  # a hostile client: NaN, inf and 1e300 for every frame
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        while not stop.is_set():
            ready, _, _ = select.select([listener], [], [], 0.05)
            if ready:
                listener.recv(MAX_PACKET)
                out.sendto(_bad_commands(False), commands)
        out.close()

    worker = threading.Thread(target=reply, daemon=True)
    worker.start()
    try:
        result = fake.play()
    finally:
        stop.set()
        worker.join()
        fake.close()
        listener.close()
    assert fake.stats["frames"] == 30 and fake.stats["refused"] == 3 * fake.stats["packets"]
    assert fake.stats["packets"] >= 25
    assert all(math.isfinite(d) for d in result.distance_m)
    assert result.report()["blue"] == "remote" and "blue (remote)" in result.summary()


def test_vss_says_where_it_listens_and_sends():
    vision, commands = free_port(), free_port()
    r = CliRunner().invoke(app, ["vss", "--seconds", "0.2", "--vision", f"127.0.0.1:{vision}",
                                 "--commands", f"localhost:{commands}"])
    assert r.exit_code == 0, r.output
    lines = r.stderr.splitlines()
    assert len(lines) == 1
    assert f"listening for vision on 127.0.0.1:{vision}" in lines[0]
    assert f"sending commands to 127.0.0.1:{commands}" in lines[0]
    assert r.stdout.startswith("received 0, dropped 0")


def test_fake_sim_names_the_socket_team_remote():
    vision, commands = free_port(), free_port()
    r = CliRunner().invoke(app, ["fake-sim", "--remote", "yellow", "--seconds", "0.1",
                                 "--wait", "0.01", "--vision", f"127.0.0.1:{vision}",
                                 "--commands", f"127.0.0.1:{commands}"])
    assert r.exit_code == 0, r.output
    assert "yellow (remote)" in r.stdout and "idle" not in r.stdout
    assert "frames 6, packets 0, dropped 0, waits 6, refused 0" in r.stdout
    assert f"sending vision to 127.0.0.1:{vision}" in r.stderr


@pytest.mark.parametrize("args,option", [(["vss", "--strategy", ":X"], "--strategy"),
                                         (["fake-sim", "--opponent", ".x:Y"], "--opponent")])
def test_a_bad_strategy_spec_is_one_line_naming_its_option(args, option):
    r = CliRunner().invoke(app, [*args, "--seconds", "0.1"])
    assert r.exit_code == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"pfnav: error: {option}: "), r.stderr
