# The factory watchdog's verdict on the run (latched on /factory/run): `running` while it
# follows the run, then exactly one end. Readers act on the fields; `detail` is the one line
# for people (DESIGN section 6; docs/decisions.md). Bags of older releases hold a
# std_msgs/String "<state words>: <detail>" instead.
# (A string constant takes the whole rest of its line: its comment goes above it.)
# the watchdog follows the run
string RUNNING = running
# every team done
string COMPLETED = completed
# the watchdog stopped a run that cannot end: no progress (stall), coordination not done
string STOPPED = stopped
# the mediator reported an error, or a team failed and stayed failed
string FATAL = fatal
# the operator stopped the launch (SIGINT), or sent ABORT (/factory/command)
string ABORTED = aborted

# Why, for an end that is not completed
# nothing wrong (running, completed)
string NONE = none
# no progress of any team for stall_timeout
string STALL = stall
# the mediator did not finish coordinating within coordination_timeout
string COORDINATION_TIMEOUT = coordination_timeout
# /mediator/status said error
string MEDIATOR_ERROR = mediator_error
# a team failed and did not recover within failed_grace: team, step, robots and its
# execution cause (ExecutionStatus.cause) say which and why
string TEAM_FAILED = team_failed
# SIGINT
string SIGINT = sigint
# the operator's ABORT command (its reason in detail)
string OPERATOR = operator

Header header
string state              # one of the states above
string cause              # one of the causes above
string team               # team_failed: the failed team; else empty
int32 step                # team_failed: the step it failed at; else 0
string execution_cause    # team_failed: the team's ExecutionStatus.cause; else empty
string[] robots           # team_failed: the robots its failure concerns; else empty
string[] teams            # the teams the watchdog follows
string[] gone_nodes       # stopped: nodes of the factory that had gone; else empty
float64 elapsed           # [s] since the watchdog started
string detail             # one line for people
