"""Named model/controller set-ups: what ``--model`` and ``--controller`` mean.

A *set-up* is the person's parameters, a controller and an MII detector that belong
together:

=========  ===========  ==========================================================
model      controller   meaning
=========  ===========  ==========================================================
rmp        vmc          RMP with the ankle/hip ICP + VMC controller (thesis ch. 4)
ip         vmc          IP (all masses at the hip) with the ankle strategy (§5.1)
ip-planar  any          the IP's set-up with the frontal ankle axis locked: the planar
                        (sagittal) IP of Langlois et al. 2009 (thesis Table 5.4); build
                        its model with ``Setup.rmp_model()``
any        pd           joint PD hold, no balance strategy: falls only, no MIIs
=========  ===========  ==========================================================

Other set-ups register themselves with :func:`register` (the QP controller does).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from rmp_pin.controller import Controller
from rmp_pin.exceptions import ParameterError
from rmp_pin.mii import MiiDetector
from rmp_pin.person.model import RmpModel
from rmp_pin.person.parameters import RmpParameters

MODEL_NAMES = ("rmp", "ip", "ip-planar")


@dataclass
class Setup:
    """Parameters, controller and detector of one simulated person.

    Attributes:
        model: Model name ("rmp", "ip", ...), stored in events and metadata.
        parameters: Physical parameters.
        controller: Balance controller.
        detector: MII detector, or ``None`` for no MII detection.
    """

    model: str
    parameters: RmpParameters
    controller: Controller
    detector: MiiDetector | None

    def rmp_model(self) -> RmpModel:
        """A new model of these parameters ("ip-planar": ankle roll welded)."""
        if self.model == "ip-planar":
            from rmp_pin.person.planar_rmp_model import PlanarRmpModel

            return PlanarRmpModel(self.parameters)
        return RmpModel(self.parameters)


SetupFactory = Callable[[str, RmpParameters], Setup]
_FACTORIES: dict[str, SetupFactory] = {}


def register(controller_name: str, factory: SetupFactory) -> None:
    """Make ``controller_name`` available to :func:`make_setup` and the CLI."""
    _FACTORIES[controller_name] = factory


def model_parameters(model: str, parameters: RmpParameters | None = None) -> RmpParameters:
    """The parameters of a named model: "rmp" as given; "ip", "ip-planar": masses at the hip."""
    if model not in MODEL_NAMES:
        raise ParameterError("model", model, f"one of {list(MODEL_NAMES)}", "make_setup")
    base = parameters or RmpParameters()
    return base.inverted_pendulum() if model in ("ip", "ip-planar") else base


def _pd_setup(model: str, parameters: RmpParameters) -> Setup:
    from controllers.joint_pd import JointPdController
    from rmp_pin.mii import FallDetector

    return Setup(model, parameters, JointPdController(), FallDetector(parameters))


register("pd", _pd_setup)


def controller_names() -> list[str]:
    """Registered controller names."""
    _load_builtin()
    return sorted(_FACTORIES)


def _load_builtin() -> None:
    # Controllers that live in their own modules register on import.
    import importlib

    for module in ("controllers.vmc.setups", "controllers.qp.setups"):
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as error:
            if error.name != module:
                raise


def make_setup(
    model: str = "rmp", controller: str = "vmc", parameters: RmpParameters | None = None
) -> Setup:
    """The set-up for a model name and a controller name.

    Args:
        model: "rmp", "ip" or "ip-planar".
        controller: A registered controller name ("vmc", "pd", "qp", ...).
        parameters: Base parameters (defaults: thesis §4.4); "ip" moves the masses to the hip.
    """
    _load_builtin()
    if controller not in _FACTORIES:
        raise ParameterError(
            "controller", controller, f"one of {sorted(_FACTORIES)}", "make_setup"
        )
    if model == "ip-planar":
        from controllers.frontal_ankle_lock import FrontalAnkleLock

        ip = _FACTORIES[controller]("ip", model_parameters(model, parameters))
        return Setup(model, ip.parameters, FrontalAnkleLock(ip.controller), ip.detector)
    return _FACTORIES[controller](model, model_parameters(model, parameters))
