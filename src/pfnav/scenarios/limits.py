"""What a scenario file may be: its size, its nesting, its values, its obstacles.

Each limit is far beyond any real scene (the paper's have five robots; a whole league
field a few dozen), and each is checked before the work it bounds: the size before the
file is parsed, the nesting and the number of values (YAML aliases counted every time
they are used, so an alias bomb is refused, and an alias that holds itself too) before
the schema looks at it, the obstacles before any is built. Past a limit: a one-line
ScenarioError that names it. A method may take fewer obstacles (``subgoals``: 200).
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
