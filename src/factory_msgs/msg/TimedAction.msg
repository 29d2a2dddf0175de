# One action of a plan (DESIGN section 5). Fields not used by `action` are left empty / zero.
int32 t               # plan step at which the action is done; its effect holds at t+1
string robot          # robot name; borrowed robots are `borrowed:<type>:<k>` until bound
string action         # move | change_tool | process | charge | lend
Cell to               # move: target cell
string tool           # change_tool: new tool (a stage of the team, or `none`)
string toy            # process: toy id
string stage          # process: stage done on the toy
string target         # charge: worker robot that is charged
string team           # lend: borrowing team when known (global plan), else empty
