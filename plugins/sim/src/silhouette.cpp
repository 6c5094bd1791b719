// The body's exact outline in the image (sim/silhouette.hpp).
#include "sim/silhouette.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::sim {

using softservo::outline::Point;
using softservo::outline::Points;

namespace {

double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }

bool in_triangle(const Point& p, const Point& a, const Point& b, const Point& c) {
  const double d1 = cross(b - a, p - a), d2 = cross(c - b, p - b), d3 = cross(a - c, p - c);
  const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
}

}  // namespace

bool Silhouette::compute(const ElasticBody& body, const PinholeCamera& camera, Points& out) {
  out.clear();
  project_nodes(body, camera);
  if (!find_silhouette_edges(body, camera)) return false;
  split_at_crossings();
  keep_boundary_pieces();
  if (!largest_loop(out)) return false;
  if (camera.has_distortion()) distort(camera, out);
  return true;
}

void Silhouette::project_nodes(const ElasticBody& body, const PinholeCamera& camera) {
  const int N = body.node_count();
  const auto& c = camera.config();
  px_.resize(static_cast<std::size_t>(N));
  depth_.resize(static_cast<std::size_t>(N));
  for (int n = 0; n < N; ++n) {
    const Eigen::Vector3d Xc = camera.to_camera(body.position(n));
    depth_[static_cast<std::size_t>(n)] = Xc.z();
    px_[static_cast<std::size_t>(n)] = {c.fx * Xc.x() / Xc.z() + c.cx, c.fy * Xc.y() / Xc.z() + c.cy};
  }
}

bool Silhouette::find_silhouette_edges(const ElasticBody& body, const PinholeCamera& camera) {
  // The triangles as the renderer draws them, and which face the camera.
  const int N = body.node_count();
  const Eigen::Vector3d C = camera.config().position;
  front_.clear();
  edges_.clear();
  const auto key = [N](int a, int b) { return static_cast<long>(std::min(a, b)) * N + std::max(a, b); };
  for (const auto& q : body.mesh().boundary()) {
    bool visible = true;
    for (int k = 0; k < 4; ++k) visible = visible && depth_[static_cast<std::size_t>(q.nodes[k])] > 1e-6;
    if (!visible) continue;  // crossing the camera plane: not drawn
    const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (const auto& t : tri) {
      const int a = q.nodes[t[0]], b = q.nodes[t[1]], c = q.nodes[t[2]];
      const Eigen::Vector3d P0 = body.position(a), P1 = body.position(b), P2 = body.position(c);
      const bool facing = (P1 - P0).cross(P2 - P0).dot(C - P0) > 0;
      if (facing) front_.push_back({a, b, c});
      for (const auto& e : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}})
        edges_.emplace_back(key(e.first, e.second), facing ? 1 : -1);
    }
  }
  if (front_.empty()) return false;
  // Silhouette edges: their triangles disagree about facing the camera.
  std::sort(edges_.begin(), edges_.end());
  silhouette_.clear();
  for (std::size_t i = 0; i < edges_.size();) {
    std::size_t j = i;
    int facing = 0, turned = 0;
    for (; j < edges_.size() && edges_[j].first == edges_[i].first; ++j) (edges_[j].second > 0 ? facing : turned)++;
    if (facing > 0 && turned > 0)
      silhouette_.emplace_back(static_cast<int>(edges_[i].first / N), static_cast<int>(edges_[i].first % N));
    i = j;
  }
  return true;
}

void Silhouette::split_at_crossings() {
  // Each crossing point is stored once, so the pieces on either side share
  // its id exactly.
  const std::size_t E = silhouette_.size();
  cuts_.assign(E, {});
  for (std::size_t i = 0; i < E; ++i) {
    cuts_[i].emplace_back(0.0, silhouette_[i].first);
    cuts_[i].emplace_back(1.0, silhouette_[i].second);
  }
  for (std::size_t i = 0; i < E; ++i)
    for (std::size_t j = i + 1; j < E; ++j) {
      const auto [a, b] = silhouette_[i];
      const auto [c, d] = silhouette_[j];
      if (a == c || a == d || b == c || b == d) continue;
      const Point p = px_[static_cast<std::size_t>(a)], r = px_[static_cast<std::size_t>(b)] - p;
      const Point q = px_[static_cast<std::size_t>(c)], s = px_[static_cast<std::size_t>(d)] - q;
      const double denom = cross(r, s);
      if (std::fabs(denom) < 1e-14) continue;
      const double t = cross(q - p, s) / denom, u = cross(q - p, r) / denom;
      if (t <= 0 || t >= 1 || u <= 0 || u >= 1) continue;
      const int id = static_cast<int>(px_.size());
      px_.push_back(p + t * r);
      cuts_[i].emplace_back(t, id);
      cuts_[j].emplace_back(u, id);
    }
}

void Silhouette::keep_boundary_pieces() {
  // The pieces on the boundary of the union, oriented with the body's image
  // on their left on screen (counter-clockwise for the outer loop).
  pieces_.clear();
  const auto inside = [&](const Point& p) {
    for (const auto& t : front_)
      if (in_triangle(p, px_[static_cast<std::size_t>(t[0])], px_[static_cast<std::size_t>(t[1])],
                      px_[static_cast<std::size_t>(t[2])]))
        return true;
    return false;
  };
  for (auto& cut : cuts_) {
    std::sort(cut.begin(), cut.end());
    for (std::size_t k = 0; k + 1 < cut.size(); ++k) {
      const int a = cut[k].second, b = cut[k + 1].second;
      const Point pa = px_[static_cast<std::size_t>(a)], pb = px_[static_cast<std::size_t>(b)];
      const Point d = pb - pa;
      const double len = d.norm();
      if (!(len > 1e-12)) continue;
      // "Left on screen" of the direction d (v down) is (d_v, −d_u).
      const Point left = Point(d.y(), -d.x()) / len * 1e-4, mid = 0.5 * (pa + pb);
      const bool l = inside(mid + left), r = inside(mid - left);
      if (l == r) continue;
      pieces_.push_back(l ? Piece{a, b} : Piece{b, a});
    }
  }
}

bool Silhouette::largest_loop(Points& out) {
  // Chain the pieces into loops; keep the largest.
  const std::size_t P = px_.size();
  std::vector<std::vector<int>> leaving(P);
  for (std::size_t k = 0; k < pieces_.size(); ++k)
    leaving[static_cast<std::size_t>(pieces_[k].a)].push_back(static_cast<int>(k));
  used_.assign(pieces_.size(), 0);
  double best = 0.0;
  for (std::size_t k0 = 0; k0 < pieces_.size(); ++k0) {
    if (used_[k0]) continue;
    loop_.clear();
    int k = static_cast<int>(k0);
    bool closed = false;
    while (k >= 0 && !used_[static_cast<std::size_t>(k)]) {
      used_[static_cast<std::size_t>(k)] = 1;
      loop_.push_back(px_[static_cast<std::size_t>(pieces_[static_cast<std::size_t>(k)].a)]);
      const int end = pieces_[static_cast<std::size_t>(k)].b;
      if (end == pieces_[k0].a) {
        closed = true;
        break;
      }
      k = -1;
      for (int cand : leaving[static_cast<std::size_t>(end)])
        if (!used_[static_cast<std::size_t>(cand)]) {
          k = cand;
          break;
        }
    }
    if (!closed || loop_.size() < 3) continue;
    const double area = softservo::outline::screen_area(loop_);
    if (area > best) {
      best = area;
      out.assign(loop_.begin(), loop_.end());
    }
  }
  return !out.empty();
}

void Silhouette::distort(const PinholeCamera& camera, Points& out) {
  // Straight in the ideal image, curved after distortion: 1 px pieces, each
  // point distorted.
  loop_.clear();
  const auto& c = camera.config();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Point a = out[i], b = out[i + 1 == out.size() ? 0 : i + 1];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
    for (int s = 0; s < steps; ++s) {
      const Point p = a + (b - a) * (static_cast<double>(s) / steps);
      loop_.push_back(camera.distort_to_pixel((p.x() - c.cx) / c.fx, (p.y() - c.cy) / c.fy));
    }
  }
  out.assign(loop_.begin(), loop_.end());
}

}  // namespace softservo::sim
