% = OPTIMIZE: TIME ============================================================================
% in:  mv/4, type/2, time_cost/4, does/3, action_time/1   out: minimise the estimated execution
% time: a move costs its time estimate for the robot's type (time_cost/4, milliseconds), any
% other action action_time/1 milliseconds.
#minimize{ W,R,T : mv(R,C1,C2,T), type(R,X), time_cost(X,C1,C2,W) ;
           W,R,T : does(R,A,T), A != lend, not moving(R,T), action_time(W) }.
