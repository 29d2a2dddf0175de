% = STATIC: ONE ACTION PER STEP, COLLISIONS ===================================================
% in:  does/3, charged/2, at/3, mv/4, cell/1, pit/1, edge/2, step/1
% out: act/2

% act(R,T): R does an action at T.
act(R,T) :- does(R,_,T).

% - Constraints -------------------------------------------------------------------------------
% DESIGN §4: each robot does at most one action per step; a charged worker does nothing.
:- robot(R), step(T), #count{ A : does(R,A,T) ; charged : charged(R,T) } > 1.
% DESIGN §4: no two robots in one cell, except at the pit stop.
:- cell(C), not pit(C), step(T), #count{ R : at(R,C,T) } > 1.
% DESIGN §4: no swap across one edge (two robots on one edge in one step always violate a rule).
:- edge(C1,C2), C1 < C2, step(T+1), #count{ R : mv(R,C1,C2,T) ; R : mv(R,C2,C1,T) } > 1.
% DESIGN §4: no two moves crossing on the diagonals of one 2x2 block.
:- edge((X,Y),(X+1,Y+1)), edge((X+1,Y),(X,Y+1)), step(T+1),
   #count{ R : mv(R,(X,Y),(X+1,Y+1),T) ; R : mv(R,(X+1,Y+1),(X,Y),T) ;
           R : mv(R,(X+1,Y),(X,Y+1),T) ; R : mv(R,(X,Y+1),(X+1,Y),T) } > 1.
