"""The layout of a run's state vector ``y``: one definition for the kernels, the integrator,
the histories and the tests.

For ``n`` cylinders (in the topology's order) ``y`` holds four blocks of ``n`` values, and a
dig cycle two more states after them ([W] §2.2–2.3):

    block LENGTH     pin-to-pin lengths L                [m]
    block RATE       their rates dL/dt                   [m/s]
    block P_PISTON   piston-side chamber pressures       [Pa]
    block P_ROD      rod-side chamber pressures          [Pa]
    travel_index(n)  the vehicle's travel s              [m]    (dig cycles; 0 in a seabed cut)
    payload_index(n) the payload area P                  [m²]   (dig cycles), or the bank
                     volume cut V                        [m³]   (a seabed cut)

and, last, the ``n_el`` elastic coordinates η of the flexible bodies (m or rad) and their
rates η' (:func:`elastic_start`; none for a rigid machine, whose layout is unchanged).

The kernels take a block with :func:`block` (a view) or one cylinder's value at
``start(block, n) + i``; code outside them takes columns of sampled states with
:func:`columns`.
"""

import numpy as np

from loadcalc.core.jit import inline_kernel

LENGTH, RATE, P_PISTON, P_ROD = 0, 1, 2, 3
"""The blocks of ``y``, each ``n`` values long (one per cylinder)."""
N_BLOCKS = 4
N_DIG = 2
"""States a dig cycle (or a seabed cut) adds after the blocks: the travel, then the payload
area (the volume cut)."""


@inline_kernel
def start(k, n):
    """Index of cylinder 0's value in block ``k``."""
    return k * n


@inline_kernel
def block(y, k, n):
    """Block ``k`` of ``y`` (a view: writing into it writes ``y``)."""
    return y[k * n : (k + 1) * n]


@inline_kernel
def travel_index(n):
    """Index of the vehicle's travel s [m] (dig cycles)."""
    return N_BLOCKS * n


@inline_kernel
def payload_index(n):
    """Index of the payload area P [m²] (dig cycles)."""
    return N_BLOCKS * n + 1


@inline_kernel
def elastic_start(y, n_el):
    """Index of the first elastic coordinate: the η block, then the η' block, end ``y``."""
    return y.shape[0] - 2 * n_el


@inline_kernel
def independent(y, k, n, n_el):
    """The independent coordinates (``k`` = LENGTH) or speeds (``k`` = RATE) as a new array:
    block ``k`` of the cylinders, then the elastic block (η or η')."""
    out = np.empty(n + n_el)
    out[:n] = y[k * n : (k + 1) * n]
    e = y.shape[0] - 2 * n_el + (n_el if k == RATE else 0)
    out[n:] = y[e : e + n_el]
    return out


def columns(k: int, n: int) -> slice:
    """The slice of block ``k`` (``ys[:, columns(P_ROD, n)]``: the rod pressures of every
    sample)."""
    return slice(k * n, (k + 1) * n)


def size(n: int, dig: bool, n_el: int = 0) -> int:
    """Length of ``y`` for ``n`` cylinders, with or without the dig states, and ``n_el``
    elastic coordinates."""
    return N_BLOCKS * n + (N_DIG if dig else 0) + 2 * n_el
