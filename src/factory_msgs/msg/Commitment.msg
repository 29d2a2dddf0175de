# What the mediator tells one team about its own part of the coordination.
# The other team is never named (privacy, DESIGN section 1).
string LEND = lend
string BORROW = borrow
string kind           # lend | borrow
string robot_type     # exchangeable robot type
int32 count           # number of robots u >= 1
int32 step            # lend: step at which the robots leave from the pit stop; borrow: arrival step
