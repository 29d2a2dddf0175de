#include "factory_perception/ar_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <opencv2/imgproc.hpp>

namespace factory_perception
{
namespace fg = factory_geometry;

namespace
{
// RGB colours.
const cv::Scalar kGrid(80, 220, 255);
const cv::Scalar kStatic(230, 40, 40);
const cv::Scalar kPerceived(255, 150, 0);
const cv::Scalar kPit(255, 230, 0);
const cv::Scalar kSeen(60, 255, 60);
const cv::Scalar kStale(170, 170, 170);
const cv::Scalar kOther(200, 80, 255);
const cv::Scalar kMove(255, 255, 255);
const cv::Scalar kToy(255, 200, 120);
const cv::Scalar kText(255, 255, 255);
const cv::Scalar kPanel(20, 20, 20);

bool isBorrowed(const std::string& robot)
{
  return robot.rfind("borrowed:", 0) == 0;
}

std::string realName(const std::string& robot, const std::map<std::string, std::string>& bound)
{
  const auto it = bound.find(robot);
  return it == bound.end() ? robot : it->second;
}

// Projects workspace-frame floor points (z in map) to pixels; false if any is behind the camera.
bool floorToPixels(const TagLocalizer& cam, const fg::WorkspaceGeometry& ws, const std::vector<fg::Point2D>& local,
                   double z, std::vector<cv::Point>& px)
{
  std::vector<cv::Point3d> map;
  const cv::Affine3d map_in_optical = cam.opticalInMap().inv();
  for (const auto& l : local)
  {
    const fg::Point2D m = ws.toMap(l);
    if ((map_in_optical * cv::Vec3d(m.x, m.y, z))[2] <= 1e-3)
      return false;
    map.emplace_back(m.x, m.y, z);
  }
  px.clear();
  for (const auto& p : cam.project(map))
    px.emplace_back(cvRound(p.x), cvRound(p.y));
  return true;
}

// A floor segment sampled so that lens distortion bends it as the camera does.
void floorLine(cv::Mat& img, const TagLocalizer& cam, const fg::WorkspaceGeometry& ws, fg::Point2D a, fg::Point2D b,
               const cv::Scalar& colour, int thickness)
{
  const int n = 8;
  std::vector<fg::Point2D> pts;
  for (int i = 0; i <= n; ++i)
  {
    fg::Point2D p;
    p.x = a.x + (b.x - a.x) * i / n;
    p.y = a.y + (b.y - a.y) * i / n;
    pts.push_back(p);
  }
  std::vector<cv::Point> px;
  if (floorToPixels(cam, ws, pts, 0.0, px))
    cv::polylines(img, px, false, colour, thickness, cv::LINE_AA);
}

std::vector<fg::Point2D> cellCorners(const fg::WorkspaceGeometry& ws, double x0, double y0, double x1, double y1)
{
  (void)ws;
  std::vector<fg::Point2D> c(4);
  c[0].x = x0, c[0].y = y0;
  c[1].x = x1, c[1].y = y0;
  c[2].x = x1, c[2].y = y1;
  c[3].x = x0, c[3].y = y1;
  return c;
}

void fillFloor(cv::Mat& img, const TagLocalizer& cam, const fg::WorkspaceGeometry& ws,
               const std::vector<fg::Point2D>& corners, const cv::Scalar& colour, double alpha)
{
  std::vector<cv::Point> px;
  if (!floorToPixels(cam, ws, corners, 0.0, px))
    return;
  cv::Mat overlay = img.clone();
  cv::fillConvexPoly(overlay, px, colour, cv::LINE_AA);
  cv::addWeighted(overlay, alpha, img, 1.0 - alpha, 0.0, img);
  cv::polylines(img, px, true, colour, 1, cv::LINE_AA);
}

// Text with a dark box behind it, so it reads on any floor.
void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour, double scale = 0.4)
{
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  at.x = std::max(0, std::min(at.x, img.cols - sz.width - 2));
  at.y = std::max(sz.height + 2, std::min(at.y, img.rows - base - 2));
  cv::rectangle(img, cv::Point(at.x - 2, at.y - sz.height - 2), cv::Point(at.x + sz.width + 2, at.y + base + 1), kPanel,
                cv::FILLED);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

cv::Point cellPixel(const TagLocalizer& cam, const fg::WorkspaceGeometry& ws, const fg::Cell& c, bool& ok)
{
  std::vector<cv::Point> px;
  ok = floorToPixels(cam, ws, { ws.cellCentreLocal(c) }, 0.0, px);
  return ok ? px[0] : cv::Point();
}

cv::Point toPixel(const cv::Point2d& apriltag_px)
{
  const cv::Point2d p = apriltagToOpenCv(apriltag_px);
  return cv::Point(cvRound(p.x), cvRound(p.y));
}
}  // namespace

PlanProgress planProgress(const TeamWorkspace& team, const std::vector<PlanAction>& actions,
                          const std::vector<PlanCommitment>& commitments, int step,
                          const std::map<std::string, std::string>& bound)
{
  PlanProgress p;
  for (const auto& r : team.robots)
  {
    p.tools[r.name] = r.tool;
    p.cells[r.name] = r.start;
  }
  // A borrowed robot arrives at the pit stop with no tool (DESIGN section 4).
  for (const auto& a : actions)
    if (isBorrowed(a.robot))
    {
      const std::string name = realName(a.robot, bound);
      if (!p.tools.count(name))
      {
        p.tools[name] = "none";
        p.cells[name] = team.pit_stop;
      }
    }
  std::map<std::string, int> done;
  std::vector<PlanAction> sorted = actions;
  std::stable_sort(sorted.begin(), sorted.end(), [](const PlanAction& a, const PlanAction& b) { return a.t < b.t; });
  std::set<std::string> lent;
  for (const auto& a : sorted)
  {
    const std::string name = realName(a.robot, bound);
    if (a.t == step && a.action == "move")
    {
      ArMove m;
      m.robot = name;
      m.from = p.cells[name];
      m.to = a.to;
      p.moves.push_back(m);
    }
    if (a.t >= step)
    {
      if (a.action == "lend")
        p.transfers.push_back("lend " + name + " at step " + std::to_string(a.t));
      continue;
    }
    if (a.action == "move")
      p.cells[name] = a.to;
    else if (a.action == "change_tool")
      p.tools[name] = a.tool;
    else if (a.action == "process")
      ++done[a.toy];
    else if (a.action == "lend")
      lent.insert(name);
  }
  for (const auto& name : lent)
  {
    p.tools.erase(name);
    p.cells.erase(name);
  }
  for (const auto& c : commitments)
    if (c.kind == "borrow" && c.step >= step)
      p.transfers.push_back("borrow " + std::to_string(c.count) + " " + c.robot_type + " arriving at step " +
                            std::to_string(c.step));
  for (const auto& t : team.toys)
  {
    ArToy toy;
    toy.id = t.id;
    toy.slot = t.slot;
    toy.total = static_cast<int>(team.stages.size());
    toy.done = std::min(done[t.id], toy.total);
    if (toy.done < toy.total)
      toy.next = team.stages[toy.done];
    p.toys.push_back(toy);
  }
  return p;
}

void drawArView(cv::Mat& img, const TagLocalizer& cam, const ArScene& scene)
{
  const fg::WorkspaceGeometry& ws = scene.share.geometry;
  const double c = ws.cell_size;
  const int W = ws.width, H = ws.height;

  for (const auto& cell : scene.share.obstacles)
    fillFloor(img, cam, ws, cellCorners(ws, (cell.x - 1) * c, (cell.y - 1) * c, cell.x * c, cell.y * c), kStatic, 0.35);
  for (const auto& cell : scene.perceived)
    fillFloor(img, cam, ws, cellCorners(ws, (cell.x - 1) * c, (cell.y - 1) * c, cell.x * c, cell.y * c), kPerceived,
              0.35);
  const fg::Cell pit = scene.share.pit_stop;
  fillFloor(img, cam, ws, cellCorners(ws, (pit.x - 1) * c, (pit.y - 1) * c, pit.x * c, pit.y * c), kPit, 0.15);

  for (int x = 0; x <= W; ++x)
    floorLine(img, cam, ws, { x * c, 0.0 }, { x * c, H * c }, kGrid, 1);
  for (int y = 0; y <= H; ++y)
    floorLine(img, cam, ws, { 0.0, y * c }, { W * c, y * c }, kGrid, 1);
  bool ok = false;
  const cv::Point pit_px = cellPixel(cam, ws, pit, ok);
  if (ok)
    label(img, "pit stop", pit_px + cv::Point(-25, cvRound(0.0)), kPit, 0.35);

  // The toys wait on the line north of row H.
  const std::vector<ArToy>& toys = scene.plan.toys;
  for (const auto& t : scene.share.toys)
  {
    const auto it = std::find_if(toys.begin(), toys.end(), [&](const ArToy& a) { return a.id == t.id; });
    const double x0 = (t.slot - 0.8) * c, x1 = (t.slot - 0.2) * c, y0 = H * c + 0.05 * c, y1 = H * c + 0.45 * c;
    fillFloor(img, cam, ws, cellCorners(ws, x0, y0, x1, y1), kToy, 0.5);
    std::vector<cv::Point> px;
    fg::Point2D centre;
    centre.x = (t.slot - 0.5) * c;
    centre.y = H * c + 0.25 * c;
    if (!floorToPixels(cam, ws, { centre }, 0.0, px))
      continue;
    std::string text = t.id;
    if (it != toys.end())
      text += " " + std::to_string(it->done) + "/" + std::to_string(it->total) +
              (it->next.empty() ? " done" : " " + it->next);
    label(img, text, px[0] + cv::Point(-20, -12), kToy, 0.35);
  }

  for (const auto& m : scene.plan.moves)
  {
    bool a = false, b = false;
    const cv::Point from = cellPixel(cam, ws, m.from, a), to = cellPixel(cam, ws, m.to, b);
    if (a && b)
      cv::arrowedLine(img, from, to, kMove, 2, cv::LINE_AA, 0, 0.2);
  }

  for (const auto& corners : scene.other_tags)
  {
    std::vector<cv::Point> px;
    for (const auto& p : corners)
      px.push_back(toPixel(p));
    cv::polylines(img, px, true, kOther, 1, cv::LINE_AA);
  }

  for (const auto& r : scene.robots)
  {
    cv::Point anchor;
    bool have = false;
    if (r.seen && r.has_corners)
    {
      std::vector<cv::Point> px;
      for (const auto& p : r.corners)
        px.push_back(toPixel(p));
      cv::polylines(img, px, true, kSeen, 2, cv::LINE_AA);
      // The first two corners are the tag's bottom edge: mark it so the heading shows.
      cv::line(img, px[0], px[1], cv::Scalar(255, 60, 60), 2, cv::LINE_AA);
      anchor = px[2];
      have = true;
    }
    else if (r.age >= 0.0)
    {
      std::vector<cv::Point3d> at = { cv::Point3d(r.pose.x, r.pose.y, 0.0) };
      const auto px = cam.project(at);
      if (!px.empty())
      {
        anchor = cv::Point(cvRound(px[0].x), cvRound(px[0].y));
        cv::circle(img, anchor, 6, kStale, 1, cv::LINE_AA);
        have = true;
      }
    }
    if (!have)
      continue;
    char text[160];
    std::string extra;
    if (!r.tool.empty())
      extra += " " + r.tool;
    if (r.battery >= 0.0)
    {
      char b[16];
      std::snprintf(b, sizeof(b), " %d%%", static_cast<int>(std::round(r.battery * 100.0)));
      extra += b;
    }
    if (!r.seen && r.age >= 0.0)
    {
      char a[32];
      std::snprintf(a, sizeof(a), " (unseen %.1f s)", r.age);
      extra += a;
    }
    std::snprintf(text, sizeof(text), "%s%s", r.name.c_str(), extra.c_str());
    label(img, text, anchor + cv::Point(6, -6), r.seen ? kSeen : kStale);
  }

  int y = 16;
  label(img, scene.team + (scene.status.empty() ? "" : ": " + scene.status), cv::Point(6, y), kText, 0.45);
  for (const auto& t : scene.plan.transfers)
  {
    y += 16;
    label(img, t, cv::Point(6, y), kPit, 0.4);
  }
  if (!scene.has_plan)
    label(img, "no plan yet", cv::Point(6, y + 16), kStale, 0.4);
}

}  // namespace factory_perception
