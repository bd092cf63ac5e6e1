"""A finding of the diagnosis: which effect, its parameters, where, how much it explains, and
the plain words a student reads (``EXPLAIN``, ``explain``)."""
from __future__ import annotations

from dataclasses import dataclass, field

EXPLAIN = {
    "unsupported_sleeper": "the model left out a gap under sleeper {sleeper}: it hangs from the rail and the rail "
                           "deflects more as each axle rolls over it",
    "soft_spot": "the model left out soft ballast and subgrade under sleepers {from_sleeper} to {to_sleeper} "
                 "(stiffness {stiffness_factor} times the believed one)",
    "pad_stiffness": "the model's rail pads are {factor} times too {word}",
    "speed_change": "the train did not run at one speed: it went from {v_start_kmh} to {v_end_kmh} km/h "
                    "({acceleration_ms2} m/s^2) while passing the sensors",
    "wheel_flat": "the model left out a flat of {depth_mm} mm on wheel {wheel}, which strikes the rail once per "
                  "revolution",
    "rail_corrugation": "the model left out rail corrugation of wavelength {wavelength_m} m and amplitude "
                        "{amplitude_mm} mm",
    "sensor_clipping": "the sensor {channel} saturates at {limit}: those samples are left out; this is a sensor "
                       "fault, not track physics",
    "vehicle_mismatch": "the vehicle is not the believed one: {detail}",
    "sensor_gain": "the sensor {channel} reads {gain} times the deflection the other sensors and the model imply "
                   "(its gain or calibration is off); this is a sensor fault, not track physics",
}


@dataclass(frozen=True)
class Finding:
    effect: str
    parameters: dict
    where: dict
    rms_reduction: float
    evidence: str
    explanation: str
    intervals: dict = field(default_factory=dict)
    delta_bic: float | None = None

    def to_dict(self) -> dict:
        return {"effect": self.effect, "parameters": self.parameters, "where": self.where,
                "rms_reduction": round(float(self.rms_reduction), 4), "evidence": self.evidence,
                "explanation": self.explanation, "intervals": self.intervals,
                "delta_bic": None if self.delta_bic is None else round(float(self.delta_bic), 1)}


def explain(effect, params) -> str:
    """The plain-word sentence of ``EXPLAIN`` for a finding's effect and parameters."""
    p = dict(params)
    if effect == "pad_stiffness":
        f = p["factor"]
        p = {"factor": round(f if f >= 1 else 1 / f, 2), "word": "soft" if f >= 1 else "stiff"}
    try:
        return EXPLAIN[effect].format(**p)
    except (KeyError, IndexError):
        return effect
