"""Summary figures of a results table: a heat map of a metric over two job keys, or bars
over one (mean over everything else, seeds included; the sd as error bars)."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np


def _value(row: dict, metric: str) -> float:
    v = row.get(metric)
    try:
        return float(v) if v is not None else float("nan")
    except (TypeError, ValueError):
        return float("nan")


def _order(values) -> list:
    values = list(dict.fromkeys(values))
    try:
        return sorted(values)
    except TypeError:
        return values


def draw_figures(out: Path, rows: list[dict], figures) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    fig_dir = Path(out) / "figures"
    fig_dir.mkdir(exist_ok=True)
    for spec in figures:
        metric, x, y = spec.metric, spec.x, spec.y
        cells: dict[tuple, list[float]] = defaultdict(list)
        for row in rows:
            cells[(row.get(x), row.get(y) if y else None)].append(_value(row, metric))
        xs = _order(k[0] for k in cells)
        if y:
            ys = _order(k[1] for k in cells)
            grid = np.full((len(ys), len(xs)), np.nan)
            for (a, b), vals in cells.items():
                grid[ys.index(b), xs.index(a)] = np.nanmean(vals) if vals else np.nan
            fig, ax = plt.subplots(figsize=(1.0 + 0.8 * len(xs), 1.0 + 0.45 * len(ys)))
            im = ax.imshow(grid, aspect="auto", cmap="viridis")
            ax.set_xticks(range(len(xs)), [str(v) for v in xs], rotation=45, ha="right")
            ax.set_yticks(range(len(ys)), [str(v) for v in ys])
            for i in range(len(ys)):
                for j in range(len(xs)):
                    if np.isfinite(grid[i, j]):
                        ax.text(j, i, f"{grid[i, j]:.3g}", ha="center", va="center",
                                fontsize=7, color="w")
            fig.colorbar(im, ax=ax, label=metric)
            ax.set_xlabel(x)
            ax.set_ylabel(y)
            name = f"{metric}_by_{x}_{y}"
        else:
            means = [np.nanmean(cells[(v, None)]) for v in xs]
            sds = [np.nanstd(cells[(v, None)]) for v in xs]
            fig, ax = plt.subplots(figsize=(1.5 + 0.6 * len(xs), 3.5))
            ax.bar(range(len(xs)), means, yerr=sds, color="#6baed6", capsize=3)
            ax.set_xticks(range(len(xs)), [str(v) for v in xs], rotation=45, ha="right")
            ax.set_xlabel(x)
            ax.set_ylabel(metric)
            name = f"{metric}_by_{x}"
        ax.set_title(f"{metric} (mean over the other keys)")
        fig.tight_layout()
        path = fig_dir / f"{name.replace('.', '_')}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths
