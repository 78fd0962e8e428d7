"""Named edge cases that vary with the seed: the same property, another input.

A named case (a gimbal-lock pose, a half turn, two keys 150° apart) is
chosen for what it tests, not for its numbers. With the public seed
(``rng.public``, see :class:`autograder.exercise.CaseRandom`) it keeps the
teaching input a student reads in ``check()`` (90° about z, i ⊗ j); with any
other seed each case draws its own variation that keeps the property (a
random axis for the half turn, a random rotation of the whole pose, random
link lengths), so no input of a graded case can be looked up beforehand.

A suite writes each case once::

    v = Vary(rng)
    axis = v.direction([1.0, 0.0, 0.0])
    yield Case(v.name("180° about x (w = 0)", f"180° about {axis_text(axis)} (w = 0)"), (aa(axis, np.pi),))

With the public seed nothing is drawn from ``rng``, so the seeded random
cases after the named ones stay what they were.
"""

from __future__ import annotations

import numpy as np


def is_public(rng) -> bool:
    """Whether ``rng`` draws the public seed's cases (a plain generator does not)."""
    return bool(getattr(rng, "public", False))


def axis_text(axis, digits: int = 2) -> str:
    """A unit axis as a case name writes it: ``x``, ``-z`` or ``(0.27, -0.8, 0.53)``.

    Examples
    --------
    >>> axis_text([0.0, 0.0, 2.0]), axis_text([-1.0, 0.0, 0.0]), axis_text([1.0, 1.0, 0.0])
    ('z', '-x', '(0.71, 0.71, 0)')
    """
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    for i, letter in enumerate("xyz"):
        if abs(abs(a[i]) - 1.0) < 1e-12:
            return ("-" if a[i] < 0 else "") + letter
    return "(" + ", ".join(f"{c:.{digits}g}" if abs(c) >= 10 ** -digits else "0" for c in a) + ")"


def random_rotation(rng) -> np.ndarray:
    """A uniformly random rotation matrix (from a random unit quaternion)."""
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


class Vary:
    """The variation of one named case: nothing for the public seed, fresh draws for any other.

    Every method returns its public value (the teaching input) when
    ``rng.public``, and otherwise a draw from ``rng`` that keeps the case's
    property.
    """

    def __init__(self, rng):
        self.rng = rng
        self.public = is_public(rng)

    def name(self, public: str, varied: str | None = None) -> str:
        """The case's name: ``public`` with the public seed, ``varied`` (default ``public``) otherwise."""
        return public if self.public or varied is None else varied

    def uniform(self, public, low, high, size=None):
        """``public``, or a uniform draw in ``[low, high)``."""
        if self.public:
            return public
        value = self.rng.uniform(low, high, size=size)
        return float(value) if size is None else value

    def scale(self, low: float = 0.5, high: float = 2.0) -> float:
        """1, or a random factor in ``[low, high)`` (a length, a time or a quaternion's norm)."""
        return 1.0 if self.public else float(self.rng.uniform(low, high))

    def sign(self) -> float:
        """1, or ±1 at random."""
        return 1.0 if self.public else float(self.rng.choice([-1.0, 1.0]))

    def choice(self, public, options):
        """``public``, or one of ``options`` at random."""
        if self.public:
            return public
        return options[int(self.rng.integers(len(options)))]

    def angle(self, public: float = 0.0, low: float = -np.pi, high: float = np.pi) -> float:
        """``public``, or a random angle in ``[low, high)``."""
        return float(public) if self.public else float(self.rng.uniform(low, high))

    def quaternion(self) -> np.ndarray:
        """The identity quaternion, or a random unit quaternion (scalar first)."""
        if self.public:
            return np.array([1.0, 0.0, 0.0, 0.0])
        q = self.rng.normal(size=4)
        return q / np.linalg.norm(q)

    def rotation(self) -> np.ndarray:
        """The identity, or a random rotation matrix."""
        return np.eye(3) if self.public else random_rotation(self.rng)

    def direction(self, public) -> np.ndarray:
        """``public`` (a vector), or a random direction of the same length."""
        public = np.asarray(public, dtype=float)
        if self.public:
            return public.copy()
        d = self.rng.normal(size=public.shape)
        return d / np.linalg.norm(d) * np.linalg.norm(public)

    def perpendicular(self, public, to) -> np.ndarray:
        """``public``, or a random unit direction perpendicular to ``to``."""
        if self.public:
            return np.asarray(public, dtype=float).copy()
        to = np.asarray(to, dtype=float) / np.linalg.norm(to)
        d = self.rng.normal(size=3)
        d -= (d @ to) * to
        return d / np.linalg.norm(d)

    def turned(self, vectors, rotation=None) -> np.ndarray:
        """``vectors`` (``(..., 3)``) turned by ``rotation`` (default: a fresh :meth:`rotation`)."""
        R = self.rotation() if rotation is None else rotation
        return np.asarray(vectors, dtype=float) @ R.T

    def planar_turn(self, points, angle=None) -> np.ndarray:
        """2D points ``(..., 2)`` turned about the origin by ``angle`` (default: a fresh :meth:`angle`)."""
        a = self.angle() if angle is None else angle
        c, s = np.cos(a), np.sin(a)
        return np.asarray(points, dtype=float) @ np.array([[c, -s], [s, c]]).T
