"""The camera of a trial scene, and where it projects a world point on the image.

meshcat's viewer looks through a perspective camera (vertical field of view 75°) whose
orbit controls always aim at the world origin, with the world's z axis up on screen. The
camera sits in meshcat's ``/Cameras/default/rotated`` frame, which is the world turned by
+90° about x (three.js is y-up): a world point ``(x, y, z)`` has coordinates
``(x, z, −y)`` there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rmp_pin.exceptions import ParameterError

#: Vertical field of view of meshcat's default camera [deg].
MESHCAT_FOV_DEG = 75.0

#: Default direction from the world origin to the camera: ahead-right and above.
DEFAULT_DIRECTION = (2.0, -1.8, 1.3)


@dataclass(frozen=True)
class SceneCamera:
    """A camera aimed at the world origin with the world's z axis up.

    Attributes:
        position_in_world_m: Camera position in the world [m]; not on the z axis.
        fov_deg: Vertical field of view [deg] (meshcat's default 75).
    """

    position_in_world_m: tuple[float, float, float] = DEFAULT_DIRECTION
    fov_deg: float = MESHCAT_FOV_DEG

    def __post_init__(self) -> None:
        position = np.asarray(self.position_in_world_m, dtype=float)
        if position.shape != (3,) or not np.all(np.isfinite(position)):
            raise ParameterError(
                "position_in_world_m",
                self.position_in_world_m,
                "three finite coordinates [m]",
                "SceneCamera",
            )
        if math.hypot(position[0], position[1]) < 1e-3:
            raise ParameterError(
                "position_in_world_m",
                self.position_in_world_m,
                "a point off the world's z axis (the camera looks at the origin with z up)",
                "SceneCamera",
            )
        if not (1.0 <= self.fov_deg <= 170.0):
            raise ParameterError("fov_deg", self.fov_deg, "1 <= value <= 170 deg", "SceneCamera")
        object.__setattr__(self, "position_in_world_m", tuple(float(x) for x in position))

    @classmethod
    def framing(
        cls,
        points_in_world_m: ArrayLike,
        *,
        direction: tuple[float, float, float] = DEFAULT_DIRECTION,
        fov_deg: float = MESHCAT_FOV_DEG,
        fill: float = 0.9,
        min_distance_m: float = 2.0,
    ) -> SceneCamera:
        """The nearest camera along ``direction`` from the origin that sees every point.

        A point ``p`` is seen under the angle ``atan(|p⊥| / (D − p·u))`` from the view
        axis ``u`` at distance ``D``; keeping it within ``fill`` of the half field of view
        gives ``D ≥ p·u + |p⊥| / (fill tan(fov/2))``. The vertical field of view is used
        for both image axes, so the points fit any image at least as wide as it is high.

        Args:
            points_in_world_m: Points to keep in view [m], shape ``(n, 3)``.
            direction: Direction from the origin to the camera (normalised here).
            fov_deg: Vertical field of view [deg].
            fill: Fraction of the half field of view the points may use, in (0, 1].
            min_distance_m: Nearest allowed camera distance [m].
        """
        if not (0.0 < fill <= 1.0):
            raise ParameterError("fill", fill, "0 < fill <= 1", "SceneCamera.framing")
        unit = np.asarray(direction, dtype=float)
        unit = unit / np.linalg.norm(unit)
        points = np.asarray(points_in_world_m, dtype=float).reshape(-1, 3)
        along = points @ unit
        across = np.linalg.norm(points - along[:, None] * unit, axis=1)
        tangent = fill * math.tan(math.radians(fov_deg) / 2.0)
        distance = max(min_distance_m, float(np.max(along + across / tangent, initial=0.0)))
        x, y, z = (float(c) for c in distance * unit)
        return cls((x, y, z), fov_deg)

    @property
    def position_in_viewer_m(self) -> list[float]:
        """Camera position in meshcat's y-up ``rotated`` camera frame [m]."""
        x, y, z = self.position_in_world_m
        return [x, z, -y]

    def pixel_of(
        self, point_in_world_m: ArrayLike, width_px: int, height_px: int
    ) -> NDArray[np.float64]:
        """Image coordinates ``(column, row)`` [px] of a world point, origin top left.

        Pinhole projection through the look-at frame: forward ``f = −c/|c|``, right
        ``r = f × z / |f × z|``, up ``u = r × f``; then
        ``column = W (1 + x / (d tan(fov/2) W/H)) / 2`` and
        ``row = H (1 − y / (d tan(fov/2))) / 2`` with ``x, y, d`` the point's
        coordinates along ``r, u, f``.

        Raises:
            ParameterError: If the point is not in front of the camera.
        """
        camera = np.asarray(self.position_in_world_m)
        forward = -camera / np.linalg.norm(camera)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        offset = np.asarray(point_in_world_m, dtype=float) - camera
        depth = float(offset @ forward)
        if depth <= 0.0:
            raise ParameterError(
                "point_in_world_m",
                point_in_world_m,
                "a point in front of the camera",
                "SceneCamera.pixel_of",
            )
        half_height = depth * math.tan(math.radians(self.fov_deg) / 2.0)
        x_ndc = float(offset @ right) / (half_height * width_px / height_px)
        y_ndc = float(offset @ up) / half_height
        return np.array([0.5 * width_px * (1.0 + x_ndc), 0.5 * height_px * (1.0 - y_ndc)])
