% = ACTION: CHARGE ============================================================================
% in:  charger/1, worker/1, capacity/2, at/3, inrange/2, reach/3, level/3
% out: charge/3, charged/2, does/3

% - Preconditions -----------------------------------------------------------------------------
% charge(H,R,T): charger H recharges worker R at step T.
{ charge(H,R,T) : worker(R), capacity(R,_) } 1 :- charger(H), step(T+1).
% close(R,C,T): a charger at C reaches R's cell at T.
close(R,C,T) :- at(R,C2,T), inrange(C,C2), capacity(R,_), worker(R).
% DESIGN §4: the charger is in the same or a neighbouring cell of the worker.
:- charge(H,R,T), at(H,C,T), not close(R,C,T).
:- charge(H,_,T), not present(H,T).

% - Effects -----------------------------------------------------------------------------------
% charged(R,T): R is charged at T (it does nothing else at T; full at T+1, see battery.lp).
charged(R,T) :- charge(_,R,T).
does(H,charge(R),T) :- charge(H,R,T).

% - Constraints -------------------------------------------------------------------------------
% one charger per worker and step is enough.
:- worker(R), step(T), #count{ H : charge(H,R,T) } > 1.
% a full battery is never charged (such a charge can be dropped from any plan).
:- charge(_,R,T), level(R,B,T), capacity(R,B).
