"""Benchmarks of DESIGN §8, run by `cogfactory bench KIND` (commands/bench.py): `table1`
(T_query per team), `table2` (T_coord of FINDCOLLABORATION_n), `scale` (the whole pipeline for
16 teams), `hybrid` (PRE / INT / GREPL / REPL); `generators` makes table2's instances."""
