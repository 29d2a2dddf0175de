% = STATIC: COLLISIONS ========================================================================
% in:  act/2, at/3, mv/4, cell/1, pit/1, edge/2, step/1, own/1, worker/1, type/2, arrived/1,
%      capacity/2, holds/3
% out: same/3
% Left out of relaxation.lp, whose optimum bounds a local plan's cost from below.

% - Constraints -------------------------------------------------------------------------------
% DESIGN §4: no two robots in one cell, except at the pit stop.
:- cell(C), not pit(C), step(T), #count{ R : at(R,C,T) } > 1.
% DESIGN §4: no swap across one edge (two robots on one edge in one step always violate a rule).
:- edge(C1,C2), C1 < C2, step(T+1), #count{ R : mv(R,C1,C2,T) ; R : mv(R,C2,C1,T) } > 1.
% DESIGN §4: no two moves crossing on the diagonals of one 2x2 block.
:- edge((X,Y),(X+1,Y+1)), edge((X+1,Y),(X,Y+1)), step(T+1),
   #count{ R : mv(R,(X,Y),(X+1,Y+1),T) ; R : mv(R,(X+1,Y+1),(X,Y),T) ;
           R : mv(R,(X+1,Y),(X,Y+1),T) ; R : mv(R,(X,Y+1),(X+1,Y),T) } > 1.

% redundant: own workers of one type (not arrived, no battery) in the same state - both in the
% pit stop with the same tool - are interchangeable from then on: the first by name acts
% first (if neither acts they are in the same state one step later; sorting the futures of
% robots in one state, step by step, never breaks an earlier step's order).
same(R1,R2,T) :- own(R1), own(R2), R1 < R2, worker(R1), worker(R2), type(R1,X), type(R2,X),
                 not arrived(R1), not arrived(R2), not capacity(R1,_), not capacity(R2,_),
                 pit(P), at(R1,P,T), at(R2,P,T), holds(R1,S,T), holds(R2,S,T).
:- same(R1,R2,T), act(R2,T), not act(R1,T).
