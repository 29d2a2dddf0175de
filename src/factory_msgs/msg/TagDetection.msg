# One AprilTag found in a camera image (libapriltag's own output, unchanged).
int32 id                  # tag id in the family
int32 hamming             # bits corrected to decode it (0 = exact)
float64 decision_margin   # libapriltag's decoding quality; small values are doubtful
float64[8] corners        # [px] x1 y1 ... x4 y4 in libapriltag's order and pixel convention
float64[2] centre         # [px] tag centre, same convention
string robot              # robot carrying the tag; empty if the id is no robot's
bool localised            # a robot pose was derived from this detection
string rejected           # why no pose was derived (empty if localised or no robot)
