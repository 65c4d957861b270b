"""The ROS 2 message definitions the bridge speaks (from the public ROS 2 interface packages, and
eeball_msgs from ros2/eeball_msgs/msg), as MCAP's ``ros2msg`` schema text and DDS type names."""
from __future__ import annotations

from functools import lru_cache

from eeball import paths

# the .msg text of every type used (comments and constants left out where the wire does not need them)
DEFINITIONS = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec\n",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id\n",
    "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z\n",
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z\n",
    "geometry_msgs/Quaternion": "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
    "geometry_msgs/Transform": "Vector3 translation\nQuaternion rotation\n",
    "geometry_msgs/TransformStamped": "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
    "tf2_msgs/TFMessage": "geometry_msgs/TransformStamped[] transforms\n",
    "sensor_msgs/Image": ("std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n"
                          "uint8 is_bigendian\nuint32 step\nuint8[] data\n"),
    "sensor_msgs/RegionOfInterest": "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n",
    "sensor_msgs/CameraInfo": ("std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\n"
                               "float64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\n"
                               "uint32 binning_y\nRegionOfInterest roi\n"),
    "diagnostic_msgs/KeyValue": "string key\nstring value\n",
    "diagnostic_msgs/DiagnosticStatus": ("byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\n"
                                         "string name\nstring message\nstring hardware_id\nKeyValue[] values\n"),
    "diagnostic_msgs/DiagnosticArray": "std_msgs/Header header\nDiagnosticStatus[] status\n",
}
DEPENDENCIES = {
    "std_msgs/Header": ["builtin_interfaces/Time"],
    "geometry_msgs/Transform": ["geometry_msgs/Vector3", "geometry_msgs/Quaternion"],
    "geometry_msgs/TransformStamped": ["std_msgs/Header", "geometry_msgs/Transform"],
    "tf2_msgs/TFMessage": ["geometry_msgs/TransformStamped"],
    "sensor_msgs/Image": ["std_msgs/Header"],
    "sensor_msgs/CameraInfo": ["std_msgs/Header", "sensor_msgs/RegionOfInterest"],
    "diagnostic_msgs/DiagnosticStatus": ["diagnostic_msgs/KeyValue"],
    "diagnostic_msgs/DiagnosticArray": ["std_msgs/Header", "diagnostic_msgs/DiagnosticStatus"],
    "eeball_msgs/BallPercept": ["std_msgs/Header", "geometry_msgs/Point"],
    "eeball_msgs/BallModel": ["std_msgs/Header", "geometry_msgs/Point", "geometry_msgs/Vector3",
                              "builtin_interfaces/Time"],
}

IMAGE = "sensor_msgs/msg/Image"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
BALL_PERCEPT = "eeball_msgs/msg/BallPercept"
BALL_MODEL = "eeball_msgs/msg/BallModel"
DIAGNOSTIC_ARRAY = "diagnostic_msgs/msg/DiagnosticArray"


def _short(name: str) -> str:
    """sensor_msgs/msg/Image -> sensor_msgs/Image"""
    parts = name.split("/")
    return f"{parts[0]}/{parts[-1]}"


def _definition(short: str) -> str:
    if short.startswith("eeball_msgs/"):
        return (paths.root() / "ros2" / "eeball_msgs" / "msg" / f"{short.split('/')[1]}.msg").read_text()
    return DEFINITIONS[short]


@lru_cache(maxsize=None)
def schema_text(name: str) -> str:
    """The ros2msg text of a type as ROS 2 bags store it: the type's definition, then every type
    it uses, each after a line of '=' and 'MSG: pkg/Type'."""
    short = _short(name)
    order, todo = [], list(DEPENDENCIES.get(short, []))
    while todo:
        d = todo.pop(0)
        if d not in order:
            order.append(d)
            todo.extend(DEPENDENCIES.get(d, []))
    text = _definition(short)
    for d in order:
        text += "=" * 80 + f"\nMSG: {d}\n" + _definition(d)
    return text


def dds_type_name(name: str) -> str:
    """sensor_msgs/msg/Image -> sensor_msgs::msg::dds_::Image_ (ROS 2's type name on DDS)"""
    pkg, kind, typ = name.split("/")
    return f"{pkg}::{kind}::dds_::{typ}_"
