"""The run folder contract for Oncilla runs: standard trace names and metrics.json.

traces.npz holds t; trunk_pos, trunk_rpy (deg), trunk_acc, trunk_gyro (N x 3); foot_force,
contact, hip, knee (N x 4, legs FL FR HL HR); plus every recorded signal as ``node.port``.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import numpy as np

from .analysis import AnalysisError, Settings, analyze, contact_from_force

PLANT_TYPE = "oncilla.plant"


def standard_traces(traces: dict[str, np.ndarray], plant: str, dt: float) -> dict[str, np.ndarray]:
    """Rename the plant's recorded ports to the contract's names."""
    n = len(traces[f"{plant}.foot_force"])
    out = {"t": np.arange(n) * dt}
    for name, port in (("trunk_pos", "trunk_pos"), ("trunk_acc", "acc"), ("trunk_gyro", "gyro"),
                       ("foot_force", "foot_force"), ("hip", "hip"), ("knee", "knee"),
                       ("dorsum_force", "dorsum_force")):
        out[name] = traces[f"{plant}.{port}"]
    out["trunk_rpy"] = np.column_stack([traces[f"{plant}.roll"], traces[f"{plant}.pitch"],
                                        traces[f"{plant}.yaw"]])
    out["contact"] = contact_from_force(out["foot_force"], dt, Settings())
    return out


def compute_metrics(traces: dict[str, np.ndarray], run: dict,
                    settings: Settings | None = None) -> dict:
    """metrics.json content; gait fields are null when the run is too short to analyse."""
    s = settings or Settings()
    metrics = {"status": run["status"], "fall_time_s": run.get("fall_time_s"),
               "duration_s": run["duration_s"], "seed": run["seed"]}
    t = traces["t"]
    pos = traces["trunk_pos"]
    metrics["distance_m"] = float(pos[-1, 0] - pos[0, 0]) if len(pos) else 0.0
    metrics["speed_mps"] = metrics["distance_m"] / max(run["duration_s"], 1e-9)
    try:
        g, contact = analyze(t, traces["foot_force"], pos, traces["trunk_acc"],
                             traces["trunk_gyro"], s)
        traces["contact"] = contact
        metrics.update({"distance_m": g.distance_m, "speed_mps": g.speed_mps, "legs": g.legs,
                        "phase_lag": g.phase_lag, "gait": g.gait, "disp": g.disp,
                        "stab": g.stab, "harm": g.harm, "reward": g.reward,
                        "details": g.details, "analysis_error": None})
    except AnalysisError as exc:
        metrics.update({"legs": None, "phase_lag": None, "gait": None, "disp": None,
                        "stab": None, "harm": None, "reward": None,
                        "analysis_error": str(exc)})
    metrics["settings"] = asdict(s)
    return metrics


def load_traces(run_dir: str | Path) -> dict[str, np.ndarray]:
    with np.load(Path(run_dir) / "traces.npz") as data:
        return {k: data[k] for k in data.files}
