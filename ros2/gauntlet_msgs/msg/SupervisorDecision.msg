# Per joint, what the supervisor did to the command: bit 1 velocity limit, 2 acceleration
# limit, 4 position limit, 8 non-finite request (stopped), 16 stale input (stopped).
std_msgs/Header header
string[] name
uint8[] flags
