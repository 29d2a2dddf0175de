# executor params (load into <team>/executor). Units in brackets; the default follows.
# step_duration is set by team.launch from the scenario's factory.step_duration, and
# workspaces/<team> ({cell_size, origin, size}) by the generated factory launch file.
start:                     mediator  # mediator: start on /mediator/status "done…"; plan: on the first plan; default mediator
settle:                    1.0       # [s] wait after the start signal so the assigned plan is the one taken; default 1.0
start_timeout:             1800.0    # [s] no plan or start signal by then: failed; default 1800
step_timeout:              120.0     # [s] a task not done this long after it was sent fails the step; default 120
arrival_timeout:           120.0     # [s] wait for a borrowed robot's robot_arrived, then replan without it; default 120
server_timeout:            30.0      # [s] at the start: wait for each robot's /<robot>/execute; default 30
server_lost_timeout:       2.0       # [s] a server disconnected, or silent (no status), this long is lost; default 2.0
reconnect_timeout:         30.0      # [s] wait for a lost server to come back, a driver to reach its robot again, or a silent pose source (no robot seen), then replan without it; default 30
cancel_timeout:            3.0       # [s] wait for cancelled tasks to end before reading where the robots are; default 3.0
retry_period:              1.0       # [s] between tries of a task whose driver cannot reach its robot (LINK_LOST, HARDWARE_ERROR); default 1.0
goal_timeout:              0.0       # [s] RobotTask timeout per goal; 0 = driver default (~timeouts/<kind>); default 0
check_deviation:           true      # compare robot poses with the tracked cells at every step boundary; default true
deviation_tolerance_cells: 0.5       # [cells] further from the cell centre = deviation (replan); default 0.5
pose_timeout:              3.0       # [s] a robot not seen this long is lost (replan without it); default 3.0
pose_source:               tf        # tf (map -> <robot>/base_link) | robot_poses (factory_msgs/RobotPoseArray); default tf
map_frame:                 map       # default map
max_replans:               2         # replans per run (failures, deviations, lost robots or drivers, obstacles); 0 = none; default 2
replan_wait:               5.0       # [s] wait for the <team>/replan service to exist; default 5
replan_timeout:            180.0     # [s] wait for the replan answer; default 180
recoordination_timeout:    300.0     # [s] hold the robots for the mediator's re-coordination after a replan with no plan; 0 = fail at once; default 300
