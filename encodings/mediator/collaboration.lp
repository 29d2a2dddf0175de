% = MEDIATOR: FINDCOLLABORATION_n (Definition 1 of the seeds) ==================================
% in:  type/1, horizon/1, max_robots/2, lend_earliest/4, borrow_latest/4, bad_need/3,
%      hint_lend/3, hint_need/3; per Hall cut C: hall_borrower/2, hall_lender/2, hall_delay/4
% out: lend/4, need/4 (the lenders' and borrowers' choices; the transfers are a flow)
%
% The choices of Definition 1 that make it hard are discrete: which single type each lender
% lends and each borrower takes, and how many (levels, below). Given them, finding the counts
% f(i,j,x) is a transportation problem: lender i sends at most its level, at most max_robots(x)
% to one borrower, only where its lend step plus Delay(i,j,x) meets the borrower's deadline, and
% every borrower receives its level. factory_planning.collaboration solves that by max flow; when
% it has no solution, the min cut names borrowers A of one type x whose demand exceeds what the
% lenders can bring them, and the Hall condition of A (part hall_cut) rules out every choice
% with that defect. docs/coordination.md proves the reductions and the cuts.
%
%   - W1: every transfer of lender I leaves at one step, the earliest step at which I can lend
%     its total, min{ Lend_earliest_{m,X}(I) : m >= total }.
%   - W2: a lender picks a "level" K (a count at which that earliest step changes) and lends
%     at most K; a borrower picks a level S with deadline max{ Borrow_latest_{m,X}(J) : m <= S }
%     and receives at least S. Both functions are computed here, so inputs need not be monotone.

% - Input --------------------------------------------------------------------------------------
lender(I,X)   :- lend_earliest(I,_,_,X).
borrower(J,X) :- borrow_latest(J,_,_,X).
lender(I)     :- lender(I,_).
borrower(J)   :- borrower(J,_).

% Earliest step at which I can lend K robots of type X (Def. 1(b): some m >= K).
lend_by(I,X,K,T) :- lender(I,X), max_robots(X,Mb), K = 1..Mb, horizon(H),
                    T = #min{ L : lend_earliest(I,M,L,X), M >= K }, T <= H.
% Latest arrival at which S received robots of type X suffice (Def. 1(a): some m <= S).
borrow_by(J,X,S,D) :- borrower(J,X), max_robots(X,Mb), S = 1..Mb,
                      D = #max{ L : borrow_latest(J,M,L,X), M <= S }, D >= 0.

% Levels: the largest K with a given lend step, the smallest S with a given deadline.
lend_level(I,X,K,T) :- lend_by(I,X,K,T), not lend_by(I,X,K+1,T).
need_level(J,X,S,D) :- borrow_by(J,X,S,D), not borrow_by(J,X,S-1,D).

% - Choice -------------------------------------------------------------------------------------
% A lender lends at most one type, at one level; a borrower takes exactly one type, at one level
% (bad_need(J,X,S): no lenders could bring S robots of type X by that level's deadline even all
% together, computed by the translator).
{ lend(I,X,K,T) : lend_level(I,X,K,T) } 1 :- lender(I).
1 { need(J,X,S,D) : need_level(J,X,S,D), not bad_need(J,X,S) } 1 :- borrower(J).

% - Constraints --------------------------------------------------------------------------------
% Def. 1: a borrower of type X needs some lender of type X.
lends_type(X) :- lend(_,X,_,_).
:- need(_,X,_,_), not lends_type(X).
% Def. 1 (Hall's condition for all borrowers of one type): they need no more robots than the
% lenders of that type lend.
:- type(X), #sum{ S,b,J : need(J,X,S,_); -K,l,I : lend(I,X,K,_) } > 0.
% redundant: the least needs of all borrowers cannot exceed the largest offers of all lenders
least_need(J,S) :- borrower(J), S = #min{ S1 : need_level(J,_,S1,_) }.
most_lend(I,K)  :- lender(I), K = #max{ K1 : lend_level(I,_,K1,_) }.
:- #sum{ S,b,J : least_need(J,S); -K,l,I : most_lend(I,K) } > 0.

% - Search hints -------------------------------------------------------------------------------
% The translator's greedy split of supply and demand among the types (run with
% --heuristic=Domain): without it the solver first puts most teams on one type and then spends
% long repairing the balance (docs/coordination.md, "Solver configuration").
#heuristic lend(I,X,K,T) : lend_level(I,X,K,T), hint_lend(I,X,K). [1,true]
#heuristic lend(I,X,K,T) : lend_level(I,X,K,T), not hint_lend(I,X,K). [1,false]
#heuristic need(J,X,S,D) : need_level(J,X,S,D), hint_need(J,X,S). [1,true]
#heuristic need(J,X,S,D) : need_level(J,X,S,D), not hint_need(J,X,S). [1,false]

#show lend/4.
#show need/4.

% - Hall cut -----------------------------------------------------------------------------------
#program hall_cut(c,x).
% Def. 1 (Hall's condition for the borrowers A of cut c that take type x): lender I reaches a
% borrower J of A if it lends type x at a step T with T + Delay(I,J,x) <= J's deadline; it can
% bring A at most its level K and at most max_robots(x) per borrower it reaches.
hall_reach(c,I,J) :- hall_borrower(c,J), need(J,x,_,D), lend(I,x,_,T), hall_delay(c,I,J,Dt),
                     T + Dt <= D.
hall_brings(c,I,N) :- hall_lender(c,I), lend(I,x,K,_), max_robots(x,Mb), N = 1..K,
                      #count{ J : hall_reach(c,I,J) } >= (N+Mb-1)/Mb.
:- #sum{ S,J : hall_borrower(c,J), need(J,x,S,_) ; -1,I,N : hall_brings(c,I,N) } > 0.
