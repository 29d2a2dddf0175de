# The state of one robot at a step, as used to replan from the current situation.
string robot          # robot name
Cell cell             # current cell
string tool           # current tool, `none` if empty-handed
int32 battery         # remaining battery units; -1 if the robot has no battery model
