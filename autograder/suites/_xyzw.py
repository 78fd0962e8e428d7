"""The xyzw mistake, shared by the suites whose exercises take or return quaternions.

Other libraries (scipy, Eigen's storage, Unity) put the scalar last; a student
who does the same reads our ``(w, x, y, z)`` arrays, or writes theirs, in
``(x, y, z, w)`` order. A suite builds its "xyzw order" misconception from
these two.
"""

import numpy as np


def read_xyzw(q):
    """The quaternion a student means when reading a (w, x, y, z) array as (x, y, z, w).

    Examples
    --------
    >>> read_xyzw([0.0, 0.0, 0.0, 1.0]).tolist()     # (x, y, z, w) = identity
    [1.0, 0.0, 0.0, 0.0]
    """
    return np.roll(np.asarray(q, dtype=float), 1, axis=-1)


def write_xyzw(q):
    """A (w, x, y, z) quaternion written out in (x, y, z, w) order.

    Examples
    --------
    >>> write_xyzw([1.0, 0.0, 0.0, 0.0]).tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    return np.roll(np.asarray(q, dtype=float), -1, axis=-1)
