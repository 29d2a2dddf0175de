"""Explicit limits on everything the product accepts, each with its reason.

Every boundary (scenario YAML, plan JSON, `collaborate` input, CLI arguments, service
requests) checks sizes and ranges against these numbers *before* anything is hashed, sorted,
looped over or grounded, so no input can make a tool or a node run for hours, eat the
machine's memory or reach clingo as a number it cannot represent. A refusal names the limit
(`limit N`) so an operator who really needs more knows which constant to raise and why it is
there. docs/security.md lists them for operators.
"""
from __future__ import annotations

# -- numbers that reach clingo ------------------------------------------------------------------
# clingo's integers are 32-bit signed: a larger number written into a program wraps around
# (2^32 + 12 is read as 12) and silently changes the answer. Every limit below keeps the
# numbers derived from it (steps, sums, costs) far inside this range.
CLINGO_INT_MAX = 2 ** 31 - 1

# -- files --------------------------------------------------------------------------------------
# The largest factory the limits below allow fits in well under 1 MiB of YAML; 4 MiB leaves
# room for comments and long obstacle lists while keeping parsing below a few seconds.
MAX_SCENARIO_BYTES = 4 * 1024 * 1024
# A plan holds at most (robots + borrowed) x makespan actions of ~70 bytes each; 64 MiB covers
# a full 64-team factory of long plans.
MAX_PLAN_BYTES = 64 * 1024 * 1024
# Nesting of lists and maps: a scenario is 6 levels deep, a plan 5. Deeper input is malformed
# and would make the recursive YAML/JSON constructors fail (RecursionError).
MAX_NESTING_DEPTH = 20
# YAML nodes (scalars, lists, maps) of one scenario: 64 teams of 64 robots with 1000
# obstacles each stay below this, and the event scan that counts them stops at the limit.
MAX_YAML_NODES = 400_000
# Characters of one integer literal: 18 digits hold every accepted value, while a 5000-digit
# literal costs Python a quadratic conversion (and raises past 4300 digits).
MAX_INT_CHARS = 18

# -- names --------------------------------------------------------------------------------------
# Names become ROS namespaces, tf frame prefixes and ASP constants; 64 characters is ample for a
# person and keeps every message line readable.
MAX_NAME_LENGTH = 64

# -- scenario -----------------------------------------------------------------------------------
# The coordination problem grounds pairs of teams (teams^2 x types x transfer bound).
MAX_TEAMS = 64
MAX_ROBOT_TYPES = 16
# Stages of one team (tool names); the seeds use 3.
MAX_STAGES = 16
# Grid: the encoding grounds one position atom per robot, reachable cell and step.
MAX_GRID_SIDE = 100           # cells along one side
MAX_GRID_CELLS = 2_500        # W x H (e.g. 50 x 50)
MAX_ROBOTS_PER_TEAM = 64
MAX_TOYS_PER_TEAM = 256
# Plan horizon k (max_makespan): every step is grounded for every robot.
MAX_MAKESPAN = 500
# Battery capacity: battery levels are grounded per robot and step.
MAX_BATTERY = 1_000
# m̄_x: robots of one type moved between two teams; the mediator asks per count.
MAX_TRANSFER_ROBOTS = 16
# Transfer delay in steps: a delay beyond the horizon can never be used.
MAX_DELAY = MAX_MAKESPAN
# Feasibility boxes of one team (sub-cell obstacles the motion checker sees).
MAX_BOXES = 1_000
# Physical quantities: a cell edge, a robot radius, speeds and accelerations, step durations,
# and coordinates of a workspace origin in map; beyond these it is a typo, not a factory.
MAX_CELL_SIZE_M = 100.0
MAX_ROBOT_SIZE_M = 10.0
MAX_SPEED = 100.0             # [m/s] and [m/s^2]
MAX_STEP_DURATION_S = 3_600.0
MAX_COORDINATE_M = 1.0e6
# Grounding estimate of one team: reachable-cell position atoms per robot and step plus
# battery levels per robot and step. 2 000 000 keeps one team's clingo grounding in the order
# of a gigabyte; a factory beyond it must be split into smaller teams.
MAX_GROUND_ATOMS = 2_000_000

# -- plans --------------------------------------------------------------------------------------
# Transfers of one global plan: at most one batch per (lender, borrower) pair.
MAX_TRANSFERS = MAX_TEAMS * (MAX_TEAMS - 1)

# -- coordination -------------------------------------------------------------------------------
# FINDCOLLABORATION's ASP master grounds atoms per team, type and count only; the transportation
# step (max flow) and the Hall cuts look at lender-borrower pairs of one type, so pairs bound
# its time and memory: 1024 teams with 4 types (~10^6 pairs) take under a second and 1 GB
# (docs/benchmarks.md, Table II). Instances come from the mediator (one row set per team) or
# from `cogfactory collaborate` files, which may describe more teams than a scenario holds.
MAX_COLLABORATION_TEAMS = 2_048
MAX_TRANSPORT_PAIRS = 4_194_304       # lenders x borrowers x types
# A delay row per lender, borrower and type: 1024 teams with 4 types write ~35 MB of JSON.
MAX_INSTANCE_BYTES = 64 * 1024 * 1024

# -- services and CLI ---------------------------------------------------------------------------
# Questions in one query_batch request: the mediator asks at most one per type, count and
# search per team and round (16 types x 16 counts x 2 searches = 512).
MAX_QUERIES_PER_BATCH = 1_024
# Commitments in one assign: one per transfer of the team.
MAX_COMMITMENTS = MAX_TEAMS
# Solver processes of one team (--jobs, ~jobs).
MAX_JOBS = 64
# Time caps of the optimisation (--timeout, ~optimize_timeout), in seconds.
MAX_TIMEOUT_S = 86_400.0
