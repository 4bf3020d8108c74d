"""What a scenario file may be: its size, its nesting, its values, its obstacles.

Each limit is far beyond any real scene (the paper's have five robots; a whole league
field a few dozen), and each is checked before the work it bounds: the size before the
file is parsed, the nesting and the number of values (YAML aliases counted every time
they are used, so an alias bomb is refused, and an alias that holds itself too) before
the schema looks at it, the obstacles before any is built, a closed-loop run (its ticks
times its robots) before it starts. Past a limit: a one-line ScenarioError that names it.
A method may take fewer obstacles (``subgoals``: 200).
"""

from __future__ import annotations

from pfnav.errors import ScenarioError

#: A scenario file's size at most (bytes): 8 MiB holds 100,000 obstacles written out.
MAX_FILE_BYTES = 8 * 1024 * 1024
#: Containers inside containers at most (a scenario needs 4: obstacles, one, its centre).
MAX_DEPTH = 32
#: Values in one file at most, aliases counted each time they are used.
MAX_VALUES = 1_000_000
#: Obstacles in one scenario at most.
MAX_OBSTACLES = 100_000


def check_file_size(size: int, source: str | None) -> None:
    """Refuse a file larger than MAX_FILE_BYTES, before it is read."""
    if size > MAX_FILE_BYTES:
        raise ScenarioError(f"the file is {size / 2**20:.1f} MiB; a scenario file may be at "
                            f"most {MAX_FILE_BYTES // 2**20} MiB", source=source)


def check_structure(data: object, source: str | None) -> None:
    """Refuse data nested deeper than MAX_DEPTH, holding more than MAX_VALUES values, or
    holding itself (a YAML alias inside its own anchor). Iterative: no recursion."""
    count = 0
    # (container, depth, ids of the containers above it)
    stack: list[tuple[object, int, frozenset[int]]] = [(data, 0, frozenset())]
    while stack:
        value, depth, above = stack.pop()
        count += 1
        if count > MAX_VALUES:
            raise ScenarioError(f"holds more than {MAX_VALUES:,} values (YAML aliases count "
                                "each time they are used)", source=source)
        if isinstance(value, dict):
            children = list(value.values())
        elif isinstance(value, list):
            children = value
        else:
            continue
        if id(value) in above:
            raise ScenarioError("a value holds itself (a YAML alias inside its own anchor)",
                                source=source)
        if depth >= MAX_DEPTH:
            raise ScenarioError(f"nested more than {MAX_DEPTH} levels deep", source=source)
        inner = above | {id(value)}
        stack.extend((child, depth + 1, inner) for child in children)


def check_obstacle_count(count: int, source: str | None) -> None:
    """Refuse more than MAX_OBSTACLES obstacles, before any is built."""
    if count > MAX_OBSTACLES:
        raise ScenarioError(f"{count:,} obstacles; a scenario may hold at most "
                            f"{MAX_OBSTACLES:,}", source=source, key="obstacles")


#: The closed loop's frames a second (``sim.rate_hz``, ``--rate``): at least one a second.
MIN_SIM_RATE_HZ = 1.0
MAX_SIM_RATE_HZ = 10_000.0
#: Its time limit at most (``sim.time_limit_s``, ``--seconds``): an hour.
MAX_SIM_SECONDS = 3600.0
#: A closed-loop run at most: its ticks (rate × time limit, rounded up) times the robots
#: on the field (ours and the obstacles), each a tick's work and, when it moves, a tick's
#: record. An hour at 60 Hz among 8 robots, 20 s at 60 Hz among 1,665, 200 s at 10 kHz
#: alone; the largest run keeps about 130 MB of ticks.
MAX_SIM_ROBOT_TICKS = 2_000_000


def check_run_size(ticks: int, obstacles: int, rate_key: str, time_key: str,
                   source: str | None) -> None:
    """Refuse a closed-loop run of more than MAX_SIM_ROBOT_TICKS robot-ticks, before it
    starts: ``rate_key`` and ``time_key`` name where its rate and time limit came from."""
    work = ticks * (1 + obstacles)
    if work > MAX_SIM_ROBOT_TICKS:
        robots = f"{1 + obstacles:,} robot" + ("s" if obstacles else "")
        raise ScenarioError(f"{ticks:,} ticks × {robots} (ours and {obstacles:,} "
                            f"obstacles) is {work:,} robot-ticks; a run may have at most "
                            f"{MAX_SIM_ROBOT_TICKS:,} (lower {rate_key} or {time_key}, or "
                            "use fewer obstacles)", source=source,
                            key=f"{rate_key} × {time_key} × (1 + obstacles)")
