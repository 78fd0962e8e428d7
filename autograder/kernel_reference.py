"""What a grading kernel keeps of ``artanim_ref``: the functions an assignment's notebook uses, nothing else.

While assignment X is graded, the kernel's ``artanim_ref`` (written by
:func:`autograder.seal.write_kernel_reference`) holds

- the functions X's notebook calls in its demos (:data:`DEMO_REFERENCE`,
  declared here and kept equal to what the notebook's code uses by
  ``tests/autograder/test_kernel_environment.py``; a suite that is not the
  course's declares its own as ``DEMO_REFERENCE``, or, if it does not,
  keeps every function that is no exercise of X or later), and what they need;
- in the kernel that grades an exercise allowed to use reference functions
  ("You may use ``ref.slerp``"), those functions (``Exercise.allowed_reference``);

less the exercise functions of X and of every later assignment (a later
answer can compute an earlier one: ``quat_exp`` gives ``axis_angle_to_quat``)
and the functions :data:`SHORTCUTS` names for X (they compute one of X's
exercises from pieces the notebook did not ask for). X's exercises are
*sealed*; everything else the kernel lacks is *not available*. Both are
placeholders that hold none of the function's code and say why when called.

The exercises that allow reference functions are graded in a kernel of
their own (the *allowing* kernel, :func:`plan` with ``allowing=True``); every
other exercise is graded in the *strict* kernel, where no exercise of X and
no allowed-only function is available (``swing_twist``, allowed for
``clamp_cone``, is no route to ``swing_angle`` there).
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

DEMO_REFERENCE: dict[str, tuple[str, ...]] = {
    "01_hierarchies": (
        "forward_kinematics", "humanoid", "joint_positions", "leg", "local_transforms", "make_transform",
        "planar_arm", "reroot", "rot_axis", "rot_x", "rot_y", "rot_z", "sensor_position", "signed_bend",
        "transform_points", "translation", "viz.axes3d.make_axes3d", "viz.axes3d.set_equal_aspect",
        "viz.skeleton.SkeletonView2D", "viz.skeleton.SkeletonView3D", "viz.skeleton.plot_blend_comparison",
        "viz.skeleton.plot_joint_reach", "viz.skeleton.plot_sensor_sweep", "viz.skeleton.plot_skeleton_2d",
        "viz.skeleton.plot_skeleton_3d", "viz.skeleton_widgets.skeleton_widget"),
    "02_euler_angles": (
        "axis_angle_to_quat", "euler_rate_jacobian", "euler_to_matrix", "euler_to_quat", "gimbal_lock_angles",
        "matrix_to_quat", "other_euler_angles", "quat_angle", "quat_to_euler", "quat_to_matrix",
        "rot_axis", "rot_x", "rot_z", "slerp", "unreachable_axis", "viz.euler_plots.plot_euler_vs_slerp",
        "viz.euler_plots.plot_jacobian_singular_values", "viz.gimbal.gimbal_widget", "viz.gimbal.plot_gimbals"),
    "03_quaternions": (
        "axis_angle_to_quat", "euler_rate_jacobian", "euler_to_quat", "matrix_to_quat", "quat_angle", "quat_conj",
        "quat_exp", "quat_log", "quat_mul", "quat_norm", "quat_normalize", "quat_rotate", "quat_to_matrix", "slerp",
        "viz.orientation.interpolators", "viz.orientation.plot_double_cover", "viz.orientation.plot_orientations",
        "viz.orientation.quaternion_explorer", "viz.orientation.slerp_explorer"),
    "04_keyframes": (
        "align_hemispheres", "angular_velocity", "axis_angle_to_quat", "catmull_rom_tangents", "hermite",
        "hermite_to_bezier", "key_segments", "planar_arm", "quat_angle", "quat_log", "quat_mul", "slerp",
        "squad_keys", "viz.keyframes.keyframed_arm_widget", "viz.keyframes.orientation_tracks",
        "viz.keyframes.plot_channel", "viz.keyframes.plot_hermite_basis", "viz.keyframes.plot_tumble"),
    "05_joint_constraints": (
        "axis_angle_to_quat", "catmull_rom_tangents", "clamp_cone", "clamp_euler", "clamp_joint", "clamp_twist",
        "euler_to_matrix", "euler_to_quat", "interpolate_keys", "planar_arm", "quat_angle", "quat_mul",
        "quat_normalize", "quat_rotate", "quat_to_axis_angle", "quat_to_euler", "quat_to_matrix", "swing_angle",
        "swing_twist", "twist_angle", "viz.joint_limits.joint_limit_widget", "viz.joint_limits.plot_euler_box",
        "viz.joint_limits.plot_limited_channel", "viz.joint_limits.plot_swing_twist",
        "viz.skeleton.plot_skeleton_2d"),
    "06_procedural": (
        "bug_leg_angles", "bug_leg_points", "bug_pose", "bug_stance", "clock_angles", "clock_hand_tips",
        "clock_seconds", "draw_bug", "joint_positions", "make_transform", "rot_z", "transform_points",
        "translation", "viz.procedural.BugView", "viz.procedural.bug_widget", "viz.procedural.clock_widget",
        "viz.procedural.plot_clocks", "viz.procedural.plot_gait_and_swing", "viz.procedural.plot_hand_turns",
        "viz.procedural.plot_hour_hand_mistakes", "viz.procedural.plot_leg_mistake",
        "viz.procedural.plot_leg_poses", "viz.procedural.plot_slide_clock_check", "viz.procedural.time_label"),
    "07_closed_chains_ik": (
        "close_chain", "closure_error", "dls_ik", "joint_positions", "planar_arm", "planar_fk", "planar_jacobian",
        "reroot", "two_link_ik", "wheel_pin", "viz.inverse_kinematics.boundary_phases",
        "viz.inverse_kinematics.draw_chain", "viz.inverse_kinematics.joint_steps",
        "viz.inverse_kinematics.plot_convergence", "viz.inverse_kinematics.plot_loop_closure",
        "viz.inverse_kinematics.plot_straight_arm_steps", "viz.inverse_kinematics.plot_two_link_solutions",
        "viz.inverse_kinematics.plot_unreachable_dls", "viz.inverse_kinematics.plot_wheel_reach",
        "viz.inverse_kinematics.wheel_widget"),
    "08_motion_capture_ik": (
        "apply_two_bone_ik", "axis_angle_to_quat", "ball_chain_fk", "ball_chain_jacobian", "bone_length_violation",
        "ccd_ik_3d", "channel_rotation", "clamp_joint", "dls_ik_3d", "dls_solve", "dls_step", "euler_dls_step",
        "euler_dof_axes", "euler_to_matrix", "fit_floor", "foot_contacts", "gradient_ik_3d", "matrix_to_quat",
        "plant_targets", "positional_jacobian", "quat_angle", "quat_conj", "quat_exp", "quat_mul", "quat_normalize",
        "quat_rotate", "quat_to_matrix", "read_bvh", "rot_axis", "swing_angle", "world_transforms",
        "viz.mocap.ChainIKWidget", "viz.mocap.MocapPlayer", "viz.mocap_plots.plot_chain_convergence",
        "viz.mocap_plots.plot_clip_curves", "viz.mocap_plots.plot_misses", "viz.mocap_plots.trace"),
}
"""The ``artanim_ref`` functions each assignment's notebook calls (``ref.X``, ``from artanim_ref... import X``,
a module's ``X``, or the reference behind ``from_notebook(..., "X")``); plotting functions and classes as
``"viz.module.name"`` (the plotting package is in every kernel as it is; what matters is which math
functions those use)."""

SHORTCUTS: dict[str, dict[str, str]] = {
    "02_euler_angles": {
        "joint_rotation": "its product of elemental rotations is euler_to_matrix",
        "distance_to_gimbal_lock": "it decides is_gimbal_locked",
    },
    "03_quaternions": {
        "quat_log": "its axis and angle give quat_rotate and quat_to_matrix by Rodrigues' formula",
    },
    "05_joint_constraints": {
        "quat_log": "it gives quat_to_axis_angle, and with it swing_angle and twist_angle",
        "swing_twist": "the angles of its two parts are swing_angle and twist_angle",
    },
}
"""Functions, not exercises of X, that a student of X could compute an exercise of X with."""


def _later_exercises(assignment: str) -> dict[str, str]:
    """Function exercises of ``assignment`` and of every later course assignment: name -> its assignment."""
    from autograder.store import course_suites

    found = {}
    for suite in course_suites():
        if suite.assignment >= assignment:
            for ex in suite.exercises:
                if ex.kind == "function":
                    found.setdefault(ex.name, suite.assignment)
    return found


def plan(assignment: str, allowing: bool = False) -> dict[str, dict[str, str]]:
    """What the kernel of ``assignment`` withholds: ``{"sealed": {name: reason}, "unavailable": {...}}``.

    ``allowing``: the kernel that grades the exercises with allowed reference
    functions, where those are available (and those of them that are
    exercises of X unsealed); otherwise the strict kernel.

    Examples
    --------
    >>> strict = plan("05_joint_constraints")
    >>> "swing_twist" in strict["unavailable"], "quat_mul" in strict["unavailable"]
    (True, False)
    >>> "swing_twist" in plan("05_joint_constraints", allowing=True)["unavailable"]
    False
    >>> strict["unavailable"]["two_link_ik"]                     # a later assignment's exercise
    'artanim_ref.two_link_ik is not available while 05_joint_constraints is graded'
    """
    return {k: dict(v) for k, v in _plan(assignment, allowing).items()}


@functools.lru_cache(maxsize=64)
def _plan(assignment: str, allowing: bool) -> dict[str, dict[str, str]]:
    """Cached :func:`plan` (its callers get copies)."""
    from autograder.seal import _definitions, _package_dir, _reach
    from autograder.suites import get_suite

    suite = get_suite(assignment)
    defs = _definitions(_package_dir())
    public = _math_functions()
    allowed = {n for ex in suite.exercises for n in ex.allowed_reference}
    declared = DEMO_REFERENCE.get(assignment, suite.demo_reference)
    demo = set(public if declared is None else declared)
    later = _later_exercises(assignment)
    shortcuts = SHORTCUTS.get(assignment, {})
    own = {ex.name for ex in suite.exercises if ex.kind == "function"}
    allowed_here = allowed if allowing else set()
    keep = ((demo - set(shortcuts)) | allowed_here) - (set(later) - allowed_here)
    blocked = (set(later) | set(shortcuts)) - allowed_here
    if not allowing:
        keep -= allowed - demo
        blocked |= allowed - demo
    reached = set(keep) | viz_reach(demo)
    for name in keep:
        reached |= _reach(name, defs)
    kept = ((reached & public) - blocked) | (keep & public)
    sealed = {n: f"artanim_ref.{n} is sealed while {assignment} is graded"
              for n in sorted(own - (allowed if allowing else set())) if n in public}
    unavailable = {}
    for n in sorted(public - kept - set(sealed)):
        why = f" ({shortcuts[n]})" if n in shortcuts else ""
        unavailable[n] = f"artanim_ref.{n} is not available while {assignment} is graded{why}"
    return {"sealed": sealed, "unavailable": unavailable}


@functools.lru_cache(maxsize=1)
def _math_functions() -> frozenset[str]:
    """The public top-level functions of the reference's math modules (not its classes)."""
    from autograder.seal import _package_dir

    found = set()
    for path in sorted(_package_dir().glob("*.py")):
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not node.name.startswith("_"):
                found.add(node.name)
    return frozenset(found)


def _viz_definitions() -> dict[str, tuple[str, set[str]]]:
    """Every top-level function or class of ``artanim_ref.viz``: ``"viz.module.name"`` -> (module, names used)."""
    from autograder.seal import _package_dir

    found = {}
    for path in sorted((_package_dir() / "viz").glob("*.py")):
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                used = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}
                used |= {n.attr for n in ast.walk(node) if isinstance(n, ast.Attribute)}
                found[f"viz.{path.stem}.{node.name}"] = (path.stem, used - {node.name})
    return found


def viz_reach(names) -> set[str]:
    """The math functions the plotting functions ``names`` (``"viz.module.name"``) use, directly or not."""
    from autograder.seal import _definitions, _package_dir, _reach

    defs = _definitions(_package_dir())
    viz = _viz_definitions()
    by_name: dict[str, list[str]] = {}
    for key in viz:
        by_name.setdefault(key.rsplit(".", 1)[1], []).append(key)
    seen, todo, math = set(), [n for n in names if n in viz], set()
    while todo:
        key = todo.pop()
        if key in seen:
            continue
        seen.add(key)
        module, used = viz[key]
        for name in used:
            same = f"viz.{module}.{name}"
            todo += [same] if same in viz else by_name.get(name, [])
            if name in defs:
                math |= {name} | _reach(name, defs)
    return math


def notebook_uses(path: Path) -> set[str]:
    """The ``artanim_ref`` functions a notebook's code cells call (see :data:`DEMO_REFERENCE`).

    Reads ``ref.X`` for a name bound to ``artanim_ref`` or one of its modules,
    ``from artanim_ref[.module] import X`` and ``from_notebook("...", "X")``.
    Math functions come as their names (``"slerp"``), plotting functions and
    classes as ``"viz.module.name"``.
    """
    import json

    functions = _math_functions()
    viz = set(_viz_definitions())
    nb = json.loads(Path(path).read_text(encoding="utf-8"))
    modules: dict[str, str] = {}   # local name -> module path ("artanim_ref.viz.orientation")
    used: set[str] = set()

    def record(module: str, name: str) -> None:
        if module.startswith("artanim_ref.viz."):
            key = f"viz.{module.split('.')[2]}.{name}"
            if key in viz:
                used.add(key)
        elif name in functions:
            used.add(name)

    for cell in nb["cells"]:
        if cell["cell_type"] != "code":
            continue
        source = "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]
        source = "\n".join(line for line in source.splitlines() if not line.lstrip().startswith("%"))
        try:
            tree = ast.parse(source)
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.startswith("artanim_ref"):
                        modules[a.asname or a.name.split(".")[0]] = a.name if a.asname else "artanim_ref"
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("artanim_ref"):
                for a in node.names:
                    full = f"{node.module}.{a.name}"
                    if a.name in functions or full.count(".") >= 3 or (node.module.startswith("artanim_ref.viz.")):
                        record(node.module, a.name)
                    else:
                        modules[a.asname or a.name] = full
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in modules:
                record(modules[node.value.id], node.attr)
            elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "from_notebook"
                  and len(node.args) >= 2 and isinstance(node.args[1], ast.Constant)):
                record("artanim_ref", str(node.args[1].value))
    return used
