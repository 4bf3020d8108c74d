"""The Navigator's settings, grouped by concern: six frozen dataclasses, checked once.

``Navigator(robot, rate_hz, potential=Potential(d0=0.2), approach=Approach(method="ditch"),
safety=Safety(margin=0.02), ...)``: each group is checked in its ``__post_init__`` (a
ScenarioError naming the setting and what is allowed), so a Navigator's step only reads
plain floats. Each group's docstring holds the table of its settings (name, unit, default,
what it does); :func:`reference` renders them all as Markdown (``docs/settings.md``), with
the defaults read from the fields, and a test holds every table to its fields.

Every setting keeps one flat name (:data:`FLAT`: the keyword the Navigator took before
the groups, ``approach_method`` for ``Approach.method``): the key its error names, the
name ``pfnav tune --set`` takes. A scenario file's ``navigator:`` section holds the same
groups (:func:`from_mapping`).

    >>> from pfnav.robot.settings import Approach, Safety
    >>> Approach(method="ditch").method
    'ditch'
    >>> Safety(steps=24.0).steps
    24
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from pfnav import checks
from pfnav.errors import ScenarioError, suggest, unknown
from pfnav.scenarios.model import BARRIERS, PAPER_D0, PAPER_ETA, PAPER_XI

#: How the Navigator arrives along an approach direction: staged behind the ball, a
#: univector field (Kim et al., Lim et al.), or the paper's own proposal, a ditch on the
#: approach side and a barrier beyond the ball added to its field (``robot/approach.py``).
APPROACHES = ("univector", "ditch", "stage")

_set = object.__setattr__


def _number(group, name: str, **bounds) -> None:
    """The setting ``name`` of ``group`` checked as a number within ``bounds``."""
    _set(group, name, checks.number(getattr(group, name), key_of(group, name), **bounds))


def _flag(group, name: str) -> None:
    """The setting ``name`` of ``group`` checked as a bool (or 0, 1)."""
    _set(group, name, checks.flag(getattr(group, name), key_of(group, name)))


@dataclass(frozen=True)
class Potential:
    """The paper's field as the Navigator follows it: U = U_at + U_rep (eq. 2–5), and the
    look-ahead along its descent that sets the heading.

    | setting | unit | default | what it does |
    |---|---|---|---|
    | `xi` | — | 1.0 | ξ, the attraction's gain (eq. 2, Table I) |
    | `eta` | — | 2.82 | η, the barriers' gain (eq. 3, Table I) |
    | `d0` | m | 0.14 | the barriers' reach from an obstacle's centre (eq. 3); the room to the nearest robot below which the robot slows |
    | `barrier` | — | "paper" | the obstacles' barrier: "paper" (eq. 3), "goal-near-1" or "goal-near-2" (Ge & Cui's, scaled by ρgⁿ) |
    | `walls` | — | False | whether the field's walls repel too (eq. 3 with the wall as the obstacle) |
    | `lookahead` | m | 0.05 | how far ahead the descent is followed: the heading is toward the point lookahead / δ steps of eq. (6) reach |
    | `lookahead_step` | m | 0.005 | δ, the look-ahead's step |
    """  # noqa: E501 (a table row is one line)

    group: ClassVar[str] = "potential"

    xi: float = PAPER_XI
    eta: float = PAPER_ETA
    d0: float = PAPER_D0
    barrier: str = "paper"
    walls: bool = False
    lookahead: float = 0.05
    lookahead_step: float = 0.005

    def __post_init__(self):
        _number(self, "xi", gt=0.0, le=checks.MAX_GAIN)
        _number(self, "eta", ge=0.0, le=checks.MAX_GAIN)
        _number(self, "d0", gt=0.0, le=checks.MAX_LENGTH)
        _set(self, "barrier", checks.one_of(self.barrier, BARRIERS, key_of(self, "barrier")))
        _flag(self, "walls")
        _number(self, "lookahead_step", ge=checks.MIN_STEP, le=1.0)
        _number(self, "lookahead", ge=self.lookahead_step, le=10.0)


@dataclass(frozen=True)
class Control:
    """Heading control with two faces: ω = k e toward the field's direction, and the speed
    along it.

    | setting | unit | default | what it does |
    |---|---|---|---|
    | `cruise` | × top speed | 0.8 | the cruising speed, v = cruise × max_speed × cos e |
    | `turn_gain` | 1/s | 15.0 | k in ω = k e (e the heading error) |
    | `brake` | × top accel. | 0.5 | the braking deceleration taken: v ≤ √(a r) near the robots; the braking distance of `relative_velocity` |
    """  # noqa: E501 (a table row is one line)

    group: ClassVar[str] = "control"

    cruise: float = 0.8
    turn_gain: float = 15.0
    brake: float = 0.5

    def __post_init__(self):
        _number(self, "cruise", gt=0.0, le=1.0)
        _number(self, "turn_gain", gt=0.0, le=1000.0)
        _number(self, "brake", gt=0.0, le=1.0)


@dataclass(frozen=True)
class Prediction:
    """Where the other robots will be, given their velocities
    (``docs/references.md#moving-obstacles``).

    | setting | unit | default | what it does |
    |---|---|---|---|
    | `horizon` | s | 1.0 | each robot is taken at its closest approach within this time (0: where it is) |
    | `relative_velocity` | — | False | each barrier felt earlier by the braking distance v_RO² / 2a while its robot comes closer (Ge & Cui 2002) |
    """  # noqa: E501 (a table row is one line)

    group: ClassVar[str] = "prediction"

    horizon: float = 1.0
    relative_velocity: bool = False

    def __post_init__(self):
        _number(self, "horizon", ge=0.0, le=60.0)
        _flag(self, "relative_velocity")


@dataclass(frozen=True)
class Safety:
    """The dynamic window (``robot/safety.py``, ``safety.Window``): each command rolled
    forward against the moving robots and the walls, and a safe one of a grid taken
    instead where it comes within contact. Checked as ``Window`` checks them, here and
    even where the window is off.

    | setting | unit | default | what it does |
    |---|---|---|---|
    | `enabled` | — | True | whether the window checks the commands (where the robots' velocities are known) |
    | `rollout_s` | s | 0.6 | how far ahead each command is rolled |
    | `steps` | — | 24 | a rollout's steps |
    | `margin` | m | 0.01 | added to the contact of two robots' discs |
    | `walls_s` | s | 0.2 | leaving the field sooner than this is a contact |
    """  # noqa: E501 (a table row is one line)

    group: ClassVar[str] = "safety"

    enabled: bool = True
    rollout_s: float = 0.6
    steps: int = 24
    margin: float = 0.01
    walls_s: float = 0.2

    def __post_init__(self):
        _flag(self, "enabled")
        _number(self, "rollout_s", gt=0.0, le=10.0)
        key = key_of(self, "steps")
        count = checks.number(self.steps, key, ge=1, le=1000)
        if count != int(count):
            raise ScenarioError("expected a whole number of steps "
                                f"(got {checks.show(self.steps)})", key=key)
        _set(self, "steps", int(count))
        _number(self, "margin", ge=0.0, le=1.0)
        _number(self, "walls_s", ge=0.0, le=10.0)


@dataclass(frozen=True)
class Approach:
    """How the robot arrives at the ball along an approach direction (``step(...,
    approach=radians)``; ``robot/approach.py``).

    | setting | unit | default | what it does |
    |---|---|---|---|
    | `method` | — | "stage" | "stage" (behind the ball, then along the line through it), "univector" (Kim et al., Lim et al.) or "ditch" (the paper's) |
    | `fit` | — | True | take the approach the walls allow nearest the one asked |
    | `run_up` | m | 0.0 | the run-up behind the ball a fitted approach leaves room for |
    | `retry` | m | 0.2 | held on an approach the walls barely allow: retry once with this run-up (None: never) |
    | `speed` | × top speed | 0.25 | the speed near the ball on an approach (added to √(a × the distance left)) |
    | `stage_distance` | m | 0.12 | stage: the point behind the ball's contact the robot goes round to |
    | `stage_clear` | m | 0.1 | stage: the clearance its way round the ball keeps |
    | `line_width` | m | 0.04 | stage: the line-following field's width (u − n × lateral / width) |
    | `spiral_radius` | m | 0.0537 | univector: de, the spirals' radius (Lim et al. 2008) |
    | `spiral_gain` | m | 0.0415 | univector: kr, the spirals' gain |
    | `avoid_distance` | m | 0.0348 | univector: dmin, the avoidance's full-weight distance |
    | `avoid_width` | m | 0.0457 | univector: σ, the avoidance's Gaussian width |
    | `ditch_gain` | — | 40.0 | ditch: k in ½ k × (the distance from the approach line)² |
    """  # noqa: E501 (a table row is one line)

    group: ClassVar[str] = "approach"

    method: str = "stage"
    fit: bool = True
    run_up: float = 0.0
    retry: float | None = 0.2
    speed: float = 0.25
    stage_distance: float = 0.12
    stage_clear: float = 0.1
    line_width: float = 0.04
    spiral_radius: float = 0.0537
    spiral_gain: float = 0.0415
    avoid_distance: float = 0.0348
    avoid_width: float = 0.0457
    ditch_gain: float = 40.0

    def __post_init__(self):
        _number(self, "spiral_radius", gt=0.0, le=10.0)
        _number(self, "spiral_gain", gt=0.0, le=10.0)
        _number(self, "avoid_distance", ge=0.0, le=10.0)
        _number(self, "avoid_width", gt=0.0, le=10.0)
        _number(self, "speed", gt=0.0, le=1.0)
        _set(self, "method", checks.one_of(self.method, APPROACHES, key_of(self, "method")))
        _number(self, "ditch_gain", ge=0.0, le=checks.MAX_GAIN)
        _flag(self, "fit")
        _number(self, "stage_distance", ge=0.0, le=10.0)
        _number(self, "stage_clear", ge=0.0, le=10.0)
        _number(self, "line_width", gt=0.0, le=10.0)
        _number(self, "run_up", ge=0.0, le=10.0)
        if self.retry is not None:
            _number(self, "retry", ge=0.0, le=10.0)


@dataclass(frozen=True)
class Escape:
    """Out of trouble: the higher layer's plan where the field holds the robot among
    robots that stand still, and the dodge out of a moving robot's path.

    | setting | unit | default | what it does |
    |---|---|---|---|
    | `plan` | — | True | held by the field, plan with `subgoals` and follow the path (3 times a run at most) |
    | `speed` | × top speed | 0.4 | the speed along an escape path |
    | `stuck_s` | s | 2.0 | no net progress (half the robot's size) over this long is being held |
    | `dodge` | — | True | out of a moving robot's path at full speed, where velocities are known |
    | `dodge_s` | s | 1.0 | how far ahead a robot's path counts for the dodge |
    | `dodge_margin` | m | 0.02 | added to two robots' reach for the dodge |
    """  # noqa: E501 (a table row is one line)

    group: ClassVar[str] = "escape"

    plan: bool = True
    speed: float = 0.4
    stuck_s: float = 2.0
    dodge: bool = True
    dodge_s: float = 1.0
    dodge_margin: float = 0.02

    def __post_init__(self):
        _number(self, "stuck_s", gt=0.0, le=3600.0)
        _flag(self, "plan")
        _number(self, "speed", gt=0.0, le=1.0)
        _flag(self, "dodge")
        _number(self, "dodge_s", gt=0.0, le=10.0)
        _number(self, "dodge_margin", ge=0.0, le=1.0)


#: The groups, by the Navigator keyword (and scenario key) that takes each.
GROUPS: dict[str, type] = {cls.group: cls for cls in (Potential, Control, Prediction, Safety,
                                                      Approach, Escape)}

#: Each setting's flat name (the Navigator's keyword before the groups) → (group, field).
FLAT: dict[str, tuple[str, str]] = {
    **{name: ("potential", name) for name in ("xi", "eta", "d0", "barrier", "walls",
                                               "lookahead", "lookahead_step")},
    **{name: ("control", name) for name in ("cruise", "turn_gain", "brake")},
    **{name: ("prediction", name) for name in ("horizon", "relative_velocity")},
    "safety": ("safety", "enabled"), "safety_s": ("safety", "rollout_s"),
    "safety_steps": ("safety", "steps"), "safety_margin": ("safety", "margin"),
    "safety_walls_s": ("safety", "walls_s"),
    "approach_method": ("approach", "method"), "approach_fit": ("approach", "fit"),
    "approach_run_up": ("approach", "run_up"), "approach_retry": ("approach", "retry"),
    "approach_speed": ("approach", "speed"),
    **{name: ("approach", name) for name in ("stage_distance", "stage_clear", "line_width",
                                              "spiral_radius", "spiral_gain",
                                              "avoid_distance", "avoid_width", "ditch_gain")},
    "escape": ("escape", "plan"), "escape_speed": ("escape", "speed"),
    **{name: ("escape", name) for name in ("stuck_s", "dodge", "dodge_s", "dodge_margin")},
}
_NAME = {where: name for name, where in FLAT.items()}
#: Table I's keys, named as a scenario's ``params`` names them.
_KEYS = {"xi": "params.xi", "eta": "params.eta", "d0": "params.d0"}


def key_of(group, name: str) -> str:
    """The key an error about setting ``name`` of ``group`` (a group or its class) names:
    its flat name (``params.d0`` for Table I's)."""
    flat = _NAME[(group.group, name)]
    return _KEYS.get(flat, flat)


@dataclass(frozen=True)
class Settings:
    """All six groups of one Navigator (``nav.settings``), each at its defaults unless
    given."""

    potential: Potential = Potential()
    control: Control = Control()
    prediction: Prediction = Prediction()
    safety: Safety = Safety()
    approach: Approach = Approach()
    escape: Escape = Escape()

    def __post_init__(self):
        for name, cls in GROUPS.items():
            value = getattr(self, name)
            if not isinstance(value, cls):
                raise ScenarioError(f"expected {cls.__name__} (got {type(value).__name__})",
                                    key=name)

    def groups(self) -> dict[str, Any]:
        """The groups by their keyword: ``Navigator(robot, rate_hz, **s.groups())``."""
        return {name: getattr(self, name) for name in GROUPS}


def default(name: str) -> Any:
    """The default of the setting with flat name ``name`` (``"horizon"``: 1.0)."""
    group, field = FLAT[name]
    return {f.name: f.default for f in dataclasses.fields(GROUPS[group])}[field]


def grouped(flat: Mapping[str, Any]) -> dict[str, Any]:
    """Settings by flat name (``{"horizon": 0.5, "d0": 0.2}``, as ``pfnav tune`` gives them)
    as the groups that hold them, the rest at their defaults: ``Navigator(**grouped(...))``.
    An unknown name is a ScenarioError."""
    by_group: dict[str, dict[str, Any]] = {}
    for name, value in flat.items():
        if name not in FLAT:
            raise unknown("Navigator setting", name, FLAT, key=name)
        group, field = FLAT[name]
        by_group.setdefault(group, {})[field] = value
    return {group: GROUPS[group](**values) for group, values in by_group.items()}


def from_mapping(section: object, *, source: str | None = None,
                 fixed: Mapping[str, str] | None = None,
                 base: Mapping[str, Mapping[str, Any]] | None = None) -> Settings:
    """A scenario file's ``navigator:`` section (a mapping of groups, each a mapping of
    settings) as Settings. ``fixed`` names the settings the scenario sets elsewhere
    (``"potential.d0"`` → ``"params.d0"``), which the section may not hold; ``base`` the
    values they take (by group, then field). An unknown group or setting, or a bad value,
    is a ScenarioError naming ``source`` and the key (``navigator.approach.method``)."""
    if not isinstance(section, Mapping):
        raise ScenarioError(f"expected a mapping of groups (got {checks.show(section)})",
                            source=source, key="navigator")
    fixed, base = fixed or {}, base or {}
    groups: dict[str, Any] = {}
    for group in section:
        if group not in GROUPS:
            raise _unknown_key(group, list(GROUPS), source, f"navigator.{group}")
    for group, cls in GROUPS.items():
        values = dict(base.get(group, {}))
        given = section.get(group, {})
        if given is None:
            given = {}
        if not isinstance(given, Mapping):
            raise ScenarioError(f"expected a mapping of settings (got {checks.show(given)})",
                                source=source, key=f"navigator.{group}")
        allowed = [f.name for f in dataclasses.fields(cls)
                   if f"{group}.{f.name}" not in fixed]
        for name, value in given.items():
            key = f"navigator.{group}.{name}"
            if f"{group}.{name}" in fixed:
                raise ScenarioError(f"set by the scenario's {fixed[f'{group}.{name}']}",
                                    source=source, key=key)
            if name not in allowed:
                raise _unknown_key(name, allowed, source, key)
            values[name] = value
        try:
            groups[group] = cls(**values)
        except ScenarioError as exc:
            field = next((f for f in values if exc.key == key_of(cls, f)), None)
            key = f"navigator.{group}.{field}" if field in given else exc.key or "navigator"
            raise ScenarioError(exc.message, source=source, key=key) from None
    return Settings(**groups)


def _unknown_key(name: object, allowed: list[str], source: str | None,
                 key: str) -> ScenarioError:
    """An unknown key of a file's section, as the scenario schema words one."""
    return ScenarioError(f"unknown key; {suggest(str(name), allowed)}allowed: "
                         f"{', '.join(allowed)}", source=source, key=key)


def to_mapping(settings: Settings, *, skip: tuple[str, ...] = ()) -> dict:
    """The settings that differ from the defaults, as a scenario's ``navigator:`` section
    (``skip``: the ``group.field`` keys the scenario holds elsewhere)."""
    out: dict = {}
    for group in GROUPS:
        value = getattr(settings, group)
        changed = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)
                   if getattr(value, f.name) != f.default and f"{group}.{f.name}" not in skip}
        if changed:
            out[group] = changed
    return out


def _show(value: object) -> str:
    """A default as the tables write it: Python's spelling, strings in double quotes."""
    return f'"{value}"' if isinstance(value, str) else repr(value)


def table(cls: type) -> dict[str, tuple[str, str, str]]:
    """A group's docstring table: setting → (unit, default, what it does), as written."""
    rows: dict[str, tuple[str, str, str]] = {}
    for line in (cls.__doc__ or "").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0].startswith("`"):
            rows[cells[0].strip("`")] = (cells[1], cells[2], cells[3])
    return rows


def reference() -> str:
    """Every group's settings as Markdown (``docs/settings.md``): per group, its keyword,
    its summary, and a row a setting, the default read from the field."""
    out = ["# The Navigator's settings", "",
           "Generated by `pfnav.robot.settings.reference()` from the groups' docstrings and "
           "fields; each setting's flat name is the key its errors name and the name "
           "`pfnav tune --set` takes.", ""]
    for name, cls in GROUPS.items():
        summary = " ".join((cls.__doc__ or "").split("\n\n")[0].split())
        rows = table(cls)
        out += [f"## `{cls.__name__}` (`Navigator({name}=...)`, scenario key "
                f"`navigator.{name}`)", "", summary, "",
                "| setting | flat name | unit | default | what it does |",
                "|---|---|---|---|---|"]
        for f in dataclasses.fields(cls):
            unit, _, what = rows.get(f.name, ("?", "", "(no row in the docstring)"))
            out.append(f"| `{f.name}` | `{_NAME[(name, f.name)]}` | {unit} | "
                       f"{_show(f.default)} | {what} |")
        out.append("")
    return "\n".join(out)
