% = ACTION: PROCESS ===========================================================================
% in:  worker/1, usable/2, todo/2, stage/2, line/2, ready/4, lb/3, at/3, holds/3, done0/2
% out: proc/4, prog/3, does/3

% - Preconditions -----------------------------------------------------------------------------
% proc(R,Y,J,T): worker R does stage J of toy Y at step T.
{ proc(R,Y,J,T) } :- todo(Y,J), stage(J,S), usable(R,S), line(Y,C), ready(R,S,C,E), lb(Y,J,E2),
                     step(T+1), T >= E, T >= E2.
% DESIGN §4: the worker stands at the toy's line cell ...
:- proc(R,Y,_,T), line(Y,C), not at(R,C,T).
% ... holding the stage's tool ...
:- proc(R,Y,J,T), stage(J,S), not holds(R,S,T).
% ... and the stage is the toy's next undone one.
:- proc(R,Y,J,T), J > 1, not prog(Y,J-1,T).
:- proc(R,Y,J,T), prog(Y,J,T).
% DESIGN §4: at most one process per toy per step.
:- toy(Y), step(T), #count{ R,J : proc(R,Y,J,T) } > 1.

% - Effects -----------------------------------------------------------------------------------
% prog(Y,J,T): stage J of toy Y is done at T.
prog(Y,J,0) :- done0(Y,N), stage(J,_), J <= N.
prog(Y,J,T+1) :- proc(_,Y,J,T).
does(R,process(Y,J),T) :- proc(R,Y,J,T).

% - Inertia -----------------------------------------------------------------------------------
prog(Y,J,T+1) :- prog(Y,J,T), step(T+1).
