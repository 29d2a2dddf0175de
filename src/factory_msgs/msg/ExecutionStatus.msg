# Progress of one team's executor (published on <team>/execution/status).
string IDLE = idle
string RUNNING = running
# WAITING: waiting for a borrowed robot, or for a robot's action server to come back
string WAITING = waiting
string REPLANNING = replanning
string DONE = done
string FAILED = failed
Header header
string team           # team name
string state          # idle | running | waiting | replanning | done | failed
int32 step            # current plan step
int32 makespan        # makespan of the plan being executed
string[] busy_robots  # robots whose task for this step is still running
string detail         # human-readable reason of the last state change
