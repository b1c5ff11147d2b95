/// \file walls.cpp
/// Repulsive-layer walls, eq. (13). See walls.hpp.
#include "core/geometry/walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace reefsph {

namespace {
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
}  // namespace

Walls::Walls(std::vector<Polyline> lines, WallLayer layer) : lines_(std::move(lines)), layer_(layer) {
  for (const auto& pl : lines_) {
    if (pl.points.size() < 2) throw std::invalid_argument("wall '" + pl.name + "' needs at least two points");
    std::vector<Segment> segs;
    for (std::size_t i = 0; i + 1 < pl.points.size(); ++i) {
      const Vec2 a = pl.points[i];
      const Vec2 e = pl.points[i + 1] - a;
      const double len = e.norm();
      if (len <= 0.0) throw std::invalid_argument("wall '" + pl.name + "' has two equal consecutive points");
      const Vec2 t = e / len;
      segs.push_back({a, t, Vec2(-t.y(), t.x()), len});
    }
    LineRange range{segments_.size(), 0, convex_.size(), 0};
    for (std::size_t i = 0; i + 1 < segs.size(); ++i)
      if (cross(segs[i].t, segs[i + 1].t) < 0.0) convex_.push_back({pl.points[i + 1], segs[i].t, segs[i + 1].t});
    segments_.insert(segments_.end(), segs.begin(), segs.end());
    range.seg_end = segments_.size();
    range.vtx_end = convex_.size();
    update_box(range);
    ranges_.push_back(range);
  }
  segments0_ = segments_;
  convex0_ = convex_;
}

long Walls::find(const std::string& name) const {
  for (std::size_t i = 0; i < lines_.size(); ++i)
    if (lines_[i].name == name) return static_cast<long>(i);
  return -1;
}

void Walls::make_moving(std::size_t index) {
  ranges_.at(index).moving = true;
  any_moving_ = true;
}

void Walls::move(std::size_t index, const Vec2& offset) {
  LineRange& r = ranges_.at(index);
  for (std::size_t i = r.seg_begin; i < r.seg_end; ++i) segments_[i].a = segments0_[i].a + offset;
  for (std::size_t i = r.vtx_begin; i < r.vtx_end; ++i) convex_[i].p = convex0_[i].p + offset;
  update_box(r);
}

void Walls::update_box(LineRange& r) {
  // A line's convex vertices are its segments' ends: the segments' box is
  // the line's.
  r.lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  r.hi = -r.lo;
  for (std::size_t i = r.seg_begin; i < r.seg_end; ++i) {
    const Segment& s = segments_[i];
    const Vec2 b = s.a + s.len * s.t;
    r.lo = r.lo.cwiseMin(s.a).cwiseMin(b);
    r.hi = r.hi.cwiseMax(s.a).cwiseMax(b);
  }
}

void Walls::add_vertex(const Vertex& v, const Vec2& x, Contact& c) const {
  const Vec2 rel = x - v.p;
  if (rel.dot(v.t_in) <= 0.0 || rel.dot(v.t_out) >= 0.0) return;  // not in the uncovered wedge
  const double r = rel.norm();
  const double d = layer_.d;
  if (r >= d || r <= 0.0) return;
  const double s = d - r;
  const double k = layer_.stiffness();
  c.acc += (k * s / r) * rel;
  c.energy += 0.5 * k * s * s;
}

namespace {
template <class Seg>
void segment_contact(const Seg& s, const Vec2& x, double d, double k, Walls::Contact& c) {
  const Vec2 rel = x - s.a;
  const double along = rel.dot(s.t);
  if (along < 0.0 || along > s.len) return;
  const double dist = rel.dot(s.n);
  if (dist >= d || dist <= -2.0 * d) return;
  const double pen = d - dist;
  c.acc += (k * pen) * s.n;
  c.energy += 0.5 * k * pen * pen;
  if (dist < -d) c.lost = true;
}
}  // namespace

Walls::Contact Walls::contact_all(const Vec2& x) const {
  Contact c;
  const double d = layer_.d, k = layer_.stiffness();
  for (const auto& s : segments_) segment_contact(s, x, d, k, c);
  for (const auto& v : convex_) add_vertex(v, x, c);
  return c;
}

Walls::Contact Walls::contact(const Vec2& x, std::size_t cell) const {
  Contact c;
  if (reach_.empty()) return contact_all(x);
  const double d = layer_.d, k = layer_.stiffness();
  reach_.for_each(
      cell, [&](std::uint32_t i) { segment_contact(segments_[i], x, d, k, c); },
      [&](std::uint32_t i) { add_vertex(convex_[i], x, c); });
  if (any_moving_) add_moving(x, c);
  return c;
}

void Walls::add_moving(const Vec2& x, Contact& c) const {
  const double d = layer_.d, k = layer_.stiffness();
  for (const auto& r : ranges_) {
    // The force reaches d into the water and the loss check 2d behind.
    if (!r.moving || !r.within(x, 2.0 * d)) continue;
    for (std::size_t i = r.seg_begin; i < r.seg_end; ++i) segment_contact(segments_[i], x, d, k, c);
    for (std::size_t i = r.vtx_begin; i < r.vtx_end; ++i) add_vertex(convex_[i], x, c);
  }
}

void Walls::bind(const CellList<2>& cells, double near) {
  const Grid<2>& grid = cells.grid();
  const std::size_t nc = grid.cells();
  if (segments_.size() >= CellFeatures::kVertex || convex_.size() >= CellFeatures::kVertex)
    throw std::runtime_error("walls: too many segments to list by cell");
  auto build = [&](double reach, CellFeatures& out) {
    // fn(r, entry) for every cell r each static feature can reach: every
    // segment, then every vertex, in stored order, so that each cell's
    // entries are its segments, then its vertices, in stored order.
    auto each = [&](auto&& fn) {
      auto mark = [&](Vec2 lo, Vec2 hi, std::uint32_t entry) {
        lo.array() -= reach;
        hi.array() += reach;
        std::array<int, 2> c0{grid.coord(0, lo.x()), grid.coord(1, lo.y())};
        std::array<int, 2> c1{grid.coord(0, hi.x()), grid.coord(1, hi.y())};
        for (int iy = c0[1]; iy <= c1[1]; ++iy)
          for (int ix = c0[0]; ix <= c1[0]; ++ix) fn(cells.rank_of({ix, iy}), entry);
      };
      for (const auto& r : ranges_) {
        if (r.moving) continue;
        for (auto i = r.seg_begin; i < r.seg_end; ++i) {
          const auto& s = segments_[i];
          const Vec2 b = s.a + s.len * s.t;
          mark(s.a.cwiseMin(b), s.a.cwiseMax(b), static_cast<std::uint32_t>(i));
        }
      }
      for (const auto& r : ranges_)
        if (!r.moving)
          for (auto i = r.vtx_begin; i < r.vtx_end; ++i)
            mark(convex_[i].p, convex_[i].p, static_cast<std::uint32_t>(i) | CellFeatures::kVertex);
    };
    // Counted, then placed: start[r + 1] counts cell r's entries, then
    // (summed) is where they begin, then (placed) where they end, which is
    // where cell r + 1's begin, so start shifted by one is the CSR.
    out.start.assign(nc + 1, 0);
    each([&](std::size_t r, std::uint32_t) { ++out.start[r + 1]; });
    std::uint32_t total = 0;
    for (std::size_t r = 1; r <= nc; ++r) {
      const std::uint32_t k = out.start[r];
      out.start[r] = total;
      total += k;
    }
    out.list.assign(total, 0);
    each([&](std::size_t r, std::uint32_t entry) { out.list[out.start[r + 1]++] = entry; });
  };
  // A feature can act in a cell if the cell box, grown by 2d (the reach of
  // the force and of the loss check), meets the feature's bounding box.
  build(2.0 * layer_.d, reach_);
  near_ = near;
  if (near > 0.0) build(near, near_features_);
}

namespace {
/// Remove from dr its part along -n (into the wall whose water-side normal is n).
void drop_into(const Vec2& n, Vec2& dr) {
  const double into = dr.dot(n);
  if (into < 0.0) dr -= into * n;
}
template <class Seg>
void keep_off_segment(const Seg& s, const Vec2& x, double near, Vec2& dr) {
  const Vec2 rel = x - s.a;
  const double along = rel.dot(s.t);
  if (along < 0.0 || along > s.len) return;
  const double dist = rel.dot(s.n);
  if (dist < near && dist > -near) drop_into(s.n, dr);
}
template <class Vtx>
void keep_off_vertex(const Vtx& v, const Vec2& x, double near, Vec2& dr) {
  const Vec2 rel = x - v.p;
  const double r = rel.norm();
  // Only the wedge the two segments leave uncovered (the feet fall off both).
  if (r >= near || r <= 0.0 || rel.dot(v.t_in) <= 0.0 || rel.dot(v.t_out) >= 0.0) return;
  drop_into(rel / r, dr);
}
}  // namespace

void Walls::set_velocity(std::size_t index, const Vec2& v) { ranges_.at(index).velocity = v; }

template <class Take>
void Walls::mirror_candidates(const Vec2& x, std::size_t cell, Take&& take) const {
  auto consider = [&](const Segment& s, const Vec2& v) {
    const Vec2 rel = x - s.a;
    const double along = rel.dot(s.t);
    if (along < 0.0 || along > s.len) return true;
    const double delta = rel.dot(s.n);
    if (delta < -layer_.d || delta >= near_) return true;
    return take(s, v, delta);
  };
  const auto& nf = near_features_;
  for (auto i = nf.start[cell]; i < nf.start[cell + 1] && (nf.list[i] & CellFeatures::kVertex) == 0; ++i)
    if (!consider(segments_[nf.list[i]], Vec2::Zero())) return;
  if (any_moving_)
    for (const auto& r : ranges_) {
      if (!r.moving || !r.within(x, std::max(near_, layer_.d))) continue;
      for (std::size_t i = r.seg_begin; i < r.seg_end; ++i)
        if (!consider(segments_[i], r.velocity)) return;
    }
}

bool Walls::mirrored(const Vec2& x, std::size_t cell) const {
  if (near_ <= 0.0) return false;
  bool found = false;
  mirror_candidates(x, cell, [&](const Segment&, const Vec2&, double) {
    found = true;
    return false;  // one is enough
  });
  return found;
}

Walls::Mirrors Walls::mirrors(const Vec2& x, std::size_t cell) const {
  Mirrors out;
  if (near_ <= 0.0) return out;
  // The qualifying segments in a fixed order (static lists, then moving
  // lines), so the choice does not depend on the caller; ties keep the first.
  constexpr int kMax = 8;
  Mirror cand[kMax];
  double dist[kMax];
  int n = 0;
  mirror_candidates(x, cell, [&](const Segment& s, const Vec2& v, double delta) {
    if (n == kMax) return false;
    cand[n] = Mirror{s.a, s.n, v};
    dist[n++] = std::max(delta, 0.0);
    return true;
  });
  if (n == 0) return out;
  int first = 0;
  for (int i = 1; i < n; ++i)
    if (dist[i] < dist[first]) first = i;
  out.m[0] = cand[first];
  out.count = 1;
  int second = -1;
  for (int i = 0; i < n; ++i)
    if (std::abs(cand[i].n.dot(cand[first].n)) < 0.5 && (second < 0 || dist[i] < dist[second])) second = i;
  if (second >= 0) {
    out.m[1] = cand[second];
    out.count = 2;
  }
  return out;
}

Vec2 Walls::keep_off(const Vec2& x, std::size_t cell, Vec2 dr) const {
  if (near_ <= 0.0) return dr;
  near_features_.for_each(
      cell, [&](std::uint32_t i) { keep_off_segment(segments_[i], x, near_, dr); },
      [&](std::uint32_t i) { keep_off_vertex(convex_[i], x, near_, dr); });
  if (any_moving_)
    for (const auto& r : ranges_) {
      if (!r.moving || !r.within(x, near_)) continue;
      for (std::size_t i = r.seg_begin; i < r.seg_end; ++i) keep_off_segment(segments_[i], x, near_, dr);
      for (std::size_t i = r.vtx_begin; i < r.vtx_end; ++i) keep_off_vertex(convex_[i], x, near_, dr);
    }
  return dr;
}

double Walls::distance(const Vec2& x) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : segments_) {
    const Vec2 rel = x - s.a;
    const double along = std::clamp(rel.dot(s.t), 0.0, s.len);
    best = std::min(best, (rel - along * s.t).norm());
  }
  return best;
}

void Walls::bounds(Vec2& lo, Vec2& hi) const {
  lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const auto& pl : lines_)
    for (const auto& p : pl.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
}

bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& x) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > x.y()) != (b.y() > x.y())) {
      const double xc = a.x() + (x.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x.x() < xc) inside = !inside;
    }
  }
  return inside;
}

}  // namespace reefsph
