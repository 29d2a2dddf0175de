% = INPUT =====================================================================================
% in:  horizon/1, cell/1, pit/1, height/1, edge/2, dist/3, neighbour/2, stage/2, rtype/1, can/2,
%      exchangeable/1, charger_type/1, toy/1, slot/2, done/2, robot/1, type/2, start/2, tool/2,
%      battery/2, capacity/2, borrowed/1, arrived/1
% out: step/1, last/1, nstages/1, charger/1, worker/1, own/1, line/2, adj/2, inrange/2,
%      usable/2, origin/2, reach/3, ready/4, todo/2, gap/2, lb/3

% step(T): a time point 0..k.                      last(K): the last time point k.
step(0..K) :- horizon(K).
last(K) :- horizon(K).
% nstages(N): number of stages every toy passes.
nstages(N) :- N = #count{ J : stage(J,_) }.

% - Robots ------------------------------------------------------------------------------------
% charger(R): R recharges workers.                  worker(R): R holds tools and processes toys.
charger(R) :- robot(R), type(R,X), charger_type(X).
worker(R) :- robot(R), not charger(R).
% own(R): R is in the workspace from step 0 (not a robot that may be borrowed).
own(R) :- robot(R), not borrowed(R).
% usable(R,S): worker R's type can do stage S of this team.
usable(R,S) :- worker(R), type(R,X), can(X,S), stage(_,S).

% - Workspace ---------------------------------------------------------------------------------
% line(Y,C): toy Y is processed from cell C (its slot in the north row).
line(Y,(S,H)) :- slot(Y,S), height(H).
% adj(C1,C2): a robot at C1 may be at C2 one step later (stay or allowed move).
adj(C,C) :- cell(C).
adj(C1,C2) :- edge(C1,C2).
% inrange(C1,C2): a charger at C1 reaches a worker at C2 (same or neighbouring cell).
inrange(C,C) :- cell(C).
inrange(C1,C2) :- neighbour(C1,C2).

% - Reachability (grounding bounds) -----------------------------------------------------------
% origin(R,C): where R starts (borrowed robots arrive at the pit stop, at step 0 at the earliest).
origin(R,C) :- start(R,C).
origin(R,P) :- borrowed(R), pit(P).
% reach(R,C,T): R can be at C at T (shortest path from its origin).
reach(R,C,T) :- origin(R,O), dist(O,C,D), step(T), T >= D.
% ready(R,S,C,E): the earliest step E at which R can stand at line cell C holding tool S.
lcell(C) :- line(_,C).
ready(R,S,C,D) :- usable(R,S), tool(R,S), start(R,O), lcell(C), dist(O,C,D).
ready(R,S,C,D1+1+D2) :- usable(R,S), not tool(R,S), origin(R,O), pit(P), lcell(C),
                        dist(O,P,D1), dist(P,C,D2).
% todo(Y,J): stage J of toy Y is not done at step 0.
done0(Y,N) :- done(Y,N).
done0(Y,0) :- toy(Y), not done(Y,_).
todo(Y,J) :- toy(Y), stage(J,_), done0(Y,N), J > N.
% gap(Y,G): consecutive stages of toy Y are processed at least G steps apart: 2 at a line cell
% that is not the pit stop (the next stage needs another tool, so another robot, which can
% enter the cell only after the first one left), else 1.
gap(Y,2) :- line(Y,C), not pit(C).
gap(Y,1) :- line(Y,C), pit(C).
% lb(Y,J,E): stage J of toy Y cannot be processed before step E.
rdy(Y,J,E) :- todo(Y,J), stage(J,S), line(Y,C), E = #min{ E1,R : ready(R,S,C,E1) }, E < #sup.
lb(Y,J,E) :- rdy(Y,J,E), done0(Y,J-1).
lb(Y,J,E1) :- rdy(Y,J,E1), lb(Y,J-1,E2), gap(Y,G), E1 > E2+G-1.
lb(Y,J,E2+G) :- rdy(Y,J,E1), lb(Y,J-1,E2), gap(Y,G), E1 <= E2+G-1.
