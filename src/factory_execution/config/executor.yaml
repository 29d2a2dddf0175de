# executor params (load into <team>/executor). Units in brackets; the default follows.
# step_duration is set by team.launch from the scenario's factory.step_duration.
start:               mediator  # mediator: start on /mediator/status "done…"; plan: on the first plan; default mediator
settle:              1.0       # [s] wait after the start signal so the assigned plan is the one taken; default 1.0
step_timeout:        120.0     # [s] step barrier: every task of a step done by then; default 120
arrival_timeout:     120.0     # [s] wait for a borrowed robot's robot_arrived; default 120
server_timeout:      30.0      # [s] wait for /<robot>/execute to come up; default 30
goal_timeout:        0.0       # [s] RobotTask timeout per goal; 0 = driver default (~timeouts/<kind>); default 0
check_deviation:     true      # compare tf map -> <robot>/base_link with the expected cell after moves; default true
deviation_tolerance: 0.2       # [m] further from the cell centre = deviation, execution fails; default 0.2
map_frame:           map       # default map
max_replans:         2         # replans per run after a task failure or deviation (team planner's replan); 0 = fail at once; default 2
replan_wait:         5.0       # [s] wait for the <team>/replan service to exist; default 5
