% = TEAM PLANNER ==============================================================================
% One team's planning problem (DESIGN §4). Instance facts come from factory_planning.instance;
% query.lp (externals for the mediator's questions) and optimize-*.lp are added by
% factory_planning.solver when needed.

#include "input.lp".               % instance facts -> working predicates, reachability bounds
#include "transfer.lp".            % lend / borrow: which robots are present when
#include "action-move.lp".         % positions and moves
#include "action-change_tool.lp".  % tools, changed at the pit stop
#include "action-process.lp".      % processing toys along the line
#include "action-charge.lp".       % chargers recharge workers
#include "battery.lp".             % battery levels where set
#include "step.lp".                % one action per step
#include "static.lp".              % collisions
#include "goal.lp".                % every toy done by the limit, nothing after it
#include "show.lp".                % the plan's actions
