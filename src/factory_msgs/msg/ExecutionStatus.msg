# Progress of one team's executor (published on <team>/execution/status). Readers act on
# `state`, `cause` and `robots`; `detail` is for people only: no node parses it
# (DESIGN section 6; docs/decisions.md). A bag of an older release has no cause and no robots.
# (A string constant takes the whole rest of its line: its comment goes above it.)
string IDLE = idle
string RUNNING = running
# WAITING: waiting for a borrowed robot, or for a robot's action server to come back
string WAITING = waiting
string REPLANNING = replanning
string DONE = done
string FAILED = failed

# The cause: why the executor is in this state (waiting, replanning, failed). A failed status
# after a fault it could not replan around (no replan left, replanning off, a robot's cell
# unknown) keeps the fault's cause; REPLAN_FAILED, PLAN_REJECTED and RECOORDINATION_FAILED are
# the correction itself failing.
# nothing wrong (idle, running, done)
string NONE = none
# a task failed (the driver's reason in detail); robots: the robot whose task failed
string TASK_FAILED = task_failed
# the step barrier: tasks not done within ~step_timeout; robots: those still running
string STEP_TIMEOUT = step_timeout
# a robot is off its tracked cell (or off its move's path); robots: that robot
string DEVIATION = deviation
# a robot not seen for ~pose_timeout: it leaves the team's plan
string ROBOT_LOST = robot_lost
# a robot's action server (its driver) disconnected, silent or gone: waiting, then dropped;
# running with it: the task re-issued after the server came back
string SERVER_LOST = server_lost
# the driver cannot reach its robot (link down): its task is tried again, then dropped
string ROBOT_UNREACHABLE = robot_unreachable
# no fresh pose of any robot: the pose source is silent (waiting before calling robots lost)
string POSE_SOURCE_SILENT = pose_source_silent
# waiting for a borrowed robot's robot_arrived
string ARRIVAL = arrival
# a borrowed robot did not arrive within ~arrival_timeout; robots: its borrowed name
string ARRIVAL_TIMEOUT = arrival_timeout
# a robot_arrived that no borrowed robot of the plan matches
string UNEXPECTED_ARRIVAL = unexpected_arrival
# a perceived or static obstacle on the remaining plan; robots: the robot whose action it blocks
string OBSTACLE = obstacle
# restarted and the robots or the latched plan do not match the run store
string RESTART_MISMATCH = restart_mismatch
# the replan service failed or found no plan (and no re-coordination followed)
string REPLAN_FAILED = replan_failed
# a plan (first, replanned, re-coordinated) does not fit the team's state or commitments
string PLAN_REJECTED = plan_rejected
# holding the robots for the mediator's re-coordination (waiting)
string HOLD = hold
# the re-coordination was refused, failed, timed out or gave this team no plan
string RECOORDINATION_FAILED = recoordination_failed
# no plan or no start signal within ~start_timeout, or the mediator reported an error first
string NOT_STARTED = not_started
# the run store cannot be read or holds no executable plan
string RUN_STORE = run_store
# paused by the operator (/factory/operator): holding the robots at the step boundary (waiting)
string PAUSED = paused

Header header
string team           # team name
string state          # idle | running | waiting | replanning | done | failed
int32 step            # current plan step
int32 makespan        # makespan of the plan being executed
string[] busy_robots  # robots whose task for this step is still running
string cause          # one of the causes above; none while nothing is wrong
string[] robots       # the robots the cause concerns (real names; a borrowed robot not yet
                      # bound by its borrowed name); may be empty
string detail         # human-readable reason of the last state change
