"""The benchmark's random states, in both conventions, and the files the timing program reads.

Pinocchio's: q = [base position; base quaternion (x, y, z, w); joints] and
v, a, tau = [base linear; base angular; joints], the base's in its local
frame, joints in the bridge's depth-first order. Ours: joints in kindsl
order, base velocity and acceleration [angular; linear] in base coordinates
(the same local-frame quantities, halves swapped) and gravity in base
coordinates: with the base at a random orientation R in Pinocchio's world,
that is R^T (0, 0, -9.81). Both are drawn from the same seed, so every
implementation sees the same 1000 states.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kindsl.model import JointKind, Robot
from kindsl.pinocchio_bridge import PinocchioModel

GRAVITY = np.array([0.0, 0.0, -9.81])


@dataclass
class States:
    """N states; pin_* in Pinocchio's convention, the rest in ours."""

    pin_q: np.ndarray
    pin_v: np.ndarray
    pin_a: np.ndarray
    pin_tau: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    base_v: np.ndarray
    base_a: np.ndarray
    gravity: np.ndarray

    @property
    def count(self) -> int:
        return int(self.q.shape[0])


def quat_to_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def random_states(robot: Robot, pm: PinocchioModel, count: int, seed: int = 0) -> States:
    rng = np.random.default_rng(seed)
    n = robot.dof
    prismatic = np.array([j.kind is JointKind.PRISMATIC for j in robot.joints], dtype=bool)
    q = rng.uniform(-np.pi, np.pi, (count, n))
    q[:, prismatic] = rng.uniform(-0.3, 0.3, (count, int(prismatic.sum())))
    qd = rng.uniform(-2.0, 2.0, (count, n))
    qdd = rng.uniform(-5.0, 5.0, (count, n))
    tau = rng.uniform(-10.0, 10.0, (count, n))
    nq, nv = pm.model.nq, pm.model.nv
    pin_q, pin_v = np.zeros((count, nq)), np.zeros((count, nv))
    pin_a, pin_tau = np.zeros((count, nv)), np.zeros((count, nv))
    base_v, base_a = np.zeros((count, 6)), np.zeros((count, 6))
    gravity = np.tile(GRAVITY, (count, 1))
    iq, iv = list(pm.idx_q), list(pm.idx_v)
    pin_q[:, iq], pin_v[:, iv], pin_a[:, iv], pin_tau[:, iv] = q, qd, qdd, tau
    if robot.floating:
        base_v = rng.uniform(-1.0, 1.0, (count, 6))
        base_a = rng.uniform(-2.0, 2.0, (count, 6))
        quat = rng.normal(size=(count, 4))
        quat /= np.linalg.norm(quat, axis=1, keepdims=True)
        pin_q[:, :3] = rng.uniform(-1.0, 1.0, (count, 3))
        pin_q[:, 3:7] = quat
        pin_v[:, :3], pin_v[:, 3:6] = base_v[:, 3:], base_v[:, :3]
        pin_a[:, :3], pin_a[:, 3:6] = base_a[:, 3:], base_a[:, :3]
        for i in range(count):
            gravity[i] = quat_to_matrix(*quat[i]).T @ GRAVITY
    return States(pin_q, pin_v, pin_a, pin_tau, q, qd, qdd, tau, base_v, base_a, gravity)


def deepest_link(robot: Robot) -> str:
    """The link farthest from the base (most joints on its chain; the last of equals)."""
    best, depth = robot.links[-1].name, -1
    for lk in robot.links[1:]:
        d = len(robot.chain(f"fr_{lk.name}"))
        if d >= depth:
            best, depth = lk.name, d
    return best


def write_data(out: Path, robot: Robot, pm: PinocchioModel, st: States, reps: int,
               functions: list[str], jac_link: str) -> None:
    """meta.txt, model.bin and the state arrays, as bench_main.cpp reads them."""
    out.mkdir(parents=True, exist_ok=True)
    pm.model.saveToBinary(str(out / "model.bin"))
    arrays = {"pin_q": st.pin_q, "pin_v": st.pin_v, "pin_a": st.pin_a, "pin_tau": st.pin_tau,
              "ours_q": st.q, "ours_qd": st.qd, "ours_qdd": st.qdd, "ours_tau": st.tau,
              "ours_vb": st.base_v, "ours_ab": st.base_a, "ours_g": st.gravity}
    for name, a in arrays.items():
        np.ascontiguousarray(a, dtype="<f8").tofile(out / f"{name}.bin")
    fk_frames = [pm.frame_ids[f] for f in robot.frame_names()]
    meta = {
        "n_states": st.count, "reps": reps, "nq": pm.model.nq, "nv": pm.model.nv,
        "n": robot.dof, "floating": int(robot.floating),
        "omap": " ".join(str(i) for i in pm.order()),
        "fk_frames": " ".join(str(i) for i in fk_frames),
        "jac_frame": pm.frame_ids[f"fr_{jac_link}"],
        "functions": " ".join(functions),
    }
    (out / "meta.txt").write_text("".join(f"{k} {v}\n" for k, v in meta.items()))
