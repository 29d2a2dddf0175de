% = OPTIMIZE: FUEL ============================================================================
% in:  mv/4, fuel_cost/3, does/3   out: minimise fuel: a move costs its length (1 orthogonal,
% sqrt 2 diagonal), any other action 1; weights in hundredths (fuel_cost/3: 100 or 141).
#minimize{ W,R,T : mv(R,C1,C2,T), fuel_cost(C1,C2,W) ;
           100,R,T : does(R,A,T), A != lend, not moving(R,T) }.
