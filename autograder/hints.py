"""One-sentence hints shared by several suites (suite-specific hints live in the suite)."""

DEGREES_HINT = "Angles are radians everywhere in the API; np.degrees and np.radians are only for display."
XYZW_HINT = "Quaternions here are scalar first, (w, x, y, z): q[0] is w, not q[3]."
