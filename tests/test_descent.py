"""The lecture's scalar loop x_{i+1} = x_i + beta (g - f_i) / s_i."""

import numpy as np
import pytest

import lecture_lib as ll


def square(x):
    return x**2


@pytest.mark.parametrize("dfdx", [lambda x: 2 * x, None], ids=["exact", "numerical"])
def test_finds_sqrt2(dfdx):
    r = ll.gradient_descent(square, 1.0, goal=2.0, dfdx=dfdx)
    assert r.status == "converged" and r.converged
    assert r.x == pytest.approx(np.sqrt(2), abs=1e-10)
    assert abs(r.x**2 - 2) <= 1e-10


def test_history_follows_the_lecture_update():
    beta = 0.5
    r = ll.gradient_descent(square, 1.0, goal=2.0, dfdx=lambda x: 2 * x, beta=beta)
    assert r.xs[0] == 1.0 and r.fs[0] == 1.0
    assert len(r.xs) == len(r.fs) == r.iterations + 1 == len(r.slopes) + 1
    for i in range(r.iterations):
        assert r.slopes[i] == pytest.approx(2 * r.xs[i])
        assert r.xs[i + 1] == pytest.approx(r.xs[i] + beta * (2.0 - r.fs[i]) / r.slopes[i])
        assert r.fs[i + 1] == pytest.approx(r.xs[i + 1] ** 2)


def test_smaller_beta_takes_more_iterations():
    counts = [ll.gradient_descent(square, 1.0, goal=2.0, beta=b, max_iter=1000).iterations
              for b in (1.0, 0.5, 0.2)]
    assert counts[0] < counts[1] < counts[2]


def test_zero_slope_is_stuck_not_a_division_by_zero():
    r = ll.gradient_descent(square, 0.0, goal=2.0, dfdx=lambda x: 2 * x)
    assert r.status == "stalled" and not r.converged
    assert r.iterations == 0 and np.all(np.isfinite(r.xs))


def test_newton_two_cycle_is_stuck_by_patience():
    # f(x) = x^3 - 2x + 2 from x0 = 0 bounces 0, 1, 0, 1, ... forever
    r = ll.gradient_descent(lambda x: x**3 - 2 * x + 2, 0.0, dfdx=lambda x: 3 * x**2 - 2,
                            patience=6)
    assert r.status == "stalled"
    assert r.iterations <= 8
    np.testing.assert_allclose(r.xs[:4], [0.0, 1.0, 0.0, 1.0])


def test_no_root_ends_within_max_iter_and_never_worse_than_x0():
    r = ll.gradient_descent(lambda x: x**2 + 1, 3.0, goal=0.0, max_iter=50)
    assert r.status in ("stalled", "max_iter")
    assert r.iterations <= 50
    assert abs(r.x**2 + 1) <= abs(3.0**2 + 1)
    assert np.all(np.isfinite(r.xs)) and np.all(np.isfinite(r.fs))


def test_max_iter_is_respected():
    r = ll.gradient_descent(square, 1.0, goal=2.0, beta=0.01, max_iter=7)
    assert r.status == "max_iter" and r.iterations == 7


def test_overflowing_steps_are_stuck_not_inf():
    # the tangent of a steep exponential sends x to where f overflows
    r = ll.gradient_descent(np.exp, -800.0, goal=5.0)
    assert r.status in ("stalled", "converged", "max_iter")
    assert np.all(np.isfinite(r.fs))


def test_goal_already_met():
    r = ll.gradient_descent(square, 2.0, goal=4.0)
    assert r.status == "converged" and r.iterations == 0


def test_result_reads_well():
    r = ll.gradient_descent(square, 1.0, goal=2.0)
    assert repr(r).startswith("DescentResult(status='converged', x=1.41421356")
