"""Shared by the validation modules and the benchmark: the passage over the middle third.

Every seed check runs the vehicle over the track "from the first wheel entering to the
last wheel leaving the middle third" of the modelled rail: far enough from both ends
that the track ends do not show, and long enough that every wheel passes the sensors in
the middle.  The run starts from the static equilibrium with the first axle at L / 3.
"""
from __future__ import annotations

from railedu.contact import Contact
from railedu.motion import Motion, time_to_travel_s
from railedu.scenario import Scenario, Sensor, SolverSettings
from railedu.vehicle import vehicle_model


def middle_third_scenario(track, vehicle, speed_kmh: float = 100.0, sensors=(), dt_s: float = 1e-4,
                          contact: Contact | None = None, name: str = "middle third") -> Scenario:
    """Scenario of one passage at constant speed over the middle third of ``track``.

    The first axle starts at x = L / 3 [m]; the run ends when the last axle reaches
    x = 2 L / 3, i.e. after the first axle has travelled L / 3 + l_v (l_v the distance
    from the first to the last axle).
    """
    L = track.length_m
    l_v = vehicle_model(vehicle).length_m
    motion = Motion(speed_kmh=speed_kmh, start_x_m=L / 3)
    t_end = time_to_travel_s(motion, L / 3 + l_v)
    return Scenario(track=track, vehicle=vehicle, motion=motion,
                    contact=contact if contact is not None else Contact(law="hertz"),
                    sensors=tuple(sensors), solver=SolverSettings(dt_s=dt_s, t_end_s=t_end), name=name)


def sensor(quantity: str, x_m: float) -> Sensor:
    return Sensor(quantity, float(x_m))
