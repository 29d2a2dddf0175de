#include "factory_drivers/driver_io.h"

#include <chrono>
#include <thread>

namespace factory_drivers
{
DriverIo defaultIo()
{
  DriverIo io;
  io.now = [] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); };
  io.sleep = [](double dt) { std::this_thread::sleep_for(std::chrono::duration<double>(dt)); };
  io.workspace = [](const std::string&, factory_geometry::WorkspaceGeometry&) { return false; };
  return io;
}

}  // namespace factory_drivers
