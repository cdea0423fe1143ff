"""A meshcat scene of a trial: the RMP on its deck, moving with the ship, frame by frame.

The scene is a list of meshcat commands (lowered to msgpack-able dicts) and a set of
animation tracks; :mod:`validation.render.meshcat_html` writes both into an offline HTML file.
No meshcat server is started: the commands are built with :mod:`meshcat.commands` and
:mod:`meshcat.geometry` and lowered directly.

Scene tree (meshcat paths):

* ``/rmp/deck`` — the foot frame, animated with the trial's deck pose in the world
  (``deck_x_m`` … ``deck_qw``), the world shifted so that its origin is the foot's mean
  position over the trial (where meshcat's camera aims). Everything else is its child, in
  foot-frame coordinates:
* ``/rmp/deck/plate`` — the deck plate, a square of ``SceneStyle.deck_size_m`` in the
  URDF's "deck" colour (unlit, so it renders in exactly that colour);
* ``/rmp/deck/support`` — the support rectangle, the URDF's visual on link ``foot``; its
  colour turns to ``SceneStyle.mii_colour`` for ``mii_flash_s`` after each MII;
* ``/rmp/deck/leg`` — the URDF's leg cylinder, stretched from the ankle to the hip;
* ``/rmp/deck/mass_x`` … ``mass_z_mirror`` — the URDF's six point-mass spheres;
* ``/rmp/deck/ellipsoid`` — translucent ellipsoid through the six masses (trunk frame,
  semi-axes the three hip-to-mass distances);
* ``/rmp/deck/com``, ``/rmp/deck/cop``, ``/rmp/deck/icp`` — markers of the centre of
  mass, centre of pressure and capture point (the last two on the sole plane).

The person's link poses come from Pinocchio's forward kinematics of
:class:`~rmp_pin.person.model.RmpModel` with the deck at the identity (so in the foot frame),
and the URDF's visual geometry is turned into meshcat geometry by Pinocchio's
``meshcat_visualizer.loadPrimitive``. Each frame shows the recorded row nearest in time
(:class:`~validation.render.frame_span.FrameSpan`). A missing COP or ICP (NaN) keeps the marker
at its last defined place.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from typing import Any

import meshcat.geometry as mg
import numpy as np
import pandas as pd
import pinocchio as pin
from meshcat.commands import SetObject, SetProperty, SetTransform
from meshcat.path import Path as MeshcatPath
from numpy.typing import NDArray
from pinocchio.visualize.meshcat_visualizer import loadPrimitive
from scipy.spatial.transform import Rotation

from rmp_pin.exceptions import InputDataError, ParameterError
from rmp_pin.person.model import NQ_DECK, RmpModel
from rmp_pin.person.parameters import RmpParameters
from rmp_pin.person.urdf import generate_urdf
from rmp_pin.schema import DECK_POSE_COLUMNS, Q_COLUMNS
from rmp_pin.trial import Trial
from validation.render.frame_span import FrameSpan
from validation.render.scene_camera import SceneCamera

ROOT = "/rmp"
DECK = "/rmp/deck"

#: Height of the COP and ICP markers above the sole plane, so they show on the plate [m].
_COP_LIFT_M = 0.003
_ICP_LIFT_M = 0.006
_PLATE_THICKNESS_M = 0.04
_MASS_RADIUS_M = 0.05  # the URDF's mass spheres (for framing only)
_MIN_SCALE = 1e-3  # an ellipsoid semi-axis of 0 would make a singular matrix

#: three.js interpolation modes (``THREE.InterpolateDiscrete``, ``THREE.InterpolateLinear``).
INTERPOLATE_DISCRETE = 2300
INTERPOLATE_LINEAR = 2301


def _hex(rgb: tuple[float, float, float]) -> int:
    r, g, b = (round(255 * min(max(c, 0.0), 1.0)) for c in rgb)
    return (r << 16) | (g << 8) | b


def _colour(value: tuple[float, ...], name: str) -> tuple[float, float, float]:
    rgb = tuple(float(c) for c in value)
    if len(rgb) != 3 or not all(0.0 <= c <= 1.0 for c in rgb):
        raise ParameterError(name, value, "three components in [0, 1]", "SceneStyle")
    return rgb


@dataclass(frozen=True)
class SceneStyle:
    """How a trial scene looks.

    Attributes:
        deck_size_m: Side of the square deck plate around the foot [m].
        marker_radius_m: Radius of the COM, COP and ICP markers [m].
        mii_flash_s: How long the support rectangle shows the MII colour after an MII [s].
        mii_colour: RGB in [0, 1] of the support rectangle during an MII flash.
        com_colour: RGB of the COM marker.
        cop_colour: RGB of the COP marker.
        icp_colour: RGB of the capture-point marker.
        ellipsoid_opacity: Opacity of the ellipsoid through the masses, in (0, 1].
        camera: The camera; ``None`` (default) frames the person over the whole span,
            along :data:`~validation.render.scene_camera.DEFAULT_DIRECTION`
            (:meth:`SceneCamera.framing` of the sole and the top of the upper mass at
            every frame).
    """

    deck_size_m: float = 3.0
    marker_radius_m: float = 0.035
    mii_flash_s: float = 1.0
    mii_colour: tuple[float, float, float] = (0.90, 0.10, 0.10)
    com_colour: tuple[float, float, float] = (0.95, 0.85, 0.10)
    cop_colour: tuple[float, float, float] = (0.10, 0.35, 0.95)
    icp_colour: tuple[float, float, float] = (0.85, 0.10, 0.85)
    ellipsoid_opacity: float = 0.25
    camera: SceneCamera | None = None

    def __post_init__(self) -> None:
        if not (0.1 <= self.deck_size_m <= 50.0):
            raise ParameterError(
                "deck_size_m", self.deck_size_m, "0.1 <= value <= 50 m", "SceneStyle"
            )
        if not (0.001 <= self.marker_radius_m <= 0.5):
            raise ParameterError(
                "marker_radius_m", self.marker_radius_m, "0.001 <= value <= 0.5 m", "SceneStyle"
            )
        if not (0.0 < self.mii_flash_s <= 60.0):
            raise ParameterError(
                "mii_flash_s", self.mii_flash_s, "0 < value <= 60 s", "SceneStyle"
            )
        if not (0.0 < self.ellipsoid_opacity <= 1.0):
            raise ParameterError(
                "ellipsoid_opacity", self.ellipsoid_opacity, "0 < value <= 1", "SceneStyle"
            )
        for name in ("mii_colour", "com_colour", "cop_colour", "icp_colour"):
            object.__setattr__(self, name, _colour(getattr(self, name), name))


@dataclass(frozen=True)
class Track:
    """One animated property of one scene node (a three.js keyframe track).

    Attributes:
        path: meshcat path of the animated node (``…/<object>`` for the mesh itself).
        property: Animated property: "position", "quaternion", "scale" or
            "material.color".
        jstype: three.js track type: "vector3", "quaternion" or "color".
        frames: Key times in frames (frame ``k`` is trial time ``start_s + k / fps``),
            shape ``(keys,)``; stored as float32.
        values: Key values, shape ``(keys, width)``, stored as float32; quaternions are
            ``(x, y, z, w)``.
        interpolation: :data:`INTERPOLATE_LINEAR` or :data:`INTERPOLATE_DISCRETE`.
    """

    path: str
    property: str
    jstype: str
    frames: NDArray[np.floating[Any]]
    values: NDArray[np.floating[Any]]
    interpolation: int = INTERPOLATE_LINEAR

    def __post_init__(self) -> None:
        frames = np.asarray(self.frames, dtype=np.float32)
        values = np.asarray(self.values, dtype=np.float32)
        if values.ndim != 2 or values.shape[0] != frames.shape[0] or frames.ndim != 1:
            raise ParameterError(
                "values",
                values.shape,
                f"shape (keys, width) with keys = {frames.shape[0]}",
                f"Track({self.path}.{self.property})",
            )
        if frames.size and np.any(np.diff(frames) <= 0):
            raise ParameterError(
                "frames",
                "not increasing",
                "strictly increasing key times",
                f"Track({self.path}.{self.property})",
            )
        if not np.all(np.isfinite(values)):
            raise ParameterError(
                "values", "non-finite", "finite key values", f"Track({self.path}.{self.property})"
            )
        object.__setattr__(self, "frames", frames)
        object.__setattr__(self, "values", values)


@dataclass(frozen=True)
class Caption:
    """What the caption over the scene shows: time, strategy and MII count.

    Attributes:
        title: First line (trial model and file).
        strategy_names: Strategy names, indexed by ``strategy_codes``.
        strategy_codes: Strategy of each frame, index into ``strategy_names``.
        mii_times_s: Trial times of the MIIs [s] (all of the trial's, in order).
        fall_times_s: Trial times of the falls [s].
        mii_flash_s: Duration of the MII highlight [s].
    """

    title: str
    strategy_names: tuple[str, ...]
    strategy_codes: NDArray[np.int64]
    mii_times_s: tuple[float, ...]
    fall_times_s: tuple[float, ...]
    mii_flash_s: float


@dataclass(frozen=True)
class Scene:
    """A trial as meshcat commands plus animation tracks.

    Attributes:
        span: The frames (time span and frame rate).
        commands: Static meshcat commands (set_object, set_transform, set_property),
            lowered to dicts, in the order they are to be applied.
        tracks: The animation tracks, all in clip time measured in frames.
        caption: The caption data.
        style: The style the scene was built with.
        camera: The camera the scene is seen through.
    """

    span: FrameSpan
    commands: tuple[dict[str, Any], ...]
    tracks: tuple[Track, ...]
    caption: Caption
    style: SceneStyle
    camera: SceneCamera

    @classmethod
    def from_trial(
        cls,
        trial: Trial,
        span: FrameSpan | None = None,
        style: SceneStyle | None = None,
        *,
        parameters: RmpParameters | None = None,
        title: str = "",
    ) -> Scene:
        """Build the scene of ``trial`` over ``span``.

        Args:
            trial: The trial (time series with the schema of :mod:`rmp_pin.trial`).
            span: Frames to build; default the whole trial at 30 frames/s.
            style: Look of the scene; default :class:`SceneStyle()`.
            parameters: Model parameters; default those in the trial's metadata
                (``metadata["parameters"]``) if they are complete, else the thesis's.
            title: Caption's first line; default the trial's model name.
        """
        span = span or FrameSpan.of_trial(trial)
        style = style or SceneStyle()
        parameters = parameters or parameters_of(trial)
        ts = trial.timeseries
        rows = span.row_indices(ts["time_s"].to_numpy(float))
        frames = np.arange(span.frame_count, dtype=np.float32)
        rmp = RmpModel(parameters)
        urdf = generate_urdf(parameters)
        geometry_model = pin.buildGeomFromUrdfString(rmp.model, urdf, pin.GeometryType.VISUAL)

        tracks: list[Track] = [
            _deck_pose_track(ts, rows, frames, "position"),
            _deck_pose_track(ts, rows, frames, "quaternion"),
        ]
        camera = style.camera or _framing_camera(tracks[0].values, tracks[1].values, parameters)
        commands: list[dict[str, Any]] = _viewer_setup(camera)
        commands += _deck_plate(style, _urdf_colours(urdf)["deck"])
        person = _PersonKinematics(rmp, geometry_model, ts, rows)
        support_path = ""
        for geometry in geometry_model.geometryObjects:
            name = geometry.name.rsplit("_", 1)[0]
            mesh = loadPrimitive(geometry)
            path = f"{DECK}/{'support' if name == 'foot' else 'leg' if name == 'hip' else name}"
            commands.append(_set_object(path, mesh, _material(geometry), name))
            if geometry.parentJoint == rmp.model.getJointId("deck"):
                support_path = path
                commands.append(
                    SetTransform(
                        geometry.placement.homogeneous, MeshcatPath(tuple(path[1:].split("/")))
                    ).lower()
                )
            elif isinstance(mesh, mg.Cylinder):
                tracks += person.leg_tracks(path, frames, 2.0 * geometry.geometry.halfLength)
            else:
                tracks.append(
                    Track(path, "position", "vector3", frames, person.geometry_positions(geometry))
                )
        tracks += person.ellipsoid_tracks(f"{DECK}/ellipsoid", frames)
        commands.append(
            _set_object(
                f"{DECK}/ellipsoid",
                mg.Sphere(1.0),
                mg.MeshPhongMaterial(
                    color=_hex(_urdf_colours(urdf)["mass"]),
                    opacity=style.ellipsoid_opacity,
                    transparent=True,
                ),
                "ellipsoid",
            )
        )
        tracks += _marker_tracks(ts, rows, frames, style, commands)
        if support_path:
            tracks.append(
                _flash_track(
                    f"{support_path}/<object>", span, trial, _urdf_colours(urdf)["support"], style
                )
            )
        return cls(
            span,
            tuple(commands),
            tuple(tracks),
            _caption(trial, rows, style, title),
            style,
            camera,
        )

    def track(self, path: str, property: str) -> Track:
        """The track animating ``property`` of the node at ``path``.

        Raises:
            ParameterError: If the scene has no such track.
        """
        for track in self.tracks:
            if track.path == path and track.property == property:
                return track
        raise ParameterError(
            "path",
            f"{path}.{property}",
            "one of " + ", ".join(f"{t.path}.{t.property}" for t in self.tracks),
            "Scene.track",
        )

    def animation_command(self, *, play: bool = True) -> dict[str, Any]:
        """The ``set_animation`` command of the tracks, one clip per animated node.

        Keys are packed as float32 arrays (msgpack extension 0x17, which the viewer
        decodes into ``Float32Array``): 4 bytes per number.
        """
        by_path: dict[str, list[Track]] = {}
        for track in self.tracks:
            by_path.setdefault(track.path, []).append(track)
        animations = [
            {
                "path": path,
                "clip": {
                    "fps": float(self.span.fps),
                    "name": "default",
                    "tracks": [
                        {
                            "name": f".{t.property}",
                            "type": t.jstype,
                            "times": _float32_ext(t.frames),
                            "values": _float32_ext(t.values.ravel()),
                            "interpolation": t.interpolation,
                        }
                        for t in tracks
                    ],
                },
            }
            for path, tracks in by_path.items()
        ]
        return {
            "type": "set_animation",
            "path": "",
            "animations": animations,
            "options": {"play": play, "repetitions": 1},
        }


def parameters_of(trial: Trial) -> RmpParameters:
    """The trial's model parameters (``metadata["parameters"]``), or the thesis's if absent.

    Raises:
        ParameterError: If the stored parameters are not valid.
    """
    stored = trial.metadata.get("parameters")
    if not isinstance(stored, dict):
        return RmpParameters()
    return RmpParameters.from_dict(stored)


def _float32_ext(array: NDArray[Any]) -> Any:
    import umsgpack

    return umsgpack.Ext(0x17, np.ascontiguousarray(array, dtype="<f4").tobytes())


def _meshcat_path(path: str) -> MeshcatPath:
    return MeshcatPath(tuple(path.strip("/").split("/")))


def _set_object(
    path: str, geometry: mg.Geometry, material: mg.Material, name: str
) -> dict[str, Any]:
    # Fixed uuids make the HTML of a trial reproducible byte for byte.
    geometry.uuid = f"rmp-{name}-geometry"
    material.uuid = f"rmp-{name}-material"
    mesh = mg.Mesh(geometry, material)
    mesh.uuid = f"rmp-{name}-mesh"
    return SetObject(mesh, path=_meshcat_path(path)).lower()


def _material(geometry: pin.GeometryObject) -> mg.Material:
    rgba = np.asarray(geometry.meshColor, dtype=float)
    return mg.MeshLambertMaterial(color=_hex(tuple(rgba[:3])), opacity=float(rgba[3]))


def _urdf_colours(urdf: str) -> dict[str, tuple[float, float, float]]:
    """The URDF's named materials' RGB colours."""
    colours = {}
    for material in ElementTree.fromstring(urdf).iter("material"):
        colour = material.find("color")
        if colour is not None:
            rgba = [float(x) for x in colour.attrib["rgba"].split()]
            colours[material.attrib["name"]] = (rgba[0], rgba[1], rgba[2])
    return colours


def _framing_camera(
    deck_position: NDArray[np.float32],
    deck_quaternion: NDArray[np.float32],
    parameters: RmpParameters,
) -> SceneCamera:
    """Camera that keeps the sole and the top of the upper mass in view at every frame."""
    top_m = parameters.com_height_m + parameters.mass_distance_vertical_m + 2 * _MASS_RADIUS_M
    rotation = Rotation.from_quat(np.asarray(deck_quaternion, dtype=float))
    position = np.asarray(deck_position, dtype=float)
    head = position + rotation.apply([0.0, 0.0, top_m])
    return SceneCamera.framing(np.vstack([position, head]))


def _viewer_setup(camera: SceneCamera) -> list[dict[str, Any]]:
    return [
        SetProperty("visible", False, _meshcat_path("/Grid")).lower(),
        SetProperty("visible", False, _meshcat_path("/Axes")).lower(),
        SetProperty(
            "position",
            camera.position_in_viewer_m,
            _meshcat_path("/Cameras/default/rotated/<object>"),
        ).lower(),
    ]


def _deck_plate(style: SceneStyle, colour: tuple[float, float, float]) -> list[dict[str, Any]]:
    size = style.deck_size_m
    plate = mg.Box([size, size, _PLATE_THICKNESS_M])
    # Unlit: the plate renders in exactly the URDF's deck colour, whatever the lighting.
    command = _set_object(
        f"{DECK}/plate", plate, mg.MeshBasicMaterial(color=_hex(colour)), "plate"
    )
    below_sole = np.eye(4)
    below_sole[2, 3] = -0.5 * _PLATE_THICKNESS_M - 0.001  # top 1 mm under the support box
    return [command, SetTransform(below_sole, _meshcat_path(f"{DECK}/plate")).lower()]


def scene_origin_in_world_m(timeseries: pd.DataFrame) -> NDArray[np.float64]:
    """Where the scene's origin lies in the world: the foot's mean position [m].

    meshcat's camera always aims at the origin, and a deck point metres from the ship's
    reference point would otherwise put the person small and off-centre; the scene's
    world is the world shifted by this point.
    """
    return timeseries.loc[:, list(DECK_POSE_COLUMNS[:3])].to_numpy(float).mean(axis=0)


def _deck_pose_track(
    ts: pd.DataFrame, rows: NDArray[np.intp], frames: NDArray[np.float32], property: str
) -> Track:
    if property == "position":
        position = ts.loc[:, list(DECK_POSE_COLUMNS[:3])].to_numpy(float)
        origin = scene_origin_in_world_m(ts)
        return Track(DECK, "position", "vector3", frames, (position - origin)[rows])
    quaternion = ts.loc[:, list(DECK_POSE_COLUMNS[3:])].to_numpy(float)[rows]
    return Track(DECK, "quaternion", "quaternion", frames, _normalised(quaternion, "deck_q"))


def _normalised(quaternion: NDArray[np.float64], column: str) -> NDArray[np.float64]:
    norm = np.linalg.norm(quaternion, axis=1, keepdims=True)
    bad = np.flatnonzero(~(norm[:, 0] > 1e-9))
    if bad.size:
        raise InputDataError(
            "<trial timeseries>", "quaternion of zero norm or NaN", row=int(bad[0]), column=column
        )
    return quaternion / norm


def _filled(ts: pd.DataFrame, columns: list[str], rows: NDArray[np.intp]) -> NDArray[np.float64]:
    """Columns at ``rows``, a NaN replaced by the last defined value before it (else 0)."""
    return ts.loc[:, columns].ffill().fillna(0.0).to_numpy(float)[rows]


def _marker_tracks(
    ts: pd.DataFrame,
    rows: NDArray[np.intp],
    frames: NDArray[np.float32],
    style: SceneStyle,
    commands: list[dict[str, Any]],
) -> list[Track]:
    r = style.marker_radius_m
    com = _filled(ts, ["com_x_m", "com_y_m", "com_z_m"], rows)
    cop = np.column_stack(
        [_filled(ts, ["cop_x_m", "cop_y_m"], rows), np.full(len(rows), _COP_LIFT_M)]
    )
    icp = np.column_stack(
        [_filled(ts, ["icp_x_m", "icp_y_m"], rows), np.full(len(rows), _ICP_LIFT_M)]
    )
    disc = np.array([[1.0, 0, 0, 0], [0, 0, -1.0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]])
    flat_disc = type("FlatDisc", (mg.Cylinder,), {"intrinsic_transform": lambda self: disc})
    markers = (
        ("com", mg.Sphere(r), style.com_colour, com),
        ("cop", flat_disc(0.002, r), style.cop_colour, cop),
        ("icp", flat_disc(0.002, r), style.icp_colour, icp),
    )
    tracks = []
    for name, geometry, colour, position in markers:
        path = f"{DECK}/{name}"
        commands.append(
            _set_object(path, geometry, mg.MeshLambertMaterial(color=_hex(colour)), name)
        )
        tracks.append(Track(path, "position", "vector3", frames, position))
    return tracks


def _flash_track(
    path: str, span: FrameSpan, trial: Trial, colour: tuple[float, float, float], style: SceneStyle
) -> Track:
    """Discrete colour keys: ``colour``, and ``mii_colour`` for ``mii_flash_s`` per MII."""
    intervals: list[list[float]] = []
    for start in np.sort(trial.mii_times_s):
        end = start + style.mii_flash_s
        if intervals and start <= intervals[-1][1]:
            intervals[-1][1] = max(intervals[-1][1], end)
        else:
            intervals.append([float(start), float(end)])
    keys = [(0.0, colour)]
    last_frame = span.frame_count - 1
    for start, end in intervals:
        first, after = (start - span.start_s) * span.fps, (end - span.start_s) * span.fps
        if after <= 0.0 or first > last_frame:
            continue
        if first <= 0.0:
            keys[0] = (0.0, style.mii_colour)
        else:
            keys.append((first, style.mii_colour))
        if after <= last_frame:
            keys.append((after, colour))
    if keys[-1][0] < last_frame:  # every clip as long as the span: one duration to seek in
        keys.append((float(last_frame), keys[-1][1]))
    return Track(
        path,
        "material.color",
        "color",
        np.array([k[0] for k in keys]),
        np.array([k[1] for k in keys]),
        INTERPOLATE_DISCRETE,
    )


def _caption(trial: Trial, rows: NDArray[np.intp], style: SceneStyle, title: str) -> Caption:
    strategy = trial.timeseries["strategy"].astype("string").fillna("").to_numpy(str)[rows]
    names, codes = np.unique(strategy, return_inverse=True)
    kinds = trial.events["kind"].astype(str).to_numpy()
    times = trial.events["time_s"].to_numpy(float)
    return Caption(
        title=title or str(trial.metadata.get("model", "rmp")),
        strategy_names=tuple(str(n) for n in names),
        strategy_codes=codes.astype(np.int64),
        mii_times_s=tuple(float(t) for t in np.sort(times[kinds == "mii"])),
        fall_times_s=tuple(float(t) for t in np.sort(times[kinds == "fall"])),
        mii_flash_s=style.mii_flash_s,
    )


class _PersonKinematics:
    """Foot-frame placements of the person's frames and geometries at the frames' rows."""

    def __init__(
        self,
        rmp: RmpModel,
        geometry_model: pin.GeometryModel,
        ts: pd.DataFrame,
        rows: NDArray[np.intp],
    ) -> None:
        self.model = rmp.model
        self.geometry_model = geometry_model
        self.rows = rows
        self.q_person = ts.loc[:, list(Q_COLUMNS)].to_numpy(float)
        bad = np.argwhere(~np.isfinite(self.q_person[np.unique(rows)]))
        if bad.size:
            raise InputDataError(
                "<trial timeseries>",
                "non-finite configuration",
                row=int(np.unique(rows)[bad[0, 0]]),
                column=Q_COLUMNS[bad[0, 1]],
            )
        self.frame_ids = {name: self.model.getFrameId(name) for name in ("shank", "hip", "trunk")}
        self._placements: dict[str, NDArray[np.float64]] = {}
        self._compute()

    def _compute(self) -> None:
        unique_rows, inverse = np.unique(self.rows, return_inverse=True)
        data = self.model.createData()
        geometry_data = pin.GeometryData(self.geometry_model)
        q = pin.neutral(self.model)
        n = len(unique_rows)
        frames = {name: np.empty((n, 4, 4)) for name in self.frame_ids}
        geometries = {g.name: np.empty((n, 3)) for g in self.geometry_model.geometryObjects}
        for i, row in enumerate(unique_rows):
            q[NQ_DECK:] = self.q_person[row]
            pin.framesForwardKinematics(self.model, data, q)
            pin.updateGeometryPlacements(self.model, data, self.geometry_model, geometry_data)
            for name, frame_id in self.frame_ids.items():
                frames[name][i] = data.oMf[frame_id].homogeneous
            for k, geometry in enumerate(self.geometry_model.geometryObjects):
                geometries[geometry.name][i] = geometry_data.oMg[k].translation
        for name, value in {**frames, **geometries}.items():
            self._placements[name] = value[inverse]

    def geometry_positions(self, geometry: pin.GeometryObject) -> NDArray[np.float64]:
        """Foot-frame position of a geometry at each frame [m], shape ``(frames, 3)``."""
        return self._placements[geometry.name]

    def leg_tracks(self, path: str, frames: NDArray[np.float32], length_m: float) -> list[Track]:
        """The leg cylinder from the ankle (frame ``shank``) to the hip (frame ``hip``)."""
        ankle, hip = self._placements["shank"], self._placements["hip"]
        ankle_to_hip = hip[:, :3, 3] - ankle[:, :3, 3]
        scale = np.ones((len(frames), 3))
        scale[:, 2] = np.maximum(np.linalg.norm(ankle_to_hip, axis=1) / length_m, _MIN_SCALE)
        return [
            Track(path, "position", "vector3", frames, ankle[:, :3, 3] + 0.5 * ankle_to_hip),
            Track(path, "quaternion", "quaternion", frames, _quaternions(ankle[:, :3, :3])),
            Track(path, "scale", "vector3", frames, scale),
        ]

    def ellipsoid_tracks(self, path: str, frames: NDArray[np.float32]) -> list[Track]:
        """Unit sphere in the trunk frame scaled by the three hip-to-mass distances."""
        trunk = self._placements["trunk"]
        distances = np.abs(self.q_person[self.rows][:, 7:10])
        return [
            Track(path, "position", "vector3", frames, trunk[:, :3, 3]),
            Track(path, "quaternion", "quaternion", frames, _quaternions(trunk[:, :3, :3])),
            Track(path, "scale", "vector3", frames, np.maximum(distances, _MIN_SCALE)),
        ]


def _quaternions(rotations: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(x, y, z, w)`` of each rotation matrix, as three.js orders them."""
    return np.array([pin.Quaternion(r).coeffs() for r in rotations])
