# One team's part of the global plan, as the mediator knows it (GlobalPlan).
string team               # team name
int32 makespan            # the makespan the team's assigned plan reaches
int32 own_makespan        # the team's minimum makespan alone (from Q1 answers); -1: cannot finish alone
bool optimal              # the team's secondary cost was proven optimal (false after a time cap)
