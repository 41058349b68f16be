"""Navigation: IMU error model, strapdown INS, GNSS-aided error-state EKF, truth records.

Conventions: frame I (Earth-centred, axes fixed at lift-off), quaternions scalar first with
q_BI body from inertial (``rotations``), SI units. Public entry points:

* ``create_navigator`` / ``Navigator.update``: step-wise, once per IMU period;
* ``run_navigation``: over a whole ``TruthRecord``, returning a ``NavigationResult``;
* ``ascent_truth``: a closed-form ascent-like reference motion with exact IMU increments.
"""

from .gnss import GnssFix, GnssModel, antenna_truth
from .imu import ImuModel, PulseQuantiser, lever_arm_dv_B
from .navigator import Navigator, create_navigator
from .records import STATE_NAMES, NavigationResult, TruthRecord
from .run import run_navigation
from .strapdown import NavState, Strapdown, gravity_function
from .truth import AscentProfile, AscentTruth, ascent_truth

__all__ = [
    "STATE_NAMES",
    "AscentProfile",
    "AscentTruth",
    "GnssFix",
    "GnssModel",
    "ImuModel",
    "NavState",
    "NavigationResult",
    "Navigator",
    "PulseQuantiser",
    "Strapdown",
    "TruthRecord",
    "antenna_truth",
    "ascent_truth",
    "create_navigator",
    "gravity_function",
    "lever_arm_dv_B",
    "run_navigation",
]
