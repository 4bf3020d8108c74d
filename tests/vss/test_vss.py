import ipaddress
import math
import select
import socket

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from pfnav.bench.vss import free_port, through_sockets
from pfnav.cli import app
from pfnav.errors import PfnavError
from pfnav.soccer.match import MatchConfig, play
from pfnav.vss import messages as m
from pfnav.vss.client import VssClient, address
from pfnav.vss.fake import FakeSimulator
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
    assert to_m_s(to_rad_s(1.2)) == pytest.approx(1.2) and to_rad_s(0.026) == 1.0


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
    assert all(abs(c.wheel_left) <= 1.2 / 0.026 + 1e-9 for c in cmds)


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
    with pytest.raises(PfnavError, match="blue_left"):
        FakeSimulator(MatchConfig(blue_left=False))


@pytest.mark.parametrize("args,words", [
    (["vss", "--team", "red"], "--team"), (["vss", "--vision", "255.255.255.255:10002"], "unicast"),
    (["vss", "--strategy", "nobody"], "--strategy: unknown strategy"),
    (["vss", "--seconds", "-1"], "--seconds"), (["fake-sim", "--remote", "x"], "--remote"),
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
