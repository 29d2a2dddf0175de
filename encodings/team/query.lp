% = QUERY: THE MEDIATOR'S QUESTIONS ===========================================================
% in:  step/1, lendable/2, borrowed/1, type/2
% out: limit/1, lend/3, arrive/2
% Externals set by factory_planning.solver before each solve (one grounding for all queries):
% Q1(L): q_limit(L). Q2(L,M,X,l): q_limit(L), q_lend(X,M,l). Q3(L,M,X,l): q_limit(L),
% q_borrow(X,M,l).

% lendn(X,M): the team has at least M lendable robots of type X.
lendn(X,1..N) :- exchangeable(X), N = #count{ R : lendable(R,X) }, N > 0.
% borrown(X,M): at least M robots of type X may be borrowed.
borrown(X,1..N) :- rtype(X), N = #count{ R : borrowed(R), type(R,X) }, N > 0.

#external q_limit(L) : step(L).
#external q_lend(X,M,L) : lendn(X,M), step(L).
#external q_borrow(X,M,L) : borrown(X,M), step(L).

limit(L) :- q_limit(L).
lend(X,M,L) :- q_lend(X,M,L).
arrive(b(X,I),L) :- q_borrow(X,M,L), borrowed(b(X,I)), I <= M.

% q_needed: set by the solver for Q3(L,M,X,l) when Q3(L,M-1,X,l) is known to be no (Q1(L) for
% M = 1). Then every borrowed robot processes something: in a plan where one never processes,
% that robot can be left out (one robot fewer only removes constraints), which is a plan for
% M-1 robots (arriving together, they are interchangeable). Exact, not a guess.
#external q_needed.
works(R) :- proc(R,_,_,_), borrowed(R).
:- q_needed, arrive(R,_), not works(R).
