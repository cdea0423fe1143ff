"""rmp-pin: Motion Induced Interruption prediction with a Reaction Mass Pendulum on Pinocchio.

The core package: model, deck motion, dynamics, simulation loop, capture point and MII
events. It never imports :mod:`controllers` or :mod:`validation`.
"""

from rmp_pin.exceptions import (
    InputDataError,
    ModelError,
    ParameterError,
    RmpPinError,
    SimulationError,
)
from rmp_pin.motion.deck_motion import DeckMotion, DeckState, DeckTrajectory
from rmp_pin.motion.recorded_ship_motion import RecordedShipMotion, write_ship_motion_csv
from rmp_pin.motion.sea_state_ship_motion import SeaStateShipMotion
from rmp_pin.motion.ship_motion import (
    DOF_NAMES,
    QuadraticShipMotion,
    RegularWaveShipMotion,
    ShipDisplacements,
    ShipMotion,
    still_ship,
)
from rmp_pin.seakeeping.hull_parameters import HullParameters
from rmp_pin.seakeeping.sea_state import SeaState
from rmp_pin.seakeeping.ship_response import ShipResponse
from rmp_pin.seakeeping.wave_spectrum import (
    Cos2sSpreading,
    JonswapSpectrum,
    PiersonMoskowitzSpectrum,
    WaveSpectrum,
)

__version__ = "0.1.0"

__all__ = [
    "DOF_NAMES",
    "Cos2sSpreading",
    "DeckMotion",
    "DeckState",
    "DeckTrajectory",
    "HullParameters",
    "InputDataError",
    "JonswapSpectrum",
    "ModelError",
    "ParameterError",
    "PiersonMoskowitzSpectrum",
    "QuadraticShipMotion",
    "RecordedShipMotion",
    "RegularWaveShipMotion",
    "RmpPinError",
    "SeaState",
    "SeaStateShipMotion",
    "ShipDisplacements",
    "ShipMotion",
    "ShipResponse",
    "SimulationError",
    "WaveSpectrum",
    "__version__",
    "still_ship",
    "write_ship_motion_csv",
]
