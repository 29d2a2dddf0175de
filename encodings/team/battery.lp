% = BATTERY ===================================================================================
% in:  battery/2, capacity/2, arrive/2, moving/2, changing/2, proc/4, charged/2, present/2
% out: level/3, uses/2

% - Effects -----------------------------------------------------------------------------------
% level(R,B,T): R's battery holds B at T (only robots with a battery).
level(R,B,0) :- battery(R,B).
level(R,B,L) :- arrive(R,L), capacity(R,B).
% uses(R,T): R spends one unit at T (move, process, change_tool).
uses(R,T) :- moving(R,T), capacity(R,_).
uses(R,T) :- changing(R,T), capacity(R,_).
uses(R,T) :- proc(R,_,_,T), capacity(R,_).
level(R,B-1,T+1) :- level(R,B,T), uses(R,T), B > 0.
% DESIGN §4: a charged worker is full one step later.
level(R,C,T+1) :- charged(R,T), capacity(R,C).

% - Inertia -----------------------------------------------------------------------------------
level(R,B,T+1) :- level(R,B,T), not uses(R,T), not charged(R,T), present(R,T+1).

% - Constraints -------------------------------------------------------------------------------
% DESIGN §4: a robot at 0 cannot move, process or change tools.
:- uses(R,T), level(R,0,T).
