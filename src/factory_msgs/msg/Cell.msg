# A grid cell of a team workspace (DESIGN section 3): x = 1..W west to east, y = 1..H south to north.
int32 x
int32 y
