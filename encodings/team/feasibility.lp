% = FEASIBILITY: HYBRID REASONING WITH THE MOTION CHECKER ====================================
% in:  mv/4, at/3, type/2, denied/3   out: constraints only
% Added by factory_planning.hybrid after the base part, only for teams with a `feasibility:`
% entry (docs/hybrid.md). Nothing here is in `base`, so teams without it ground as before.

% - PRE ---------------------------------------------------------------------------------------
#program feasibility.
% denied(X,C1,C2): the checker finds no collision-free straight path for the footprint of type
% X from C1 to C2, although another type of the team can make that move (edge/2 is the union).
% DESIGN §4: a move needs a collision-free straight path for the robot's footprint.
:- mv(R,C1,C2,_), type(R,X), denied(X,C1,C2).

% - GREPL: a move found infeasible after planning ---------------------------------------------
#program infeasible(x,c1,c2).
% DESIGN §4: robots of type x never move from c1 to c2 (the check does not depend on the step).
:- mv(R,c1,c2,_), type(R,x).

% - GREPL: a collision found after planning ---------------------------------------------------
#program collision(r1,a1,b1,r2,a2,b2,t).
% DESIGN §4 (feasibility of concurrent motion): r1 going a1 -> b1 while r2 goes a2 -> b2 in
% step t sweeps their footprints into each other (a1 = b1: r1 waits).
:- at(r1,a1,t), at(r1,b1,t+1), at(r2,a2,t), at(r2,b2,t+1).

#program collision_any(r1,a1,b1,r2,a2,b2).
% The same at every step (the default, feasibility.collision_scope: any): the footprints and
% the straight segments do not depend on the step, so the pair collides whenever it happens.
:- at(r1,a1,T), at(r1,b1,T+1), at(r2,a2,T), at(r2,b2,T+1).
