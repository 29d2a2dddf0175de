% = OPTIMIZE: LOWER BOUNDS ON EVERY ROBOT'S ACTIONS ===========================================
% in:  does/3, proc/4, moving/2, stage/2, line/2, lcell/1, worker/1, usable/2, tool/2, start/2,
%      origin/2, pit/1, dist/3, at/3, robot/1, last/1, step/1
% out: acts/2 (acts(R,N): robot R does at least N actions; a lend is committed and not counted)
% Added by factory_planning.team_planner before optimize-{actions,fuel,time}.lp, whose costs
% are written over acts/2, so that the bounds below raise a robot's cost as soon as its work is
% known (docs/planner.md, "Secondary costs").

% - Count --------------------------------------------------------------------------------------
% acts(R,N): robot R does at least N actions (one action per step, so N <= k).
acts(R,N) :- robot(R), last(K), N = 1..K, #count{ T : does(R,A,T), A != lend } >= N.
:- acts(R,N), N > 1, not acts(R,N-1).

% - Lower bounds (redundant: each holds in every plan; docs/planner.md) ------------------------
% works_at(R,S,C): R processes with tool S at line cell C.
works_at(R,S,C) :- proc(R,Y,J,_), stage(J,S), line(Y,C).
% first(R,S,C,D): R needs at least D actions to process once with S at C: straight there if it
% holds S, else to the pit stop, one tool change, to C; and the process itself.
first(R,S,C,D+1) :- worker(R), tool(R,S), usable(R,S), start(R,O), lcell(C), dist(O,C,D).
first(R,S,C,D1+1+D2+1) :- usable(R,S), not tool(R,S), origin(R,O), pit(P), lcell(C),
                          dist(O,P,D1), dist(P,C,D2).
% makes_way(R,1): R moves after its last process (to let another robot in), else makes_way(R,0).
proc_after(R,T) :- proc(R,_,_,T+1).
proc_after(R,T) :- proc_after(R,T+1), step(T).
move_after(R,T) :- moving(R,T+1).
move_after(R,T) :- move_after(R,T+1), step(T).
makes_way(R,1) :- proc(R,_,_,T), not proc_after(R,T), move_after(R,T).
makes_way(R,0) :- worker(R), not makes_way(R,1).
% one cell: the way there and the process (and the move away, if any)
:- works_at(R,S,C), first(R,S,C,D), makes_way(R,E), not acts(R,D+E).
% two cells with one tool: the nearer first, then the way between them and another process
:- works_at(R,S,C1), works_at(R,S,C2), C1 < C2, first(R,S,C1,D1), first(R,S,C2,D2),
   dist(C1,C2,D), makes_way(R,E), not acts(R,M+D+1+E), M = #min{ D1; D2 }.
% two tools: back to the pit stop between them, another change, to the other cell, a process
:- works_at(R,S1,C1), works_at(R,S2,C2), S1 < S2, first(R,S1,C1,D1), first(R,S2,C2,D2),
   pit(P), dist(C1,P,E1), dist(C2,P,E2), makes_way(R,E), not acts(R,M+E),
   M = #min{ D1+E1+1+E2+1; D2+E2+1+E1+1 }.
% a robot whose last process is at a line cell (not the pit stop) where another robot processes
% later has to leave it, so it moves after its last process
:- proc(R,Y1,_,T1), proc(R2,Y2,_,T2), R != R2, T2 > T1, line(Y1,C), line(Y2,C), not pit(C),
   not proc_after(R,T1), makes_way(R,0).
% a robot whose start cell (not the pit stop) another robot uses later moves at least once
leaves_start(R) :- start(R,C), not pit(C), at(R2,C,T), R2 != R, T > 0.
:- leaves_start(R), not acts(R,1).
