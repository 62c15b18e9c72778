"""`blocks analyze` and `blocks compare`: metrics and reports from a run folder."""

from __future__ import annotations

import json
from pathlib import Path

from blocks.atomic import write_text
from oncilla_blocks.analysis import LEGS, AnalysisError


def analyze_run(run_dir: str | Path, window: tuple[float, float | None] | None = None) -> dict:
    """Metrics and report of a run folder, by the profile of the plant that made it."""
    from blocks.block import registry

    run_dir = Path(run_dir)
    run = json.loads((run_dir / "run.json").read_text())
    cls = registry().get(run.get("boundary_type") or "")
    profile = getattr(cls, "profile", None)
    if profile is None:
        raise AnalysisError(f"{run_dir}: the run has no plant with an analysis profile "
                            f"(boundary type {run.get('boundary_type')!r})")
    return profile.analyze(run_dir, window)


def compare_rows(run_dirs: list[Path]) -> tuple[list[str], list[list[str]]]:
    header = ["metric"] + [Path(d).name for d in run_dirs]
    metrics = [json.loads((Path(d) / "metrics.json").read_text()) for d in run_dirs]

    def leg_row(key: str, leg: str) -> list[str]:
        cells = []
        for m in metrics:
            s = (m.get("legs") or {}).get(leg)
            cells.append(f"{s[key + '_mean_s']:.3f} ± {s[key + '_sd_s']:.3f}" if s else "n/a")
        return [f"{key} {leg}"] + cells

    rows = [["status"] + [m["status"] for m in metrics],
            ["gait"] + [str(m.get("gait")) for m in metrics]]
    rows += [leg_row("T_sw", leg) for leg in LEGS] + [leg_row("T_st", leg) for leg in LEGS]
    def duty(m: dict, leg: str) -> str:
        s = (m.get("legs") or {}).get(leg)
        return f"{s['duty_factor']:.3f}" if s else "n/a"

    rows += [[f"β {leg}"] + [duty(m, leg) for m in metrics] for leg in LEGS]
    for key in ("disp", "harm", "stab", "reward", "speed_mps"):
        rows.append([key] + ["n/a" if m.get(key) is None else f"{m[key]:.3f}" for m in metrics])
    return header, rows


def compare(run_dirs: list[Path], thesis: dict[str, str] | None, out: Path | None) -> str:
    header, rows = compare_rows(run_dirs)
    if thesis:
        header.append("thesis")
        for row in rows:
            row.append(thesis.get(row[0], ""))
    md = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    md += ["| " + " | ".join(r) + " |" for r in rows]
    text = "\n".join(md) + "\n"
    if out:
        write_text(out, text)
    return text
