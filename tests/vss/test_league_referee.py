"""The league's referee protocol (VSSRef) on the client's side: the messages from the
.proto files, placements legal for every foul, and the commands through sockets."""

import math
import select
import socket
import threading
import time

import pytest
from typer.testing import CliRunner

from pfnav.cli import app
from pfnav.net import free_port
from pfnav.vss import messages as m
from pfnav.vss.client import VssClient
from pfnav.vss.placement import FOULS, SEPARATION, ball_place, check, default, place
from pfnav.vss.referee import BURST, MAX_PACKET, TRANSITION_S, RefereeLink

# VSSRef_Command{foul KICKOFF, teamcolor YELLOW, foulQuadrant QUADRANT_2, timestamp 3.5,
# gameHalf SECOND_HALF}, encoded by hand from the wire format: 08 04, 10 01, 18 02,
# 21 <3.5 as a little-endian double>, 28 02.
KICKOFF_YELLOW = bytes.fromhex("0804" "1001" "1802" "21" "0000000000000c40" "2802")


def _cmd(foul, color="BLUE", quadrant=0, half="FIRST_HALF", timestamp=1.0) -> bytes:
    return m.RefCommand(foul=m.FOUL[foul], teamcolor=m.COLOR[color], foulQuadrant=quadrant,
                        timestamp=timestamp, gameHalf=m.HALF[half]).SerializeToString()


class _Still:
    """A strategy that stands still, and counts its resets."""

    def __init__(self):
        self.resets = 0

    def reset(self):
        self.resets += 1

    def act(self, frame):
        return [(0.3, 0.3)] * 3


def test_the_messages_have_the_protocols_field_numbers_and_enums():
    assert m.RefCommand.FromString(KICKOFF_YELLOW) == m.RefCommand(
        foul=4, teamcolor=1, foulQuadrant=2, timestamp=3.5, gameHalf=2)
    assert _cmd("KICKOFF", "YELLOW", 2, "SECOND_HALF", 3.5) == KICKOFF_YELLOW
    fields = {f.name: f.number for f in m.RefCommand.DESCRIPTOR.fields}
    assert fields == {"foul": 1, "teamcolor": 2, "foulQuadrant": 3, "timestamp": 4,
                      "gameHalf": 5}
    assert m.RefCommand.DESCRIPTOR.full_name == "VSSRef.ref_to_team.VSSRef_Command"
    assert m.RefCommand.DESCRIPTOR.fields_by_name["foul"].enum_type.full_name == "VSSRef.Foul"
    world = m.RefPlacement.DESCRIPTOR.fields_by_name["world"]
    assert world.number == 1 and world.message_type.full_name == "VSSRef.Frame"
    assert m.RefPlacement.DESCRIPTOR.full_name == "VSSRef.team_to_ref.VSSRef_Placement"
    assert {f.name: f.number for f in m.RefRobot.DESCRIPTOR.fields} == {
        "robot_id": 1, "x": 2, "y": 3, "orientation": 4}
    assert m.FOUL == {"FREE_KICK": 0, "PENALTY_KICK": 1, "GOAL_KICK": 2, "FREE_BALL": 3,
                      "KICKOFF": 4, "STOP": 5, "GAME_ON": 6, "HALT": 7}
    assert m.COLOR == {"BLUE": 0, "YELLOW": 1, "NONE": 2}
    assert m.QUADRANT["NO_QUADRANT"] == 0 and m.QUADRANT["QUADRANT_4"] == 4
    # FIRASim's messages are their own (the two protocols both name a Robot and a Frame)
    assert m.Robot.DESCRIPTOR.full_name == "fira_message.Robot"
    assert m.RefRobot.DESCRIPTOR.full_name == "VSSRef.Robot"


def _firasim(placement: bytes):
    p = m.RefPlacement.FromString(placement)
    return p.world.teamColor, [(r.robot_id, r.x, r.y, r.orientation) for r in p.world.robots]


@pytest.mark.parametrize("yellow", [False, True])
@pytest.mark.parametrize("quadrant", range(5))
@pytest.mark.parametrize("kicker", ["BLUE", "YELLOW", "NONE"])
@pytest.mark.parametrize("foul", FOULS)
def test_every_placement_is_legal_in_firasims_frame(foul, kicker, quadrant, yellow):
    link = RefereeLink(_Still(), yellow, ("127.0.0.1", 1))
    color, robots = _firasim(link.command(_cmd(foul, kicker, quadrant)))
    assert color == m.COLOR["YELLOW" if yellow else "BLUE"]
    assert [r[0] for r in robots] == [0, 1, 2]
    own = 1.0 if yellow else -1.0  # the sign of x on the team's own half
    for _, x, y, degrees in robots:
        assert abs(x) <= 0.75 - 0.0375 and abs(y) <= 0.65 - 0.0375
        assert -180.0 <= degrees <= 180.0
        assert not (abs(x) >= 0.6 and abs(y) <= 0.35 and x * own < 0)  # opponent's area
        if foul == "KICKOFF":
            assert x * own >= 0.0
    for i in range(3):
        for j in range(i):
            assert math.dist(robots[i][1:3], robots[j][1:3]) >= SEPARATION
    in_area = [abs(x) >= 0.6 and abs(y) <= 0.35 for _, x, y, _ in robots]
    assert sum(in_area) <= 1
    ours = m.COLOR[kicker] == color
    ball = ball_place(foul, ours, quadrant, yellow)
    # the pure check agrees, in the team's view
    view = [((0.75 - x, 0.65 - y) if yellow else (x + 0.75, y + 0.65)) for _, x, y, _ in robots]
    assert check([(vx, vy, 0.0) for vx, vy in view], foul, ours, ball) is None
    if foul == "FREE_BALL" and quadrant:
        mark = ((1 if quadrant in (1, 4) else -1) * 0.375, (1 if quadrant < 3 else -1) * 0.4)
        beside = [math.dist((x, y), mark) for _, x, y, _ in robots]
        assert min(beside) == pytest.approx(0.2)  # one robot 0.2 m beside the mark
    if foul == "KICKOFF":
        keeper, attacker, supporter = (abs(r[1]) for r in robots)
        assert (keeper, attacker, supporter) == pytest.approx((0.675, 0.2, 0.4))


def test_the_check_catches_each_illegal_placement():
    ball = ball_place("KICKOFF", False, 0, False)
    good = default("KICKOFF", False, ball)
    assert check(good, "KICKOFF", False, ball) is None
    bad = {
        "outside the field": [(-0.1, 0.65, 0.0), good[1], good[2]],
        "overlap": [good[0], good[1], (good[1][0] + 0.05, good[1][1], 0.0)],
        "opponent's half": [good[0], (0.9, 0.3, 0.0), good[2]],
        "centre circle": [good[0], (0.555, 0.65, 0.0), good[2]],
        "more than one robot in the goal area": [good[0], (0.1, 0.4, 0.0), good[2]],
        "opponent's goal area": [good[0], good[1], (1.45, 0.65, 0.0)],
    }
    for words, poses in bad.items():
        assert words in (check(poses, "KICKOFF", False, ball) or ""), words
    ball = ball_place("PENALTY_KICK", False, 0, False)
    near_the_kicker = [(0.05, 0.65, 0.0), (0.6, 0.3, 0.0), (0.85, 0.95, 0.0)]
    assert "own half" in check(near_the_kicker, "PENALTY_KICK", False, ball)


class _Places(_Still):
    """A strategy with its own placement (or a broken one)."""

    def __init__(self, poses):
        super().__init__()
        self.poses = poses

    def placement(self, foul, ours, ball):
        if isinstance(self.poses, Exception):
            raise self.poses
        return self.poses


def test_a_strategys_legal_placement_is_sent_and_an_illegal_one_replaced():
    ball = ball_place("KICKOFF", True, 0, False)
    mine = [(0.1, 0.65, 0.0), (0.6, 0.5, 0.0), (0.4, 0.9, 0.0)]
    assert place(_Places(mine), "KICKOFF", True, 0, False) == (mine, True)
    for broken in ([(0.1, 0.65, 0.0)] * 3, [(math.nan, 0.0, 0.0)] * 3, "xyz", None,
                   RuntimeError("boom"), [(0.1, 0.65, 0.0)] * 2):
        poses, own = place(_Places(broken), "KICKOFF", True, 0, False)
        assert not own and poses == default("KICKOFF", True, ball)
    link = RefereeLink(_Places(mine), False, ("127.0.0.1", 1))
    _, robots = _firasim(link.command(_cmd("KICKOFF")))
    assert [v for _, x, y, _ in robots for v in (x, y)] == pytest.approx(
        [v for x, y, _ in mine for v in (x - 0.75, y - 0.65)])
    assert link.stats["own_placements"] == 1 and link.stats["placements"] == 1


def test_stop_halt_and_fouls_stop_game_on_resumes_and_the_half_is_kept():
    strategy = _Still()
    link = RefereeLink(strategy, False, ("127.0.0.1", 1))
    assert not link.stopped and link.half == "NO_HALF"
    assert link.command(_cmd("STOP")) is None and link.stopped
    assert link.command(_cmd("GAME_ON", half="SECOND_HALF")) is None and not link.stopped
    assert link.half == "SECOND_HALF"
    assert link.command(_cmd("HALT")) is None and link.stopped
    assert link.command(_cmd("GAME_ON")) is None and not link.stopped
    assert link.command(_cmd("FREE_BALL", "NONE", 3)) is not None and link.stopped
    assert strategy.resets == 1 and link.half == "FIRST_HALF"


@pytest.mark.parametrize("data", [
    b"\xff\xff\xff garbage", KICKOFF_YELLOW[:5],
    m.RefCommand(foul=99).SerializeToString(), m.RefCommand(teamcolor=7).SerializeToString(),
    m.RefCommand(foulQuadrant=9).SerializeToString(),
    m.RefCommand(gameHalf=42).SerializeToString(),
    m.RefCommand(foul=4, timestamp=math.nan).SerializeToString(),
    _cmd("STOP") + b"\x00" * MAX_PACKET,  # too long, though it parses
])
def test_a_malformed_command_is_ignored_and_counted(data):
    link = RefereeLink(_Still(), True, ("127.0.0.1", 1))
    assert link.command(data) is None
    assert link.stats["ref_dropped"] == 1 and not link.stopped and link.foul is None


def _env(step):
    e = m.Environment(step=step)
    e.frame.ball.x, e.frame.ball.y = 0.3, 0.2
    for k in range(3):
        e.frame.robots_blue.add(robot_id=k, x=-0.5 + 0.2 * k, y=0.1)
        e.frame.robots_yellow.add(robot_id=k, x=0.5 - 0.2 * k, y=-0.1, orientation=3.0)
    return e.SerializeToString()


def test_the_protocol_round_trips_through_sockets():
    # A fake referee and a fake simulator on 127.0.0.1: the client plays under the
    # referee's commands, answers a kick-off with its placement within the transition
    # time, sends zero wheels on STOP and drives again on GAME_ON.
    vision, referee = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    commands = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    commands.bind(("127.0.0.1", 0))
    replacer = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    replacer.bind(("127.0.0.1", 0))
    client = VssClient("yellow", "chaser", vision, commands.getsockname(), silence_s=5.0)
    client.referee = RefereeLink(client.strategy, True, referee, replacer.getsockname(),
                                 client.stats)
    client.open()
    done = threading.Event()
    thread = threading.Thread(target=client.run, kwargs={"seconds": 10.0, "until": done.is_set})
    thread.start()
    out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    step = [0]

    def wheels():
        """One vision frame sent; the wheel speeds the client sends back (what came before,
        such as the stop sent the moment a command stops the robots, is passed over)."""
        while select.select([commands], [], [], 0.05)[0]:
            commands.recv(4096)
        step[0] += 17
        out.sendto(_env(step[0]), vision)
        while True:
            ready, _, _ = select.select([commands], [], [], 2.0)
            assert ready, "no commands"
            p = m.Packet.FromString(commands.recv(4096))
            if len(p.cmd.robot_commands) == 3:
                return [(c.wheel_left, c.wheel_right) for c in p.cmd.robot_commands]

    try:
        assert any(w != (0.0, 0.0) for w in wheels())  # playing before any command
        started = time.monotonic()
        out.sendto(_cmd("KICKOFF", "YELLOW", 0, "FIRST_HALF"), referee)
        ready, _, _ = select.select([replacer], [], [], TRANSITION_S)
        assert ready and time.monotonic() - started < TRANSITION_S
        color, robots = _firasim(replacer.recv(4096))
        assert color == m.COLOR["YELLOW"] and len(robots) == 3
        assert all(x > 0 for _, x, _, _ in robots)  # yellow's own half
        assert all(w == (0.0, 0.0) for w in wheels())  # placed: standing still
        out.sendto(_cmd("GAME_ON"), referee)
        time.sleep(0.1)
        assert any(w != (0.0, 0.0) for w in wheels())
        out.sendto(_cmd("STOP", half="SECOND_HALF"), referee)
        ready, _, _ = select.select([commands], [], [], 2.0)  # at once, without a frame
        stop = m.Packet.FromString(commands.recv(4096)).cmd.robot_commands
        assert ready and all(c.wheel_left == 0.0 == c.wheel_right for c in stop)
        assert all(w == (0.0, 0.0) for w in wheels())
        out.sendto(b"\x08\xff\xff\xff\xff\x0f", referee)  # a foul of 4294967295
        out.sendto(_cmd("GAME_ON", half="SECOND_HALF"), referee)
        time.sleep(0.1)
        assert any(w != (0.0, 0.0) for w in wheels())
    finally:
        done.set()
        thread.join(5.0)
        client.close()
        for s in (out, commands, replacer):
            s.close()
    assert client.stats["placements"] == 1 and client.stats["ref_dropped"] == 1
    assert client.stats["ref_commands"] == 5 and client.referee.half == "SECOND_HALF"


def test_a_flood_of_commands_is_read_a_burst_at_a_time():
    referee = ("127.0.0.1", free_port())
    link = RefereeLink(_Still(), False, referee, ("127.0.0.1", free_port()))
    link.open()
    out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        for _ in range(3 * BURST):
            out.sendto(_cmd("STOP"), referee)
        time.sleep(0.1)
        link.serve()
        assert link.stats["ref_commands"] == BURST
        link.serve()
        assert link.stats["ref_commands"] == 2 * BURST
    finally:
        link.close()
        out.close()


@pytest.mark.parametrize("args,words", [
    (["--referee", "239.5.23.2:10003"], "--referee: 239.5.23.2 is not a unicast"),
    (["--referee", "10003"], "--referee: expected HOST:PORT"),
    (["--referee", "127.0.0.1:10003", "--replacer", "255.255.255.255:10004"],
     "--replacer: 255.255.255.255 is not a unicast"),
    (["--replacer", "127.0.0.1:10004"],
     "--replacer: placements answer the referee's commands: give --referee too"),
    (["--referee", "127.0.0.1:10002"], "--referee: 127.0.0.1:10002 is --vision's address"),
    (["--referee", "127.0.0.1:10003", "--replacer", "127.0.0.1:20011"],
     "--replacer: 127.0.0.1:20011 is --commands's address"),
])
def test_a_bad_referee_option_is_one_line_and_exit_2(args, words):
    r = CliRunner().invoke(app, ["vss", "--seconds", "0.1", *args])
    assert r.exit_code == 2, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("pfnav: error: ") and words in lines[0]


def test_vss_says_where_it_listens_for_the_referee():
    referee, replacer = free_port(), free_port()
    r = CliRunner().invoke(app, ["vss", "--seconds", "0.2", "--vision",
                                 f"127.0.0.1:{free_port()}", "--referee",
                                 f"127.0.0.1:{referee}", "--replacer", f"127.0.0.1:{replacer}"])
    assert r.exit_code == 0, r.output
    assert f"listening for the referee on 127.0.0.1:{referee}" in r.stderr
    assert f"sending placements to 127.0.0.1:{replacer}" in r.stderr
    assert "ref_commands 0, ref_dropped 0, placements 0" in r.stdout


class _Placed(_Still):
    """Drives ahead, and places its robots on its own kick-off places."""

    POSES = [(0.1, 0.65, 0.0), (0.6, 0.45, 0.0), (0.45, 0.9, 0.0)]

    def placement(self, foul, ours, ball):
        return self.POSES


def test_fake_sim_plays_the_referee_and_takes_the_remote_teams_placement():
    from pfnav.soccer.match import MatchConfig
    from pfnav.vss.fake import FakeSimulator
    from pfnav.vss.fakeref import FakeReferee

    vision, commands = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    referee, replacer = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    config = MatchConfig(seconds=1.0, seed=1, blue="idle", yellow="chaser", periods=2)
    client = VssClient("blue", "chaser", vision, commands, silence_s=5.0)
    client.strategy = _Placed()
    client.referee = RefereeLink(client.strategy, False, referee, replacer, client.stats)
    client.open()
    fake = FakeSimulator(config, "blue", vision, commands, wait_s=1.0)
    fake.referee = FakeReferee(fake, referee, replacer, transition_s=0.1)
    thread = threading.Thread(target=client.run, kwargs={"until": lambda: fake.done})
    thread.start()
    try:
        result = fake.play(record=True)
    finally:
        fake.close()
        thread.join(5.0)
        client.close()
    # the kick-off at the start and the one at half time: both placed as the team said
    # (each with STOP before and after, then GAME_ON; HALT at the end)
    assert fake.referee.stats == {"commands": 9, "placements": 2, "bad_placements": 0,
                                  "no_placements": 0, "collisions": 0}
    assert client.stats["placements"] == 2 and client.stats["own_placements"] == 2
    first = result.ticks[0][1]
    for k, (x, y, _) in enumerate(_Placed.POSES):
        assert math.dist(first[k][:2], (x, y)) < 0.02  # one tick of driving at most
    assert client.referee.stopped and client.referee.half == "SECOND_HALF"  # halted


def test_the_fake_refuses_an_illegal_or_foreign_placement():
    from pfnav.soccer.match import MatchConfig
    from pfnav.vss.fake import FakeSimulator
    from pfnav.vss.fakeref import FakeReferee, quadrant

    assert [quadrant(*p) for p in ((1, 1), (-1, 1), (-1, -1), (1, -1), (0, 0))] == \
        [1, 2, 3, 4, 3]
    fake = FakeSimulator(MatchConfig(seconds=0.1), "yellow", ("127.0.0.1", free_port()),
                         ("127.0.0.1", free_port()), wait_s=0.01)
    ref = FakeReferee(fake, ("127.0.0.1", free_port()), ("127.0.0.1", free_port()))
    try:
        link = RefereeLink(_Still(), True, ("127.0.0.1", 1))
        good = link.command(_cmd("KICKOFF", "YELLOW"))
        assert ref._poses(good, "KICKOFF", True) is not None
        blue = RefereeLink(_Still(), False, ("127.0.0.1", 1)).command(_cmd("KICKOFF"))
        two = m.RefPlacement.FromString(good)
        del two.world.robots[2]
        stacked = m.RefPlacement.FromString(good)
        stacked.world.robots[1].x = stacked.world.robots[0].x
        stacked.world.robots[1].y = stacked.world.robots[0].y
        nan = m.RefPlacement.FromString(good)
        nan.world.robots[0].orientation = math.nan
        for bad in (blue, two.SerializeToString(), stacked.SerializeToString(),
                    nan.SerializeToString(), b"\xff" * 9, good + b"\x00" * MAX_PACKET):
            assert ref._poses(bad, "KICKOFF", True) is None
    finally:
        fake.close()
        ref.close()


@pytest.mark.parametrize("args,words", [
    (["--referee-to", "239.5.23.2:10003"], "--referee-to: 239.5.23.2 is not a unicast"),
    (["--placements", "127.0.0.1:10004"],
     "--placements: placements answer the referee's commands: give --referee-to too"),
    (["--referee-to", "127.0.0.1:10003", "--placements", "0.0.0.0:1"],
     "--placements: 0.0.0.0 is not a unicast"),
    (["--referee-to", "127.0.0.1:9", "--placements", "127.0.0.1:8", "--commands",
      "127.0.0.1:8"], "--placements: 127.0.0.1:8 is --commands's address"),
])
def test_a_bad_fake_referee_option_is_one_line_and_exit_2(args, words):
    r = CliRunner().invoke(app, ["fake-sim", "--seconds", "0.1", "--wait", "0.01",
                                 "--vision", f"127.0.0.1:{free_port()}",
                                 "--commands", f"127.0.0.1:{free_port()}", *args])
    assert r.exit_code == 2, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("pfnav: error: ") and words in lines[0]


def test_fake_sim_with_the_referee_and_nobody_answering():
    r = CliRunner().invoke(app, ["fake-sim", "--seconds", "0.1", "--wait", "0.01",
                                 "--vision", f"127.0.0.1:{free_port()}",
                                 "--commands", f"127.0.0.1:{free_port()}",
                                 "--referee-to", f"127.0.0.1:{free_port()}",
                                 "--placements", f"127.0.0.1:{free_port()}",
                                 "--transition", "0"])
    assert r.exit_code == 0, r.output
    assert "referee: commands 5, placements 0, bad_placements 0, no_placements 1, collisions 0; " \
        "at the end FIRST_HALF" in r.stdout
    assert "sending the referee's commands to 127.0.0.1:" in r.stderr
