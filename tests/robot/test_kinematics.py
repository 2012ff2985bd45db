"""UR5e forward and inverse kinematics against hand-derived poses and round trips."""

import dataclasses
import math

import numpy as np
import pytest

from lgmcts.robot.base import BasePose
from lgmcts.robot.kinematics import fk, fk_tcp, ik_nearest, pose_error, quat_to_matrix, quat_wxyz, solve_ik, top_down_tcp
from lgmcts.robot.ur5e import UR5E

POS_TOL_M = 1e-4  # the targets: 0.1 mm, 0.01 rad
ROT_TOL_RAD = 0.01


def test_zero_configuration_matches_the_dh_table_by_hand():
    # All joints 0: x along a2 + a3 (negative), y by -(d4 + d6), z = d1 - d5 (derived by
    # chaining Rz(0) Tz(d) Tx(a) Rx(alpha) on paper).
    t = fk(UR5E, np.zeros(6))
    assert np.allclose(t[:3, 3], [-0.425 - 0.3922, -(0.1333 + 0.0996), 0.1625 - 0.0997], atol=1e-12)
    assert np.allclose(t[:3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-12)


def test_upright_configuration_matches_the_dh_table_by_hand():
    # q = (0, -90, 0, -90, 0, 0) deg: the arm points straight up; flange at d1 + |a2| + |a3| + d5.
    t = fk(UR5E, np.array([0.0, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0]))
    assert np.allclose(t[:3, 3], [0.0, -(0.1333 + 0.0996), 0.1625 + 0.425 + 0.3922 + 0.0997], atol=1e-12)
    assert np.allclose(t[:3, :3], [[-1, 0, 0], [0, 0, -1], [0, -1, 0]], atol=1e-12)


def test_tool_offset_is_along_the_flange_z_axis():
    q = np.array([0.3, -1.2, 1.4, -1.8, -1.57, 0.4])
    f, t = fk(UR5E, q), fk_tcp(UR5E, q)
    assert np.allclose(t[:3, 3] - f[:3, 3], UR5E.tool_offset_m * f[:3, 2])


def test_round_trip_random_configurations():
    rng = np.random.default_rng(7)
    for _ in range(200):
        q = rng.uniform(-math.pi, math.pi, 6)
        target = fk_tcp(UR5E, q)
        sols = solve_ik(UR5E, target, near=q)
        assert len(sols) >= 1
        dp, dr = pose_error(fk_tcp(UR5E, sols), target[None])
        assert dp.max() <= POS_TOL_M and dr.max() <= ROT_TOL_RAD
        assert np.abs(sols[0] - q).max() < 1e-6  # the nearest solution is the configuration itself


def test_round_trip_random_top_down_poses_over_the_table():
    rng = np.random.default_rng(3)
    n_found = 0
    for _ in range(200):
        x, y, z, yaw = rng.uniform(0.3, 0.7), rng.uniform(-0.4, 0.4), rng.uniform(0.0, 0.3), rng.uniform(-3, 3)
        target = top_down_tcp(x, y, z, yaw)
        sols = solve_ik(UR5E, target)
        n_found += len(sols) > 0
        if len(sols):
            dp, dr = pose_error(fk_tcp(UR5E, sols), target[None])
            assert dp.max() <= POS_TOL_M and dr.max() <= ROT_TOL_RAD
    assert n_found == 200  # the default workspace is within reach at these heights


def test_generic_pose_has_eight_solutions():
    q = np.array([0.3, -1.2, 1.4, -1.8, -1.57, 0.4])
    sols = solve_ik(UR5E, fk_tcp(UR5E, q), near=q)
    assert len(sols) == 8
    assert len({tuple(np.round(s, 6)) for s in sols}) == 8


@pytest.mark.parametrize("xyz", [(1.2, 0.0, 0.1), (0.0, 0.0, 1.3), (0.7, 0.7, 0.0)])
def test_unreachable_poses_are_refused(xyz):
    t = top_down_tcp(*xyz, 0.0)
    assert len(solve_ik(UR5E, t)) == 0
    assert ik_nearest(UR5E, t) is None


def test_ik_respects_joint_limits():
    q = np.array([0.3, -1.2, 1.4, -1.8, -1.57, 0.4])
    target = fk_tcp(UR5E, q)
    all_sols = solve_ik(UR5E, target, near=q)
    # limit the elbow to [0, pi]: only the solutions with a positive elbow remain, all inside the limits
    lo, hi = list(UR5E.joint_min_rad), list(UR5E.joint_max_rad)
    lo[2], hi[2] = 0.0, math.pi
    tight = dataclasses.replace(UR5E, joint_min_rad=tuple(lo), joint_max_rad=tuple(hi))
    sols = solve_ik(tight, target, near=q)
    assert 0 < len(sols) < len(all_sols)
    assert (sols >= np.array(lo) - 1e-12).all() and (sols <= np.array(hi) + 1e-12).all()
    # a wrist 3 that may not turn at all cannot reach a pose that needs it turned
    lo6, hi6 = list(UR5E.joint_min_rad), list(UR5E.joint_max_rad)
    lo6[5], hi6[5] = -0.01, 0.01
    stuck = dataclasses.replace(UR5E, joint_min_rad=tuple(lo6), joint_max_rad=tuple(hi6))
    assert len(solve_ik(stuck, fk_tcp(UR5E, np.array([0.3, -1.2, 1.4, -1.8, 1.3, 1.0])))) <= 4
    assert all(abs(s[5]) <= 0.01 for s in solve_ik(stuck, target, near=q))


def test_nearest_solution_uses_the_full_joint_range():
    # +-360 deg joints: a configuration beyond pi is reached as itself, not wrapped
    q = np.array([3.5, -1.2, 1.4, -1.8, -1.57, -4.0])
    sols = solve_ik(UR5E, fk_tcp(UR5E, q), near=q)
    assert np.abs(sols[0] - q).max() < 1e-6


def test_quaternion_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.uniform(-math.pi, math.pi, 6)
        r = fk_tcp(UR5E, q)[:3, :3]
        w = quat_wxyz(r)
        assert abs(np.linalg.norm(w) - 1) < 1e-12 and w[0] >= 0
        assert np.allclose(quat_to_matrix(w), r, atol=1e-9)


def test_base_pose_parse_and_inverse():
    b = BasePose.parse("0.1, -0.2, 0.05, 30")
    assert math.isclose(b.yaw_rad, math.radians(30))
    assert np.allclose(b.world_from_base() @ b.base_from_world(), np.eye(4))
    from lgmcts.errors import ExecutionError

    for bad in ("1,2,3", "a,b,c,d", "0,0,0,nan"):
        with pytest.raises(ExecutionError):
            BasePose.parse(bad)
