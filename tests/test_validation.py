"""Bad input raises ValueError with a message a student can act on."""

import numpy as np
import pytest

import artanim_ref as ref

Q = np.array([1.0, 0.0, 0.0, 0.0])
Q2 = np.array([0.5, 0.5, 0.5, 0.5])
V = np.array([1.0, 2.0, 3.0])
R = np.eye(3)

# (function, good arguments, index of the argument to spoil, its name in messages, required trailing shape)
QUAT_ARGS = [
    (ref.quat_mul, (Q, Q2), 0, "p"),
    (ref.quat_mul, (Q, Q2), 1, "q"),
    (ref.quat_conj, (Q,), 0, "q"),
    (ref.quat_inv, (Q,), 0, "q"),
    (ref.quat_norm, (Q,), 0, "q"),
    (ref.quat_normalize, (Q,), 0, "q"),
    (ref.quat_canonical, (Q,), 0, "q"),
    (ref.quat_to_axis_angle, (Q,), 0, "q"),
    (ref.quat_rotate, (Q, V), 0, "q"),
    (ref.quat_to_matrix, (Q,), 0, "q"),
    (ref.quat_log, (Q,), 0, "q"),
    (ref.quat_angle, (Q, Q2), 1, "q"),
    (ref.slerp, (Q, Q2, 0.5), 0, "q0"),
    (ref.slerp, (Q, Q2, 0.5), 1, "q1"),
    (ref.nlerp, (Q, Q2, 0.5), 1, "q1"),
    (ref.swing_twist, (Q, V), 0, "q"),
]
VEC_ARGS = [
    (ref.quat_rotate, (Q, V), 1, "v"),
    (ref.quat_exp, (V,), 0, "v"),
    (ref.axis_angle_to_quat, (V, 0.3), 0, "axis"),
    (ref.swing_twist, (Q, V), 1, "axis"),
    (ref.make_transform, (R, V), 1, "t"),
]
MAT_ARGS = [
    (ref.matrix_to_quat, (R,), 0, "R"),
    (ref.make_transform, (R, V), 0, "R"),
]
SCALAR_ARGS = [
    (ref.rot_x, (0.3,), 0, "angle"),
    (ref.rot_y, (0.3,), 0, "angle"),
    (ref.rot_z, (0.3,), 0, "angle"),
    (ref.axis_angle_to_quat, (V, 0.3), 1, "angle"),
    (ref.slerp, (Q, Q2, 0.5), 2, "t"),
]
ALL_ARRAY_ARGS = QUAT_ARGS + VEC_ARGS + MAT_ARGS
EVERY_ARG = ALL_ARRAY_ARGS + SCALAR_ARGS


def _ids(cases):
    return [f"{f.__name__}-{name}" for f, _, _, name in cases]


def _call(f, args, i, bad):
    args = list(args)
    args[i] = bad
    return f(*args)


def test_good_arguments_are_accepted():
    for f, args, _, _ in EVERY_ARG:
        f(*args)


@pytest.mark.parametrize(("f", "args", "i", "name"), QUAT_ARGS, ids=_ids(QUAT_ARGS))
@pytest.mark.parametrize("bad", [np.zeros(3), np.zeros(5), np.zeros((4, 3)), 1.0], ids=["3", "5", "4x3", "scalar"])
def test_quaternion_with_wrong_last_dimension(f, args, i, name, bad):
    with pytest.raises(ValueError, match=rf"^{name} must be an array of shape \(\.\.\., 4\); got shape"):
        _call(f, args, i, bad)


@pytest.mark.parametrize(("f", "args", "i", "name"), VEC_ARGS, ids=_ids(VEC_ARGS))
@pytest.mark.parametrize("bad", [np.zeros(2), np.ones(4), np.ones((3, 4))], ids=["2", "4", "3x4"])
def test_vector_with_wrong_last_dimension(f, args, i, name, bad):
    with pytest.raises(ValueError, match=rf"^{name} must be an array of shape \(\.\.\., 3\); got shape"):
        _call(f, args, i, bad)


@pytest.mark.parametrize(("f", "args", "i", "name"), MAT_ARGS, ids=_ids(MAT_ARGS))
@pytest.mark.parametrize("bad", [np.eye(4), np.eye(3)[:2], np.ones(9)], ids=["4x4", "2x3", "9"])
def test_matrix_with_wrong_shape(f, args, i, name, bad):
    with pytest.raises(ValueError, match=rf"^{name} must be an array of shape \(\.\.\., 3, 3\); got shape"):
        _call(f, args, i, bad)


@pytest.mark.parametrize(
    ("bad", "message"),
    [
        (np.zeros(3), r"must be an array of shape"),
        ([np.nan, 0, 0, 1], "contains NaN or inf"),
        (np.zeros(4), "contains a zero quaternion"),
        ("abc", "must be numeric"),
    ],
    ids=["shape", "nan", "zero", "string"],
)
def test_quat_angle_names_its_first_argument_p(bad, message):
    with pytest.raises(ValueError, match=rf"^p {message}"):
        ref.quat_angle(bad, Q2)


def test_wrong_shape_message_reports_the_shape():
    with pytest.raises(ValueError, match=r"got shape \(7, 3\)"):
        ref.quat_to_matrix(np.ones((7, 3)))


@pytest.mark.parametrize(("f", "args", "i", "name"), ALL_ARRAY_ARGS, ids=_ids(ALL_ARRAY_ARGS))
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
def test_nan_and_inf_are_rejected(f, args, i, name, value):
    bad = np.array(args[i], dtype=float)
    bad = np.broadcast_to(bad, (3,) + bad.shape).copy()  # one bad entry hidden in a batch
    bad.reshape(3, -1)[1, 0] = value
    with pytest.raises(ValueError, match=rf"^{name} contains NaN or inf"):
        _call(f, args, i, bad)


@pytest.mark.parametrize(("f", "args", "i", "name"), SCALAR_ARGS, ids=_ids(SCALAR_ARGS))
@pytest.mark.parametrize("value", [np.nan, np.inf], ids=["nan", "inf"])
def test_nan_and_inf_angles_are_rejected(f, args, i, name, value):
    with pytest.raises(ValueError, match=rf"^{name} contains NaN or inf"):
        _call(f, args, i, [0.1, value])


ZERO_REJECTED = [
    (ref.quat_normalize, (Q,), 0, "q"),
    (ref.quat_inv, (Q,), 0, "q"),
    (ref.quat_rotate, (Q, V), 0, "q"),
    (ref.quat_to_matrix, (Q,), 0, "q"),
    (ref.quat_to_axis_angle, (Q,), 0, "q"),
    (ref.quat_angle, (Q, Q2), 1, "q"),
    (ref.quat_log, (Q,), 0, "q"),
    (ref.slerp, (Q, Q2, 0.5), 0, "q0"),
    (ref.swing_twist, (Q, V), 0, "q"),
]


@pytest.mark.parametrize(("f", "args", "i", "name"), ZERO_REJECTED, ids=_ids(ZERO_REJECTED))
def test_zero_quaternion_is_rejected(f, args, i, name):
    batch = np.array([[1.0, 0, 0, 0], [0.0, 0, 0, 0], [0.0, 1, 0, 0]])
    with pytest.raises(ValueError, match=rf"^{name} contains a zero quaternion"):
        _call(f, args, i, batch)


def test_algebra_accepts_the_zero_quaternion():
    """Products, conjugates and norms are defined for 0; only rotations need a non-zero q."""
    np.testing.assert_array_equal(ref.quat_mul(np.zeros(4), Q2), np.zeros(4))
    np.testing.assert_array_equal(ref.quat_conj(np.zeros(4)), np.zeros(4))
    assert ref.quat_norm(np.zeros(4)) == 0.0


def test_zero_axis_is_rejected():
    with pytest.raises(ValueError, match="^axis contains a zero vector"):
        ref.axis_angle_to_quat([0.0, 0.0, 0.0], 1.0)


REFLECTION = np.diag([1.0, 1.0, -1.0])
SHEAR = np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
NOT_ROTATIONS = {
    "reflection": (REFLECTION, "its determinant is not \\+1"),
    "minus-identity": (-np.eye(3), "its determinant is not \\+1"),
    "rotation-times-reflection": (ref.rot_z(0.4) @ REFLECTION, "its determinant is not \\+1"),
    "scaled-2": (2.0 * np.eye(3), "R\\^T R is not the identity"),
    "scaled-0.5-rotation": (0.5 * ref.rot_x(1.0), "R\\^T R is not the identity"),
    "sheared": (SHEAR, "R\\^T R is not the identity"),
    "zeros": (np.zeros((3, 3)), "R\\^T R is not the identity"),
    "off-by-1e-3": (ref.rot_y(0.2) + 1e-3, "R\\^T R is not the identity"),
}


@pytest.mark.parametrize(("f", "args", "i", "name"), MAT_ARGS, ids=_ids(MAT_ARGS))
@pytest.mark.parametrize("case", NOT_ROTATIONS, ids=list(NOT_ROTATIONS))
def test_non_rotation_matrix_is_rejected(f, args, i, name, case):
    bad, why = NOT_ROTATIONS[case]
    batch = np.stack([np.eye(3), bad])
    with pytest.raises(ValueError, match=rf"^{name} is not a rotation matrix: {why}"):
        _call(f, args, i, batch)


def test_nearly_orthogonal_matrix_is_accepted():
    """Round-off (here 1e-9) is not a reason to reject a rotation."""
    Rn = ref.rot_x(0.3) + 1e-9
    q = ref.matrix_to_quat(Rn)
    np.testing.assert_allclose(ref.quat_to_matrix(q), ref.rot_x(0.3), atol=1e-8)


STRINGS = ["abc", "1, 0, 0, 0", ["a", "b", "c", "d"], b"\x00" * 32]


@pytest.mark.parametrize(("f", "args", "i", "name"), EVERY_ARG, ids=_ids(EVERY_ARG))
@pytest.mark.parametrize("bad", STRINGS, ids=["word", "numbers-in-a-string", "list-of-letters", "bytes"])
def test_strings_are_rejected(f, args, i, name, bad):
    with pytest.raises(ValueError, match=rf"^{name} must be numeric"):
        _call(f, args, i, bad)


@pytest.mark.parametrize(("f", "args", "i", "name"), EVERY_ARG, ids=_ids(EVERY_ARG))
def test_none_is_rejected(f, args, i, name):
    if f is ref.make_transform:
        pytest.skip("None means the default (identity rotation, zero translation) in make_transform")
    with pytest.raises(ValueError, match=rf"^{name} "):
        _call(f, args, i, None)


@pytest.mark.parametrize(
    "call",
    [
        lambda: ref.rot_x(None),
        lambda: ref.quat_normalize(None),
        lambda: ref.quat_to_matrix([1.0, None, 0.0, 0.0]),
        lambda: ref.slerp(Q, Q2, None),
    ],
    ids=["rot_x(None)", "quat_normalize(None)", "None-inside-a-list", "slerp-t-None"],
)
def test_none_is_reported_as_not_numeric(call):
    with pytest.raises(ValueError, match="must be numeric"):
        call()


UNIT_REQUIRED = [
    (ref.slerp, (Q, Q2, 0.5), 0, "q0"),
    (ref.slerp, (Q, Q2, 0.5), 1, "q1"),
    (ref.nlerp, (Q, Q2, 0.5), 0, "q0"),
    (ref.quat_log, (Q,), 0, "q"),
]


@pytest.mark.parametrize(("f", "args", "i", "name"), UNIT_REQUIRED, ids=_ids(UNIT_REQUIRED))
@pytest.mark.parametrize("scale", [2.0, 0.5, 1.0 + 1e-4])
def test_non_unit_input_is_rejected_where_unit_is_required(f, args, i, name, scale):
    with pytest.raises(ValueError, match=rf"^{name} must be a unit quaternion .*quat_normalize"):
        _call(f, args, i, np.array(args[i]) * scale)


@pytest.mark.parametrize(("f", "args", "i", "name"), UNIT_REQUIRED, ids=_ids(UNIT_REQUIRED))
def test_round_off_from_unit_is_accepted(f, args, i, name):
    _call(f, args, i, np.array(args[i]) * (1.0 + 1e-10))


def test_rotation_functions_accept_non_unit_quaternions():
    q = np.array([2.0, 0.0, 0.0, 2.0])  # 90° about z, norm 2√2
    np.testing.assert_allclose(ref.quat_rotate(q, [1.0, 0, 0]), [0.0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(ref.quat_to_matrix(q), ref.rot_z(np.pi / 2), atol=1e-15)
    np.testing.assert_allclose(ref.quat_to_axis_angle(q)[1], np.pi / 2, atol=1e-15)


LARGE = 40_000  # bad input is found anywhere in a large batch, not only in its first elements


@pytest.mark.parametrize("where", [0, LARGE // 2, LARGE - 1], ids=["first", "middle", "last"])
def test_bad_element_anywhere_in_a_large_batch(rng, where):
    q = rng.normal(size=(LARGE, 4))
    nan_q, zero_q = q.copy(), q.copy()
    nan_q[where, 2] = np.nan
    zero_q[where] = 0.0
    for f in (ref.quat_to_matrix, ref.quat_normalize, lambda q: ref.quat_rotate(q, np.ones((LARGE, 3)))):
        with pytest.raises(ValueError, match="^q contains NaN or inf"):
            f(nan_q)
        with pytest.raises(ValueError, match="^q contains a zero quaternion"):
            f(zero_q)
    R = np.broadcast_to(np.eye(3), (LARGE, 3, 3)).copy()
    R[where] = REFLECTION
    with pytest.raises(ValueError, match="^R is not a rotation matrix: its determinant"):
        ref.matrix_to_quat(R)
    unit = q / np.linalg.norm(q, axis=-1, keepdims=True)
    unit[where] *= 2.0
    with pytest.raises(ValueError, match="^q1 must be a unit quaternion"):
        ref.slerp(q / np.linalg.norm(q, axis=-1, keepdims=True), unit, np.zeros(LARGE))
