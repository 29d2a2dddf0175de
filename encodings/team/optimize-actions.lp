% = OPTIMIZE: ACTIONS =========================================================================
% in:  acts/2 (optimize-bounds.lp)   out: minimise the number of actions (every action costs 1;
% a lend is committed and costs nothing): the sum over robots of their action counts.
#minimize{ 1,R,N : acts(R,N) }.
