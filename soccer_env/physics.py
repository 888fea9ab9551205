"""B MSL fields stepped together, with the robots' drive, kicker and dribbler.

Arrays have a leading field dimension B. Robots are indexed globally: blue robots
``0 .. n_blue-1``, then yellow ``n_blue .. N-1``. All quantities here are in the world
frame (see `soccer_env.field`), SI units.

Per control step (`Physics.control`, then `Physics.step`):

* **Drive.** A robot command is a velocity (vx, vy, omega) in the robot frame
  (x forward, towards the kicker; y to the left). Its speed is clipped to the limits
  (lower while the robot holds the ball), it is turned into the world frame at the
  heading expected half-way through the control period, and the velocity target of the
  wheel actuators moves towards it by at most ``max_accel * dt`` (norm) and
  ``max_turn_accel * dt``. MuJoCo velocity actuators track the target during the
  substeps, their force capped by the wheels' traction.
* **Kicker.** At a control boundary, a robot whose kick power is > 0, whose kicker has
  recharged and whose ball lies in its kick zone (in front within ``grab_angle`` and
  ``grab_distance``, below ``grab_height``) sets the ball velocity: flat at
  ``min_kick_speed + power * (flat_kick_speed - min_kick_speed)`` along its heading,
  or lobbed at ``lob_angle`` with the lob speed. The robot's own velocity is added.
* **Dribbler.** A robot with the dribbler on and the ball in its zone engages a MuJoCo
  ``connect`` equality that holds the ball centre ``mouth_distance`` in front of it
  (one holder per field). The hold is released when the dribbler is
  turned off, the robot kicks, contact pushes the ball ``hold_break_distance`` from the
  mouth point, or another robot with its dribbler on gets the ball into its own zone (a
  ball fight: while two robots contest it, neither holds it).
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from soccer_env import kernels
from soccer_env.config import BallSpec, PhysicsSpec, RobotSpec
from soccer_env.field import BALL_BODY, FieldSpec, build_model


@dataclasses.dataclass(slots=True)
class BallGeometry:
    """The ball relative to each robot, (B, N) arrays, robot frame, m."""

    dist: np.ndarray
    """Planar distance robot centre to ball centre."""
    fwd: np.ndarray
    """Ball ahead of the robot (robot-frame x)."""
    side: np.ndarray
    """Ball to the robot's left (robot-frame y)."""
    in_zone: np.ndarray
    """Ball in the kicker/dribbler zone (bool)."""
    near: int = 0
    """Number of (field, robot) pairs with the ball within twice the grab distance."""


@dataclasses.dataclass(slots=True)
class ControlResult:
    """What happened at one control boundary, per field and robot."""

    kicked: np.ndarray
    """(B, N) bool: the robot kicked the ball this step."""
    holding: np.ndarray
    """(B, N) bool: the robot holds the ball with its dribbler after this step."""


class Physics:
    """B copies of one field model: `mujoco.batch.Batch` for B > 1, one MjData for B == 1.

    Attributes ``qpos``, ``qvel``, ``ctrl``, ``eq_active`` are live ``(B, ...)`` views of
    the simulation state; writing them changes the simulation.
    """

    def __init__(
        self,
        field: FieldSpec,
        n_blue: int,
        n_yellow: int,
        robot: RobotSpec,
        ball: BallSpec,
        physics_step: float,
        substeps: int,
        num_fields: int = 1,
        nthread: int = 0,
        options: PhysicsSpec | None = None,
    ) -> None:
        self.field, self.robot, self.ball = field, robot, ball
        self.options = PhysicsSpec() if options is None else options
        """MuJoCo solver options of the model."""
        self.n_blue, self.n_yellow = n_blue, n_yellow
        self.num_robots = n_blue + n_yellow
        self.num_fields = num_fields
        self.substeps = substeps
        self.control_period = physics_step * substeps
        self.physics_step = physics_step
        self.nthread = nthread
        n = self.num_robots
        # Memory of the drive: velocity target (world frame) and kicker recharge.
        self.target = np.zeros((num_fields, n, 3))
        self.kick_timer = np.zeros((num_fields, n))
        self.holding = np.zeros((num_fields, n), dtype=bool)
        self._attach()
        self._tan_grab = float(np.tan(robot.grab_angle))
        shape = (num_fields, n)
        self.cos_yaw, self.sin_yaw = np.zeros(shape), np.zeros(shape)
        self.geometry = BallGeometry(np.zeros(shape), np.zeros(shape), np.zeros(shape), np.zeros(shape, dtype=bool))
        """Ball relative to each robot, as of the last `update_geometry` call."""
        self._no_kick = np.zeros((num_fields, n), dtype=bool)
        self._no_kick.flags.writeable = False

    # ------------------------------------------------------------------ MuJoCo state
    def _attach(self) -> None:
        """Build the model and the simulation (MjData or Batch) and make the live views of
        its state (at construction, and again after unpickling: the views cannot be pickled)."""
        self.model = build_model(self.field, self.n_blue, self.n_yellow, self.robot, self.ball, self.physics_step,
                                 self.options)
        m, num_fields, n = self.model, self.num_fields, self.num_robots
        if num_fields == 1:
            self._data = mujoco.MjData(m)
            self._batch = None
            self.qpos = self._data.qpos[None]
            self.qvel = self._data.qvel[None]
            self.ctrl = self._data.ctrl[None]
            self.eq_active = self._data.eq_active[None]
        else:
            from mujoco import batch as mjbatch

            self._data = None
            self._batch = mjbatch.Batch(m, num_fields, self.nthread)
            self.qpos = self._batch.bind("qpos")
            self.qvel = self._batch.bind("qvel")
            self.ctrl = self._batch.bind("ctrl")
            self.eq_active = self._batch.bind("eq_active")
        ball_jnt = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, BALL_BODY)
        self.ball_qpos = int(m.jnt_qposadr[ball_jnt])
        self.ball_dof = int(m.jnt_dofadr[ball_jnt])
        if self.ball_qpos != 3 * n or self.ball_dof != 3 * n:
            raise RuntimeError("unexpected joint layout: robots must precede the ball")
        self._bq = slice(self.ball_qpos, self.ball_qpos + 3)
        self._bv = slice(self.ball_dof, self.ball_dof + 3)
        self._bw = slice(self.ball_dof + 3, self.ball_dof + 6)
        # Live views of the state, made once (the buffers never move).
        self._pose = self.qpos[:, : 3 * n].reshape(num_fields, n, 3)
        self._vel = self.qvel[:, : 3 * n].reshape(num_fields, n, 3)
        self._ball_pos = self.qpos[:, self._bq]
        self._ball_vel = self.qvel[:, self._bv]
        if not (np.shares_memory(self._pose, self.qpos) and np.shares_memory(self._vel, self.qvel)):
            raise RuntimeError("state views are not live")

    _SIM = ("model", "_data", "_batch", "qpos", "qvel", "ctrl", "eq_active", "_pose", "_vel", "_ball_pos",
            "_ball_vel")
    """Attributes made by `_attach`: the simulation and views of it, never pickled."""

    def get_state(self) -> np.ndarray:
        """(B, S) copy of MuJoCo's whole integration state (``mjSTATE_INTEGRATION``: time,
        qpos, qvel, act, warm start, ctrl, applied forces, eq_active, mocap, ...) per field:
        everything the next `step` depends on besides the model."""
        if self._batch is not None:
            return self._batch.state.copy()
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        out = np.empty((1, mujoco.mj_stateSize(self.model, spec)))
        mujoco.mj_getState(self.model, self._data, out[0], spec)
        return out

    def set_state(self, state: np.ndarray) -> None:
        """Restore a `get_state` array (same model and number of fields)."""
        state = np.asarray(state, dtype=np.float64)
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        want = (self.num_fields, mujoco.mj_stateSize(self.model, spec))
        if state.shape != want:
            raise ValueError(f"physics state must have shape {want}, got {state.shape}")
        if self._batch is not None:
            self._batch.state[:] = state
        else:
            mujoco.mj_setState(self.model, self._data, state[0], spec)

    def __getstate__(self) -> dict:
        """Pickle (and deep-copy) support: the specs and the memory of the drive as they
        are, MuJoCo's state as a `get_state` array; the model, the simulation and the views
        are rebuilt by `__setstate__` (a copy steps bit-identically to the original)."""
        state = {k: v for k, v in self.__dict__.items() if k not in self._SIM}
        state["_mj_state"] = self.get_state()
        return state

    def __setstate__(self, state: dict) -> None:
        state = dict(state)
        mj_state = state.pop("_mj_state")
        state.setdefault("options", PhysicsSpec())  # pickled before the solver options existed
        self.__dict__.update(state)
        self._attach()
        self.set_state(mj_state)
        self._no_kick.flags.writeable = False

    # ------------------------------------------------------------------ state views
    def robot_pose(self) -> np.ndarray:
        """(B, N, 3) view: x, y, yaw of every robot (writable)."""
        return self._pose

    def robot_vel(self) -> np.ndarray:
        """(B, N, 3) view: vx, vy, omega (world frame, writable)."""
        return self._vel

    def ball_pos(self) -> np.ndarray:
        """(B, 3) view of the ball centre (writable)."""
        return self._ball_pos

    def ball_vel(self) -> np.ndarray:
        """(B, 3) view of the ball's linear velocity (writable)."""
        return self._ball_vel

    # ------------------------------------------------------------------ control
    def update_geometry(self) -> BallGeometry:
        """Compute the ball relative to every robot at the current state into `geometry`
        (buffers reused every call) and return it."""
        g, r = self.geometry, self.robot
        g.near = kernels.ball_geometry(self._pose, self._ball_pos, r.grab_distance, self._tan_grab, r.grab_height,
                                       self.cos_yaw, self.sin_yaw, g.fwd, g.side, g.dist, g.in_zone)
        return g

    def control(self, command: np.ndarray, kick: np.ndarray, lob: np.ndarray, dribble: np.ndarray,
                geometry: BallGeometry | None = None) -> ControlResult:
        """Apply one control step's commands (see module doc); call `step` afterwards.

        Args:
            command: (B, N, 3) velocity (vx, vy, omega) in the robot frame, m/s and rad/s.
            kick: (B, N) kick power in [0, 1]; 0 means no kick.
            lob: (B, N) bool, lob instead of a flat kick.
            dribble: (B, N) bool, dribbler on.
            geometry: `update_geometry()` of the current state, if the caller has it.
        """
        r, dt = self.robot, self.control_period
        pose = self._pose
        held = self.holding
        kernels.drive(command, pose[..., 2], held, self.target, self.ctrl, r.max_speed, r.max_turn_rate,
                      r.max_turn_accel, r.ball_max_speed, r.ball_max_turn_rate, r.ball_max_turn_accel, r.max_accel, dt)
        self.kick_timer -= dt

        # Kicker and dribbler act only on a ball near a robot (rare: skip the rest).
        geo = self.update_geometry() if geometry is None else geometry
        dist = geo.dist
        if not geo.near:
            if np.count_nonzero(held):
                self.holding = np.zeros_like(held)
                self.eq_active[:] = 0
            return ControlResult(kicked=self._no_kick, holding=self.holding)
        in_zone = geo.in_zone
        kicked = (kick > 0) & (self.kick_timer <= 0) & in_zone
        if np.count_nonzero(kicked):
            kicked = self._kick(kicked, kick, lob, pose, dist)
        # Dribbler: keep holds that are still valid; at most one new holder per field; a ball
        # fight (the ball in the zones of two robots with dribblers on) is held by neither.
        keep = np.empty_like(held)
        if kernels.hold_update(held, dribble, kicked, in_zone, geo.fwd, geo.side, r.mouth_distance,
                               r.hold_break_distance, keep):
            self.holding = keep
            self.eq_active[:] = keep
        return ControlResult(kicked=kicked, holding=self.holding)

    def _kick(self, kicked: np.ndarray, power: np.ndarray, lob: np.ndarray, pose: np.ndarray,
              dist: np.ndarray) -> np.ndarray:
        """Fire the kicks (one per field: the closest kicker) and return who kicked."""
        r = self.robot
        rows = np.flatnonzero(kicked.any(axis=1))
        who = np.argmin(np.where(kicked[rows], dist[rows], np.inf), axis=1)
        out = np.zeros_like(kicked)
        out[rows, who] = True
        p = np.clip(power[rows, who], 0.0, 1.0)
        is_lob = lob[rows, who]
        top = np.where(is_lob, r.lob_kick_speed, r.flat_kick_speed)
        speed = r.min_kick_speed + p * (top - r.min_kick_speed)
        yaw = pose[rows, who, 2]
        elev = np.where(is_lob, r.lob_angle, 0.0)
        horiz = speed * np.cos(elev)
        robot_v = self.robot_vel()[rows, who, :2]
        v = np.stack([horiz * np.cos(yaw) + robot_v[:, 0], horiz * np.sin(yaw) + robot_v[:, 1],
                      speed * np.sin(elev)], axis=-1)
        self.qvel[rows, self._bv] = v
        # A flat kick leaves the ball rolling (no slip); a lob leaves it without spin.
        # The free joint's angular velocity is in the ball frame: reset the (irrelevant)
        # orientation of the uniform sphere so that ball frame = world frame.
        quat = slice(self.ball_qpos + 3, self.ball_qpos + 7)
        self.qpos[rows, quat] = (1.0, 0.0, 0.0, 0.0)
        rad = self.ball.radius
        spin = np.stack([-v[:, 1] / rad, v[:, 0] / rad, np.zeros(len(rows))], axis=-1)
        self.qvel[rows, self._bw] = np.where(is_lob[:, None], 0.0, spin)
        self.kick_timer[rows, who] = r.kick_cooldown
        return out

    def step(self) -> None:
        """Advance every field by one control period (``substeps`` MuJoCo steps)."""
        if self._batch is None:
            mujoco.mj_step(self.model, self._data, nstep=self.substeps)
        else:
            self._batch.step(nstep=self.substeps)

    # ------------------------------------------------------------------ placement
    def release(self, fields: np.ndarray) -> None:
        """Release the dribbler holds in ``fields`` (index array or bool mask)."""
        self.holding[fields] = False
        self.eq_active[:] = self.holding

    def clear_motion(self, fields: np.ndarray) -> None:
        """Zero all velocities, targets and commands in ``fields``."""
        self.qvel[fields] = 0.0
        self.target[fields] = 0.0
        self.ctrl[fields] = 0.0
        self.kick_timer[fields] = 0.0
        self.release(fields)

    def clear_ball(self, fields: np.ndarray, spot: np.ndarray) -> None:
        """Put the ball at rest on the floor at ``spot`` (len(fields), 2) and release holds."""
        self.release(fields)
        b = self.ball_qpos
        self.qpos[fields, b:b + 2] = spot
        self.qpos[fields, b + 2] = self.ball.radius
        self.qpos[fields, b + 3:b + 7] = (1.0, 0.0, 0.0, 0.0)
        self.qvel[fields, self.ball_dof:self.ball_dof + 6] = 0.0

    def stop_robots(self, rows: np.ndarray, robots: np.ndarray) -> None:
        """Zero velocity and velocity target of the given (field, robot) pairs."""
        self.robot_vel()[rows, robots] = 0.0
        self.target[rows, robots] = 0.0
