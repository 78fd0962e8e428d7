"""Values in feedback: short, in significant digits, without rounding noise."""

import numpy as np

from autograder.student.formatting import short


def test_tiny_entries_keep_their_digits_and_rounding_noise_prints_as_zero():
    assert short(np.array([1.0, 1e-8, -0.0, 2.2e-16, 0.70710678])) == "[1, 1e-08, 0, 0, 0.7071]"


def test_a_tiny_array_is_not_noise_relative_to_itself():
    assert short(np.array([3e-9, -1e-9])) == "[3e-09, -1e-09]"


def test_non_finite_values_and_long_arrays():
    assert short(np.array([np.nan, np.inf, 1.0])) == "[nan, inf, 1]"
    long = short(np.arange(1000.0), max_chars=40)
    assert "..." in long and len(long) <= 40
    assert short(list(range(100)), max_chars=20).endswith("…")


def test_angles_read_degrees_first_then_radians():
    import numpy as np

    from autograder.student.formatting import angle
    assert angle(np.pi / 2) == "90° (1.57 rad)"
    assert angle(np.radians(-30)) == "-30° (-0.524 rad)"
