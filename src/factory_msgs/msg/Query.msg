# One yes/no question of the mediator to a team (DESIGN section 4).
uint8 Q1 = 1          # can you finish within `horizon` steps?
uint8 Q2 = 2          # ... if you lend `count` robots of `robot_type` leaving at some step <= `step`?
uint8 Q3 = 3          # ... if you borrow `count` robots of `robot_type` arriving at step `step`?
uint8 kind            # Q1, Q2 or Q3
int32 horizon         # L: makespan asked about, 1..max_makespan
string robot_type     # Q2/Q3: an exchangeable robot type; empty for Q1
int32 count           # Q2/Q3: number of robots m >= 1; 0 for Q1
int32 step            # Q2: latest lend step l; Q3: arrival step l; 0..horizon
int32 from_step       # 0: from the start; s > 0: a re-coordination, asked about the remaining
                      # problem from the team's own state at step s (docs/coordination.md)
