# What eeball's perception saw in one camera frame: one message per processed frame, seen or not.
# header.stamp: the image's capture stamp (the stamp of the sensor_msgs/Image it came from);
# header.frame_id: the ground frame (base_footprint by default, REP 105; x forward, y left, z up).

uint8 CAMERA_TOP=0
uint8 CAMERA_BOTTOM=1

uint8 STATUS_SEEN=0
uint8 STATUS_NO_CANDIDATES=1      # the candidate stage found nothing
uint8 STATUS_ALL_REJECTED=2       # every candidate was rejected by the CNN
uint8 STATUS_INVALID_FRAME=3      # the frame was unusable

std_msgs/Header header
uint8 camera                      # CAMERA_*
bool seen
uint8 status                      # STATUS_*

# where the ball is, valid when seen: the point on the ground below its centre, in header.frame_id (m)
geometry_msgs/Point position

# where the ball is in the image (pixels; u right, v down) and its radius there
float32 image_x
float32 image_y
float32 image_radius

float32 confidence                # the CNN's confidence of the accepted candidate (of the best one otherwise)

int16 candidates                  # candidates in this frame
int16 candidates_tried            # candidates the CNN looked at before it stopped
