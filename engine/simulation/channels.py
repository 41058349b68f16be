"""Output channels of a 3-DoF simulation: name, unit and meaning, in one place."""

from __future__ import annotations

CHANNELS: tuple[tuple[str, str, str], ...] = (
    ("alt_m", "m", "Geodetic altitude above the ellipsoid"),
    ("lat_deg", "deg", "Geodetic latitude"),
    ("lon_deg", "deg", "Longitude, east positive"),
    ("downrange_m", "m", "Great-circle distance from the launch site on the equatorial sphere"),
    ("r_I_x_m", "m", "Position in I, x"),
    ("r_I_y_m", "m", "Position in I, y"),
    ("r_I_z_m", "m", "Position in I, z"),
    ("v_I_x_m_s", "m/s", "Inertial velocity in I, x"),
    ("v_I_y_m_s", "m/s", "Inertial velocity in I, y"),
    ("v_I_z_m_s", "m/s", "Inertial velocity in I, z"),
    ("speed_I_m_s", "m/s", "Inertial speed"),
    ("speed_E_m_s", "m/s", "Speed relative to the rotating Earth"),
    ("flight_path_angle_deg", "deg", "Earth-relative flight-path angle above the local horizontal"),
    ("heading_deg", "deg", "Earth-relative heading, clockwise from north"),
    ("flight_path_angle_I_deg", "deg", "Inertial flight-path angle"),
    ("radial_velocity_m_s", "m/s", "Rate of change of the geocentric radius"),
    ("mach", "1", "Mach number of the air-relative speed"),
    ("q_Pa", "Pa", "Dynamic pressure"),
    ("alpha_deg", "deg", "Total angle of attack"),
    ("qalpha_Pa_deg", "Pa*deg", "Dynamic pressure times total angle of attack"),
    ("n_axial_g", "g", "Sensed acceleration along the vehicle axis"),
    ("n_normal_g", "g", "Sensed acceleration normal to the vehicle axis"),
    ("mass_kg", "kg", "Vehicle mass"),
    ("thrust_N", "N", "Delivered thrust"),
    ("drag_N", "N", "Aerodynamic force opposite the air-relative velocity"),
    ("pitch_deg", "deg", "Vehicle-axis elevation in the launch frame"),
    ("yaw_deg", "deg", "Vehicle-axis azimuth in the launch frame"),
    ("velocity_ng_m_s", "m/s", "Non-gravitational velocity (integral of |thrust + aero| / m)"),
    ("sma_m", "m", "Osculating semi-major axis"),
    ("ecc", "1", "Osculating eccentricity"),
    ("inc_deg", "deg", "Osculating inclination"),
    ("raan_deg", "deg", "Osculating right ascension of the ascending node: from the meridian of mission time 0, or in the epoch's inertial frame with mission.epoch_utc"),
    ("argp_deg", "deg", "Osculating argument of perigee"),
    ("perigee_alt_m", "m", "Osculating perigee altitude above the equatorial radius"),
    ("apogee_alt_m", "m", "Osculating apogee altitude above the equatorial radius"),
    ("density_kg_m3", "kg/m^3", "Air density"),
    ("pressure_Pa", "Pa", "Ambient pressure"),
    ("b_I_x", "1", "Vehicle axis in I, x"),
    ("b_I_y", "1", "Vehicle axis in I, y"),
    ("b_I_z", "1", "Vehicle axis in I, z"),
    ("heat_flux_W_m2", "W/m^2", "Free-molecular heat flux 1/2 rho V^3 (air-relative)"),
)

NAMES = tuple(c[0] for c in CHANNELS)
UNITS = {c[0]: c[1] for c in CHANNELS} | {"time_s": "s", "phase_index": "1"}
DESCRIPTIONS = {c[0]: c[2] for c in CHANNELS} | {
    "time_s": "Mission time since lift-off",
    "phase_index": "Index of the phase being flown",
}
