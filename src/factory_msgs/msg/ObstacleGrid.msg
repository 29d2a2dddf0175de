# Occupied cells of a team workspace (latched on <team>/obstacles).
Header header         # frame_id: <team>/workspace
string team           # team whose workspace this is
int32 width           # W: columns
int32 height          # H: rows
float64 cell_size     # [m] edge length of one cell
Cell[] static_cells   # obstacles from the scenario file
Cell[] perceived_cells # obstacles added by perception at run time
