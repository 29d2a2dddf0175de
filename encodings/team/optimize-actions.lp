% = OPTIMIZE: ACTIONS =========================================================================
% in:  does/3   out: minimise the number of actions (every action costs 1; a lend is committed
% and costs nothing).
#minimize{ 1,R,T : does(R,A,T), A != lend }.
