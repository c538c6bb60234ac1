"""Finite differences against exact derivatives; the error's order in h."""

import numpy as np
import pytest

import lecture_lib as ll


@pytest.mark.parametrize("method", ["forward", "backward", "central"])
@pytest.mark.parametrize("x", [-3.0, 0.0, 0.5, 2.0, 1e3])
def test_derivative_of_x_squared_is_2x(method, x):
    assert ll.derivative(lambda t: t**2, x, method=method) == pytest.approx(2 * x, rel=1e-6,
                                                                             abs=1e-6)


def test_forward_difference_of_x_squared_is_2x_plus_h():
    # the lecture's limit: ((x + h)^2 - x^2) / h = 2x + h exactly
    for h in [0.5, 0.1, 0.01]:
        assert ll.derivative(lambda t: t**2, 3.0, h=h, method="forward") == pytest.approx(6 + h)
        assert ll.derivative(lambda t: t**2, 3.0, h=h, method="backward") == pytest.approx(6 - h)
        assert ll.derivative(lambda t: t**2, 3.0, h=h, method="central") == pytest.approx(6.0)


@pytest.mark.parametrize(
    ("method", "order", "h_range"),
    [("forward", 1, (1e-6, 1e-2)), ("backward", 1, (1e-6, 1e-2)), ("central", 2, (1e-4, 1e-1))],
)
def test_error_shrinks_like_h_to_the_order(method, order, h_range):
    study = ll.finite_difference_error(np.exp, 0.7, np.exp(0.7), method=method)
    assert study.slope(*h_range) == pytest.approx(order, abs=0.1)


@pytest.mark.parametrize("method", ["forward", "central"])
def test_round_off_makes_a_v(method):
    study = ll.finite_difference_error(np.sin, 1.0, np.cos(1.0), method=method)
    # below the best step the error grows again, about like eps / h
    assert study.slope(1e-15, 1e-11) < -0.5
    best = study.best_step()
    expected = ll.default_step(1.0, method)
    assert expected / 100 < best < expected * 100


def test_default_step_scales_with_x():
    assert ll.default_step(1e4, "forward") == pytest.approx(1e4 * np.sqrt(np.finfo(float).eps))
    assert ll.default_step(0.0, "central") == pytest.approx(np.cbrt(np.finfo(float).eps))


def test_numerical_jacobian_of_a_linear_map_is_the_matrix(rng):
    A = rng.normal(size=(3, 5))
    x = rng.normal(size=5)
    for method in ["forward", "backward", "central"]:
        np.testing.assert_allclose(ll.numerical_jacobian(lambda v: A @ v, x, method=method), A,
                                   atol=1e-7)


def test_numerical_jacobian_of_polar_coordinates():
    def f(x):
        r, t = x
        return np.array([r * np.cos(t), r * np.sin(t)])

    r, t = 2.0, 0.3
    exact = np.array([[np.cos(t), -r * np.sin(t)], [np.sin(t), r * np.cos(t)]])
    np.testing.assert_allclose(ll.numerical_jacobian(f, [r, t]), exact, atol=1e-9)


def test_numerical_jacobian_accepts_a_scalar_x():
    assert ll.numerical_jacobian(lambda x: x**3, 2.0).shape == (1, 1)
    assert ll.numerical_jacobian(lambda x: x**3, 2.0)[0, 0] == pytest.approx(12.0)
