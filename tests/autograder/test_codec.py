import json
import pickle

import numpy as np
import pytest

from autograder.student import codec


@pytest.mark.parametrize("value", [
    None, True, 3, -2.5, "quat", [1, 2.0, "x"], (1, (2, 3)), {"a": (1.0, None)},
    np.arange(12.0).reshape(3, 4), np.array([True, False]), np.zeros((0, 4)),
    np.array(7, dtype=np.int32), (np.eye(3), np.array([0.1, 0.2])),
])
def test_round_trip(value):
    back = codec.loads(codec.dumps(value))
    assert type(back) is type(value) or isinstance(value, np.generic)
    if isinstance(value, np.ndarray):
        assert back.dtype == value.dtype and back.shape == value.shape
        np.testing.assert_array_equal(back, value)
    elif isinstance(value, tuple) and isinstance(value[0], np.ndarray):
        np.testing.assert_array_equal(back[0], value[0])
    else:
        assert back == value


def test_float_bits_survive():
    x = np.array([np.pi, np.nextafter(1.0, 2.0), -0.0, np.inf, np.nan])
    back = codec.loads(codec.dumps(x))
    assert back.tobytes() == x.tobytes()


def test_numpy_scalar_becomes_number():
    assert codec.loads(codec.dumps(np.float64(0.5))) == 0.5


def test_refuses_pickle_bytes():
    with pytest.raises(codec.CodecError, match="not"):
        codec.loads(pickle.dumps(np.eye(3)))


@pytest.mark.parametrize("payload", [
    {"__ndarray__": "AAAA", "dtype": "object", "shape": [1]},
    {"__ndarray__": "AAAA", "dtype": "float64", "shape": [5]},
    {"__ndarray__": "AAAA", "dtype": "float64", "shape": [10**9]},
    {"__pickle__": "gASV"},
    {"__type__": "Popen", "data": {}},
    {"plain": "dict without tag"},
])
def test_refuses_unknown_or_malformed(payload):
    with pytest.raises(codec.CodecError):
        codec.loads(json.dumps(payload))


def test_refuses_object_arrays_and_unknown_types():
    with pytest.raises(codec.CodecError):
        codec.dumps(np.array([object()]))
    with pytest.raises(codec.CodecError, match="cannot be sent"):
        codec.dumps({1, 2})


def test_caps_payload_size():
    with pytest.raises(codec.CodecError, match="larger"):
        codec.loads("[" + "1," * 100 + "1]", max_bytes=50)
    with pytest.raises(codec.CodecError):
        codec.loads("[" * 5000 + "]" * 5000)
