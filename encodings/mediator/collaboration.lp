% = MEDIATOR: FINDCOLLABORATION_n (Definition 1 of the seeds) ==================
% in:  type/1, team/1, horizon/1, max_robots/2, delay/4, lend_earliest/4,
%      borrow_latest/4
% out: f/5   f(I,J,L,U,X): team I lends U robots of type X to team J at step L
%
% A team with borrow_latest/4 facts for type X is in Borrowers_X and must be
% served; a team with lend_earliest/4 facts for X is in Lenders_X and may lend.
% The two sets are disjoint (the translator rejects a team in both).
%
% Search space (docs/coordination.md proves each reduction):
%   - W1: every transfer of lender I leaves at one step, the earliest step at
%     which I can lend its total U_I, i.e. min{ Lend_earliest_{m,X}(I) : m >= U_I }.
%   - W2: a lender picks the smallest "level" K >= U_I (K a count at which that
%     earliest step changes); a borrower picks the largest level S <= its
%     received total, with deadline max{ Borrow_latest_{m,X}(J) : m <= S }.
%     Both functions are computed here, so inputs need not be monotone.
%   - W3: robots are unary: give(I,J,X,N) = "I gives J at least N robots".

% - Input ---------------------------------------------------------------------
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
lend_prev(I,X,K,K0) :- lend_level(I,X,K,_),
                       K0 = #max{ K1 : lend_level(I,X,K1,_), K1 < K }, K0 > 0.
need_next(J,X,S,S1) :- need_level(J,X,S,_), max_robots(X,Mb),
                       S1 = #min{ S2 : need_level(J,X,S2,_), S2 > S }, S1 <= Mb.

% Pairs that some choice of levels could make meet in time (Def. 1(a): l + t <= latest).
pair(I,J,X) :- lender(I,X), borrower(J,X), delay(I,J,X,Dt), horizon(H), Dt <= H,
               T0 = #min{ T : lend_level(I,X,_,T) }, D0 = #max{ D : need_level(J,X,_,D) },
               T0 + Dt <= D0.

% - Choice --------------------------------------------------------------------
% A lender lends at most one type, at one level; a borrower takes exactly one type.
{ lend(I,X,K,T) : lend_level(I,X,K,T) } 1 :- lender(I).
1 { need(J,X,S,D) : need_level(J,X,S,D) } 1 :- borrower(J).
lends(I,X) :- lend(I,X,_,_).
needs(J,X) :- need(J,X,_,_).

% At most max_robots(X) robots of type X between two teams, in one batch.
{ give(I,J,X,N) : N = 1..Mb } :- pair(I,J,X), max_robots(X,Mb).

% - Constraints ---------------------------------------------------------------
% unary counts: "at least N" implies "at least N-1"
:- give(I,J,X,N), N > 1, not give(I,J,X,N-1).
% only the lender's single type is lent (DESIGN §4: lenders lend at most one type)
:- give(I,J,X,1), not lends(I,X).
% only the borrower's single type is borrowed (DESIGN §4: borrowers take exactly one type)
:- give(I,J,X,1), not needs(J,X).
% Def. 1(a): lend step + Delay(I,J,X) <= the borrower's latest step for its level
:- give(I,J,X,1), lend(I,X,_,T), need(J,X,_,D), delay(I,J,X,Dt), T + Dt > D.
% Def. 1(a): the borrower receives at least the count of its level
:- need(J,X,S,_), #count{ I,N : give(I,J,X,N) } < S.
% Def. 1(b): the lender lends at most the count of its level
:- lend(I,X,K,_), #count{ J,N : give(I,J,X,N) } > K.

% symmetry breaking, for speed: a lender that lends nothing picks no level
:- lend(I,X,_,_), not give(I,_,X,1).
% symmetry breaking, for speed: the lender's level is the smallest that covers its total
:- lend(I,X,K,_), lend_prev(I,X,K,K0), #count{ J,N : give(I,J,X,N) } <= K0.
% symmetry breaking, for speed: the borrower's level is the largest its total reaches
:- need(J,X,S,_), need_next(J,X,S,S1), #count{ I,N : give(I,J,X,N) } >= S1.

% redundant: per type, borrowers' counts cannot exceed lenders' counts
:- type(X), #sum{ S,b,J : need(J,X,S,_); -K,l,I : lend(I,X,K,_) } > 0.
% redundant: the same over all types
:- #sum{ S,b,J : need(J,_,S,_); -K,l,I : lend(I,_,K,_) } > 0.
% redundant: the least needs of all borrowers cannot exceed the largest offers of all lenders
least_need(J,S) :- borrower(J), S = #min{ S1 : need_level(J,_,S1,_) }.
most_lend(I,K)  :- lender(I), K = #max{ K1 : lend_level(I,_,K1,_) }.
:- #sum{ S,b,J : least_need(J,S); -K,l,I : most_lend(I,K) } > 0.

% - Output --------------------------------------------------------------------
f(I,J,L,U,X) :- give(I,J,X,1), lend(I,X,_,L), U = #count{ N : give(I,J,X,N) }.
#show f/5.
