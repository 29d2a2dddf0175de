#include "factory_drivers/driver_factory.h"

namespace factory_drivers
{
std::unique_ptr<RobotDriver> makeDriver(const std::string& hardware, const BackendSettings& s)
{
  if (hardware == "mock")
    return std::unique_ptr<RobotDriver>(new MockDriver(s.mock));
  if (hardware == "youbot")
  {
    if (!s.youbot_io)
      throw DriverConfigError("hardware youbot needs the youBot topic interface (YoubotIo)");
    return std::unique_ptr<RobotDriver>(new YoubotDriver(s.youbot, *s.youbot_io));
  }
  if (hardware == "nxt")
    return std::unique_ptr<RobotDriver>(new NxtDriver(s.nxt, s.nxt_transport));
  throw DriverConfigError("hardware '" + hardware + "' is unknown; use one of mock, youbot, nxt");
}

}  // namespace factory_drivers
