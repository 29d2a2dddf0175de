% = RELAXATION: THE TEAM PROBLEM WITHOUT COLLISIONS ===========================================
% team.lp without static.lp: robots may share cells, swap and cross. Every plan of team.lp is
% a plan here, so the optimum of a cost here (optimize-*.lp added as for a plan) is a lower
% bound of that cost's optimum (factory_planning.team_planner, docs/planner.md).

#include "input.lp".               % instance facts -> working predicates, reachability bounds
#include "transfer.lp".            % lend / borrow: which robots are present when
#include "action-move.lp".         % positions and moves
#include "action-change_tool.lp".  % tools, changed at the pit stop
#include "action-process.lp".      % processing toys along the line
#include "action-charge.lp".       % chargers recharge workers
#include "battery.lp".             % battery levels where set
#include "step.lp".                % one action per step
#include "goal.lp".                % every toy done by the limit, nothing after it
#include "show.lp".                % the plan's actions
