"""An inertial sensor mounted rotated relative to the hull (``sensor_rotation_deg``).

The log of a rotated sensor (:func:`simulated_imu_log` with ``sensor_rotation_deg``) read
with its mounting gives the deck motion of the same sensor mounted aligned; read without
it, it does not (negative control); and the gravity check sees through a mounting.
"""

from __future__ import annotations

import numpy as np
import pytest

from rmp_pin.exceptions import InputDataError, ParameterError
from rmp_pin.motion.imu_ship_motion import (
    ImuDeckMotion,
    ImuNoise,
    ImuShipMotion,
    mounting_rotation,
    simulated_imu_log,
)
from rmp_pin.motion.read_record import read_record
from rmp_pin.presets import LAB_DECK_POINT_IN_SHIP_M, default_sea_ship_motion

SENSOR_POINT_M = (12.0, -3.0, 6.0)
NO_NOISE = ImuNoise(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
MOUNT_DEG = (4.0, -7.0, 35.0)
"""A sensor turned 35° about the vertical, and tilted: its axes in the ship's."""
TIMES = np.arange(10.0, 110.0, 0.05)  # the filter's ends left out


@pytest.fixture(scope="module")
def sea():
    return default_sea_ship_motion(duration_s=120.0, seed=2012)


def _deck(imu: ImuShipMotion) -> np.ndarray:
    trajectory = ImuDeckMotion.from_stance_deg(imu, 90.0, LAB_DECK_POINT_IN_SHIP_M).sample(TIMES)
    return np.hstack(
        [
            trajectory.rotation_foot_to_world.reshape(len(TIMES), 9),
            trajectory.velocity_foot_local[:, 3:],
            trajectory.acceleration_foot_local,
        ]
    )


def _log(sea, mount=(0.0, 0.0, 0.0)):
    times = np.arange(0.0, 120.0 + 1e-9, 0.01)
    return simulated_imu_log(sea, SENSOR_POINT_M, times, NO_NOISE, sensor_rotation_deg=mount)


def test_the_mounting_rotation_is_the_z_y_x_product():
    mount = mounting_rotation((0.0, 0.0, 90.0))  # yaw 90°: the sensor's x is the ship's y
    np.testing.assert_allclose(mount @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(mounting_rotation((0.0, 0.0, 0.0)), np.eye(3))


def test_a_rotated_sensors_log_read_with_its_mounting_gives_the_aligned_sensors_deck(sea):
    aligned = ImuShipMotion.from_dataframe(_log(sea), sensor_point_in_ship_m=SENSOR_POINT_M)
    rotated_log = _log(sea, MOUNT_DEG)
    assert not np.allclose(rotated_log["yaw_rad"], _log(sea)["yaw_rad"], atol=0.1)
    rotated = ImuShipMotion.from_dataframe(
        rotated_log, sensor_point_in_ship_m=SENSOR_POINT_M, sensor_rotation_deg=MOUNT_DEG
    )
    want, got = _deck(aligned), _deck(rotated)
    scale = np.max(np.abs(want), axis=0)
    assert np.max(np.abs(got - want) / np.maximum(scale, 1e-9)) < 1e-9
    assert rotated.describe()["sensor_rotation_deg"] == list(MOUNT_DEG)
    assert aligned.describe()["sensor_rotation_deg"] == [0.0, 0.0, 0.0]


def test_the_same_log_read_without_its_mounting_gives_another_deck_negative_control(sea):
    aligned = ImuShipMotion.from_dataframe(_log(sea), sensor_point_in_ship_m=SENSOR_POINT_M)
    unmounted = ImuShipMotion.from_dataframe(
        _log(sea, MOUNT_DEG), sensor_point_in_ship_m=SENSOR_POINT_M
    )
    want, got = _deck(aligned), _deck(unmounted)
    # The angular accelerations (last three columns) are mixed between the axes.
    error = np.sqrt(np.mean((got[:, -3:] - want[:, -3:]) ** 2, axis=0))
    assert np.max(error) > 0.3 * np.max(np.sqrt(np.mean(want[:, -3:] ** 2, axis=0)))


def test_a_sensor_mounted_on_its_side_passes_the_gravity_check_only_with_its_mounting(sea):
    side = (90.0, 0.0, 0.0)  # rolled 90°: its y axis points up
    log = _log(sea, side)
    with pytest.raises(InputDataError, match="upward specific force"):
        # Read as aligned, the roll is 90° off: "up" is the sensor's z, which is level.
        ImuShipMotion.from_dataframe(log.assign(roll_rad=0.0 * log["roll_rad"]))
    imu = ImuShipMotion.from_dataframe(log, sensor_rotation_deg=side)
    aligned = ImuShipMotion.from_dataframe(_log(sea))
    np.testing.assert_allclose(imu.angles_rad, aligned.angles_rad, rtol=0, atol=1e-9)
    np.testing.assert_allclose(
        imu.specific_force_in_ship, aligned.specific_force_in_ship, rtol=0, atol=1e-9
    )


def test_a_mounting_given_the_wrong_way_round_is_refused_naming_it(sea):
    log = _log(sea, (90.0, 0.0, 0.0))
    with pytest.raises(InputDataError, match=r"the ship's roll is .* mounting") as error:
        ImuShipMotion.from_dataframe(log, sensor_rotation_deg=(-90.0, 0.0, 0.0))
    assert "roll_rad" in str(error.value)


def test_read_record_takes_the_mounting_for_an_inertial_record_only(sea):
    log = _log(sea, MOUNT_DEG)
    imu = read_record(log, kind="imu", sensor_rotation_deg=MOUNT_DEG)
    assert imu.sensor_rotation_deg == MOUNT_DEG
    with pytest.raises(ParameterError, match="displacement record"):
        read_record(log, kind="displacement", sensor_rotation_deg=MOUNT_DEG)
    with pytest.raises(ParameterError, match="sensor_rotation_deg"):
        read_record(log, kind="imu", sensor_rotation_deg=(0.0, 95.0, 0.0))


def test_a_mapped_log_takes_its_mounting_too(sea):
    from rmp_pin.motion.column_map import ColumnMap

    log = _log(sea, MOUNT_DEG)
    foreign = log.rename(columns={"roll_rad": "Roll", "acc_z_mps2": "Az"})
    mapping = ColumnMap.from_text("Roll=roll_rad,Az=acc_z_mps2", "--columns")
    direct = read_record(log, kind="imu", sensor_rotation_deg=MOUNT_DEG)
    mapped = read_record(foreign, kind="imu", column_map=mapping, sensor_rotation_deg=MOUNT_DEG)
    np.testing.assert_array_equal(mapped.angles_rad, direct.angles_rad)
    np.testing.assert_array_equal(mapped.specific_force_in_ship, direct.specific_force_in_ship)
