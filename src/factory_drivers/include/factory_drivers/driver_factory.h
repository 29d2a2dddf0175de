// Picks the RobotDriver backend from `hardware:` (mock | youbot | nxt).
#ifndef FACTORY_DRIVERS_DRIVER_FACTORY_H
#define FACTORY_DRIVERS_DRIVER_FACTORY_H

#include <memory>
#include <string>

#include "factory_drivers/mock_driver.h"
#include "factory_drivers/nxt_driver.h"
#include "factory_drivers/youbot_driver.h"

namespace factory_drivers
{
struct BackendSettings
{
  MockSettings mock;
  YoubotSettings youbot;
  NxtSettings nxt;
  YoubotIo* youbot_io = nullptr;  // required for hardware youbot
  NxtDriver::TransportFactory nxt_transport = nxt::makeTransport;
};

// DriverConfigError for an unknown hardware name (listing the accepted ones)
// or a missing youbot_io.
std::unique_ptr<RobotDriver> makeDriver(const std::string& hardware, const BackendSettings& settings);

}  // namespace factory_drivers

#endif  // FACTORY_DRIVERS_DRIVER_FACTORY_H
