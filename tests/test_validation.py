"""Bad input gets a clear error that names the argument: DESIGN.md's "Behaviour" list."""

import numpy as np
import pytest

import lecture_lib as ll

ARM = ll.planar_arm([1.0, 1.0])
CHAIN = ll.Chain([ll.Hinge(), ll.Hinge(offset=(1, 0, 0), axis=(0, 1, 0))], tip=(1, 0, 0))


def square(x):
    return x**2


@pytest.mark.parametrize(("call", "exc", "name"), [
    # shapes
    (lambda: ARM.end_effector([0.1, 0.2, 0.3]), ValueError, "phi"),
    (lambda: ARM.jacobian([[0.1, 0.2, 0.3]]), ValueError, "phi"),
    (lambda: ARM.jacobian(np.zeros((1, 1, 2))), ValueError, "phi"),
    (lambda: CHAIN.world_matrices(0.3), ValueError, "phi"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0, 0.0]), ValueError, "goal"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], phi0=[0.0]), ValueError, "phi0"),
    (lambda: ll.solve_ik_batch(ARM, [1.0, 1.0]), ValueError, "goals"),
    (lambda: ll.solve_ik_batch(ARM, [[1.0, 1.0]], phi0=np.zeros((3, 2))), ValueError, "phi0"),
    (lambda: ll.rotation((1, 0), 0.3), ValueError, "axis"),
    (lambda: ll.translation((1, 2)), ValueError, "v"),
    (lambda: ll.transform_point(np.eye(3), (0, 0, 0)), ValueError, "W"),
    (lambda: ll.transform_direction(np.eye(4), (0, 0)), ValueError, "a"),
    (lambda: ll.Chain([ll.Hinge()], tip=(0, 0)), ValueError, "tip"),
    (lambda: ll.Hinge(offset=(0, 0)), ValueError, "offset"),
    # NaN and inf
    (lambda: ARM.end_effector([np.nan, 0.0]), ValueError, "phi"),
    (lambda: ll.solve_ik(ARM, [np.inf, 0.0]), ValueError, "goal"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], phi0=[0.0, np.nan]), ValueError, "phi0"),
    (lambda: ll.derivative(square, np.nan), ValueError, "x"),
    (lambda: ll.derivative(square, 1.0, h=np.inf), ValueError, "h"),
    (lambda: ll.gradient_descent(square, np.inf), ValueError, "x0"),
    (lambda: ll.gradient_descent(square, 1.0, goal=np.nan), ValueError, "goal"),
    (lambda: ll.numerical_jacobian(lambda x: x, [1.0, np.nan]), ValueError, "x"),
    (lambda: ll.rotation((0, 0, 1), np.nan), ValueError, "angle"),
    (lambda: ll.Hinge(axis=(np.nan, 0, 1)), ValueError, "axis"),
    (lambda: ll.Hinge(limits=(np.nan, 1.0)), ValueError, "limits"),
    # a zero axis
    (lambda: ll.Hinge(axis=(0, 0, 0)), ValueError, "axis"),
    (lambda: ll.Slider(axis=(0.0, 0.0, 0.0)), ValueError, "axis"),
    (lambda: ll.rotation((0, 0, 0), 1.0), ValueError, "axis"),
    # beta outside (0, 1]
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], beta=0.0), ValueError, "beta"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], beta=1.5), ValueError, "beta"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], beta=-0.1), ValueError, "beta"),
    (lambda: ll.gradient_descent(square, 1.0, beta=2.0), ValueError, "beta"),
    (lambda: ll.gradient_descent(square, 1.0, beta=np.nan), ValueError, "beta"),
    # tol <= 0
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], tol=0.0), ValueError, "tol"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], tol=-1e-6), ValueError, "tol"),
    (lambda: ll.gradient_descent(square, 1.0, tol=0), ValueError, "tol"),
    # max_iter < 1
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], max_iter=0), ValueError, "max_iter"),
    (lambda: ll.gradient_descent(square, 1.0, max_iter=-3), ValueError, "max_iter"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], max_iter=2.5), TypeError, "max_iter"),
    (lambda: ll.gradient_descent(square, 1.0, max_iter=True), TypeError, "max_iter"),
    # unknown methods
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], method="newton"), ValueError, "method"),
    (lambda: ll.solve_ik_batch(ARM, [[1.0, 1.0]], method="DLS"), ValueError, "method"),
    (lambda: ll.derivative(square, 1.0, method="centered"), ValueError, "method"),
    (lambda: ll.numerical_jacobian(square, [1.0], method="symmetric"), ValueError, "method"),
    # other arguments
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], damping=0.0), ValueError, "damping"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], max_step=-1.0), ValueError, "max_step"),
    (lambda: ll.solve_ik("arm", [1.0, 1.0]), TypeError, "chain"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], restarts=-1), ValueError, "restarts"),
    (lambda: ll.solve_ik_batch(ARM, [[1.0, 1.0]], seed=1.5), TypeError, "seed"),
    (lambda: ll.solve_ik_batch(ARM, [[1.0, 1.0]], seed=-1), ValueError, "seed"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], restarts="2"), TypeError, "restarts"),
    (lambda: ll.solve_ik(ARM, [1.0, 1.0], patience=0), ValueError, "patience"),
    (lambda: ll.solve_ik(ARM, "far away"), TypeError, "goal"),
    (lambda: ll.derivative("x**2", 1.0), TypeError, "f"),
    (lambda: ll.gradient_descent(square, 1.0, dfdx=3.0), TypeError, "dfdx"),
    (lambda: ll.Chain([]), ValueError, "joints"),
    (lambda: ll.Chain([ll.Hinge(), "hinge"]), TypeError, "joints[1]"),
    (lambda: ll.Hinge(limits=(1.0, -1.0)), ValueError, "limits"),
    (lambda: ll.Hinge(limits=3.0), TypeError, "limits"),
    (lambda: ll.planar_arm([1.0, -1.0]), ValueError, "lengths"),
    (lambda: ll.planar_arm([]), ValueError, "lengths"),
    (lambda: ll.planar_arm([1.0, 1.0], limits=[(-1, 1)] * 3), ValueError, "limits"),
    (lambda: ll.finite_difference_error(square, 1.0, 2.0, hs=[1e-3, -1e-3]), ValueError, "hs"),
])
def test_bad_input_names_the_argument(call, exc, name):
    with pytest.raises(exc) as info:
        call()
    assert name in str(info.value)


def test_phi0_outside_the_limits_is_refused_with_the_joint_named():
    arm = ll.planar_arm([1.0, 1.0], limits=[(-1, 1), (0, 2)])
    with pytest.raises(ValueError, match=r"phi0\[1\] = -0.5 is outside \[0, 2\]"):
        ll.solve_ik(arm, [1.0, 1.0], phi0=[0.0, -0.5])


def test_default_start_lies_within_the_limits():
    arm = ll.planar_arm([1.0, 1.0], limits=[(0.5, 1.5), (-1, 1)])
    r = ll.solve_ik(arm, [0.5, 1.5])
    np.testing.assert_allclose(r.phis[0], [1.0, 0.0])


def test_functions_that_are_not_finite_near_x_say_so():
    with pytest.raises(ValueError, match="not finite"):
        ll.derivative(np.log, 0.0)
    with pytest.raises(ValueError, match="f"):
        ll.gradient_descent(np.log, 0.0)
    with pytest.raises(ValueError, match="scalar"):
        ll.derivative(lambda x: [x, x], 1.0)
