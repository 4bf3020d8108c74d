"""The Gymnasium environments' baselines (pfnav's Navigator, the pfnav strategy) against
random actions: the table of ``pfnav bench envs``, and the environments' steps a second, one
and 8 vectorised (``gymnasium.make_vec``, sync and async). The episodes are run by the command
(``pfnav.envs.evaluate`` and ``pfnav.envs.vector``, an extra: the benchmarks' room does not
import the environments)."""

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
    vector = data.get("vector")
    if vector:  # records from before the vector rows have none
        single = {r["env"]: r["steps_per_s"] for r in vector if r["mode"] == "single"}
        first = vector[0]
        table = Table(title=f"Steps a second on random actions ({first['steps']} steps of "
                      f"8 environments a round, one environment as many; the median of "
                      f"{first['rounds']} interleaved rounds)")
        for col in ("environment", "mode", "envs", "steps/s", "x one env"):
            table.add_column(col, justify="left" if col in ("environment", "mode")
                             else "right")
        for r in vector:
            base = single.get(r["env"])
            table.add_row(r["env"], r["mode"], str(r["envs"]), f"{r['steps_per_s']:,.0f}",
                          f"{r['steps_per_s'] / base:.2f}" if base else "")
        console.print(table)
