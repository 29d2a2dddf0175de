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
% redundant: stage J of every toy is done by L-(N-J).
:- limit(L), toy(Y), stage(J,_), nstages(N), L-N+J >= 0, not prog(Y,J,L-N+J).
% redundant: the stages left at a slot fit into the steps left (one robot per line cell and
% one process per step; the slot's cell is not the pit stop).
lslot(S) :- slot(_,S), height(H), not pit((S,H)).
:- lslot(S), step(T), last(K), T < K,
   #count{ Y,J : slot(Y,S), todo(Y,J), not prog(Y,J,T) ; idle,T2 : idle(T2), T2 >= T, T2 < K }
   > K-T.
% redundant: the same per toy where the line cell is the pit stop.
:- toy(Y), slot(Y,S), height(H), pit((S,H)), step(T), last(K), T < K,
   #count{ J : todo(Y,J), not prog(Y,J,T) ; idle,T2 : idle(T2), T2 >= T, T2 < K } > K-T.
% redundant: toys on one slot with equal progress are interchangeable: the first (by name)
% is never behind the second.
sym(Y1,Y2) :- slot(Y1,S), slot(Y2,S), Y1 < Y2, done0(Y1,N), done0(Y2,N),
              not between(Y1,Y2).
between(Y1,Y2) :- slot(Y1,S), slot(Y2,S), slot(Y3,S), Y1 < Y3, Y3 < Y2,
                  done0(Y1,N), done0(Y2,N), done0(Y3,N).
:- sym(Y1,Y2), prog(Y2,J,T), not prog(Y1,J,T).
