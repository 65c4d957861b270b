"""LCM messages of the stack -> rerun entities, and the default layout (blueprint).

Entities (one timeline ``time``: the message's ``utime``, i.e. the capture time of the camera
frame a percept or candidate list belongs to, so boxes sit on their own image):

  cameras/{top,bottom}              the camera image (JPEG, or raw RGB with jpeg_quality 0)
  cameras/<cam>/candidates          BALL_CANDIDATES boxes, class = the detector's decision
                                    (annotation context on ``cameras``: grey not run, orange early
                                    exit, red rejected, green accepted)
  cameras/<cam>/ball                BALL_PERCEPT circle (cyan) when seen, labelled with its confidence
  cameras/<cam>/truth               SIM_GROUND_TRUTH ball box (simulator only)
  field/lines, field/goals          SPL field, static
  field/robot                       robot (SIM_GROUND_TRUTH robot pose, else --robot-pose)
  field/ball_model                  BALL_MODEL position, velocity arrow, 2-sigma ellipse
  field/percepts                    seen BALL_PERCEPTs on the ground
  field/truth                       simulated ball
  timing/<cam>/<Module>, total      PERCEPTION_TIMING per-module microseconds
  detector/<cam>/...                candidates, early exits, full runs per frame
  counters/...                      frames received / processed / dropped / rejected
  ball/distance/{model,percept,truth}  distance to the ball, metres
  behaviour                         BEHAVIOUR_STATUS state changes (text log)
"""
from __future__ import annotations

import math
from collections import Counter

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from eeball.bus import channels as CH
from eeball.viewer import field, images

CAMERAS = {0: "top", 1: "bottom"}
IMAGE_CHANNELS = {CH.CAMERA_TOP: 0, CH.CAMERA_BOTTOM: 1}

DECISIONS = [  # ball_candidate_t.DECISION_*: id, name, colour (those of the demo's annotated frames)
    (0, "not run", (150, 150, 150)),
    (1, "early exit", (255, 160, 0)),
    (2, "rejected", (255, 40, 40)),
    (3, "accepted", (0, 255, 0)),
]
BALL_COLOUR = (0, 230, 255)
TRUTH_COLOUR = (255, 255, 255)
ROBOT_COLOUR = (0, 160, 255)
MODEL_COLOUR, LOST_COLOUR = (255, 120, 0), (140, 140, 140)


def channel_types(spl) -> dict:
    return {ch: t for ch, t in CH.message_types(spl).items() if ch not in (CH.ROBOT_STATE, CH.ROS2_BRIDGE_TIMING)}


def blueprint() -> rrb.Blueprint:
    def cam(name):
        return rrb.Spatial2DView(origin=f"cameras/{name}", name=f"{name} camera")
    return rrb.Blueprint(
        rrb.Vertical(
            rrb.Horizontal(cam("top"), cam("bottom"),
                           rrb.Spatial2DView(origin="field", name="field (robot, ball model)",
                                             background=(20, 90, 40)),
                           column_shares=[4, 2, 3]),
            rrb.Horizontal(
                rrb.TimeSeriesView(origin="timing/top", name="top: module µs"),
                rrb.TimeSeriesView(origin="timing/bottom", name="bottom: module µs"),
                rrb.TimeSeriesView(origin="detector", name="detector work per frame"),
                rrb.Vertical(rrb.TimeSeriesView(origin="ball/distance", name="ball distance (m)"),
                             rrb.TimeSeriesView(origin="counters", name="frame counters")),
                rrb.TextLogView(origin="behaviour", name="behaviour"),
                column_shares=[3, 3, 2, 2, 2]),
            row_shares=[3, 2]),
        rrb.TimePanel(state="collapsed"),
        collapse_panels=True,
    )


def _finite(*values) -> bool:
    return all(math.isfinite(float(v)) for v in values)


class StackView:
    """Logs decoded stack messages to a rerun recording (the global one unless given)."""

    def __init__(self, spl, *, recording: rr.RecordingStream | None = None, jpeg_quality: int = 80,
                 image_every: int = 1, robot_pose=(0.0, 0.0, 0.0)):
        self.spl = spl
        self.types = channel_types(spl)
        self.rec = recording
        self.jpeg_quality = int(jpeg_quality)
        self.image_every = max(1, int(image_every))
        self.default_pose = tuple(float(v) for v in robot_pose)
        self.pose = self.default_pose
        self.counts = Counter()          # what was logged, per channel ("<channel>:bad" when undecodable)
        self._images_seen = Counter()
        self._last_state = None
        self._truth_pose_utime = None
        self._static()

    # ------------------------------------------------------------------ helpers
    def _log(self, path, *archetypes, static=False):
        rr.log(path, *archetypes, static=static, recording=self.rec)

    def _time(self, utime: int):
        rr.set_time("time", timestamp=utime * 1e-6, recording=self.rec)

    def _static(self):
        self._log("cameras", rr.AnnotationContext([rr.AnnotationInfo(id=i, label=n, color=c) for i, n, c in DECISIONS]),
                  static=True)
        self._log("field/carpet", rr.LineStrips2D([field.plot(field.carpet())], colors=[(60, 60, 60)], radii=0.01,
                                                  draw_order=0.0), static=True)
        self._log("field/lines", rr.LineStrips2D([field.plot(s) for s in field.lines()], colors=[(235, 235, 235)],
                                                 radii=0.025, draw_order=1.0), static=True)
        self._log("field/goals", rr.LineStrips2D([field.plot(s) for s in field.goals()], colors=[(255, 255, 120)],
                                                 radii=0.05, draw_order=1.0), static=True)
        for cam in CAMERAS.values():
            self._log(f"timing/{cam}/total", rr.SeriesLines(colors=[(255, 255, 255)], widths=[2.0], names=["total"]),
                      static=True)
        for name, colour in (("model", MODEL_COLOUR), ("percept", BALL_COLOUR), ("truth", TRUTH_COLOUR)):
            self._log(f"ball/distance/{name}", rr.SeriesLines(colors=[colour], names=[name]), static=True)
        self._log("ball/distance/percept", rr.SeriesPoints(colors=[BALL_COLOUR], names=["percept"], marker_sizes=[2.0]),
                  static=True)

    # ------------------------------------------------------------------ dispatch
    def handle(self, channel: str, data: bytes, recv_utime: int) -> bool:
        """Decode and log one message; False when the channel is unknown or the data undecodable."""
        t = self.types.get(channel)
        if t is None:
            return False
        try:
            msg = t.decode(data)
        except (ValueError, IndexError, OSError) as e:   # noqa: F841  (foreign or damaged message)
            self.counts[channel + ":bad"] += 1
            return False
        utime = int(getattr(msg, "utime", 0)) or int(recv_utime)
        self._time(utime)
        if self._truth_pose_utime is None and not self.counts:
            self._draw_robot()                      # at --robot-pose until the simulator says otherwise
        getattr(self, "_" + t.__name__)(channel, msg)
        self.counts[channel] += 1
        return True

    # ------------------------------------------------------------------ cameras
    def _image_t(self, channel, m):
        cam = CAMERAS.get(IMAGE_CHANNELS[channel])
        path = f"cameras/{cam}"
        # a frame the perception drops gets no candidates: clear the previous frame's overlays;
        # the candidates and the percept of this frame come later with the same time and win
        for sub in ("candidates", "ball", "truth"):
            self._log(f"{path}/{sub}", rr.Clear(recursive=False))
        self._images_seen[cam] += 1
        if (self._images_seen[cam] - 1) % self.image_every:
            return
        if int(m.pixel_format) == images.FORMAT_MJPEG and self.jpeg_quality > 0:
            self._log(path, rr.EncodedImage(contents=bytes(m.data), media_type="image/jpeg", draw_order=-10.0))
            return
        rgb = images.decode(m)
        if rgb is None:
            self.counts[channel + ":bad"] += 1
            return
        if self.jpeg_quality > 0:
            self._log(path, rr.EncodedImage(contents=images.jpeg(rgb, self.jpeg_quality), media_type="image/jpeg",
                                            draw_order=-10.0))
        else:
            self._log(path, rr.Image(rgb, draw_order=-10.0))

    def _ball_candidates_t(self, channel, m):
        cam = CAMERAS.get(int(m.camera))
        if cam is None:
            return
        cands = [c for c in m.candidates[: max(0, int(m.count))]
                 if _finite(c.box_x, c.box_y, c.box_size) and c.box_size > 0]
        if not cands:
            self._log(f"cameras/{cam}/candidates", rr.Clear(recursive=False))
            return
        boxes = np.array([(c.box_x, c.box_y, c.box_size, c.box_size) for c in cands], np.float32)
        decisions = [int(c.decision) if 0 <= int(c.decision) <= 3 else 0 for c in cands]
        labels = [f"{DECISIONS[d][1]}  exit {c.exit_confidence:.2f}  cnn {c.confidence:.2f}  score {c.score:.2f}"
                  for c, d in zip(cands, decisions)]
        self._log(f"cameras/{cam}/candidates",
                  rr.Boxes2D(array=boxes, array_format=rr.Box2DFormat.XYWH, class_ids=decisions, labels=labels,
                             show_labels=False, radii=[1.5 if d == 3 else 0.75 for d in decisions], draw_order=10.0))

    def _ball_percept_t(self, channel, m):
        cam = CAMERAS.get(int(m.camera))
        if cam is None:
            return
        path = f"cameras/{cam}/ball"
        if not (m.seen and _finite(m.center_x, m.center_y, m.radius_px)):
            self._log(path, rr.Clear(recursive=False))
            return
        self._log(path, rr.Ellipses2D(centers=[(m.center_x, m.center_y)], half_sizes=[(m.radius_px, m.radius_px)],
                                      colors=[BALL_COLOUR], line_radii=[2.0], labels=[f"ball {m.confidence:.2f}"],
                                      show_labels=True, draw_order=20.0))
        if _finite(m.position_x, m.position_y):
            p = field.to_field(self.pose, (m.position_x, m.position_y))
            self._log("field/percepts", rr.Points2D([field.plot(p)], colors=[BALL_COLOUR], radii=[0.04],
                                                    draw_order=5.0))
            self._log("ball/distance/percept", rr.Scalars([math.hypot(m.position_x, m.position_y)]))

    def _sim_ground_truth_t(self, channel, m):
        cam = CAMERAS.get(int(m.camera))
        if cam is not None and m.ball_visible and _finite(*m.bbox):
            x0, y0, x1, y1 = (float(v) for v in m.bbox)
            self._log(f"cameras/{cam}/truth", rr.Boxes2D(array=[(x0, y0, x1 - x0, y1 - y0)],
                                                         array_format=rr.Box2DFormat.XYWH, colors=[TRUTH_COLOUR],
                                                         radii=[0.5], labels=["truth"], show_labels=False,
                                                         draw_order=5.0))
        if m.utime == self._truth_pose_utime:       # one field update per tick, not per camera
            return
        self._truth_pose_utime = m.utime
        if _finite(*m.robot_pose):
            self.pose = tuple(float(v) for v in m.robot_pose)
            self._draw_robot()
        if m.ball_in_scene and _finite(*m.ball_robot):
            p = field.to_field(self.pose, m.ball_robot)
            self._log("field/truth", rr.Points2D([field.plot(p)], colors=[TRUTH_COLOUR], radii=[0.03],
                                                 labels=["simulated ball"], show_labels=False, draw_order=4.0))
            self._log("ball/distance/truth", rr.Scalars([math.hypot(*m.ball_robot)]))
        else:
            self._log("field/truth", rr.Clear(recursive=False))

    def _draw_robot(self):
        x, y, th = self.pose
        heading = 0.35 * np.array([math.cos(th), math.sin(th)])
        self._log("field/robot", rr.Points2D([field.plot((x, y))], colors=[ROBOT_COLOUR], radii=[0.12],
                                             labels=["robot"], show_labels=False, draw_order=6.0),
                  rr.Arrows2D(origins=[field.plot((x, y))], vectors=[field.plot(heading)], colors=[ROBOT_COLOUR],
                              radii=[0.03], draw_order=6.0))

    # ------------------------------------------------------------------ localization, behaviour
    def _ball_model_t(self, channel, m):
        path = "field/ball_model"
        if not (m.valid and _finite(*m.position, *m.velocity)):
            self._log(path, rr.Clear(recursive=True))
            return
        colour = LOST_COLOUR if m.lost else MODEL_COLOUR
        p = field.to_field(self.pose, m.position)
        v = field.rotate(self.pose, m.velocity)
        label = f"ball model ({m.percepts_accepted} percepts, {m.percepts_rejected} outliers)"
        self._log(path, rr.Points2D([field.plot(p)], colors=[colour], radii=[0.06], labels=[label],
                                    show_labels=False, draw_order=7.0))
        self._log(f"{path}/velocity", rr.Arrows2D(origins=[field.plot(p)], vectors=[field.plot(v)], colors=[colour],
                                                  radii=[0.02], draw_order=7.0))
        cov = np.asarray(m.covariance, dtype=np.float64).reshape(4, 4)[:2, :2]
        ell = field.covariance_ellipse(self.pose, p, cov)
        if ell is not None:
            self._log(f"{path}/covariance", rr.LineStrips2D([field.plot(ell)], colors=[colour], radii=[0.01],
                                                            draw_order=7.0))
        self._log("ball/distance/model", rr.Scalars([math.hypot(*m.position)]))

    def _behaviour_status_t(self, channel, m):
        if m.state_name != self._last_state:
            text = f"{self._last_state or 'start'} -> {m.state_name}"
            if m.ball_distance >= 0:
                text += f" (ball {m.ball_distance:.2f} m)"
            self._log("behaviour", rr.TextLog(text, level="INFO"))
            self._last_state = m.state_name

    # ------------------------------------------------------------------ perception telemetry
    def _timing_t(self, channel, m):
        cam = CAMERAS.get(int(m.camera))
        if cam is None:
            return
        n = max(0, min(int(m.num_modules), len(m.module_names), len(m.module_us)))
        for name, us in zip(m.module_names[:n], m.module_us[:n]):
            self._log(f"timing/{cam}/{rr.escape_entity_path_part(name)}", rr.Scalars([float(us)]))
        self._log(f"timing/{cam}/total", rr.Scalars([float(m.total_us)]))
        for name in ("candidates", "early_exits", "full_runs"):
            self._log(f"detector/{cam}/{name}", rr.Scalars([float(getattr(m, name))]))
        for name in ("frames_received", "frames_processed", "frames_dropped", "messages_rejected"):
            self._log(f"counters/{name}", rr.Scalars([float(getattr(m, name))]))
