#include "iso_contour.hpp"

#include <algorithm>

namespace softservo::trackers {

namespace {

// The field with everything outside it below the level.
struct Field {
  const cv::Mat& F;
  float level;
  float at(int x, int y) const {
    if (x < 0 || y < 0 || x >= F.cols || y >= F.rows) return level - 1.0f;
    return F.ptr<float>(y)[x];
  }
  bool in(int x, int y) const { return at(x, y) >= level; }
};

// Cell (cx, cy) has corners TL (cx, cy), TR (cx+1, cy), BR (cx+1, cy+1),
// BL (cx, cy+1) and edges 0 top (TL-TR), 1 right (TR-BR), 2 bottom
// (BL-BR), 3 left (TL-BL). The crossing on an edge is interpolated from
// the same two corners in the same order in both cells that share it, so
// neighbours agree exactly.
outline::Point crossing(const Field& f, int cx, int cy, int edge) {
  int x0 = cx, y0 = cy, x1 = cx + 1, y1 = cy;  // top
  if (edge == 1) {
    x0 = cx + 1;
    y0 = cy;
    x1 = cx + 1;
    y1 = cy + 1;
  } else if (edge == 2) {
    x0 = cx;
    y0 = cy + 1;
    x1 = cx + 1;
    y1 = cy + 1;
  } else if (edge == 3) {
    x0 = cx;
    y0 = cy;
    x1 = cx;
    y1 = cy + 1;
  }
  const double a = f.at(x0, y0), b = f.at(x1, y1);
  const double t = b != a ? std::clamp((f.level - a) / (b - a), 0.0, 1.0) : 0.5;
  return {x0 + t * (x1 - x0), y0 + t * (y1 - y0)};
}

// The edge the line leaves a cell by, having entered by `entry`.
int exit_edge(const Field& f, int cx, int cy, int entry) {
  const bool tl = f.in(cx, cy), tr = f.in(cx + 1, cy), br = f.in(cx + 1, cy + 1), bl = f.in(cx, cy + 1);
  const bool cross[4] = {tl != tr, tr != br, bl != br, tl != bl};
  const bool saddle = tl == br && tr == bl && tl != tr;
  if (!saddle) {
    for (int e = 0; e < 4; ++e)
      if (e != entry && cross[e]) return e;
    return -1;
  }
  // Two lines through the cell: which pairs of edges they join depends on
  // whether the centre (the corners' mean) is inside.
  const float centre = 0.25f * (f.at(cx, cy) + f.at(cx + 1, cy) + f.at(cx + 1, cy + 1) + f.at(cx, cy + 1));
  const bool centre_in = centre >= f.level;
  // Pairing A joins 0-1 and 2-3 (lines around TR and BL); B joins 3-0 and 1-2.
  const bool pairing_a = tl ? centre_in : !centre_in;
  static const int a_pair[4] = {1, 0, 3, 2}, b_pair[4] = {3, 2, 1, 0};
  return pairing_a ? a_pair[entry] : b_pair[entry];
}

}  // namespace

bool trace_outer_iso_line(const cv::Mat& F, float level, int seed_row, const outline::Point& offset,
                          std::size_t max_vertices, outline::Points& out) {
  out.clear();
  const Field f{F, level};
  // The first crossing from the left in the seed row, then in rows further away.
  int sx = -2, sy = -2;
  for (int k = 0; k <= 2 * F.rows && sx < -1; ++k) {
    const int y = seed_row + (k % 2 == 0 ? k / 2 : -(k + 1) / 2);
    if (y < 0 || y >= F.rows) continue;
    for (int x = -1; x < F.cols; ++x)
      if (!f.in(x, y) && f.in(x + 1, y)) {
        sx = x;
        sy = y;
        break;
      }
  }
  if (sx < -1) return false;
  // That crossing is the top edge of cell (sx, sy): walk from it until back.
  int cx = sx, cy = sy, entry = 0;
  do {
    if (out.size() >= max_vertices) {
      out.clear();
      return false;
    }
    out.push_back(crossing(f, cx, cy, entry) + offset);
    const int e = exit_edge(f, cx, cy, entry);
    if (e < 0) {  // cannot happen on a consistent field; refuse rather than loop
      out.clear();
      return false;
    }
    switch (e) {
      case 0:
        --cy;
        entry = 2;
        break;
      case 1:
        ++cx;
        entry = 3;
        break;
      case 2:
        ++cy;
        entry = 0;
        break;
      default:
        --cx;
        entry = 1;
        break;
    }
  } while (!(cx == sx && cy == sy && entry == 0));
  return out.size() >= 3;
}

}  // namespace softservo::trackers
