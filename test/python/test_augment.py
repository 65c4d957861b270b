"""eeball.training.augment: the growing schedule and labels that move with the image."""

import cv2
import numpy as np
import pytest

tf = pytest.importorskip("tensorflow")
from eeball.training import augment as A

YY, XX = np.mgrid[0:32, 0:32] + 0.5


def discs(n, seed=0, r=3.0, lo=9, hi=23):
    rng = np.random.default_rng(seed)
    imgs = np.zeros((n, 32, 32, 3), np.float32)
    t = np.zeros((n, 5), np.float32)
    for i in range(n):
        cx, cy = rng.uniform(lo, hi, 2)
        # anti-aliased disc so that the centroid is the centre to subpixel precision
        d = np.sqrt((XX - cx) ** 2 + (YY - cy) ** 2)
        imgs[i, ..., :] = (255 * np.clip(r + 0.5 - d, 0, 1))[..., None]
        t[i] = [1, cx, cy, 1, 0]
    return imgs, t


def centroid(imgs):
    w = imgs[..., 0]
    return np.stack([(w * XX).sum((1, 2)) / w.sum((1, 2)), (w * YY).sum((1, 2)) / w.sum((1, 2))], 1)


def test_flip_mirrors_image_and_label_exactly():
    x, t = discs(16)
    p = A.AugmentParams(flip=1.0)
    y, u = A.numpy_augment(x, t, p, seed=3)
    assert np.allclose(y, x[:, :, ::-1], atol=1e-3)
    assert u[:, 1] == pytest.approx(32 - t[:, 1], abs=1e-5)
    assert u[:, 2] == pytest.approx(t[:, 2], abs=1e-5)


def test_translation_moves_the_label_by_the_same_offset():
    x, t = discs(4)
    A_ = tf.constant(np.tile(np.eye(2, dtype=np.float32), (4, 1, 1)))
    sh = tf.constant(np.array([[2, 0], [0, 3], [-1, -1], [1, 2]], np.float32))
    y, u = A.apply_affine(tf.constant(x), tf.constant(t), A_, sh)
    assert u.numpy()[:, 1:3] == pytest.approx(t[:, 1:3] + sh.numpy(), abs=1e-5)
    assert np.allclose(y.numpy()[0, :, 2:], x[0, :, :-2], atol=1e-3)  # integer shift: exact pixels


@pytest.mark.parametrize("kind", ["scale", "rotate", "shear", "all"])
def test_every_geometric_transform_moves_the_label_with_the_ball(kind):
    x, t = discs(48, seed=1)
    kw = dict(p_affine=1.0, flip=0.5)
    kw.update({"scale": dict(scale=0.3), "rotate": dict(rotate_deg=45), "shear": dict(shear=0.25),
               "all": dict(scale=0.2, translate=3, rotate_deg=30, shear=0.15)}[kind])
    y, u = A.numpy_augment(x, t, A.AugmentParams(**kw), seed=5)
    moved = np.abs(u[:, 1:3] - t[:, 1:3]).max(1) > 0.5
    assert moved.mean() > 0.5                                      # the transform did something
    assert np.abs(centroid(y) - u[:, 1:3]).max() < 0.15            # and the label followed the ball
    assert u[:, [0, 3, 4]] == pytest.approx(t[:, [0, 3, 4]])       # other targets unchanged


def test_positives_keep_their_ball_inside_the_patch():
    x, t = discs(64, seed=2, lo=0.5, hi=4)  # centres close to the top-left corner
    p = A.AugmentParams(p_affine=1.0, translate=6, rotate_deg=40, scale=0.3)
    _, u = A.numpy_augment(x, t, p, seed=9)
    assert (u[:, 1:3] >= 0).all() and (u[:, 1:3] < 32).all()


def test_schedule_starts_geometric_and_adds_photometric_later():
    s = [A.schedule(e, ramp=4, photometric_from=3) for e in range(10)]
    assert s[0].p_affine > 0 and s[0].flip == 0.5 and s[0].p_photo == 0 and s[0].p_jpeg == 0
    assert all(a.rotate_deg <= b.rotate_deg for a, b in zip(s, s[1:]))       # grows
    assert s[2].p_photo == 0 and s[3].p_photo > 0
    assert all(a.p_photo <= b.p_photo and a.blur_px <= b.blur_px for a, b in zip(s, s[1:]))
    assert s[9].p_blur > 0 and s[9].p_jpeg > 0 and s[9].jpeg_min_quality < s[4].jpeg_min_quality


def test_photometric_keeps_labels_and_range():
    x, t = discs(32, seed=4)
    x = x * 0.5 + 60
    p = A.schedule(12)
    p.p_affine, p.flip = 0.0, 0.0
    y, u = A.numpy_augment(x, t, p, seed=1)
    assert u == pytest.approx(t)
    assert y.min() >= 0 and y.max() <= 255
    assert np.abs(y - x).mean() > 1.0


def test_motion_blur_is_a_normalised_line_kernel():
    bank = A.blur_kernels(7.0)
    assert bank.shape == (7, 7, 1, 12)
    assert bank.sum((0, 1, 2)) == pytest.approx(np.ones(12), abs=1e-5)
    img = np.random.default_rng(0).uniform(0, 255, (3, 32, 32, 3)).astype(np.float32)
    which = np.array([0, 5, 11])
    y = A.motion_blur(tf.constant(img), tf.constant(which)).numpy()
    for i, k in enumerate(which):
        ref = cv2.filter2D(img[i], -1, bank[:, :, 0, k], borderType=cv2.BORDER_REFLECT)
        assert np.abs(ref - y[i]).max() < 1e-3
