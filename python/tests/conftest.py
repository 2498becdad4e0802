import numpy as np
import pytest


def sphere(x):
    return float(np.dot(x, x))


def hyperbola(x):
    """Minimise x0 + x1 subject to x0 * x1 >= 1: f = 2 at (1, 1)."""
    return x[0] + x[1], [1.0 - x[0] * x[1]]


def hyperbola_batch(X):
    return X[:, 0] + X[:, 1], 1.0 - X[:, 0] * X[:, 1]


@pytest.fixture
def box3():
    return [(-5.0, 5.0)] * 3
