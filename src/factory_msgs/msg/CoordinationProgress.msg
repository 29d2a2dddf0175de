# What the mediator is doing while it coordinates (latched on /mediator/progress, at most 2 per
# second while it changes; factory_planning.coordination_progress): how far the search is, for
# the people watching (wait_for_factory, rviz, factory_report). Never a team's answers, cells or
# robots: only what /mediator/plan will publish anyway, and the counts.
# (A string constant takes the whole rest of its line: its comment goes above it.)
# each team's own minimum makespan (Q1)
string OWN_MAKESPANS = own_makespans
# global makespans L with transfers (Q2, Q3, the solver)
string SEARCHING = searching
# the chosen lenders' earliest lend steps
string EARLIEST_LENDS = earliest_lends
# the teams plan under their commitments
string ASSIGNING = assigning
# every team has its local plan
string DONE = done
# no global plan, or a team failed (see /mediator/status)
string FAILED = failed
Header header             # stamp: when this snapshot was taken
string phase              # one of the constants above
int32 from_step           # 0: the first coordination; s > 0: a re-coordination from step s
int32 horizon             # the global makespan L (step bound) being tried; 0: none
int32 lowest              # the global makespans still open: lowest..highest (none if lowest > highest)
int32 highest
int32 best                # the smallest global makespan known to work so far; 0: none yet
int32 questions           # yes/no questions the teams answered so far
int32 inferred            # questions settled by monotonicity, never asked
int32 rounds              # rounds of questions so far (one batch per team per round)
string[] teams_asked      # teams answering a batch of questions right now
string[] teams_planning   # teams still computing their local plans (phase assigning)
string[] teams_planned    # teams whose local plan is ready
float64 elapsed_s         # [s] since the mediator started coordinating
