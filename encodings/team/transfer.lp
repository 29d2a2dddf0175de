% = TRANSFER: LEND / BORROW ===================================================================
% in:  lend/3 (lend(X,M,L): lend M robots of type X at step L; facts or from query.lp),
%      arrive/2 (arrive(R,L): borrowed robot R appears at the pit stop at L), own/1, type/2,
%      exchangeable/1, arrived/1, pit/1, step/1
% out: leave/2, gone/2, present/2

% - Preconditions -----------------------------------------------------------------------------
% lendable(R,X): R is one of the team's own robots of exchangeable type X.
lendable(R,X) :- own(R), type(R,X), exchangeable(X), not arrived(R).
% leave(R,L): R is lent at step L (it does the lend action at L, from the pit stop).
M { leave(R,L) : lendable(R,X) } M :- lend(X,M,L).

% - Effects -----------------------------------------------------------------------------------
% gone(R,T): R has left the workspace before T.
gone(R,T) :- leave(R,L), step(T), T > L.
% present(R,T): R is in the workspace at T.
present(R,T) :- own(R), step(T), not gone(R,T).
present(R,T) :- arrive(R,L), step(T), T >= L.
does(R,lend,L) :- leave(R,L).

% - Constraints -------------------------------------------------------------------------------
% DESIGN §4: a robot is lent at most once.
:- lendable(R,_), #count{ L : leave(R,L) } > 1.
% DESIGN §4: lent robots are at the pit stop at the lend step.
:- leave(R,L), pit(P), not at(R,P,L).
% redundant: a robot that arrived at L is at most T-L moves away from the pit stop at T, and
% processes only after a tool change.
:- arrive(R,L), at(R,C,T), pit(P), dist(P,C,D), T < L+D.
:- arrive(R,L), proc(R,Y,_,T), line(Y,C), pit(P), dist(P,C,D), T < L+D+1.
% redundant: borrowed robots arriving together are interchangeable: the one with the smaller
% number leaves the pit stop first.
out(R,T) :- borrowed(R), at(R,C,T), not pit(C).
out(R,T+1) :- out(R,T), step(T+1).
:- arrive(b(X,I),L), arrive(b(X,I+1),L), out(b(X,I+1),T), not out(b(X,I),T).
