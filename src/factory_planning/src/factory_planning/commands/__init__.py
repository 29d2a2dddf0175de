"""Sub-commands of `cogfactory`, one module each (see factory_planning.cli)."""
