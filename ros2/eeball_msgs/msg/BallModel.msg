# eeball's ball model (localization): the ball's estimated position and velocity on the ground.
# header.stamp: the time of the estimate; header.frame_id: the ground frame (base_footprint by
# default, REP 105; x forward, y left, z up).

std_msgs/Header header
bool valid                        # false until the first percept and after the timeout
bool lost                         # true after the timeout

geometry_msgs/Point position      # m, z = 0
geometry_msgs/Vector3 velocity    # m/s, z = 0
float64[16] covariance            # row-major 4x4 over (x, y, vx, vy)

builtin_interfaces/Time last_seen # stamp of the last accepted percept (zero: never)
uint8 camera                      # camera of the last percept that updated it (BallPercept.CAMERA_*)
int32 percepts_accepted
int32 percepts_rejected           # outliers removed by gating
