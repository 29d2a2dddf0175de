# A team's local plan (latched on <team>/plan), or one team's part of the global plan.
Header header         # stamp: when the plan was computed
string scenario       # factory name
string team           # team the plan belongs to
int32 makespan        # number of steps until every toy has every stage done
Commitment[] commitments  # lend/borrow commitments the plan respects
time assignment       # the mediator's assignment the commitments come from (Assign.assignment;
                      # /mediator/status tells which one is in force); 0: none (a team alone)
TimedAction[] actions # sorted by t, then robot
string[] cost_names   # secondary costs reported, e.g. actions, early, fuel, time
float64[] cost_values # value of each cost in cost_names (same order)
bool optimal          # makespan and secondary cost proven optimal
float64[] cost_bounds # if not optimal: the best lower bound of each cost in cost_names (same order)
float64 cost_cap_s    # [s] time cap of the cost optimisation (0: none)
string[] robots       # the team's own robots (its scenario entry, lent ones included); empty if unknown
string[] robot_types  # type of each robot in `robots` (same order); the executor checks lends against them
