"""fake-sim as a whole league (issue 30 item 4): VSSReferee's STOP before each GAME_ON and
HALT at the end, the remote team's robots still while play is held, the team that really
kicks off announced, the goal kick's ball on its goalkeeper's side, and --realtime."""

import math
import os
import re
import select
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app
from pfnav.net import free_port
from pfnav.soccer.field import CENTRE, LENGTH
from pfnav.soccer.match import MatchConfig
from pfnav.vss import messages as m
from pfnav.vss.client import VssClient
from pfnav.vss.fake import FakeSimulator
from pfnav.vss.fakeref import FakeReferee
from pfnav.vss.referee import RefereeLink

_FOULS = {number: name for name, number in m.FOUL.items()}
_COLORS = {number: name for name, number in m.COLOR.items()}
_HALVES = {number: name for name, number in m.HALF.items()}


class _Driving:
    """Drives ahead at 0.5 m/s whenever it plays."""

    def reset(self):
        pass

    def act(self, frame):
        return [(0.5, 0.5)] * 3


class _Heard(RefereeLink):
    """A referee link that keeps every command it takes: (foul, team, half)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.heard = []

    def command(self, data):
        cmd = m.RefCommand.FromString(data)
        self.heard.append((_FOULS[cmd.foul], _COLORS[cmd.teamcolor], _HALVES[cmd.gameHalf]))
        return super().command(data)


def _league(config, remote="blue", transition_s=0.1, referee=True, strategy=None):
    """A match through the fake with its referee and a client (listening to the referee
    where ``referee``): the result, the fake and the client."""
    vision, commands = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    to, placements = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    client = VssClient(remote, "chaser", vision, commands, silence_s=5.0)
    if strategy is not None:
        client.strategy = strategy
    if referee:
        client.referee = _Heard(client.strategy, remote == "yellow", to, placements,
                                client.stats)
    client.open()
    fake = FakeSimulator(config, remote, vision, commands, wait_s=1.0)
    fake.referee = FakeReferee(fake, to, placements, transition_s=transition_s)
    thread = threading.Thread(target=client.run, kwargs={"until": lambda: fake.done})
    thread.start()
    try:
        result = fake.play(record=True)
    finally:
        fake.close()
        thread.join(5.0)
        client.close()
    return result, fake, client


def test_the_fake_sends_vssreferees_commands_in_its_order():
    # VSSReferee: STOP, then the kick-off; after the placements STOP for the transition,
    # then GAME_ON; at half time STOP and the other team's kick-off; HALT at the end.
    config = MatchConfig(seconds=1.0, seed=1, blue="idle", yellow="idle", periods=2)
    result, fake, client = _league(config, transition_s=0.1)
    assert client.referee.heard == [
        ("STOP", "NONE", "FIRST_HALF"), ("KICKOFF", "BLUE", "FIRST_HALF"),
        ("STOP", "NONE", "FIRST_HALF"), ("GAME_ON", "NONE", "FIRST_HALF"),
        ("STOP", "NONE", "SECOND_HALF"), ("KICKOFF", "YELLOW", "SECOND_HALF"),
        ("STOP", "NONE", "SECOND_HALF"), ("GAME_ON", "NONE", "SECOND_HALF"),
        ("HALT", "NONE", "SECOND_HALF")]
    # 0.1 s of frames held after each of the two placements and at the end; the
    # match's 60 frames besides
    assert fake.stats["held"] == 3 * 6 and fake.stats["frames"] == 60 + 3 * 6
    assert result.config.seconds == 1.0 and fake.referee.half == "SECOND_HALF"
    assert fake.referee.stats["placements"] == 2 and client.referee.stopped
    # after half time blue defends pfnav's x = LENGTH; FIRASim's frame is turned, so the
    # client's own-half placement lands on that half
    assert all(x > LENGTH / 2 for x, _, _ in result.ticks[30][1][:3])
    assert all(x < LENGTH / 2 for x, _, _ in result.ticks[0][1][:3])


def test_the_remote_team_stops_on_halt_and_stop_end_to_end():
    # pfnav's client stops its robots on HALT: over the 0.5 s halted at the end they
    # brake and stand; a team that does not listen to the referee drives on.
    config = MatchConfig(seconds=0.5, seed=2, blue="idle", yellow="idle")
    moved = {}
    for listens in (True, False):
        result, fake, _ = _league(config, transition_s=0.5, referee=listens,
                                  strategy=_Driving())
        at_halt = result.ticks[-1][1][:3]
        moved[listens] = max(math.dist(a[:2], b[:2])
                             for a, b in zip(at_halt, fake.game.poses[:3]))
        if listens:
            assert all(fake.held[k] == (0.0, 0.0) for k in range(3))
        assert fake.game.ball == pytest.approx(result.ticks[-1][2])  # held while halted
    assert moved[True] < 0.03 < 0.15 < moved[False]


def test_the_team_that_really_kicks_off_is_announced():
    # Yellow on the left kicks off first: KICKOFF YELLOW; and FIRASim's frame is turned
    # so that blue still defends −x (VSSReferee does not change ends).
    config = MatchConfig(seconds=0.2, seed=3, blue="idle", yellow="idle", blue_left=False)
    _, fake, client = _league(config, remote="yellow", transition_s=0.0)
    assert client.referee.heard[1] == ("KICKOFF", "YELLOW", "FIRST_HALF")
    env = m.Environment.FromString(fake.environment())
    assert max(r.x for r in env.frame.robots_blue) < 0.0 < min(
        r.x for r in env.frame.robots_yellow)
    assert fake.referee.stats["placements"] == 1


class _OnTheirs(_Driving):
    """Stands still; at a free ball puts its attacker where the other team's stands."""

    def act(self, frame):
        return [(0.0, 0.0)] * 3

    def placement(self, foul, ours, ball):
        if foul != "FREE_BALL":
            return None
        return [(0.075, CENTRE[1], 0.0), (ball[0] + 0.2, ball[1], 0.0), (0.4, 0.3, 0.0)]


def test_a_placement_on_the_other_teams_robots_is_halted_and_placed_by_the_referee():
    # VSSReferee's collision: HALT, then the foul again and the referee's own places.
    config = MatchConfig(seconds=5.5, blue="idle", yellow="idle")  # a free ball at 5 s
    _, fake, client = _league(config, transition_s=0.05, strategy=_OnTheirs())
    heard = [h[0] for h in client.referee.heard]
    assert heard[4:] == ["FREE_BALL", "HALT", "FREE_BALL", "STOP", "GAME_ON", "HALT"]
    assert fake.referee.stats["collisions"] == 1 and fake.referee.stats["placements"] == 2
    mine, theirs = fake.game.poses[:3], fake.game.poses[3:]
    assert min(math.dist(p[:2], q[:2]) for p in mine for q in theirs) > 0.1


def test_the_remote_teams_goal_kick_puts_the_ball_by_its_goalkeeper():
    fake = FakeSimulator(MatchConfig(seconds=0.1), "yellow", ("127.0.0.1", free_port()),
                         ("127.0.0.1", free_port()), wait_s=0.01)
    ref = FakeReferee(fake, ("127.0.0.1", free_port()), ("127.0.0.1", free_port()))
    try:
        link = RefereeLink(_Driving(), True, ("127.0.0.1", 1))
        # yellow's goal kick with the ball below its goal area in its view...
        fake.game.ball = (LENGTH - 0.15, CENTRE[1] + 0.3535)
        cy = CENTRE[1]
        upper = link.placement([(0.075, cy + 0.2, 0.0), (0.45, cy + 0.3, 0.0),
                                (0.35, cy - 0.3, 0.0)])
        poses, ball = ref._poses(upper, "GOAL_KICK", True)
        # ...and its goalkeeper placed above: the ball goes above (below in the field)
        assert ball == pytest.approx((LENGTH - 0.15, cy - 0.3535))
        assert poses[0][:2] == pytest.approx((LENGTH - 0.075, cy - 0.2))
        lower = link.placement([(0.075, cy - 0.2, 0.0), (0.45, cy - 0.3, 0.0),
                                (0.35, cy + 0.3, 0.0)])
        assert ref._poses(lower, "GOAL_KICK", True)[1] == pytest.approx(fake.game.ball)
    finally:
        fake.close()
        ref.close()


def _answering(vision, commands, stall_at=-1, stall_s=0.0):
    """A client thread that answers each vision frame with zero wheels at once (but for
    frame ``stall_at``, answered ``stall_s`` late); it stops on its own after silence."""
    inbox = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    inbox.bind(vision)
    out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    packet = m.Packet()
    for k in range(3):
        packet.cmd.robot_commands.add(id=k, yellowteam=False, wheel_left=0.0,
                                      wheel_right=0.0)
    reply = packet.SerializeToString()

    def serve():
        seen = 0
        while select.select([inbox], [], [], 1.0)[0]:
            inbox.recv(65536)
            if seen == stall_at:
                time.sleep(stall_s)
            seen += 1
            out.sendto(reply, commands)
        inbox.close()
        out.close()

    thread = threading.Thread(target=serve)
    thread.start()
    return thread


@pytest.mark.parametrize("stall_s", [0.0, 0.2])
def test_realtime_paces_frames_at_the_rate_without_drift(stall_s):
    # 90 frames at 60 Hz take 1.5 s, a slow frame (0.2 s) caught up, not added on;
    # without --realtime the same match goes as fast as the client answers.
    config = MatchConfig(seconds=1.5, blue="idle", yellow="idle")
    took = {}
    for realtime in (True, False):
        vision, commands = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
        fake = FakeSimulator(config, "blue", vision, commands, wait_s=1.0,
                             realtime=realtime)
        thread = _answering(vision, commands, stall_at=30, stall_s=stall_s)
        try:
            started = time.monotonic()
            fake.play()
            took[realtime] = time.monotonic() - started
        finally:
            fake.close()
            thread.join(5.0)
        assert fake.stats["frames"] == 90
    assert 89 / 60 <= took[True] < 1.5 + 0.15
    assert took[False] < 0.6 * took[True]


@pytest.mark.parametrize("args,words", [
    (["--transition", "-1"], "--transition: expected a number of seconds in [0, 60]"),
    (["--transition", "nan"], "--transition: expected a number of seconds in [0, 60]"),
    (["--transition", "61", "--referee-to", "127.0.0.1:9"], "--transition: expected"),
    (["--periods", "3"], "--periods"),
])
def test_a_bad_league_option_is_one_line_and_exit_2(args, words):
    r = CliRunner().invoke(app, ["fake-sim", "--seconds", "0.1", "--wait", "0.01",
                                 "--vision", f"127.0.0.1:{free_port()}",
                                 "--commands", f"127.0.0.1:{free_port()}", *args])
    assert r.exit_code == 2, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("pfnav: error: ") and words in lines[0]


def test_fake_sim_reports_the_half_and_runs_realtime():
    started = time.monotonic()
    r = CliRunner().invoke(app, ["fake-sim", "--seconds", "0.5", "--wait", "0.01",
                                 "--periods", "2", "--realtime", "--transition", "0",
                                 "--vision", f"127.0.0.1:{free_port()}",
                                 "--commands", f"127.0.0.1:{free_port()}",
                                 "--referee-to", f"127.0.0.1:{free_port()}",
                                 "--placements", f"127.0.0.1:{free_port()}"])
    took = time.monotonic() - started
    assert r.exit_code == 0, r.output
    # paced, nobody answering: the frames held while the placements are awaited (0.01 s)
    # go on at the rate too
    frames = int(re.search(r"^frames (\d+),", r.stdout, re.M).group(1))
    assert 30 < frames <= 30 + 2 and (frames - 1) / 60 <= took < frames / 60 + 1.0
    assert "commands 9, placements 0, bad_placements 0, no_placements 2, collisions 0; " \
        "at the end SECOND_HALF" in r.stdout


def _documented_pair():
    """The two commands of docs/firasim.md's league-pair example, as argument lists."""
    text = (Path(__file__).parents[2] / "docs" / "firasim.md").read_text(encoding="utf-8")
    block = re.search(r"<!-- example: league-pair -->\n```console\n(.*?)```", text, re.S)
    assert block, "docs/firasim.md: no league-pair example"
    lines = [line[2:] for line in block.group(1).splitlines() if line.startswith("$ ")]
    assert len(lines) == 2
    return [shlex.split(line) for line in lines]


@pytest.mark.slow  # two processes start (about 10 s)
def test_the_documented_league_pair_plays_a_match_on_127_0_0_1():
    # The page's two commands, run together as written but for tiny counts and free
    # ports (the same port for both where the page has one): a whole match, refereed.
    client, fake = _documented_pair()
    assert client[:2] == ["pfnav", "vss"] and fake[:2] == ["pfnav", "fake-sim"]
    ports: dict[str, str] = {}

    def local(words):
        return [re.sub(r"127\.0\.0\.1:(\d+)",
                       lambda g: "127.0.0.1:" + ports.setdefault(g.group(1), str(free_port())),
                       w) for w in words]

    shared = {"--vision": "10002", "--commands": "20011"}
    client = local(client) + [x for k, p in shared.items()
                              for x in (k, local([f"127.0.0.1:{p}"])[0])] + [
        "--replacer", local(["127.0.0.1:10004"])[0]]
    fake = local(fake) + [x for k, p in shared.items()
                          for x in (k, local([f"127.0.0.1:{p}"])[0])] + [
        "--placements", local(["127.0.0.1:10004"])[0], "--transition", "0.1",
        "--wait", "10"]  # a loaded machine's client answers late; a missed answer fails
    fake[fake.index("--seconds") + 1] = "1"
    env = dict(os.environ, PYTHONPATH=str(Path(pfnav.__file__).parents[1]))
    run = [sys.executable, "-c", "import sys; from pfnav.cli import main; sys.exit(main())"]
    vss = subprocess.Popen(run + client[1:], env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    try:
        assert vss.stderr is not None
        heard = ""
        while "listening for the referee" not in heard:  # bound before fake-sim sends
            line = vss.stderr.readline()
            assert line, f"pfnav vss ended: {heard}"
            heard += line
        played = subprocess.run(run + fake[1:], env=env, capture_output=True, text=True,
                                timeout=120)
    finally:
        vss.send_signal(signal.SIGINT)
        out, err = vss.communicate(timeout=30)
    assert played.returncode == 0, played.stderr
    lines = played.stdout.splitlines()
    assert lines[-1].startswith("referee: commands ") and lines[-1].endswith(
        "bad_placements 0, no_placements 0, collisions 0; at the end SECOND_HALF"), lines[-1]
    taken = int(re.search(r" placements (\d+),", lines[-1]).group(1))
    assert taken >= 2  # the two kick-offs at least, each the remote team's own
    answered = re.search(r"ref_commands (\d+), ref_dropped 0, placements (\d+)", out)
    assert answered and int(answered.group(2)) == taken, out + err


def test_a_flood_of_bad_commands_does_not_hold_a_frame_back():
    # A team that never stops sending garbage: a frame reads at most a burst of it and
    # goes on (before, the fake read packets as long as any were waiting: without end).
    commands = ("127.0.0.1", free_port())
    fake = FakeSimulator(MatchConfig(seconds=0.1), "blue", ("127.0.0.1", free_port()),
                         commands, wait_s=0.05)
    stop = threading.Event()

    def flood():
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            while not stop.is_set():
                s.sendto(b"\xff" * 32, commands)

    worker = threading.Thread(target=flood, daemon=True)
    worker.start()
    try:
        time.sleep(0.05)
        started = time.monotonic()
        fake._exchange()
        took = time.monotonic() - started
    finally:
        stop.set()
        worker.join(timeout=5)
        fake.close()
    assert took < 2.0
    assert fake.stats["dropped"] <= 64 and fake.stats["waits"] == 1
