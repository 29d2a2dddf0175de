% = OPTIMIZE: FUEL ============================================================================
% in:  acts/2 (optimize-bounds.lp), mv/4, fuel_cost/3   out: minimise fuel: a move costs its
% length (1 orthogonal, sqrt 2 diagonal), any other action 1; weights in hundredths
% (fuel_cost/3: 100 or 141). Written as 100 per action (acts/2, so the action bounds count)
% plus the extra of each longer move.
#minimize{ 100,R,N,a : acts(R,N) ; W-100,R,T,m : mv(R,C1,C2,T), fuel_cost(C1,C2,W), W > 100 }.
