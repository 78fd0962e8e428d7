"""Motion capture in the Biovision hierarchy (BVH) format: read, play, write.

A BVH file has two parts. ``HIERARCHY`` is the skeleton: nested ``ROOT`` /
``JOINT`` blocks, each with an ``OFFSET`` (its rest translation from the
parent, in the parent's frame) and a ``CHANNELS`` list, and ``End Site``
blocks that only carry an offset (the tip of a head, a hand, a toe).
``MOTION`` holds ``Frames:``, ``Frame Time:`` (seconds) and one line of
channel values per frame, in the order the channels were declared.

How a frame becomes a pose
--------------------------
* A joint's local transform is :math:`L_j = T(\\mathbf{t}_j)\\, R_j`.
* :math:`R_j` is the product of its rotation channels **in the order they
  are listed**, each about its own axis in degrees:
  ``Zrotation Xrotation Yrotation`` is :math:`R_z(a_0) R_x(a_1) R_y(a_2)`,
  the intrinsic Euler sequence ``"zxy"`` (:func:`artanim_ref.euler_to_matrix`).
  Files differ in that order from joint to joint, so it is read per joint.
  The readers in use agree on this.
* :math:`\\mathbf{t}_j` is the ``OFFSET`` of a joint without position
  channels. On the root, its position channels give its translation, each
  channel replacing that component of the ``OFFSET`` (the readers agree; the
  root's ``OFFSET`` is usually zero).
* Position channels on **other joints** are where the readers disagree, so
  :func:`read_bvh` makes it a choice, ``position_channels``:

  ``"replace"`` (the default)
      each channel replaces that component of the ``OFFSET``, a component
      without a channel keeping the ``OFFSET``'s: bvhio reads files so (the
      tests compare with it), and Blender's importer replaces the offset too;
  ``"add"``
      the channels are added to the ``OFFSET`` (PyMO);
  ``"ignore"``
      the ``OFFSET`` alone, the channels read but unused (bvhtoolbox).

  Most files (the shipped clip too) have position channels on the root
  only, where the three agree.
* World transforms compose from the root down, :math:`W_j = W_{p(j)} L_j`.

:func:`read_bvh` returns a :class:`Motion`, whose ``skeleton`` is an
:class:`artanim_ref.Skeleton` with one joint per ``ROOT``/``JOINT`` and one
per ``End Site`` (named ``<parent>_end``, no DOFs), its DOF strings the
rotation channels' axes (``"zxy"``). Lengths are the file's (BVH names no
unit; :meth:`Motion.scaled` converts them); angles in the API are radians.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from artanim_ref.skeleton import Skeleton, _levels, forward_kinematics, local_rotations

__all__ = ["Motion", "read_bvh", "write_bvh", "channel_rotation", "SAMPLE_CAPTURE", "CMU_UNIT_CM"]

SAMPLE_CAPTURE = Path(__file__).resolve().parent / "data" / "cmu_02_01_walk.bvh"
"""A real capture shipped with the package: CMU subject 02 walking (38 joints with End Sites, 344 frames at
120 fps, frame 0 a T-pose added by the conversion, y up). Lengths are in CMU's units, ``CMU_UNIT_CM``
centimetres each. Its source, terms and sha256 are in ``artanim_ref/data/README.md``."""

CMU_UNIT_CM = 2.54 / 0.45
"""Centimetres per length unit of CMU's ASF/AMC files and of their BVH conversion (5.6444): the data are in
inches scaled by the ASF's ``length 0.45`` (CMU's FAQ: metres = units * (1.0/0.45) * 2.54/100)."""

POSITION_MODES = ("replace", "add", "ignore")

ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
CHANNEL_NAMES = ROTATION_CHANNELS + POSITION_CHANNELS


def channel_rotation(channels, degrees) -> np.ndarray:
    """Rotation matrix of one joint from its BVH rotation channels.

    .. math:: R = R_{c_1}(a_1)\\, R_{c_2}(a_2)\\, R_{c_3}(a_3)

    in the order the channels are listed (position channels are skipped):
    the first listed axis is the outermost factor, so it turns the joint's
    frame first and the other turns happen about the moved axes (intrinsic).

    Parameters
    ----------
    channels : sequence of str
        The joint's channel names, e.g. ``["Zrotation", "Xrotation", "Yrotation"]``.
    degrees : array_like, shape (..., len(channels))
        The values of those channels (degrees, as in the file); values of
        position channels are ignored.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> R = channel_rotation(["Zrotation", "Xrotation"], [90.0, 90.0])   # Rz(90°) @ Rx(90°)
    >>> np.round(R @ [0.0, 1.0, 0.0], 12) + 0.0                           # x first: y -> z, then z stays
    array([0., 0., 1.])
    """
    from artanim_ref.skeleton import joint_rotation

    channels = list(channels)
    bad = [c for c in channels if c not in CHANNEL_NAMES]
    if bad:
        raise ValueError(f"unknown BVH channel {bad[0]!r}; channels are {', '.join(CHANNEL_NAMES)}")
    values = np.asarray(degrees, dtype=float)
    if values.shape[-1:] != (len(channels),):
        raise ValueError(f"degrees must have shape (..., {len(channels)}), one value per channel; got {values.shape}")
    picks = [i for i, c in enumerate(channels) if c in ROTATION_CHANNELS]
    axes = "".join(channels[i][0].lower() for i in picks)
    return joint_rotation(axes, np.radians(values[..., picks]))


@dataclass(frozen=True, eq=False)
class Motion:
    """A skeleton and its channel values over time: what a BVH file holds.

    Parameters
    ----------
    skeleton : Skeleton
        Joints in file order; End Sites are joints with ``dofs == ""``.
        ``skeleton.dofs[j]`` is the axis string of joint ``j``'s rotation
        channels, in the file's order (``"zxy"``).
    channels : tuple of tuple of str, length J
        Each joint's channel names as listed in the file (``()`` for End Sites).
    values : ndarray, shape (frames, n_channels)
        The channel values of every frame, joints' channels concatenated in
        joint order, in the file's units (degrees for rotations).
    frame_time : float
        Seconds per frame.
    end_sites : tuple of bool, length J
        Which joints are ``End Site`` blocks.
    position_channels : {"replace", "add", "ignore"}
        How position channels on joints other than the root combine with
        their ``OFFSET`` (the module's docstring; the root's always replace).

    Examples
    --------
    >>> import io, tempfile, os
    >>> text = '''HIERARCHY
    ... ROOT hip
    ... {
    ...   OFFSET 0 0 0
    ...   CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
    ...   End Site
    ...   {
    ...     OFFSET 0 1 0
    ...   }
    ... }
    ... MOTION
    ... Frames: 1
    ... Frame Time: 0.5
    ... 1 2 3 90 0 0
    ... '''
    >>> path = os.path.join(tempfile.mkdtemp(), "tiny.bvh")
    >>> with open(path, "w") as f:
    ...     _ = f.write(text)
    >>> m = read_bvh(path)
    >>> m.skeleton.names, m.frame_time
    (('hip', 'hip_end'), 0.5)
    >>> np.round(m.joint_positions()[0], 12)      # Rz(90°) turns the end's +y into -x
    array([[1., 2., 3.],
           [0., 2., 3.]])
    """

    skeleton: Skeleton
    channels: tuple
    values: np.ndarray
    frame_time: float
    end_sites: tuple
    position_channels: str = "replace"

    def __post_init__(self):
        J = self.skeleton.n_joints
        if len(self.channels) != J or len(self.end_sites) != J:
            raise ValueError(f"channels and end_sites need one entry per joint ({J})")
        values = np.asarray(self.values, dtype=float)
        n = sum(len(c) for c in self.channels)
        if values.ndim != 2 or values.shape[1] != n:
            raise ValueError(f"values must have shape (frames, {n}), one column per channel; got {values.shape}")
        if not np.all(np.isfinite(values)):
            raise ValueError("values must be finite numbers")
        if not (np.isfinite(self.frame_time) and self.frame_time > 0):
            raise ValueError(f"frame_time must be a positive number of seconds, got {self.frame_time}")
        if self.position_channels not in POSITION_MODES:
            raise ValueError(f"position_channels must be one of {', '.join(map(repr, POSITION_MODES))}, "
                             f"got {self.position_channels!r}")
        for j, (chans, dofs) in enumerate(zip(self.channels, self.skeleton.dofs, strict=True)):
            axes = "".join(c[0].lower() for c in chans if c in ROTATION_CHANNELS)
            if axes != dofs:
                raise ValueError(f"joint {self.skeleton.names[j]!r}: dofs {dofs!r} do not match its rotation "
                                 f"channels {chans}")
        values = values.copy()
        values.setflags(write=False)
        object.__setattr__(self, "values", values)

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return int(self.values.shape[0])

    @property
    def duration(self) -> float:
        """``n_frames * frame_time``, seconds."""
        return self.n_frames * self.frame_time

    def _columns(self, names) -> list[tuple[int, int, int]]:
        """``(joint, column, component)`` of every channel whose name is in ``names``."""
        out, col = [], 0
        for j, chans in enumerate(self.channels):
            for c in chans:
                if c in names:
                    out.append((j, col, names.index(c)))
                col += 1
        return out

    def angles(self) -> np.ndarray:
        """Rotation channels in radians, shape ``(frames, n_dofs)``: the ``angles`` of :attr:`skeleton`."""
        cols = [col for _, col, _ in self._columns(ROTATION_CHANNELS)]
        return np.radians(self.values[:, cols])

    def translations(self) -> np.ndarray:
        """Every joint's translation from its parent, shape ``(frames, J, 3)``.

        The ``OFFSET``, with the position channels of the root replacing
        their components of it, and those of other joints combined as
        :attr:`position_channels` says (``"replace"``, ``"add"`` or ``"ignore"``).
        """
        t = np.broadcast_to(self.skeleton.offsets, (self.n_frames,) + self.skeleton.offsets.shape).copy()
        for j, col, k in self._columns(POSITION_CHANNELS):
            mode = "replace" if self.skeleton.parents[j] < 0 else self.position_channels
            if mode == "replace":
                t[:, j, k] = self.values[:, col]
            elif mode == "add":
                t[:, j, k] += self.values[:, col]
        return t

    def local_transforms(self) -> np.ndarray:
        """Every joint's local transform :math:`T(\\mathbf{t}_j) R_j`, shape ``(frames, J, 4, 4)``."""
        F, J = self.n_frames, self.skeleton.n_joints
        L = np.zeros((F, J, 4, 4))
        L[..., :3, :3] = local_rotations(self.skeleton, self.angles()) if F else np.zeros((0, J, 3, 3))
        L[..., :3, 3] = self.translations()
        L[..., 3, 3] = 1.0
        return L

    def world_transforms(self, compose=None) -> np.ndarray:
        """World transforms of every joint on every frame, shape ``(frames, J, 4, 4)``.

        Parameters
        ----------
        compose : callable, optional
            ``compose(parents, local) -> world``; :func:`artanim_ref.world_transforms`
            by default (a student's own from notebook 01 can be passed).
        """
        if compose is None:
            positioned = {j for j, _, _ in self._columns(POSITION_CHANNELS)}
            if self.position_channels == "ignore":
                positioned &= {0}
            if positioned <= {0} and self.n_frames:    # the usual file: positions on the root only
                root = self.translations()[:, 0] - self.skeleton.offsets[0] if positioned else None
                return forward_kinematics(self.skeleton, self.angles(), root)
            return _compose_clip(self.skeleton, self.local_transforms())
        return np.asarray(compose(list(self.skeleton.parents), self.local_transforms()), dtype=float)

    def joint_positions(self) -> np.ndarray:
        """World position of every joint on every frame, shape ``(frames, J, 3)``, in the file's units."""
        return self.world_transforms()[..., :3, 3]

    def with_values(self, values) -> Motion:
        """The same skeleton and channels with other channel values (e.g. an edited clip, or some of its frames).

        Examples
        --------
        >>> import artanim_ref as ref
        >>> clip = ref.read_bvh(ref.SAMPLE_CAPTURE)
        >>> walk = clip.with_values(clip.values[1:])      # without the conversion's T-pose on frame 0
        >>> walk.n_frames
        343
        """
        return Motion(self.skeleton, self.channels, values, self.frame_time, self.end_sites, self.position_channels)

    def scaled(self, factor: float) -> Motion:
        """The same motion with every length multiplied by ``factor`` (a change of unit); angles are unchanged.

        The offsets and the position channels are multiplied, so every
        joint position is ``factor`` times what it was: forward kinematics is
        linear in the lengths when the rotations are fixed.

        Parameters
        ----------
        factor : float
            New units per old unit, ``> 0`` (e.g. :data:`CMU_UNIT_CM` turns
            CMU's units into centimetres).

        Returns
        -------
        Motion

        Examples
        --------
        >>> import numpy as np
        >>> import artanim_ref as ref
        >>> clip = ref.read_bvh(ref.SAMPLE_CAPTURE)
        >>> cm = clip.scaled(ref.CMU_UNIT_CM)
        >>> round(float(np.linalg.norm(cm.skeleton.offsets[cm.skeleton.index("LeftLeg")])), 1)   # the thigh, cm
        42.9
        >>> bool(np.allclose(cm.joint_positions(), ref.CMU_UNIT_CM * clip.joint_positions()))
        True
        """
        factor = float(factor)
        if not (np.isfinite(factor) and factor > 0):
            raise ValueError(f"factor must be a positive number (new units per old unit), got {factor}")
        values = self.values.copy()
        for _, col, _ in self._columns(POSITION_CHANNELS):
            values[:, col] *= factor
        sk = self.skeleton
        skeleton = Skeleton(sk.names, sk.parents, factor * np.asarray(sk.offsets), sk.dofs)
        return Motion(skeleton, self.channels, values, self.frame_time, self.end_sites, self.position_channels)


def _compose_clip(skeleton: Skeleton, local: np.ndarray) -> np.ndarray:
    """:math:`W_j = W_{p(j)} L_j` for a whole clip ``(F, J, 4, 4)``: one batched product per tree level."""
    world = np.moveaxis(local, 1, 0).copy()        # (J, F, 4, 4): one level's joints are one slab
    parents = skeleton.parents
    for joints in _levels(parents)[1:]:
        world[joints] = world[parents[joints]] @ world[joints]
    return np.moveaxis(world, 0, 1)


# --------------------------------------------------------------------------- reading


class _Lines:
    """The file's tokens, each with its line number, read one line at a time."""

    def __init__(self, text: str, source: str):
        self.lines = text.splitlines()
        self.i = 0
        self.source = source

    def error(self, message: str, line: int | None = None) -> ValueError:
        n = self.i if line is None else line
        return ValueError(f"{self.source}, line {n}: {message}")

    def next(self) -> tuple[int, list[str]]:
        """The next non-blank line, split into tokens, and its number (1-based)."""
        while self.i < len(self.lines):
            self.i += 1
            tokens = self.lines[self.i - 1].split()
            if tokens:
                return self.i, tokens
        raise self.error("the file ends too early (an unclosed block or a missing MOTION section)")

    def expect(self, word: str) -> list[str]:
        n, tokens = self.next()
        if tokens[0] != word:
            raise self.error(f"expected {word!r}, found {' '.join(tokens)!r}", n)
        return tokens


def _numbers(lines: _Lines, tokens: list[str], count: int, what: str) -> list[float]:
    if len(tokens) != count:
        raise lines.error(f"{what} needs {count} numbers, found {len(tokens)}")
    try:
        values = [float(t) for t in tokens]
    except ValueError:
        raise lines.error(f"{what} has a value that is not a number: {' '.join(tokens)!r}") from None
    if not all(np.isfinite(values)):
        raise lines.error(f"{what} has a value that is not finite")
    return values


def _parse_joint(lines: _Lines, name: str, parent: int, out: dict) -> None:
    """One ROOT/JOINT block, after its name line; appends it and its children to ``out``."""
    if not name:
        raise lines.error("a ROOT or JOINT needs a name")
    if name in out["names"]:
        raise lines.error(f"joint name {name!r} is used twice")
    index = len(out["names"])
    lines.expect("{")
    n, tokens = lines.next()
    if tokens[0] != "OFFSET":
        raise lines.error(f"expected OFFSET after the opening brace of {name!r}, found {tokens[0]!r}", n)
    offset = _numbers(lines, tokens[1:], 3, "OFFSET")
    out["names"].append(name)
    out["parents"].append(parent)
    out["offsets"].append(offset)
    out["channels"].append(())
    out["end"].append(False)
    n, tokens = lines.next()
    if tokens[0] == "CHANNELS":
        if len(tokens) < 2 or not tokens[1].isdigit():
            raise lines.error("CHANNELS must be followed by the number of channels", n)
        count = int(tokens[1])
        chans = tuple(tokens[2:])
        if len(chans) != count:
            raise lines.error(f"CHANNELS announces {count} channels but lists {len(chans)}", n)
        unknown = [c for c in chans if c not in CHANNEL_NAMES]
        if unknown:
            raise lines.error(f"unknown channel {unknown[0]!r} (channels are {', '.join(CHANNEL_NAMES)})", n)
        if len(set(chans)) != len(chans):
            raise lines.error(f"a channel is listed twice in {' '.join(chans)}", n)
        axes = "".join(c[0].lower() for c in chans if c in ROTATION_CHANNELS)
        out["channels"][index] = chans
        out["dofs_line"].append((index, n, axes))
        n, tokens = lines.next()
    else:
        out["dofs_line"].append((index, n, ""))
    while tokens[0] != "}":
        if tokens[0] == "JOINT":
            _parse_joint(lines, " ".join(tokens[1:]), index, out)
        elif tokens[:2] == ["End", "Site"]:
            lines.expect("{")
            n, offset_tokens = lines.next()
            if offset_tokens[0] != "OFFSET":
                raise lines.error(f"an End Site holds only an OFFSET, found {offset_tokens[0]!r}", n)
            end_name = f"{name}_end"
            if end_name in out["names"]:
                raise lines.error(f"{name!r} has a second End Site (or a joint is already named {end_name!r})")
            out["names"].append(end_name)
            out["parents"].append(index)
            out["offsets"].append(_numbers(lines, offset_tokens[1:], 3, "OFFSET"))
            out["channels"].append(())
            out["end"].append(True)
            out["dofs_line"].append((len(out["names"]) - 1, n, ""))
            lines.expect("}")
        else:
            raise lines.error(f"expected JOINT, End Site or '}}' inside {name!r}, found {tokens[0]!r}")
        n, tokens = lines.next()


def read_bvh(path: str | os.PathLike, position_channels: str = "replace") -> Motion:
    """Read a BVH file into a :class:`Motion`.

    Parameters
    ----------
    path : str or path-like
    position_channels : {"replace", "add", "ignore"}
        How position channels on joints other than the root combine with
        their ``OFFSET``, a point on which BVH readers disagree:
        ``"replace"`` (each channel replaces its component of the offset;
        bvhio, Blender), ``"add"`` (added to the offset; PyMO) or ``"ignore"``
        (the offset alone; bvhtoolbox). The root's position channels always
        replace its offset's components (the readers agree there).

    Returns
    -------
    Motion
        ``.skeleton`` (joints in file order, End Sites named ``<parent>_end``),
        ``.frame_time`` (seconds), ``.values`` (frames, channels) and
        ``.joint_positions()`` (frames, joints, 3) in the file's units.

    Raises
    ------
    ValueError
        For anything that is not a well-formed single-root BVH file; the
        message names the file and the line.

    Examples
    --------
    >>> from pathlib import Path
    >>> import artanim_ref as ref
    >>> clip = ref.read_bvh(ref.SAMPLE_CAPTURE)
    >>> clip.skeleton.n_joints, clip.n_frames, clip.frame_time
    (38, 344, 0.0083333)
    """
    if position_channels not in POSITION_MODES:
        raise ValueError(f"position_channels must be one of {', '.join(map(repr, POSITION_MODES))}, "
                         f"got {position_channels!r}")
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8-sig") as f:
            text = f.read()
    except UnicodeDecodeError:
        raise ValueError(f"{path} is not a text file (a BVH file is plain text)") from None
    return _parse(text, os.path.basename(path), position_channels)


def _parse(text: str, source: str, position_channels: str = "replace") -> Motion:
    lines = _Lines(text, source)
    try:
        lines.expect("HIERARCHY")
    except ValueError:
        raise lines.error("a BVH file starts with HIERARCHY") from None
    n, tokens = lines.next()
    if tokens[0] != "ROOT":
        raise lines.error(f"expected ROOT, found {tokens[0]!r}", n)
    out = {"names": [], "parents": [], "offsets": [], "channels": [], "end": [], "dofs_line": []}
    _parse_joint(lines, " ".join(tokens[1:]), -1, out)
    n, tokens = lines.next()
    if tokens[0] == "ROOT":
        raise lines.error("a second ROOT: only one skeleton per file is supported", n)
    if tokens[0] != "MOTION":
        raise lines.error(f"expected MOTION after the hierarchy, found {tokens[0]!r}", n)
    n, tokens = lines.next()
    if tokens[0] != "Frames:" or len(tokens) != 2 or not tokens[1].isdigit():
        raise lines.error("expected 'Frames: <count>'", n)
    frames = int(tokens[1])
    n, tokens = lines.next()
    if tokens[:2] != ["Frame", "Time:"] or len(tokens) != 3:
        raise lines.error("expected 'Frame Time: <seconds>'", n)
    try:
        frame_time = float(tokens[2])
    except ValueError:
        raise lines.error(f"the frame time {tokens[2]!r} is not a number", n) from None
    if not (np.isfinite(frame_time) and frame_time > 0):
        raise lines.error(f"the frame time must be a positive number of seconds, got {tokens[2]}", n)
    n_channels = sum(len(c) for c in out["channels"])
    rows = []
    for k in range(frames):
        try:
            n, tokens = lines.next()
        except ValueError:
            raise lines.error(f"the file announces {frames} frames but has only {k}") from None
        rows.append(_numbers(lines, tokens, n_channels, f"frame {k}"))
    rest = [i + 1 for i in range(lines.i, len(lines.lines)) if lines.lines[i].strip()]
    if rest:
        raise lines.error(f"more frame lines than the {frames} announced", rest[0])
    dofs = [""] * len(out["names"])
    for j, line, axes in out["dofs_line"]:
        if len(axes) > 3:
            raise lines.error(f"joint {out['names'][j]!r} has {len(axes)} rotation channels; at most 3", line)
        if any(a == b for a, b in zip(axes, axes[1:], strict=False)):
            raise lines.error(f"joint {out['names'][j]!r} turns twice in a row about {axes!r}", line)
        dofs[j] = axes
    skeleton = Skeleton(out["names"], out["parents"], out["offsets"], dofs)
    values = np.array(rows, dtype=float).reshape(frames, n_channels)
    return Motion(skeleton, tuple(out["channels"]), values, frame_time, tuple(out["end"]), position_channels)


# --------------------------------------------------------------------------- writing


def _fmt(x: float) -> str:
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def write_bvh(motion: Motion, path: str | os.PathLike) -> None:
    """Write a :class:`Motion` as a BVH file that :func:`read_bvh` reads back exactly.

    Numbers are written with as many digits as needed to read back the same
    floats (``repr``); channel orders, offsets and End Sites are kept. The
    file does not record :attr:`Motion.position_channels`: read it back with
    the same choice.

    Parameters
    ----------
    motion : Motion
    path : str or path-like

    Examples
    --------
    >>> import os, tempfile
    >>> import numpy as np
    >>> from artanim_ref import Skeleton
    >>> sk = Skeleton(["root", "root_end"], [-1, 0], [[0, 0, 0], [0, 1, 0]], ["zxy", ""])
    >>> m = Motion(sk, (("Zrotation", "Xrotation", "Yrotation"), ()), np.array([[10.0, 20.0, 30.0]]),
    ...            1 / 30, (False, True))
    >>> path = os.path.join(tempfile.mkdtemp(), "m.bvh")
    >>> write_bvh(m, path)
    >>> np.array_equal(read_bvh(path).values, m.values)
    True
    """
    if not isinstance(motion, Motion):
        raise ValueError(f"write_bvh writes a Motion (from read_bvh), got {type(motion).__name__}")
    sk = motion.skeleton
    out = ["HIERARCHY"]

    def block(j: int, depth: int) -> None:
        pad = "  " * depth
        off = " ".join(_fmt(v) for v in sk.offsets[j])
        if motion.end_sites[j]:
            out.extend([f"{pad}End Site", f"{pad}{{", f"{pad}  OFFSET {off}", f"{pad}}}"])
            return
        out.append(f"{pad}{'ROOT' if j == 0 else 'JOINT'} {sk.names[j]}")
        out.append(f"{pad}{{")
        out.append(f"{pad}  OFFSET {off}")
        chans = motion.channels[j]
        out.append(f"{pad}  CHANNELS {len(chans)}" + "".join(f" {c}" for c in chans))
        for child in sk.children(j):
            block(child, depth + 1)
        out.append(f"{pad}}}")

    if motion.end_sites[0]:
        raise ValueError("the root of a BVH file cannot be an End Site")
    block(0, 0)
    out += ["MOTION", f"Frames: {motion.n_frames}", f"Frame Time: {_fmt(motion.frame_time)}"]
    out += [" ".join(_fmt(v) for v in row) for row in motion.values]
    with open(os.fspath(path), "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")
