"""Seeing a run: offscreen replay videos (EGL, falling back to OSMesa) and the live viewer."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np


def _gl_backend() -> None:
    os.environ.setdefault("MUJOCO_GL", "egl")


def _model_for_run(run_dir: Path):
    import yaml

    from .plant import OncillaPlant, PlantParams, build_model

    resolved = yaml.safe_load((run_dir / "graph.resolved.yaml").read_text())
    node = next(n for n in resolved["nodes"].values() if n["type"] == OncillaPlant.type_name)
    params = dict(node.get("params", {}))
    constants = resolved.get("constants", {})
    for k, v in params.items():
        if isinstance(v, str) and v.startswith("$"):
            params[k] = constants[v[1:]]
    return build_model(PlantParams(**params))


def render_run(run_dir: Path, output: Path, fps: int = 30, width: int = 640,
               height: int = 368) -> Path:
    """Replay the pose log of ``run_dir`` into a video with a camera that follows the trunk."""
    _gl_backend()
    import imageio.v2 as imageio
    import mujoco

    run_dir = Path(run_dir)
    with np.load(run_dir / "traces.npz") as data:
        key = next((k for k in data.files if k.endswith("replay_qpos")), None)
        if key is None:
            raise FileNotFoundError(f"{run_dir}: no pose log (replay_qpos) in traces.npz")
        qpos, t = data[key], data[key.replace("replay_qpos", "replay_t")]
    model = _model_for_run(run_dir)
    data_ = mujoco.MjData(model)
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception:  # noqa: BLE001 - EGL missing: try the software renderer
        os.environ["MUJOCO_GL"] = "osmesa"
        renderer = mujoco.Renderer(model, height, width)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.distance, cam.elevation, cam.azimuth = 1.1, -15.0, 60.0  # from the front left
    step = max(1, int(round((t[1] - t[0] if len(t) > 1 else 1 / fps) ** -1 / fps)))
    output = Path(output)
    tmp = output.with_name(f".{output.stem}.tmp{output.suffix}")
    status = json.loads((run_dir / "run.json").read_text()).get("status", "")
    with imageio.get_writer(tmp, fps=fps, macro_block_size=16) as writer:
        for i in range(0, len(qpos), step):
            data_.qpos[:] = qpos[i]
            mujoco.mj_forward(model, data_)
            cam.lookat[:] = (data_.qpos[0], data_.qpos[1], 0.12)
            renderer.update_scene(data_, cam)
            writer.append_data(renderer.render())
    renderer.close()
    os.replace(tmp, output)
    if status and status != "completed":
        print(f"note: the run ended with status '{status}'")
    return output


def view(target: str) -> int:
    """Open MuJoCo's viewer on a terrain name or a run folder (needs a display)."""
    import mujoco

    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        print("blocks view: no display here; use `blocks render RUN_DIR -o walk.mp4`")
        return 2
    import mujoco.viewer

    from .plant import PlantParams, build_model

    path = Path(target)
    model = _model_for_run(path) if path.is_dir() else build_model(PlantParams(terrain=target))
    mujoco.viewer.launch(model)
    return 0
