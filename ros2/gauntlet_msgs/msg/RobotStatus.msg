# The robot's link status (/gauntlet/status).
builtin_interfaces/Time stamp
uint32 epoch      # the epoch commands must carry
bool halted       # no fresh command within the watchdog: waiting for re-synchronisation
uint32 accepted   # commands taken
uint32 dropped    # commands dropped (not newer than the last, or of an old epoch)
string reason     # why it is halted, if it is
