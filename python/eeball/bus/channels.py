"""The project's LCM bus, written once: the URL and the channel names the C++ processes use
(their defaults: config/*.modules.toml, src/eeball/processes) and the message type on each.

The URL keeps every datagram on the host (ttl=0); a subscriber of camera images needs the large
receive buffer of IMAGE_URL (a 640x480 YUYV frame is 614,400 bytes, sent in fragments).
"""
from __future__ import annotations

URL = "udpm://239.255.76.67:7667?ttl=0"
IMAGE_URL = URL + "&recv_buf_size=8388608"
# eeball-demo --ros2: the simulator publishes on its own bus, which only the ROS 2 side reads
SIM_IMAGE_URL = "udpm://239.255.76.68:7668?ttl=0&recv_buf_size=8388608"

CAMERA_TOP = "CAMERA_TOP"
CAMERA_BOTTOM = "CAMERA_BOTTOM"
CAMERAS = (CAMERA_TOP, CAMERA_BOTTOM)   # index: image_t.camera (0 top, 1 bottom)
ROBOT_STATE = "ROBOT_STATE"
BALL_PERCEPT = "BALL_PERCEPT"
BALL_CANDIDATES = "BALL_CANDIDATES"
PERCEPTION_TIMING = "PERCEPTION_TIMING"
BALL_MODEL = "BALL_MODEL"
BEHAVIOUR_STATUS = "BEHAVIOUR_STATUS"
SIM_GROUND_TRUTH = "SIM_GROUND_TRUTH"
ROS2_BRIDGE_TIMING = "ROS2_BRIDGE_TIMING"   # ros2_bridge's own counters (timing_t)


def camera_channel(camera: int) -> str:
    """The image channel of camera 0 (top) or 1 (bottom)."""
    return CAMERAS[1 if camera == 1 else 0]


def message_types(spl) -> dict:
    """channel -> the generated LCM type published on it (spl: eeball.bus.lcmtypes.spl())."""
    return {CAMERA_TOP: spl.image_t, CAMERA_BOTTOM: spl.image_t, ROBOT_STATE: spl.robot_state_t,
            BALL_PERCEPT: spl.ball_percept_t, BALL_CANDIDATES: spl.ball_candidates_t,
            PERCEPTION_TIMING: spl.timing_t, BALL_MODEL: spl.ball_model_t,
            BEHAVIOUR_STATUS: spl.behaviour_status_t, SIM_GROUND_TRUTH: spl.sim_ground_truth_t,
            ROS2_BRIDGE_TIMING: spl.timing_t}
