"""A reference table leaving the vertical keeps the kick in its own vertical plane.

At pitch 90 deg the heading (yaw) of the axis is undefined (the 3-DoF channel reports an
arbitrary value there). Spherical geometry: an axis at elevation p and heading y is
(cos p cos y, cos p sin y, sin p); interpolating (p, y) linearly from (90, y0) to (80, y1) keeps
the axis in the vertical plane of heading y1 only when y0 = y1.
"""

from __future__ import annotations

import numpy as np

from engine.simulation.program import vertical_yaw as _vertical_yaw


def _axis(p_deg, y_deg):
    p, y = np.radians(p_deg), np.radians(y_deg)
    return np.array([np.cos(p) * np.cos(y), np.cos(p) * np.sin(y), np.sin(p)])


def test_vertical_nodes_take_the_heading_of_the_first_node_off_the_vertical():
    p = np.array([90.0, 90.0, 80.0, 70.0])
    y = np.radians([26.57, 26.57, 94.47, 94.6])
    _vertical_yaw(p, y)
    assert np.allclose(np.degrees(y), [94.47, 94.47, 94.47, 94.6])
    # halfway between the last vertical node and the next: the axis lies in the kick's plane
    mid = _axis(85.0, np.degrees(0.5 * (y[1] + y[2])))
    normal = np.cross(_axis(80.0, 94.47), [0.0, 0.0, 1.0])
    assert abs(mid @ normal) < 1e-12


def test_a_table_that_never_leaves_the_vertical_is_unchanged():
    p, y = np.array([90.0, 90.0]), np.radians([26.57, 26.57])
    _vertical_yaw(p, y)
    assert np.allclose(np.degrees(y), [26.57, 26.57])
