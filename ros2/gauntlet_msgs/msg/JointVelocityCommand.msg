# The operator's joint-velocity command over the operator <-> robot link (/gauntlet/command).
builtin_interfaces/Time sent    # when the operator sent it (wall clock)
builtin_interfaces/Time input   # when the oldest operator sample behind it was taken
uint32 seq                      # one per command; the robot drops any not newer than the last
uint32 epoch                    # the robot's epoch the operator last saw (re-synchronisation)
float64[] velocity              # rad/s, one per joint
