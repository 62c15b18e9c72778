"""The MuJoCo Oncilla as a boundary block: sensors out per leg, hip and knee commands in.

Units at the ports: forces in N, angles in degrees, rates in deg/s. Legs are lanes in the
order FL, FR, HL, HR. A run ends with status 'fell' when the trunk sinks below
``min_height``, tilts past ``max_tilt_deg`` or touches anything, and with 'error' when the
physics state stops being finite.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from pydantic import Field

from blocks import BoundaryBlock, Port, register

from .terrain import TerrainParams, build_spec

LEGS = ("FL", "FR", "HL", "HR")
DEG = 180.0 / math.pi

# Nominal ranges are the operating ranges of a walk, and "5 % noise" is 5 % of these widths:
# 1.5 N on forces (stance peaks ~30 N), 2 deg on the hip (it sweeps about +20..-15 deg),
# 2 deg on the knee (65..95 deg), 1 deg on pitch and roll.


class PlantParams(TerrainParams):
    substeps: int = Field(1, ge=1, le=50, description="physics steps per control step")
    hip0: list[float] = Field([12.0, -12.0, -12.0, 12.0], min_length=4, max_length=4,
                              description="start leg-axis angles FL FR HL HR [deg]")
    knee0: list[float] = Field([65.0, 72.0, 72.0, 65.0], min_length=4, max_length=4,
                               description="start knee flexion FL FR HL HR [deg]")
    start_height: float = Field(0.19, gt=0.05, le=0.5, description="start trunk height [m]")
    min_height: float = Field(0.09, ge=0.0, description="fall: trunk centre below this [m]")
    max_tilt_deg: float = Field(40.0, gt=0.0, description="fall: |roll| or |pitch| past this")
    trunk_mass: float = Field(3.7, gt=0.5, le=20.0, description="trunk mass [kg]")
    spring_stiffness: float = Field(460.0, gt=0.0, description="pantograph spring [N/m]")
    # 10 N, below a standing leg's share of the weight (12.5 N): legs sag ~5 mm at rest, so a
    # swing leg that overshoots AEP still reaches the ground (13 N left it hanging under delay)
    spring_preload: float = Field(10.0, ge=0.0, description="spring force at the knee stop [N]")
    servo_tau: float = Field(0.0, ge=0.0, le=0.5,
                             description="servo bandwidth: first-order lag of the position "
                                         "targets [s] (0 = ideal servo)")
    replay_hz: float = Field(30.0, ge=0.0, le=1000.0,
                             description="rate of the pose log used for replay videos")


STOP_LENGTH = 2 * 0.1 * math.cos(math.radians(65.0 / 2))  # hip-to-foot at the knee stop [m]


def build_model(p: PlantParams) -> mujoco.MjModel:
    spec = build_spec(p)
    for tendon in spec.tendons:
        if tendon.name.startswith("pantograph_"):
            tendon.stiffness[0] = p.spring_stiffness
            rest = STOP_LENGTH + p.spring_preload / p.spring_stiffness
            tendon.springlength[:] = (rest, rest)
    for body in spec.bodies:
        if body.name == "trunk":
            for geom in body.geoms:
                if geom.name == "trunk":
                    geom.mass = p.trunk_mass
    model = spec.compile()
    return model


@register
class OncillaPlant(BoundaryBlock):
    """The Oncilla-like quadruped on a terrain, stepped by MuJoCo."""

    type_name = "oncilla.plant"
    kind = "plant"
    Params = PlantParams
    outputs = {
        "foot_force": Port(unit="N", range=(0.0, 30.0), lanes=4, doc="foot pad touch (GRF)"),
        "dorsum_force": Port(unit="N", range=(0.0, 30.0), lanes=4, doc="dorsum paw touch"),
        "hip": Port(unit="deg", range=(-20.0, 20.0), lanes=4, doc="leg-axis angle, + forward"),
        "knee": Port(unit="deg", range=(60.0, 100.0), lanes=4, doc="knee flexion, + shorter"),
        "pitch": Port(unit="deg", range=(-10.0, 10.0), lanes=1, doc="body pitch, + nose up"),
        "roll": Port(unit="deg", range=(-10.0, 10.0), lanes=1, doc="body roll, + left up"),
        "acc": Port(unit="m/s^2", range=(-30.0, 30.0), lanes=3, doc="accelerometer"),
        "gyro": Port(unit="deg/s", range=(-500.0, 500.0), lanes=3, doc="gyroscope"),
        "yaw": Port(unit="deg", range=(-180.0, 180.0), lanes=1, private=True),
        "trunk_pos": Port(unit="m", range=(-10.0, 10.0), lanes=3, private=True),
        "trunk_vel": Port(unit="m/s", range=(-2.0, 2.0), lanes=3, private=True),
    }
    inputs = {
        "hip_cmd": Port(unit="deg", range=(-20.0, 20.0), lanes=4, doc="leg-axis target"),
        "knee_cmd": Port(unit="deg", range=(60.0, 100.0), lanes=4, doc="knee flexion target"),
    }

    def __init__(self, params: PlantParams, lanes: int, dt: float):
        super().__init__(params, lanes, dt)
        self.model = build_model(params)
        self.model.opt.timestep = dt / params.substeps
        self.data = mujoco.MjData(self.model)
        m = self.model
        sid = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SENSOR, i): i for i in range(m.nsensor)}

        def adr(name: str, width: int = 1) -> list[int]:
            start = m.sensor_adr[sid[name]]
            return list(range(start, start + width))

        select, scale = [], []
        for prefix, s in (("foot_", 1.0), ("dorsum_", 1.0), ("hip_", DEG), ("knee_", DEG)):
            for leg in LEGS:
                select += adr(prefix + leg)
                scale.append(s)
        self._head = len(select)                  # pitch, roll and yaw are written by hand
        tail = adr("acc", 3) + adr("gyro", 3) + adr("trunk_pos", 3) + adr("trunk_vel", 3)
        self._select = np.array(select + tail)
        self._scale = np.array(scale + [1.0] * 3 + [DEG] * 3 + [1.0] * 6)
        self._rest = np.r_[0:self._head, self._head + 3:len(self.out_buffer)]
        self._trunk = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        self._touch = adr("trunk_touch")[0]
        act = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i): i for i in range(m.nu)}
        self._hip_act = np.array([act[f"hip_{leg}"] for leg in LEGS])
        self._knee_act = np.array([act[f"knee_{leg}"] for leg in LEGS])
        self._ctrl_idx = np.r_[self._hip_act, self._knee_act]
        # a servo follows its target through its own bandwidth, not at the control rate
        self._lag = 1.0 - math.exp(-dt / params.servo_tau) if params.servo_tau > 0 else 1.0
        self._target = np.zeros(len(self._ctrl_idx))
        self._command = np.zeros(len(self._ctrl_idx))       # scratch buffers of the loop
        self._gathered = np.zeros(len(self._select))
        self.status_time = None

    # -- state -------------------------------------------------------------------------------
    def set_pose(self, hip_deg, knee_deg, height: float) -> None:
        """Trunk level at ``height``, legs at the given leg-axis and knee angles, at rest."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[0:3] = (0.0, 0.0, height)
        d.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
        for leg, hip, knee in zip(LEGS, hip_deg, knee_deg, strict=True):
            jh = m.joint(f"hip_{leg}")
            jk = m.joint(f"knee_{leg}")
            d.qpos[m.jnt_qposadr[jh.id]] = math.radians(hip + 0.5 * knee)
            d.qpos[m.jnt_qposadr[jk.id]] = math.radians(knee)
        d.ctrl[self._hip_act] = np.radians(hip_deg)
        d.ctrl[self._knee_act] = np.radians(knee_deg)
        self._target = d.ctrl[self._ctrl_idx].copy()
        mujoco.mj_forward(m, d)

    def reset(self, seed: int) -> None:
        p = self.params
        self.set_pose(p.hip0, p.knee0, p.start_height)
        self.stop_reason = ""
        self.status_time = None
        self._log_every = max(1, round(1.0 / (self.params.replay_hz * self.dt))) \
            if self.params.replay_hz else 0
        self._steps = 0
        self._qpos_log = [self.data.qpos.copy()]
        self.read()

    def read(self) -> None:
        d = self.data
        out = self.out_buffer
        np.take(d.sensordata, self._select, out=self._gathered)
        np.multiply(self._gathered, self._scale, out=self._gathered)
        out[self._rest] = self._gathered
        R = d.xmat[self._trunk]
        out[self._head] = math.asin(max(-1.0, min(1.0, R[6]))) * DEG          # nose up +
        out[self._head + 1] = math.atan2(R[7], R[8]) * DEG                     # left up +
        out[self._head + 2] = math.atan2(R[3], R[0]) * DEG                     # to the left +

    def advance(self) -> str:
        m, d = self.model, self.data
        # target += lag * (radians(command) - target), without per-step temporaries
        np.multiply(self.in_buffer, math.pi / 180.0, out=self._command)
        self._command -= self._target
        self._command *= self._lag
        self._target += self._command
        d.ctrl[self._ctrl_idx] = self._target
        for _ in range(self.params.substeps):
            mujoco.mj_step(m, d)
        self._steps += 1
        if self._log_every and self._steps % self._log_every == 0:
            self._qpos_log.append(d.qpos.copy())
        return self._check()

    def extra_traces(self) -> dict[str, np.ndarray]:
        """The pose log for replay: qpos at ``replay_hz``, from t = 0."""
        if not self._log_every:
            return {}
        qpos = np.array(self._qpos_log)
        return {"replay_qpos": qpos,
                "replay_t": np.arange(len(qpos)) * self._log_every * self.dt}

    def _check(self) -> str:
        d, p = self.data, self.params
        if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number or not math.isfinite(d.qpos[2]):
            self.stop_reason = "physics state not finite (MuJoCo bad qacc)"
            return self._stop("error")
        R = d.xmat[self._trunk]
        height = d.qpos[2]
        if height < p.min_height:
            self.stop_reason = f"trunk height {height:.3f} m below {p.min_height} m"
            return self._stop("fell")
        pitch = math.degrees(math.asin(max(-1.0, min(1.0, R[6]))))
        roll = math.degrees(math.atan2(R[7], R[8]))
        if abs(pitch) > p.max_tilt_deg or abs(roll) > p.max_tilt_deg:
            self.stop_reason = f"trunk tilted (pitch {pitch:.0f}, roll {roll:.0f} deg)"
            return self._stop("fell")
        if d.sensordata[self._touch] > 0.0:
            self.stop_reason = "trunk touched the ground"
            return self._stop("fell")
        return ""

    def _stop(self, status: str) -> str:
        self.status_time = self.data.time
        return status
