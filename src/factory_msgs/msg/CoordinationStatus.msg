# The mediator's state (latched on /mediator/status): what every executor, the watchdog,
# wait_for_factory and factory_report act on, as fields (DESIGN section 6; docs/decisions.md).
# Never a team's actions, cells or robots. `detail` is for people only: no node parses it.
# (A string constant takes the whole rest of its line: its comment goes above it.)
# questions and assignment under way (the first coordination)
string COORDINATING = coordinating
# every team has its plan: the run may start
string DONE = done
# a team reported broken commitments: every executor holds at the boundary of from_step
string RECOORDINATING = recoordinating
# the re-coordination from from_step is done: the teams in `assigned` have a new plan
string RECOORDINATED = recoordinated
# no global plan, a team that does not answer, a failed re-coordination: the run cannot go on
string ERROR = error
Header header             # stamp: when this status was published (its identity)
string state              # one of the constants above
int32 from_step           # recoordinating, recoordinated (and an error of one): step s; else 0
string[] teams            # the teams concerned: recoordinating / recoordinated: the reporting
                          # teams it serves; error: the teams it names (may be empty)
string[] assigned         # done / recoordinated: the teams given new commitments, each of
                          # which latches a plan with Plan.assignment == assignment
int32 makespan            # done / recoordinated: the global makespan L; else 0
time assignment           # the assignment the plans belong to (Assign.assignment, Plan.assignment):
                          # done / recoordinated: the new one; recoordinating: the one in force;
                          # 0: none yet
string detail             # one line for people
