"""The Gymnasium environments' baselines (pfnav's Navigator, the pfnav strategy) against
random actions: the table of ``pfnav bench envs``. The episodes are run by the command
(``pfnav.envs.evaluate``, an extra: the benchmarks' room does not import the environments)."""

from __future__ import annotations


def render(data: dict, console) -> None:
    """The mean return of each policy, a row each, printed on ``console`` (rich's)."""
    from rich.table import Table

    episodes, seed = data["episodes"], data["seed"]
    table = Table(title=f"{episodes} episodes a policy (seeds {seed}-{seed + episodes - 1})")
    for col in ("environment", "policy", "mean return", "stdev", "mean steps", "ends"):
        table.add_column(col, justify="left" if col in ("environment", "policy", "ends")
                         else "right")
    for r in data["rows"]:
        table.add_row(r["env"], r["policy"], f"{r['mean_return']:.2f}",
                      f"{r['stdev_return']:.2f}", f"{r['mean_steps']:.0f}",
                      ", ".join(f"{k} {v}" for k, v in sorted(r["ends"].items())))
    console.print(table)
