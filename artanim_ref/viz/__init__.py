"""Plotting and widget helpers for the notebooks.

The math in :mod:`artanim_ref` never imports this subpackage. Import the
submodule you need, e.g. ``from artanim_ref.viz import skeleton``.
"""
