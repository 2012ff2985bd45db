"""Forward and closed-form inverse kinematics of 6-joint arms with a UR wrist.

Why analytic IK rather than a library (mink, ikpy, TRAC-IK): the UR family has three parallel
shoulder/elbow/wrist-1 axes and a spherical-free wrist whose closed form is classical
(Hawkins, *Analytic Inverse Kinematics for the Universal Robots UR-5/UR-10 Arms*, 2013). It
gives *all* eight solutions at once (so the one nearest the current configuration can be
chosen and branch flips avoided), is exact to rounding, needs no seed, cannot stall in a
local minimum, and is vectorised with numpy over thousands of poses (the planner's
reachability masks). An iterative solver would give one solution near its seed and would
need a second dependency; it would serve arms without a closed form (add their own ``ik``).

Conventions: joint vectors ``q`` (6,) in radians; poses are homogeneous transforms (4, 4)
in the *base* frame (see :mod:`lgmcts.robot.base`).

>>> from lgmcts.robot.ur5e import UR5E
>>> import numpy as np
>>> q = np.array([0.3, -1.2, 1.4, -1.8, -1.57, 0.4])
>>> sols = solve_ik(UR5E, fk_tcp(UR5E, q), near=q)
>>> bool(np.min(np.abs(sols - q).max(axis=1)) < 1e-9)
True
"""

from __future__ import annotations

import math

import numpy as np

from lgmcts.robot.base import Robot

IK_CHECK_TOL_M = 1e-7  # an IK solution is kept only if its FK matches the target this closely (m, and rad)
SINGULAR_EPS = 1e-9  # |sin(theta5)| below this: wrist singularity, theta6 is free (set to 0)


def dh_transforms(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Per-joint DH transforms ``(..., 6, 4, 4)`` for joint vectors ``q`` of shape ``(..., 6)``."""
    q = np.asarray(q, dtype=float)
    a, d, al = (np.asarray(v, dtype=float) for v in (robot.dh.a_m, robot.dh.d_m, robot.dh.alpha_rad))
    ct, st = np.cos(q), np.sin(q)
    ca, sa = np.cos(al), np.sin(al)
    t = np.zeros(q.shape + (4, 4))
    t[..., 0, 0], t[..., 0, 1], t[..., 0, 2], t[..., 0, 3] = ct, -st * ca, st * sa, a * ct
    t[..., 1, 0], t[..., 1, 1], t[..., 1, 2], t[..., 1, 3] = st, ct * ca, -ct * sa, a * st
    t[..., 2, 1], t[..., 2, 2], t[..., 2, 3] = sa, ca, d
    t[..., 3, 3] = 1.0
    return t


def fk_frames(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Frames 0..6 in the base frame, ``(..., 7, 4, 4)``; frame 6 is the flange."""
    t = dh_transforms(robot, q)
    out = np.empty(t.shape[:-3] + (7, 4, 4))
    out[..., 0, :, :] = np.eye(4)
    for i in range(6):
        out[..., i + 1, :, :] = out[..., i, :, :] @ t[..., i, :, :]
    return out


def fk(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Flange pose in the base frame, ``(..., 4, 4)``."""
    return fk_frames(robot, q)[..., 6, :, :]


def tool_transform(robot: Robot) -> np.ndarray:
    """Flange-to-tcp transform (4, 4): ``tool_offset_m`` along the flange z axis."""
    t = np.eye(4)
    t[2, 3] = robot.tool_offset_m
    return t


def fk_tcp(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Tool-tip (suction) pose in the base frame, ``(..., 4, 4)``."""
    return fk(robot, q) @ tool_transform(robot)


def _inv_rigid(t: np.ndarray) -> np.ndarray:
    """Inverse of rigid transforms ``(..., 4, 4)``."""
    out = np.zeros_like(t)
    rt = np.swapaxes(t[..., :3, :3], -1, -2)
    out[..., :3, :3] = rt
    out[..., :3, 3] = -(rt @ t[..., :3, 3:4])[..., 0]
    out[..., 3, 3] = 1.0
    return out


def ur_ik(robot: Robot, flange: np.ndarray, branch: int | None = None) -> np.ndarray:
    """All closed-form IK solutions of a UR-type arm, ``(N, 8, 6)`` for flange poses ``(N, 4, 4)``.

    Branches ``k = 4 i + 2 j + l``: shoulder left/right (theta1, i), wrist up/down (theta5, j),
    elbow up/down (theta3, l). A branch without a solution (target out of reach) is NaN.
    Angles are in (-pi, pi]; joint limits are not applied here (see :func:`solve_ik`). With
    ``branch`` given only that one is computed (the others stay NaN).
    """
    T = np.asarray(flange, dtype=float).reshape(-1, 4, 4)
    n = len(T)
    a, d = robot.dh.a_m, robot.dh.d_m
    a2, a3, d4, d6 = a[1], a[2], d[3], d[5]
    p, R = T[:, :3, 3], T[:, :3, :3]
    p05 = p - d6 * R[:, :, 2]
    r = np.hypot(p05[:, 0], p05[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        c_psi = d4 / r
    psi = np.arccos(np.where(np.abs(c_psi) <= 1.0, c_psi, np.nan))
    phi = np.arctan2(p05[:, 1], p05[:, 0])
    out = np.full((n, 8, 6), np.nan)
    k = 0
    for s1 in (1.0, -1.0):
        if branch is not None and branch // 4 != k // 4:
            k += 4
            continue
        th1 = phi + s1 * psi + math.pi / 2
        c1, sn1 = np.cos(th1), np.sin(th1)
        c5 = (p[:, 0] * sn1 - p[:, 1] * c1 - d4) / d6
        c5 = np.where(np.abs(c5) <= 1.0 + 1e-12, np.clip(c5, -1.0, 1.0), np.nan)
        for s5 in (1.0, -1.0):
            if branch is not None and branch // 2 != k // 2:
                k += 2
                continue
            th5 = s5 * np.arccos(c5)
            sin5 = np.sin(th5)
            safe = np.where(np.abs(sin5) < SINGULAR_EPS, 1.0, sin5)
            th6 = np.arctan2((-R[:, 0, 1] * sn1 + R[:, 1, 1] * c1) / safe, (R[:, 0, 0] * sn1 - R[:, 1, 0] * c1) / safe)
            th6 = np.where(np.abs(sin5) < SINGULAR_EPS, 0.0, th6)
            q = np.zeros((n, 6))
            q[:, 0], q[:, 4], q[:, 5] = th1, th5, th6
            t = dh_transforms(robot, np.nan_to_num(q))
            t01, t45, t56 = t[:, 0], t[:, 4], t[:, 5]
            t14 = _inv_rigid(t01) @ T @ _inv_rigid(t45 @ t56)
            px, py = t14[:, 0, 3], t14[:, 1, 3]
            c3 = (px * px + py * py - a2 * a2 - a3 * a3) / (2.0 * a2 * a3)
            c3 = np.where(np.abs(c3) <= 1.0 + 1e-12, np.clip(c3, -1.0, 1.0), np.nan)
            th234 = np.arctan2(t14[:, 1, 0], t14[:, 0, 0])
            for s3 in (1.0, -1.0):
                if branch is not None and branch != k:
                    k += 1
                    continue
                th3 = s3 * np.arccos(c3)
                th2 = np.arctan2(py, px) - np.arctan2(a3 * np.sin(th3), a2 + a3 * np.cos(th3))
                sol = np.stack([th1, th2, th3, th234 - th2 - th3, th5, th6], axis=1)
                bad = np.isnan(sol).any(axis=1)
                sol = _wrap(sol)
                sol[bad] = np.nan
                out[:, k] = sol
                k += 1
    return out


def _wrap(q: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-pi, pi]."""
    return -((-q + math.pi) % (2.0 * math.pi) - math.pi)


def pose_error(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position error (m) and rotation angle (rad) between poses ``(..., 4, 4)``."""
    dp = np.linalg.norm(a[..., :3, 3] - b[..., :3, 3], axis=-1)
    rel = np.swapaxes(a[..., :3, :3], -1, -2) @ b[..., :3, :3]
    cos = np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    return dp, np.arccos(cos)


def solve_ik(robot: Robot, tcp: np.ndarray, near: np.ndarray | None = None) -> np.ndarray:
    """Every IK solution ``(S, 6)`` for one tcp pose ``(4, 4)`` (base frame), within the joint limits.

    Each solution angle is shifted by multiples of 2 pi to the value within the limits nearest
    to ``near`` (default: the robot's home); solutions are sorted by their largest joint
    distance to ``near`` (the first is the one to move to). Empty ``(0, 6)`` when the pose is
    unreachable. Every returned row reproduces ``tcp`` within ``IK_CHECK_TOL_M``.
    """
    near = np.asarray(robot.home_rad if near is None else near, dtype=float)
    flange = np.asarray(tcp, dtype=float) @ np.linalg.inv(tool_transform(robot))
    sols = robot.ik(robot, flange[None])[0]
    sols = sols[~np.isnan(sols).any(axis=1)]
    if len(sols) == 0:
        return np.zeros((0, 6))
    sols = nearest_within_limits(robot, sols, near)
    sols = sols[~np.isnan(sols).any(axis=1)]
    if len(sols) == 0:
        return np.zeros((0, 6))
    dp, dr = pose_error(fk_tcp(robot, sols), np.asarray(tcp, dtype=float)[None])
    sols = sols[(dp < IK_CHECK_TOL_M) & (dr < IK_CHECK_TOL_M * 10)]
    order = np.argsort(np.abs(sols - near).max(axis=1), kind="stable")
    return sols[order]


def nearest_within_limits(robot: Robot, q: np.ndarray, near: np.ndarray) -> np.ndarray:
    """Shift each angle of ``q`` (..., 6) by a multiple of 2 pi to the value within the limits
    closest to ``near``; NaN where no shift fits the limits."""
    lo, hi = np.asarray(robot.joint_min_rad), np.asarray(robot.joint_max_rad)
    k = np.round((near - q) / (2.0 * math.pi))
    best = q + k * 2.0 * math.pi
    for shift in (0.0, 1.0, -1.0, 2.0, -2.0):
        cand = q + (k + shift) * 2.0 * math.pi
        ok = (cand >= lo - 1e-12) & (cand <= hi + 1e-12)
        if shift == 0.0:
            best = np.where(ok, cand, np.nan)
        else:
            closer = ok & (np.isnan(best) | (np.abs(cand - near) < np.abs(best - near)))
            best = np.where(closer, cand, best)
    return best


def ik_nearest(robot: Robot, tcp: np.ndarray, near: np.ndarray | None = None) -> np.ndarray | None:
    """The IK solution (6,) nearest to ``near`` within the joint limits, or None when unreachable."""
    sols = solve_ik(robot, tcp, near)
    return sols[0] if len(sols) else None


def top_down_tcp(x: float, y: float, z: float, yaw_rad: float) -> np.ndarray:
    """Tcp pose (4, 4) pointing straight down at ``(x, y, z)`` with its x axis at ``yaw_rad``
    (rotation ``Rz(yaw) Rx(pi)``); in whichever frame x, y, z are given."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    t = np.eye(4)
    t[:3, :3] = [[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]]
    t[:3, 3] = (x, y, z)
    return t


def quat_wxyz(rot: np.ndarray) -> np.ndarray:
    """Unit quaternion ``(w, x, y, z)`` with w >= 0 of a rotation matrix (3, 3)."""
    m = np.asarray(rot, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    q = np.asarray(q)
    q /= np.linalg.norm(q)
    return -q if q[0] < 0 else q


def quat_to_matrix(q) -> np.ndarray:
    """Rotation matrix (3, 3) of a quaternion ``(w, x, y, z)`` (normalised first)."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
