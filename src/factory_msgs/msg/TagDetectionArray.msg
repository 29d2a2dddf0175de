# Every AprilTag found in one camera image (published on <team>/tag_detections).
Header header             # stamp and frame_id of the image
string family             # e.g. tag36h11
TagDetection[] detections
