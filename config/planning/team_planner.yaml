# team_planner node parameters (private, ~name).
optimize_timeout:  60.0    # [s] cap on the secondary-cost optimisation; default 60.0
