% = GOAL ======================================================================================
% in:  limit/1 (limit(L): the plan must be done by L; a fact or from query.lp), toy/1, nstages/1,
%      prog/3, act/2, slot/2, stage/2, height/1, pit/1, line/2
% out: idle/1

% idle(T): nothing happens at step T ("nothing happens after L": one grounding of the whole
% horizon k serves every limit L <= k).
idle(T) :- limit(L), step(T), T >= L.

% - Constraints -------------------------------------------------------------------------------
% DESIGN §4: no action at or after the limit.
:- idle(T), act(_,T).
% DESIGN §4: every toy has every stage done at the end.
:- toy(Y), nstages(N), last(K), not prog(Y,N,K).
% redundant: stage J of toy Y is done by L-G*(N-J) (later stages G steps apart).
:- limit(L), todo(Y,J), nstages(N), gap(Y,G), not prog(Y,J,L-G*(N-J)).
% sundone(S,J,T): some toy at slot S still needs stage J at T.
sundone(S,J,T) :- slot(Y,S), todo(Y,J), step(T), not prog(Y,J,T).
% redundant: the work left at a slot fits into the steps left: one process per step (one
% robot per line cell) plus one step at each change of stage (another robot has to come in).
lslot(S) :- slot(_,S), height(H), not pit((S,H)).
:- lslot(S), step(T), last(K), T < K,
   #sum{ 1,p(Y,J) : slot(Y,S), todo(Y,J), not prog(Y,J,T) ; 1,sw(J) : sundone(S,J,T) ;
         1,i(T2) : idle(T2), T2 >= T, T2 < K } > K-T+1.
% redundant: the same per toy where the line cell is the pit stop.
:- toy(Y), slot(Y,S), height(H), pit((S,H)), step(T), last(K), T < K,
   #count{ p(J) : todo(Y,J), not prog(Y,J,T) ; i(T2) : idle(T2), T2 >= T, T2 < K } > K-T.
% redundant: toys on one slot with equal progress are interchangeable: the first (by name)
% is never behind the second.
sym(Y1,Y2) :- slot(Y1,S), slot(Y2,S), Y1 < Y2, done0(Y1,N), done0(Y2,N),
              not between(Y1,Y2).
between(Y1,Y2) :- slot(Y1,S), slot(Y2,S), slot(Y3,S), Y1 < Y3, Y3 < Y2,
                  done0(Y1,N), done0(Y2,N), done0(Y3,N).
:- sym(Y1,Y2), prog(Y2,J,T), not prog(Y1,J,T).
