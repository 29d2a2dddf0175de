"""rviz markers of one team's workspace (DESIGN §3 geometry): the cell grid, the pit stop,
static and perceived obstacles, the line slots with their toys, and each robot's start cell;
the team's robots where tf has them, its planned paths and its plan's label; the factory's
transfers between pit stops, and the mediator's progress while it coordinates. The workspace
markers are in the `<team>/workspace` frame, where cell (x, y) spans [(x-1)·s, x·s) ×
[(y-1)·s, y·s) for cell size s (the same layout as the team's OccupancyGrid; the conversions
are `scenario.Workspace`'s). Uses message types only, no rospy, so it is tested without a
roscore."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, FrozenSet, Iterable, List, Optional, Sequence

from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from factory_planning.coordination_progress import progress_text
from factory_planning.plan_io import cost_text
from factory_planning.scenario import Cell, Team, Workspace

GRID = ColorRGBA(0.6, 0.6, 0.6, 1.0)
PIT_STOP = ColorRGBA(1.0, 0.72, 0.0, 0.6)
STATIC = ColorRGBA(0.25, 0.25, 0.25, 1.0)
PERCEIVED = ColorRGBA(0.9, 0.4, 0.1, 1.0)
LINE = ColorRGBA(0.13, 0.62, 0.74, 0.8)
TEXT = ColorRGBA(1.0, 1.0, 1.0, 1.0)
START_ALPHA = 0.35       # start-cell discs are pale; the moving robots are not
PIT_STOP_ID = 1          # marker id of a team's pit stop in its namespace (the report reads it)
ROBOT_COLOURS = (ColorRGBA(0.2, 0.4, 0.9, 0.9), ColorRGBA(0.2, 0.7, 0.3, 0.9),
                 ColorRGBA(0.8, 0.2, 0.6, 0.9), ColorRGBA(0.6, 0.5, 0.2, 0.9))


def cell_centre(workspace: Workspace, cell: Cell, z_m: float = 0.0) -> Point:
    """A cell's centre in the workspace frame, `z_m` above the floor."""
    x, y = workspace.cell_centre_local(cell)
    return Point(x, y, z_m)


def slot_point(workspace: Workspace, slot: int, z_m: float) -> Point:
    """On the assembly line along the north wall, north of the line cell (slot, H)."""
    x, _ = workspace.cell_centre_local(workspace.line_cell(slot))
    return Point(x, (workspace.height + 0.15) * workspace.cell_size, z_m)


def _marker(team: Team, ident: int, kind: int, colour: ColorRGBA) -> Marker:
    marker = Marker(type=kind, action=Marker.ADD, id=ident, ns=team.name, color=colour)
    marker.header.frame_id = f"{team.name}/workspace"
    marker.pose.orientation.w = 1.0
    marker.frame_locked = True
    return marker


def _cubes(team: Team, ident: int, cells: Iterable[Cell], colour: ColorRGBA,
           height_m: float) -> Marker:
    size = team.workspace.cell_size
    marker = _marker(team, ident, Marker.CUBE_LIST, colour)
    marker.scale.x = marker.scale.y = 0.9 * size
    marker.scale.z = height_m
    marker.points = [cell_centre(team.workspace, c, height_m / 2.0) for c in sorted(cells)]
    if not marker.points:        # rviz rejects an empty list; an invisible marker keeps the id
        marker.action = Marker.DELETE
    return marker


def workspace_markers(team: Team, perceived: FrozenSet[Cell] = frozenset()) -> MarkerArray:
    ws = team.workspace
    size = ws.cell_size
    markers = []

    grid = _marker(team, 0, Marker.LINE_LIST, GRID)
    grid.scale.x = 0.01                                    # [m] line width
    for x in range(ws.width + 1):
        grid.points += [Point(x * size, 0.0, 0.0), Point(x * size, ws.height * size, 0.0)]
    for y in range(ws.height + 1):
        grid.points += [Point(0.0, y * size, 0.0), Point(ws.width * size, y * size, 0.0)]
    markers.append(grid)

    markers.append(_cubes(team, PIT_STOP_ID, [ws.pit_stop], PIT_STOP, 0.01))
    markers.append(_cubes(team, 2, ws.obstacles, STATIC, 0.3))
    markers.append(_cubes(team, 3, perceived - ws.obstacles, PERCEIVED, 0.3))

    # The assembly line runs along the north wall: one slot north of each cell (s, H).
    line = _marker(team, 4, Marker.CUBE_LIST, LINE)
    line.scale.x, line.scale.y, line.scale.z = 0.9 * size, 0.3 * size, 0.05
    line.points = [slot_point(ws, s, 0.025) for s in range(1, ws.width + 1)]
    markers.append(line)

    ident = 10
    for toy in team.toys:
        label = _marker(team, ident, Marker.TEXT_VIEW_FACING, TEXT)
        label.scale.z = 0.25 * size                        # [m] text height
        label.pose.position = slot_point(ws, toy.slot, 0.15)
        label.text = toy.id
        markers.append(label)
        ident += 1

    types = sorted({r.type for r in team.robots})
    for robot in team.robots:
        # a pale disc on the start cell; the robot itself is drawn where tf has it
        colour = ROBOT_COLOURS[types.index(robot.type) % len(ROBOT_COLOURS)]
        body = _marker(team, ident, Marker.CYLINDER,
                       ColorRGBA(colour.r, colour.g, colour.b, START_ALPHA))
        body.scale.x = body.scale.y = 0.6 * size
        body.scale.z = 0.02
        body.pose.position = cell_centre(ws, robot.start, 0.01)
        label = _marker(team, ident + 1, Marker.TEXT_VIEW_FACING, TEXT)
        label.scale.z = 0.2 * size
        label.pose.position = cell_centre(ws, robot.start, 0.25)
        label.text = robot.name
        markers += [body, label]
        ident += 2
    return MarkerArray(markers=markers)


# -- moving robots, planned paths, transfers ------------------------------------------------

def _type_colour(team: Team, robot_type: str) -> ColorRGBA:
    types = sorted({r.type for r in team.robots} | {robot_type})
    return ROBOT_COLOURS[types.index(robot_type) % len(ROBOT_COLOURS)]


def robot_markers(team: Team) -> List[Marker]:
    """Each own robot as a body and a name in its own frame `<robot>/base_link` (frame-locked,
    so it moves with localisation, into another team's workspace too); namespace
    `<team>/robots`. The stamp stays zero (the latest tf), also in a replay. A robot whose
    frame is not in tf is not drawn (its start-cell disc is)."""
    size = team.workspace.cell_size
    markers = []
    for index, robot in enumerate(team.robots):
        frame = f"{robot.name}/base_link"
        body = _marker(team, 2 * index, Marker.CYLINDER, _type_colour(team, robot.type))
        body.ns, body.header.frame_id = f"{team.name}/robots", frame
        body.scale.x = body.scale.y = 0.5 * size
        body.scale.z = 0.2
        body.pose.position = Point(0.0, 0.0, 0.1)
        label = _marker(team, 2 * index + 1, Marker.TEXT_VIEW_FACING, TEXT)
        label.ns, label.header.frame_id = f"{team.name}/robots", frame
        label.scale.z = 0.22 * size
        label.pose.position = Point(0.0, 0.0, 0.35)
        label.text = robot.name
        markers += [body, label]
    return markers


def planned_paths(team: Team, actions: Sequence[Dict]) -> Dict[str, List[Cell]]:
    """Each robot's planned cells in order: its start cell (a borrowed robot's: the pit stop,
    where it arrives), then the target of every move (DESIGN section 5 actions)."""
    starts = {r.name: r.start for r in team.robots}
    paths: Dict[str, List[Cell]] = {}
    for action in sorted(actions, key=lambda a: (a["t"], a["robot"])):
        if action["action"] != "move":
            continue
        robot = action["robot"]
        path = paths.setdefault(robot, [starts.get(robot, team.workspace.pit_stop)])
        path.append((int(action["to"][0]), int(action["to"][1])))
    return paths


def path_markers(team: Team, actions: Sequence[Dict], known: Sequence[str] = ()) -> List[Marker]:
    """The planned path of every robot that moves, as a line through its cells' centres with a
    dot on each, in namespace `<team>/paths`; robots in `known` without moves any more get a
    DELETE, so a replan's shorter plan leaves no stale path."""
    paths = planned_paths(team, actions)
    types = {r.name: r.type for r in team.robots}
    names = sorted(set(paths) | set(known))
    markers = []
    for index, robot in enumerate(names):
        colour = _type_colour(team, types.get(robot, robot.split(":")[1] if ":" in robot
                                               else robot))
        line = _marker(team, 2 * index, Marker.LINE_STRIP, colour)
        dots = _marker(team, 2 * index + 1, Marker.SPHERE_LIST, colour)
        line.ns = dots.ns = f"{team.name}/paths"
        if robot not in paths:
            line.action = dots.action = Marker.DELETE
        else:
            line.scale.x = 0.03                                  # [m] line width
            dots.scale.x = dots.scale.y = dots.scale.z = 0.08    # [m]
            line.points = [cell_centre(team.workspace, c, 0.03) for c in paths[robot]]
            dots.points = list(line.points)
        markers += [line, dots]
    return markers


PLAN_LABEL_ID = 5        # marker id of a team's plan label in its namespace


def plan_label(team: Team, entry: Optional[Dict[str, Any]]) -> Marker:
    """One line south of the workspace: the team's plan, its makespan and cost, and what is
    proven of the cost (a capped cost search: its cap, bound and gap; `plan_io.cost_text`)."""
    ws = team.workspace
    label = _marker(team, PLAN_LABEL_ID, Marker.TEXT_VIEW_FACING, TEXT)
    label.scale.z = 0.22 * ws.cell_size                    # [m] text height
    label.pose.position = Point(ws.width * ws.cell_size / 2.0, -0.3 * ws.cell_size, 0.1)
    if entry is None:
        label.text = f"{team.name}: no plan yet"
    else:
        costs = cost_text(entry)
        label.text = f"{team.name}: plan makespan {entry['makespan']}" + \
            (f", {costs}" if costs else "")
    return label


def team_markers(team: Team, perceived: FrozenSet[Cell] = frozenset(),
                 actions: Sequence[Dict] = (), known_paths: Sequence[str] = (),
                 plan: Optional[Dict[str, Any]] = None) -> MarkerArray:
    """Everything one team's plan_markers latches on /factory/markers, in one array (a latched
    topic keeps one message per publisher): workspace, moving robots, planned paths and the
    plan's label (`plan`: its `teams.<name>` entry, None before the first plan)."""
    array = workspace_markers(team, perceived)
    array.markers += robot_markers(team) + path_markers(team, actions, known_paths)
    array.markers.append(plan_label(team, plan))
    return array


@dataclass
class TransferState:
    """A robot transfer as its events told it."""
    robot: str
    from_team: str
    to_team: str
    state: str              # transfer_out | in_transit | robot_arrived
    step: int


IN_FLIGHT = ColorRGBA(1.0, 0.45, 0.0, 0.95)
ARRIVED = ColorRGBA(0.7, 0.7, 0.7, 0.6)


def transfer_markers(transfers: Sequence[TransferState], pit_stops: Dict[str, Point]
                     ) -> MarkerArray:
    """Every transfer so far as an arrow from the lender's pit stop to the borrower's (their
    centres in map, from the tf frames `<team>/pit_stop`), namespace `transfers`: orange and
    labelled while the robot is on its way, thin and grey once it arrived. Transfers between
    unknown pit stops are left out."""
    markers = []
    for index, transfer in enumerate(transfers):
        start, end = pit_stops.get(transfer.from_team), pit_stops.get(transfer.to_team)
        if start is None or end is None:
            continue
        arrived = transfer.state == "robot_arrived"
        arrow = Marker(type=Marker.ARROW, action=Marker.ADD, id=2 * index, ns="transfers",
                       color=ARRIVED if arrived else IN_FLIGHT)
        arrow.header.frame_id = "map"
        arrow.pose.orientation.w = 1.0
        lift = 0.3 if arrived else 0.4                          # [m] above the floor
        arrow.points = [Point(start.x, start.y, lift), Point(end.x, end.y, lift)]
        arrow.scale.x = 0.03 if arrived else 0.06               # [m] shaft diameter
        arrow.scale.y = 0.08 if arrived else 0.14               # [m] head diameter
        arrow.scale.z = 0.1 if arrived else 0.18                # [m] head length
        label = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, id=2 * index + 1,
                       ns="transfers", color=TEXT)
        label.header.frame_id = "map"
        label.pose.orientation.w = 1.0
        label.pose.position = Point((start.x + end.x) / 2, (start.y + end.y) / 2, lift + 0.15)
        label.scale.z = 0.08 if arrived else 0.12               # [m] text height
        label.pose.position.y += 0.12
        label.text = (f"{transfer.robot}: {transfer.from_team} -> {transfer.to_team}"
                      + (" (arrived)" if arrived else
                         f" (lent at step {transfer.step}, in transit)"))
        markers += [arrow, label]
    return MarkerArray(markers=markers)


PROGRESS_POSITION = Point(0.0, -0.5, 0.5)     # [m] in map: south of the map origin


def progress_marker(progress: Any) -> Marker:
    """The mediator's progress while it coordinates (a CoordinationProgress, or anything with
    its fields) as one text in map, namespace `coordination`: the phase, the global makespan
    tried, the questions answered, the teams still planning (`progress_text`)."""
    label = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, id=0, ns="coordination",
                   color=TEXT)
    label.header.frame_id = "map"
    label.pose.orientation.w = 1.0
    label.pose.position = Point(PROGRESS_POSITION.x, PROGRESS_POSITION.y, PROGRESS_POSITION.z)
    label.scale.z = 0.12                                     # [m] text height
    label.text = f"mediator: {progress_text(progress)}"
    return label
