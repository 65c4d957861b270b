"""The real-hall hard cases of the simulator: our own body in view, clutter beside the
field, the hard minority of the imaging effects."""
from __future__ import annotations

import math

import numpy as np

from eeball import sim
from eeball.sim import field as F
from eeball.sim import kinematics as K
from eeball.sim.camera import CAMERA_BOTTOM, CAMERA_TOP, BodyPose, make_view
from eeball.sim.clutter import CLUTTER_OBJ, Clutter, sample_clutter
from eeball.sim.effects import EffectParams
from eeball.sim.objects import Prim
from eeball.sim.ownbody import OWN_OBJ, OwnBody, own_body_prims, own_body_robot
from eeball.sim.render import Renderer
from eeball.sim.scene import Ball, Scene, sample_random_scene

RENDER = Renderer()


def own_scene(pitch, yaw=0.0, ball=None, own=True):
    s = Scene(body=BodyPose(head_pitch=math.radians(pitch), head_yaw=math.radians(yaw)))
    s.ball = ball
    if not own:
        s.own = None
    return s


def clean(s, camera=CAMERA_BOTTOM):
    return RENDER.render(s, camera, np.random.default_rng(0), clean=True)


def test_own_body_in_bottom_camera_when_looking_down():
    down = clean(own_scene(29.0))
    assert (down.obj == OWN_OBJ).mean() > 0.05          # knees, thighs, feet at the bottom edge
    rows = np.nonzero((down.obj == OWN_OBJ).any(axis=1))[0]
    assert rows.min() > down.obj.shape[0] // 2           # ... in the lower half only
    assert (clean(own_scene(0.0)).obj == OWN_OBJ).sum() == 0        # looking ahead: none
    assert (clean(own_scene(29.0), CAMERA_TOP).obj == OWN_OBJ).sum() == 0
    side = clean(own_scene(25.0, 60.0))                   # head turned: shoulder and arm
    assert (side.obj == OWN_OBJ).mean() > 0.2


def test_own_body_never_contains_the_camera_and_has_no_head():
    rng = np.random.default_rng(4)
    for _ in range(50):
        s = sample_random_scene(rng)
        for cam in (CAMERA_TOP, CAMERA_BOTTOM):
            view = make_view(s.body, cam, s.robot_pose)
            prims = own_body_prims(s.body, s.own, s.robot_pose, view.t)
            for p in prims:
                q = ((view.t_f - p.c) @ p.R) / p.size
                assert q @ q > 1.0
        names = [n for n, *_ in own_body_robot(s.body, s.own)]
        assert not any(n.startswith(("head", "neck", "ear")) for n in names)
    # the feet stand on the ground below the torso
    parts = {n: c for n, c, *_ in own_body_robot(BodyPose(), OwnBody())}
    assert abs(parts["sole_l"][2] - 0.007) < 1e-6 and abs(parts["sole_l"][1] - 0.05) < 1e-6


def test_own_body_occludes_a_ball_exactly():
    # head turned left and down: the ball beside the left foot lies behind our own leg/arm
    for bx, full in ((0.05, True), (0.1, False)):
        free = clean(own_scene(29.0, 40.0, Ball(bx, 0.2), own=False)).gt
        f = clean(own_scene(29.0, 40.0, Ball(bx, 0.2)))
        gt = f.gt
        assert free["visible_fraction"] > 0.95 and not free["concealed"]
        assert gt["concealed"]
        if full:
            assert gt["visible_fraction"] < 0.05
        else:
            assert 0.1 < gt["visible_fraction"] < 0.9
        # the label is what was drawn: the composited coverage sums to the visible pixels,
        # and no ball pixel lies where our body is nearer
        assert abs(float(f.ball_alpha.sum()) - gt["visible_pixels"]) < 1e-2
        assert float(f.ball_alpha[f.obj == OWN_OBJ].max(initial=0.0)) < 0.5


def test_own_body_from_the_robot_state():
    st = K.RobotState()
    st.joints[K.HEAD_PITCH] = math.radians(29.0)
    for left in (True, False):
        hr, hp, kn, ap, ar = K.LEG[left]
        st.joints[hp], st.joints[kn], st.joints[ap] = -0.45, 0.9, -0.45
    s = Scene(body=st)
    f = clean(s)
    assert (f.obj == OWN_OBJ).mean() > 0.05
    parts = {n: c for n, c, *_ in own_body_robot(st, OwnBody())}
    # both soles on the ground (double support: the ground is the lower sole)
    assert abs(parts["sole_l"][2] - 0.007) < 1e-6 and abs(parts["sole_r"][2] - 0.007) < 1e-6


def test_clutter_beside_the_field_and_deterministic():
    kinds = set()
    for i in range(60):
        a, b = sim.random_scene(11, i), sim.random_scene(11, i)
        assert [(c.kind, c.x, c.y) for c in a.clutter] == [(c.kind, c.x, c.y) for c in b.clutter]
        for c in a.clutter:
            kinds.add(c.kind)
            outside = abs(c.x) > F.FIELD_LENGTH / 2 + c.radius or abs(c.y) > F.FIELD_WIDTH / 2 + c.radius
            assert outside, (c.kind, c.x, c.y)
            assert abs(c.x) < a.wall_x and abs(c.y) < a.wall_y
            if a.ball is not None:
                assert math.hypot(c.x - a.ball.x, c.y - a.ball.y) > c.radius + a.ball.radius
            assert all(p.obj >= CLUTTER_OBJ for p in c.prims)
    assert kinds == {"bag", "chair", "shoes", "board", "disc", "bin"}
    r1, _, g1 = sim.render_frame(11, 3, CAMERA_TOP)
    r2, _, g2 = sim.render_frame(11, 3, CAMERA_TOP)
    assert np.array_equal(r1, r2) and g1 == g2


def test_clutter_conceals_a_ball_behind_it():
    s = own_scene(0.0, ball=Ball(2.0, 0.0))
    s.robot_pose = (2.5, -3.3, math.pi / 2)      # on the touch line, looking along +y
    s.ball = Ball(2.5, -3.3 + 1.6)
    free = clean(s, CAMERA_TOP).gt
    bin_ = Prim("cylinder", np.array([2.5, -3.3 + 0.9, 0.2]), np.eye(3), np.array([0.15, 0.15, 0.2]),
                np.full(3, 0.05), CLUTTER_OBJ)
    s.clutter = [Clutter("bin", 2.5, -2.4, 0.0, 0.15, [bin_])]
    gt = clean(s, CAMERA_TOP).gt
    assert free["visible_fraction"] > 0.95 and not free["concealed"]
    assert gt["concealed"] and gt["visible_fraction"] < free["visible_fraction"] - 0.2


def test_box_primitive():
    p = Prim("box", np.array([1.0, 0.0, 0.0]), np.eye(3), np.array([0.1, 0.2, 0.3]), np.ones(3), 1)
    d = [np.array([1.0, 1.0], np.float32), np.array([0.0, 0.0], np.float32), np.array([0.0, 1.0], np.float32)]
    t, (px, py, pz) = p.intersect(np.zeros(3), *d)
    assert abs(t[0] - 0.9) < 1e-6 and np.isinf(t[1])
    n = p.normal(np.stack([px[:1], py[:1], pz[:1]], 1))
    assert np.allclose(n, [[-1, 0, 0]])


def test_hard_effects_are_a_minority():
    ps = [EffectParams.sample(np.random.default_rng([7, i])) for i in range(3000)]
    expo = np.array([p.exposure for p in ps])
    under = (expo < 0.62).mean()
    over = (expo > 1.8).mean()
    blur = (np.array([p.motion_len for p in ps]) > 9.0).mean()
    noisy = (np.array([p.noise_y for p in ps]) > 4.5).mean()
    assert 0.03 < under < 0.12 and 0.01 < over < 0.08
    assert 0.04 < blur < 0.1 and 0.06 < noisy < 0.14
    assert 0.7 < expo.mean() < 1.3          # most frames as before


# ---------------------------------------------------------------- hard balls (--hard-balls)

def test_hard_balls_off_keeps_every_seed_and_the_random_stream():
    for i in range(40):
        a, b = np.random.default_rng([11, i, 0]), np.random.default_rng([11, i, 0])
        sa, sb = sample_random_scene(a), sample_random_scene(b, 0.0)
        assert repr((sa.ball, sa.robot_pose, sa.robots, len(sa.clutter))) == \
            repr((sb.ball, sb.robot_pose, sb.robots, len(sb.clutter)))
        assert sb.hard_ball is None
        assert a.random() == b.random()        # the same numbers drawn


def test_hard_balls_are_what_they_say():
    kinds = {}
    for i in range(120):
        s = sample_random_scene(np.random.default_rng([12, i, 0]), 1.0)
        if s.hard_ball is None:
            continue                              # no such ball from this pose: an ordinary scene
        kinds[s.hard_ball] = kinds.get(s.hard_ball, 0) + 1
        x0, y0, _ = s.robot_pose
        dist = math.hypot(s.ball.x - x0, s.ball.y - y0)
        if s.hard_ball == "far":
            assert dist >= 3.5
        if s.hard_ball == "behind_robot" and dist >= 0.7:   # (closer: no room for a robot in between)
            # a robot on the line from us to the ball, between us and it, at most 0.2 m aside
            ux, uy = (s.ball.x - x0) / dist, (s.ball.y - y0) / dist
            def on_line(r):
                along = (r.x - x0) * ux + (r.y - y0) * uy
                aside = abs(-(r.x - x0) * uy + (r.y - y0) * ux)
                return 0.3 * dist <= along <= 0.8 * dist and aside <= 0.21
            assert any(on_line(r) for r in s.robots)
    assert set(kinds) == {"border", "far", "behind_robot"} and min(kinds.values()) >= 15, kinds


def test_border_balls_are_cut_by_the_image_border():
    cut = 0
    n = 0
    for i in range(60):
        s = sample_random_scene(np.random.default_rng([13, i, 0]), 1.0)
        if s.hard_ball != "border":
            continue
        for cam in (CAMERA_TOP, CAMERA_BOTTOM):
            f = RENDER.render(s, cam, np.random.default_rng(0), clean=True)
            if f.gt["ball_visible"]:
                n += 1
                cut += f.gt["visible_fraction"] < 0.97
    assert n >= 8 and cut >= 0.5 * n, (cut, n)
