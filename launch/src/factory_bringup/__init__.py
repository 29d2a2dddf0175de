"""factory_bringup: the factory launch file generated from a scenario, machines files."""
