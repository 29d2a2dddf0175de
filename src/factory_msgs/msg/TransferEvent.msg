# A step of a robot transfer between two teams, published by the mediator and the transport.
# TRANSFER_OUT: the lender released the robot at its pit stop
string TRANSFER_OUT = transfer_out
# IN_TRANSIT: the transport is carrying the robot
string IN_TRANSIT = in_transit
# ROBOT_ARRIVED: the robot stands at the borrower's pit stop
string ROBOT_ARRIVED = robot_arrived
Header header         # stamp: when the event happened
string event          # transfer_out | in_transit | robot_arrived
string robot          # real robot name
string robot_type     # exchangeable robot type
string from_team      # lender
string to_team        # borrower
string borrowed_as    # name in the borrower's plan, `borrowed:<type>:<k>`
int32 step            # plan step of the event
