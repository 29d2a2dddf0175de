// detect_obstacles CLOUD.pcd --workspace SCENARIO TEAM --camera-pose X Y Z ROLL PITCH YAW
// (DESIGN section 6): the operator's offline check of a recorded cloud and a camera pose.
#include <factory_perception/detect_obstacles_tool.h>

#include <iostream>

int main(int argc, char** argv)
{
  return factory_perception::runDetectObstacles(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
}
