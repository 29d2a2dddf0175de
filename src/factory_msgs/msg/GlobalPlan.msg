# The mediator's global plan (latched on /mediator/plan): everything the mediator knows, and
# nothing a team keeps private. It holds the global makespan, each team's makespan and the
# robot transfers; never a team's actions, cells, robots or obstacles (DESIGN section 1,
# docs/security.md). The full plan of DESIGN section 5 is assembled from this message and the
# teams' own <team>/plan topics by an operator who owns them all
# (`rosrun factory_planning assemble_plan`, factory_report).
Header header             # stamp: when the teams had all accepted their commitments
string scenario           # factory name
int32 makespan            # global makespan L: the latest team's makespan
bool makespan_optimal     # true: no smaller L admits a collaboration (Definition 1 of the seeds)
int32 from_step           # 0: coordinated from the start; s > 0: re-coordinated from step s, and
                          # makespan_optimal then only claims the remaining problem from s under
                          # the transfers kept (under way at s)
TeamOutcome[] teams       # one entry per team, in the scenario's order
Transfer[] transfers      # sorted by lender, borrower, lend step; robots are not named here
int32 queries             # yes/no questions the teams answered
int32 inferred            # questions settled by monotonicity, never asked
float64 t_query_s         # [s] wall time of the questions
float64 t_coord_s         # [s] wall time of FINDCOLLABORATION
float64 t_local_s         # [s] wall time of the teams' local plans (assign)
