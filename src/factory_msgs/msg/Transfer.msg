# A robot transfer of the global plan (DESIGN section 5).
string from_team      # lender
string to_team        # borrower
string robot_type     # exchangeable robot type
int32 count           # number of robots
int32 lend_step       # step at which the robots leave the lender's pit stop
int32 arrive_step     # step at which they appear at the borrower's pit stop
