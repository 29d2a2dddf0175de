"""rviz markers of one team's workspace (DESIGN §3 geometry): the cell grid, the pit stop,
static and perceived obstacles, the line slots with their toys, and each robot's start cell.
All in the `<team>/workspace` frame, where cell (x, y) spans [(x-1)·s, x·s) × [(y-1)·s, y·s)
for cell size s (the same layout as the team's OccupancyGrid; the conversions are
`scenario.Workspace`'s). Uses message types only, no rospy, so it is tested without a roscore."""
from __future__ import annotations

from typing import FrozenSet, Iterable

from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from factory_planning.scenario import Cell, Team, Workspace

GRID = ColorRGBA(0.6, 0.6, 0.6, 1.0)
PIT_STOP = ColorRGBA(1.0, 0.72, 0.0, 0.6)
STATIC = ColorRGBA(0.25, 0.25, 0.25, 1.0)
PERCEIVED = ColorRGBA(0.9, 0.4, 0.1, 1.0)
LINE = ColorRGBA(0.13, 0.62, 0.74, 0.8)
TEXT = ColorRGBA(1.0, 1.0, 1.0, 1.0)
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

    markers.append(_cubes(team, 1, [ws.pit_stop], PIT_STOP, 0.01))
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
        body = _marker(team, ident, Marker.CYLINDER,
                       ROBOT_COLOURS[types.index(robot.type) % len(ROBOT_COLOURS)])
        body.scale.x = body.scale.y = 0.6 * size
        body.scale.z = 0.1
        body.pose.position = cell_centre(ws, robot.start, 0.05)
        label = _marker(team, ident + 1, Marker.TEXT_VIEW_FACING, TEXT)
        label.scale.z = 0.2 * size
        label.pose.position = cell_centre(ws, robot.start, 0.25)
        label.text = robot.name
        markers += [body, label]
        ident += 2
    return MarkerArray(markers=markers)
