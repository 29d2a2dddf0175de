% = ACTION: CHANGE_TOOL =======================================================================
% in:  tool/2, arrive/2, present/2, usable/2, reach/3, at/3, pit/1, proc/4, stage/2
% out: holds/3, chg/3, changing/2, does/3

% - Preconditions -----------------------------------------------------------------------------
% chg(R,S,T): worker R changes to tool S at step T (tool none is never needed, so not offered).
{ chg(R,S,T) : usable(R,S) } 1 :- worker(R), pit(P), reach(R,P,T), step(T+1).
% DESIGN §4: tools are changed at the pit stop.
:- chg(R,S,T), pit(P), not at(R,P,T).
% a change to the tool already held does nothing; the planner never does it.
:- chg(R,S,T), holds(R,S,T).

% - Effects -----------------------------------------------------------------------------------
% holds(R,S,T): worker R holds tool S at T.
holds(R,S,0) :- tool(R,S).
holds(R,none,L) :- arrive(R,L), worker(R).
holds(R,S,T+1) :- chg(R,S,T).
% changing(R,T): R changes its tool at T.
changing(R,T) :- chg(R,_,T).
does(R,change_tool(S),T) :- chg(R,S,T).

% - Inertia -----------------------------------------------------------------------------------
holds(R,S,T+1) :- holds(R,S,T), not changing(R,T), present(R,T+1).

% - Constraints -------------------------------------------------------------------------------
% willuse(R,S,T): R holds S from T until it processes with S.
willuse(R,S,T) :- proc(R,_,J,T), stage(J,S).
willuse(R,S,T) :- willuse(R,S,T+1), holds(R,S,T).
% redundant: every tool change is used later (an unused change can be dropped from any plan).
:- chg(R,S,T), not willuse(R,S,T+1).
