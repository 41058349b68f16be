"""Pure Plotly figure builders shared by the web dashboards and the HTML report."""

from presentation.figures.linearization import linearization_figures
from presentation.figures.loads import loads_figures
from presentation.figures.trajectory import (
    altitude_velocity_vs_time,
    altitude_vs_downrange,
    attitude_vs_time,
    dashboard_figures,
    dynamic_pressure_vs_time,
    ground_track,
    load_factors_vs_time,
    mach_vs_time,
    mass_thrust_vs_time,
    orbital_elements_vs_time,
)

__all__ = [
    "linearization_figures",
    "loads_figures",
    "altitude_velocity_vs_time",
    "altitude_vs_downrange",
    "attitude_vs_time",
    "dashboard_figures",
    "dynamic_pressure_vs_time",
    "ground_track",
    "load_factors_vs_time",
    "mach_vs_time",
    "mass_thrust_vs_time",
    "orbital_elements_vs_time",
]
