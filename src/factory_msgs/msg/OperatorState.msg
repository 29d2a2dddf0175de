# What the operator asked of the factory (latched on /factory/operator, recorded): the
# executors hold their robots at their next step boundary while it is PAUSED.
# (A string constant takes the whole rest of its line: its comment goes above it.)
# the factory runs (no command, or resumed)
string RUNNING = running
# paused by the operator: every team holds at its next step boundary
string PAUSED = paused
# aborted by the operator: the run ends
string ABORTED = aborted

Header header
string state        # one of the states above
string reason       # the operator's reason for the last command
int32 commands      # commands accepted so far in this run
