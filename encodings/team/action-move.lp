% = ACTION: MOVE ==============================================================================
% in:  start/2, arrive/2, present/2, reach/3, adj/2, edge/2, pit/1
% out: at/3, mv/4, moving/2, does/3

% - Effects -----------------------------------------------------------------------------------
% at(R,C,T): R is at cell C at T (exactly one cell while present).
at(R,C,0) :- start(R,C).
at(R,P,L) :- arrive(R,L), pit(P).
1 { at(R,C,T) : reach(R,C,T) } 1 :- present(R,T), present(R,T-1), T > 0.
% mv(R,C1,C2,T): R moves from C1 to C2 at step T.
mv(R,C1,C2,T) :- at(R,C1,T), at(R,C2,T+1), edge(C1,C2).
% moving(R,T): R moves at T.
moving(R,T) :- mv(R,_,_,T).
% (one does/3 atom per robot and step: the target cell is in mv/4; exactly one position per
% step allows one move at most)
does(R,move,T) :- moving(R,T).

% - Constraints -------------------------------------------------------------------------------
% near(R,C,T): C is R's cell at T or one allowed move away.
near(R,C,T) :- at(R,C1,T), adj(C1,C), reach(R,C,T+1).
% DESIGN §4: a move goes to a neighbouring free cell along an allowed edge.
:- at(R,C,T), present(R,T-1), not near(R,C,T-1), T > 0.
% back(R,C,T): R's cell at T+1 is C or one allowed move from C.
back(R,C,T) :- at(R,C2,T+1), adj(C,C2), reach(R,C,T).
% redundant: the same adjacency stated backwards (helps propagation).
:- at(R,C,T), present(R,T+1), not back(R,C,T).
