# The configuration guard's verdict on one control step of one robot.
# verdict: "valid", or why the step was refused (e.g. "environment_collision", "workspace").
# body_a, body_b: the pair in contact (empty if none); distance: their distance, m (NaN if none).
# condition_number: of the unit-free Jacobian at the step.
std_msgs/Header header
string verdict
string body_a
string body_b
float64 distance
float64 condition_number
