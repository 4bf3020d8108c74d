"""The match's commands: ``pfnav match``, ``replay``, and the league's protocol, ``vss``
and ``fake-sim``. Thin, as ``cli.py``: parse, call the library, print or write."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from pfnav.cliutil import check_writable, emit_json, fail, user_errors, writing
from pfnav.options import (
    Blue,
    Commands,
    Delay,
    Gif,
    Json,
    MaybeSeconds,
    Noise,
    Periods,
    Rate,
    Realtime,
    Seconds,
    Seed,
    Transition,
    Vision,
    WheelRadius,
    Yellow,
)

#: The commands, added to pfnav's own list (cli.py's docstring says how).
soccer_app = typer.Typer()

#: The options whose names are not their MatchConfig key's.
OPTIONS = {"noise_m": "--noise", "delay_ticks": "--delay"}


def match_config(**options):
    """A MatchConfig from the command's options, and both strategies checked: bad input is
    one line naming the option (``--seconds``, ``--blue``), before anything is played."""
    from pfnav.errors import PfnavError
    from pfnav.soccer.match import MatchConfig
    from pfnav.soccer.teams import make

    try:
        config = MatchConfig(**options)
    except PfnavError as exc:
        if exc.key:  # the config's key as the option that sets it
            exc.key = OPTIONS.get(exc.key, "--" + exc.key.replace("_", "-"))
        raise
    make(config.blue, config.rate_hz, option="--blue")
    make(config.yellow, config.rate_hz, option="--yellow")
    return config


@soccer_app.command("match")
def match_command(
    seconds: Seconds = 60.0,
    seed: Seed = 0,
    blue: Blue = "pfnav",
    yellow: Yellow = "chaser",
    noise: Noise = 0.0,
    delay: Delay = 0,
    periods: Periods = 1,
    as_json: Json = False,
    gif_file: Gif = None,
    record_file: Optional[Path] = typer.Option(None, "--record", help="Write every tick to "
                                               "a JSON Lines file (pfnav replay reads it)."),
):
    """Play a 3 v 3 match in simulation (pymunk physics, VSSReferee's rules: goals, the
    free ball, penalty and goal kicks) and report it."""
    from pfnav.soccer.match import play
    from pfnav.soccer.record import read_record, write_record

    if gif_file is not None:
        check_writable(gif_file, (".gif",), "--gif")
    if record_file is not None:
        check_writable(record_file, (".jsonl",), "--record")
    with user_errors():
        config = match_config(seconds=seconds, seed=seed, blue=blue, yellow=yellow,
                              noise_m=noise, delay_ticks=delay, periods=periods)
        result = play(config, record=record_file is not None or gif_file is not None)
    if as_json:
        emit_json(result.report())
    else:
        typer.echo(result.summary())
    if record_file is not None:
        with writing(record_file, "--record"):
            write_record(result, record_file)
        typer.echo(f"wrote {record_file}", err=True)
    if gif_file is not None:
        import tempfile

        from pfnav.progress import progress
        from pfnav.viz.match import animate_match, match_frames

        with tempfile.TemporaryDirectory() as tmp, user_errors(), writing(gif_file, "--gif"):
            recording = read_record(write_record(result, Path(tmp) / "match.jsonl"))
            with progress(len(match_frames(recording)), "frames") as bar:
                animate_match(recording, gif_file, progress=bar.advance)
        typer.echo(f"wrote {gif_file}", err=True)


@soccer_app.command("replay")
def replay_command(
    record_file: Path = typer.Argument(..., help="A match record (pfnav match --record)."),
    as_json: Json = False,
    gif_file: Gif = None,
):
    """Read a match record back: its report, as pfnav match prints it, and its GIF."""
    from pfnav.soccer.record import printable, read_record, report_text

    if gif_file is not None:
        check_writable(gif_file, (".gif",), "--gif")
    with user_errors():
        recording = read_record(record_file)
    head, rep = recording.header, recording.report
    ticks = len(recording.times)
    last = float(recording.times[-1]) if ticks else 0.0
    if as_json:
        emit_json({"header": head, "report": rep, "ticks": ticks})
    elif rep:
        typer.echo(report_text(rep))
        typer.echo(f"record: {ticks} ticks, {last:g} s")
    else:  # a record cut short before its report line: what its ticks say
        b, y = recording.scores[-1].tolist() if ticks else [0, 0]
        blue, yellow = (printable(name) for name in recording.teams)
        typer.echo(f"blue ({blue}) {b} : {y} yellow ({yellow})   {last:g} s, seed "
                   f"{head['seed']}")
        typer.echo(f"record: {ticks} ticks, {last:g} s; no report (the record ends before "
                   "its report line)")
    if gif_file is not None:
        import warnings

        from pfnav.progress import progress
        from pfnav.viz.match import animate_match, match_frames

        # A GIF that cannot be written leaves matplotlib's animation unsaved, and its
        # warning at exit ("Animation was deleted without rendering anything") would be a
        # second and third line after the error's one.
        warnings.filterwarnings("ignore", "Animation was deleted", UserWarning)
        with user_errors(), writing(gif_file, "--gif"), \
                progress(len(match_frames(recording)), "frames") as bar:
            animate_match(recording, gif_file, progress=bar.advance)
        typer.echo(f"wrote {gif_file}", err=True)


@soccer_app.command("vss")
def vss_command(
    team: str = typer.Option("blue", "--team", help="blue or yellow."),
    strategy: str = typer.Option("pfnav", "--strategy", help="A registered strategy or "
                                 "module:Class."),
    vision: Vision = "127.0.0.1:10002",
    commands: Commands = "127.0.0.1:20011",
    seconds: MaybeSeconds = None,
    silence: float = typer.Option(0.5, "--silence", help="Stop the robots when vision is "
                                  "silent this long (s)."),
    rate: Rate = 60.0,
    wheel_radius: WheelRadius = "firasim",
    referee: Optional[str] = typer.Option(
        None, "--referee", help="Play under the league's referee (VSSReferee): listen for "
        "its commands on this HOST:PORT (its default is a multicast group: point it at "
        "127.0.0.1)."),
    replacer: Optional[str] = typer.Option(
        None, "--replacer", help="With --referee: the HOST:PORT placements go to "
        "(default 127.0.0.1:10004, VSSReferee's port)."),
):
    """Play a team on FIRASim's protocol: vision packets in, wheel commands out.

    It stops after --seconds (default: when interrupted); --rate is the simulator's. With
    --referee it stops on the referee's STOP and HALT and answers each foul with a
    placement."""
    from pfnav.vss.client import VssClient, address
    from pfnav.vss.referee import RefereeLink

    with user_errors():
        if seconds is not None and not seconds > 0:
            raise fail(f"--seconds: expected a positive number (got {seconds})")
        client = VssClient(team, strategy, address(vision, "--vision"),
                           address(commands, "--commands"), rate_hz=rate, silence_s=silence,
                           wheel_radius=wheel_radius)
        ref = _referee(referee, replacer, ("--referee", "--replacer"), client.vision,
                       client.target)
        if ref is not None:
            client.referee = RefereeLink(client.strategy, client.yellow, *ref, client.stats)
        client.open()
    typer.echo(f"pfnav vss: {team} ({strategy}) listening for vision on "
               f"{_where(client.vision)}, sending commands to {_where(client.target)} "
               f"(rad/s over a {client.wheel_radius:g} m wheel)", err=True)
    if client.referee is not None:
        typer.echo(f"pfnav vss: listening for the referee on {_where(client.referee.referee)},"
                   f" sending placements to {_where(client.referee.replacer)}", err=True)
    try:
        stats = client.run(seconds)
    except KeyboardInterrupt:
        stats = dict(client.stats)
    finally:
        client.close()
    typer.echo(_vss_line(stats, client.latency))


def _referee(referee: str | None, placements: str | None, options: tuple[str, str],
             vision: tuple[str, int], commands: tuple[str, int]
             ) -> tuple[tuple[str, int], tuple[str, int]] | None:
    """The referee's commands' address and its placements' (``options`` name the two), or
    None where the referee does not play; neither may be the vision's or commands' own
    address (one socket cannot be both: on Linux both would bind and one go deaf)."""
    from pfnav.vss.client import address
    from pfnav.vss.referee import REPLACER

    if referee is None:
        if placements is not None:
            raise fail(f"{options[1]}: placements answer the referee's commands: give "
                       f"{options[0]} too")
        return None
    ref = address(referee, options[0])
    placed = address(placements, options[1]) if placements is not None else REPLACER
    for name, mine, other, theirs in ((options[0], ref, "--vision", vision),
                                      (options[1], placed, "--commands", commands)):
        if mine == theirs:
            raise fail(f"{name}: {_where(mine)} is {other}'s address too; give each its "
                       "own port")
    return ref, placed


def _where(address: tuple[str, int]) -> str:
    """An address as HOST:PORT."""
    return f"{address[0]}:{address[1]}"


def _vss_line(stats: dict, latency) -> str:
    """The client's counts and latency (a ``vss.client.Latency``), one line."""
    line = ", ".join(f"{k} {v}" for k, v in stats.items())
    if latency.count:
        line += (f"; latency median {1e3 * latency.median:.3f} ms, p99 "
                 f"{1e3 * latency.quantile(0.99):.3f} ms, max {1e3 * latency.max:.3f} ms")
    return line


def _fake_simulator(remote, opponent, seconds, seed, vision, commands, wait, wheel_radius,
                    referee_to, placements, realtime=False, transition=4.0, periods=1):
    """fake-sim's simulator (and its referee, with --referee-to), its options checked: the
    FakeSimulator and the referee's (commands, placements) addresses, or None."""
    from pfnav.soccer.teams import make
    from pfnav.vss.client import address
    from pfnav.vss.fake import FakeSimulator
    from pfnav.vss.fakeref import FakeReferee, transition_frames

    if remote not in ("blue", "yellow"):
        raise fail(f"--remote: expected 'blue' or 'yellow' (got '{remote}')")
    if not 0.0 < wait <= 60.0:
        raise fail(f"--wait: expected a number of seconds in (0, 60] (got {wait})")
    transition_frames(transition, 60.0)  # checked with or without the referee
    make(opponent, option="--opponent")  # a bad one named as the option it came from
    sides = {"blue": "idle", "yellow": "idle"}  # the remote team's: named "remote"
    sides["yellow" if remote == "blue" else "blue"] = opponent
    config = match_config(seconds=seconds, seed=seed, periods=periods, **sides)
    ref = _referee(referee_to, placements, ("--referee-to", "--placements"),
                   address(vision, "--vision"), address(commands, "--commands"))
    fake = FakeSimulator(config, remote, address(vision, "--vision"),
                         address(commands, "--commands"), wait_s=wait,
                         wheel_radius=wheel_radius, realtime=realtime)
    if ref is not None:
        try:
            fake.referee = FakeReferee(fake, *ref, transition_s=transition)
        except BaseException:
            fake.close()
            raise
    return fake, ref


@soccer_app.command("fake-sim")
def fake_sim_command(
    remote: str = typer.Option("blue", "--remote", help="The team a client plays over the "
                               "sockets: blue or yellow."),
    opponent: str = typer.Option("chaser", "--opponent", help="The other team's strategy, "
                                 "played in-process."),
    seconds: Seconds = 60.0,
    seed: Seed = 0,
    vision: Vision = "127.0.0.1:10002",
    commands: Commands = "127.0.0.1:20011",
    wait: float = typer.Option(0.5, "--wait", help="How long to wait a frame for commands."),
    wheel_radius: WheelRadius = "firasim",
    referee_to: Optional[str] = typer.Option(
        None, "--referee-to", help="Play the league's referee too: send the remote team "
        "VSSRef commands at this HOST:PORT (its vss --referee) and take its placements."),
    placements: Optional[str] = typer.Option(
        None, "--placements", help="With --referee-to: the HOST:PORT to hear placements on "
        "(default 127.0.0.1:10004)."),
    transition: Transition = 4.0,
    periods: Periods = 1,
    realtime: Realtime = False,
):
    """A fake FIRASim: pfnav's match on the league's protocol, in lockstep with a client.

    With --referee-to it plays VSSReferee too: STOP, then a KICKOFF, a FREE_BALL, a
    PENALTY_KICK or a GOAL_KICK at each restart; it waits up to --wait for the placement,
    holds --transition under STOP, then GAME_ON; HALT at the end."""
    with user_errors():
        fake, ref = _fake_simulator(remote, opponent, seconds, seed, vision, commands, wait,
                                    wheel_radius, referee_to, placements, realtime,
                                    transition, periods)
    typer.echo(f"pfnav fake-sim: sending vision to {_where(fake.vision)}, listening for "
               f"{remote}'s commands on {_where(fake.commands)} (rad/s over a "
               f"{fake.wheel_radius:g} m wheel)", err=True)
    if ref is not None:
        typer.echo(f"pfnav fake-sim: sending the referee's commands to {_where(ref[0])}, "
                   f"listening for placements on {_where(ref[1])}", err=True)
    try:
        result = fake.play()
    finally:
        fake.close()
    typer.echo(result.summary())
    typer.echo(", ".join(f"{k} {v}" for k, v in fake.stats.items()))
    if fake.referee is not None:
        typer.echo("referee: " + ", ".join(f"{k} {v}" for k, v in fake.referee.stats.items())
                   + f"; at the end {fake.referee.half}")
