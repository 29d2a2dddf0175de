% = OPTIMIZE: EARLY ===========================================================================
% in:  does/3   out: minimise the sum of t+1 over all actions at steps t (lends cost nothing).
#minimize{ T+1,R,T : does(R,A,T), A != lend }.
