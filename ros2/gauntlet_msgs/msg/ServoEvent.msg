# A pose-servo event: hold, automatic_resync, manual_resync, clutch, view.
# reason: why (a hold's reason), empty if none. camera_yaw_deg, scale: the view after a view event.
std_msgs/Header header
string event
string reason
float64 camera_yaw_deg
float64 scale
