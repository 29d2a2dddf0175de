% = STEP: ONE ACTION PER ROBOT AND STEP =======================================================
% in:  does/3, charged/2, robot/1, step/1
% out: act/2

% act(R,T): R does an action at T.
act(R,T) :- does(R,_,T).

% - Constraints -------------------------------------------------------------------------------
% DESIGN §4: each robot does at most one action per step; a charged worker does nothing.
:- robot(R), step(T), #count{ A : does(R,A,T) ; charged : charged(R,T) } > 1.
