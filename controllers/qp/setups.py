"""The ``qp`` set-ups: the QP balance controller with the same MII detectors as ``vmc``.

=====  ============================================  =======================================
model  controller                                    detector
=====  ============================================  =======================================
rmp    :class:`~controllers.qp.qp_controller.        :class:`~rmp_pin.mii.StrategySwitchDetector`
       QpBalanceController` (ankle/hip)              (MII when the QP starts using the hip)
ip     ``QpBalanceController(use_hip=False)``        :class:`~rmp_pin.mii.CapturePointExitDetector`
       (ankle only, hip torque 0)                    (MII when the ICP leaves; reset)
=====  ============================================  =======================================

Importing this module registers ``"qp"`` with :func:`controllers.registry.register`;
:func:`controllers.registry.make_setup` imports it.
"""

from __future__ import annotations

from controllers.qp.qp_controller import QpBalanceController
from controllers.registry import Setup, register
from rmp_pin.exceptions import ParameterError
from rmp_pin.mii import CapturePointExitDetector, StrategySwitchDetector
from rmp_pin.person.parameters import RmpParameters


def qp_setup(model: str, parameters: RmpParameters) -> Setup:
    """The ``qp`` set-up of ``model`` ("rmp" or "ip") with the given parameters."""
    if model == "rmp":
        return Setup(
            model, parameters, QpBalanceController(parameters), StrategySwitchDetector(parameters)
        )
    if model == "ip":
        return Setup(
            model,
            parameters,
            QpBalanceController(parameters, use_hip=False),
            CapturePointExitDetector(parameters),
        )
    raise ParameterError("model", model, "'rmp' or 'ip'", "qp_setup")


register("qp", qp_setup)
