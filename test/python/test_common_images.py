"""eeball.imaging: the test publishers' camera model and colour conversion."""
import math

import numpy as np
import pytest

from eeball.imaging import intrinsics, pitched_pose, rgb_to_yuyv


def test_intrinsics_match_the_nao_opening_angles():
    fx, fy, cx, cy = intrinsics(640, 480)
    assert 2 * math.degrees(math.atan(320 / fx)) == pytest.approx(56.3)
    assert 2 * math.degrees(math.atan(240 / fy)) == pytest.approx(43.7)
    assert (cx, cy) == (320, 240)


def test_pitched_pose_is_a_rotation_looking_down():
    rot, trans = pitched_pose(30, 0.5, yaw_deg=10)
    r = np.array(rot).reshape(3, 3)
    assert np.allclose(r.T @ r, np.eye(3))
    assert np.linalg.det(r) == pytest.approx(1)
    optical_axis = r @ np.array([1.0, 0, 0])
    assert math.degrees(math.asin(-optical_axis[2])) == pytest.approx(30)
    assert math.degrees(math.atan2(optical_axis[1], optical_axis[0])) == pytest.approx(10)
    assert trans == [0, 0, 0.5]


def test_rgb_to_yuyv_is_full_range_bt601_with_paired_chroma():
    rgb = np.zeros((1, 2, 3), np.uint8)
    rgb[0, 0] = (255, 0, 0)
    rgb[0, 1] = (0, 0, 255)
    out = rgb_to_yuyv(rgb)
    y_red, y_blue = 0.299 * 255, 0.114 * 255
    assert out[0, 0, 0] == round(y_red) and out[0, 1, 0] == round(y_blue)
    clip = lambda x: min(255.0, max(0.0, x))  # noqa: E731  (each pixel is clipped before pairing)
    u = (clip(128 + 0.564 * (0 - y_red)) + clip(128 + 0.564 * (255 - y_blue))) / 2
    v = (clip(128 + 0.713 * (255 - y_red)) + clip(128 + 0.713 * (0 - y_blue))) / 2
    assert abs(int(out[0, 0, 1]) - u) <= 1.5 and abs(int(out[0, 1, 1]) - v) <= 1.5
    white = rgb_to_yuyv(np.full((2, 4, 3), 255, np.uint8))
    assert (white[:, :, 0] == 255).all() and (np.abs(white[:, :, 1].astype(int) - 128) <= 1).all()
