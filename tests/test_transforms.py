"""Homogeneous matrices: Rodrigues against a second construction; w = 1 vs w = 0."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import lecture_lib as ll

finite = st.floats(-10, 10, allow_nan=False)
vectors = st.tuples(finite, finite, finite).filter(lambda v: np.linalg.norm(v) > 1e-3)


def rotation_by_eigen_construction(axis, angle):
    """R built from an orthonormal frame (u, v, a): rotate in the (u, v) plane."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    helper = np.eye(3)[np.argmin(np.abs(a))]
    u = np.cross(a, helper)
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    F = np.column_stack([u, v, a])
    c, s = np.cos(angle), np.sin(angle)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    return F @ Rz @ F.T


@given(axis=vectors, angle=st.floats(-10, 10))
def test_rodrigues_matches_a_second_construction(axis, angle):
    R = ll.rotation(axis, angle)
    np.testing.assert_allclose(R[:3, :3], rotation_by_eigen_construction(axis, angle), atol=1e-12)
    np.testing.assert_allclose(R[3], [0, 0, 0, 1])
    np.testing.assert_allclose(R[:3, 3], 0)


@given(axis=vectors, angle=st.floats(-10, 10))
def test_rotation_is_rigid_and_keeps_its_axis(axis, angle):
    R = ll.rotation(axis, angle)[:3, :3]
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    a = np.asarray(axis) / np.linalg.norm(axis)
    np.testing.assert_allclose(R @ a, a, atol=1e-12)


def test_right_handed_quarter_turns():
    np.testing.assert_allclose(ll.rotation((0, 0, 1), np.pi / 2)[:3, :3] @ [1, 0, 0], [0, 1, 0],
                               atol=1e-15)
    np.testing.assert_allclose(ll.rotation((1, 0, 0), np.pi / 2)[:3, :3] @ [0, 1, 0], [0, 0, 1],
                               atol=1e-15)


def test_points_translate_directions_do_not():
    W = ll.translation((1, 2, 3)) @ ll.rotation((0, 0, 1), np.pi / 2)
    np.testing.assert_allclose(ll.transform_point(W, (1, 0, 0)), [1, 3, 3], atol=1e-15)
    np.testing.assert_allclose(ll.transform_direction(W, (1, 0, 0)), [0, 1, 0], atol=1e-15)
    # the same as multiplying [p 1] and [a 0]
    p = np.array([0.3, -0.2, 0.9])
    np.testing.assert_allclose(ll.transform_point(W, p), (W @ np.append(p, 1))[:3])
    np.testing.assert_allclose(ll.transform_direction(W, p), (W @ np.append(p, 0))[:3])


def test_transform_rejects_a_non_homogeneous_matrix():
    W = np.eye(4)
    W[3, 0] = 1
    with pytest.raises(ValueError, match="W"):
        ll.transform_point(W, (0, 0, 0))
