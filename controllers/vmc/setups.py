"""The ``vmc`` set-ups: the thesis's ICP + VMC controllers with their MII detectors (§5.1, §5.5).

=====  =====================================  ==========================================
model  controller                             detector
=====  =====================================  ==========================================
rmp    :class:`~controllers.vmc.ankle_hip.        :class:`~rmp_pin.mii.StrategySwitchDetector`
       AnkleHipController`                    (MII when the lunge starts)
ip     :class:`~controllers.vmc.ankle_strategy.   :class:`~rmp_pin.mii.CapturePointExitDetector`
       AnkleStrategyController`               (MII when the ICP leaves; reset)
=====  =====================================  ==========================================

Importing this module registers ``"vmc"`` with :func:`controllers.registry.register`;
:func:`controllers.registry.make_setup` imports it.
"""

from __future__ import annotations

from controllers.registry import Setup, register
from controllers.vmc.ankle_hip import AnkleHipController
from controllers.vmc.ankle_strategy import AnkleStrategyController
from controllers.vmc.gains import CapturePointGains
from rmp_pin.exceptions import ParameterError
from rmp_pin.mii import CapturePointExitDetector, StrategySwitchDetector
from rmp_pin.person.parameters import RmpParameters


def vmc_setup(
    model: str, parameters: RmpParameters, *, capture_point_gains: CapturePointGains | None = None
) -> Setup:
    """The ``vmc`` set-up of ``model`` ("rmp" or "ip") with the given parameters.

    Args:
        model: "rmp" or "ip".
        parameters: The person's parameters (already those of ``model``).
        capture_point_gains: Eq. (4.1)'s gains; default thesis §4.4 (``Kp = 0.78``).
            :mod:`validation.thesis.tuning` varies ``kp`` through this.
    """
    if model == "rmp":
        return Setup(
            model,
            parameters,
            AnkleHipController(parameters, capture_point_gains),
            StrategySwitchDetector(parameters),
        )
    if model == "ip":
        return Setup(
            model,
            parameters,
            AnkleStrategyController(parameters, capture_point_gains),
            CapturePointExitDetector(parameters),
        )
    raise ParameterError("model", model, "'rmp' or 'ip'", "vmc_setup")


register("vmc", vmc_setup)
