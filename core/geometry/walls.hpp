/// \file walls.hpp
/// Fixed structures as polylines with the repulsive-layer force, eq. (13).
///
/// A wall is a one-sided polyline; the fluid lies on its left (the left normal
/// of each segment's direction points into the water). A particle closer than
/// the layer width d to a segment (its foot on the segment) is pushed along the
/// segment normal with a_n = (beta c0)^2 / d^2 * s, s = d - distance the
/// penetration into the layer. Tangential motion is free (free slip). At a
/// vertex that is convex as seen from the water the pushes of the two segments
/// leave a wedge uncovered; there the push is radial from the vertex. At a
/// concave vertex the two segments' layers overlap and both push, as a corner
/// should. A particle more than d behind a segment (within 2d) has gone
/// through the wall: it is reported as lost. The solid behind a wall must
/// therefore be at least 2d thick.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/vec.hpp"
#include "core/particles/cell_list.hpp"

namespace reefsph {

struct Polyline {
  std::string name;
  std::vector<Vec2> points;
};

/// Eq. (13) parameters.
struct WallLayer {
  double d = 0.0;     // layer width, m
  double beta = 1.0;  // tuning parameter of order one
  double c0 = 0.0;    // speed of sound, m/s
  double stiffness() const { return (beta * c0) * (beta * c0) / (d * d); }
};

class Walls {
 public:
  Walls() = default;
  Walls(std::vector<Polyline> lines, WallLayer layer);

  /// Force on one particle at x.
  struct Contact {
    Vec2 acc = Vec2::Zero();  // m/s^2
    double energy = 0.0;      // spring energy per unit mass, J/kg
    bool lost = false;        // more than d behind a wall
  };
  /// Uses the per-cell lists of bind(); `cell` is the Morton rank of x's cell.
  Contact contact(const Vec2& x, std::size_t cell) const;
  /// Same result, testing every segment and vertex (reference).
  Contact contact_all(const Vec2& x) const;

  /// Build per-cell lists of the features that can reach into each cell.
  /// Moving lines are left out of the lists and tested for every particle.
  /// With near > 0, also the lists keep_off() uses: features within `near`.
  void bind(const CellList<2>& cells, double near = 0.0);

  /// A particle shift dr at x without its part into any wall within the
  /// `near` distance given to bind() (the kernel support): next to a wall the
  /// kernel is cut, the concentration gradient points away from the wall and
  /// a shift down it would press particles into the wall. The part along the
  /// wall, and any part away from it, is kept. Walls are taken in their
  /// stored order, so the result does not depend on the caller.
  Vec2 keep_off(const Vec2& x, std::size_t cell, Vec2 dr) const;

  /// Mark line `index` as moving (a wave paddle); its points are then
  /// displaced by the offset given to move().
  void make_moving(std::size_t index);
  /// Rigid displacement of a moving line from its scene position.
  void move(std::size_t index, const Vec2& offset);
  /// Index of the line with this name, or -1.
  long find(const std::string& name) const;

  /// A wall a particle's kernel is cut by, as a mirror line: a point on it,
  /// its unit normal into the water, and its velocity.
  struct Mirror {
    Vec2 p0 = Vec2::Zero(), n = Vec2::Zero(), v = Vec2::Zero();
    /// Image of a point, and of a velocity (free slip: the normal part
    /// relative to the wall reversed).
    Vec2 image(const Vec2& x) const { return x - 2.0 * (x - p0).dot(n) * n; }
    Vec2 image_velocity(const Vec2& u) const { return u - 2.0 * (u - v).dot(n) * n; }
    double side(const Vec2& x) const { return (x - p0).dot(n); }
  };
  /// The walls whose mirror images fill the kernel of a particle at x: the
  /// nearest segment within `near` (bind()) with x in front of it (by more
  /// than -d) and its foot on it, and a second one at 60 to 120 degrees to it
  /// (a tank's corner, whose quadrant the double image fills).
  struct Mirrors {
    Mirror m[2];
    int count = 0;
  };
  Mirrors mirrors(const Vec2& x, std::size_t cell) const;
  /// Whether mirrors(x, cell) finds any (its count > 0), without building them.
  bool mirrored(const Vec2& x, std::size_t cell) const;
  /// Velocity of a moving line (the paddle's) for its mirror images; zero
  /// until set.
  void set_velocity(std::size_t index, const Vec2& v);

  /// Smallest distance from x to any wall segment, m.
  double distance(const Vec2& x) const;

  const std::vector<Polyline>& lines() const { return lines_; }
  const WallLayer& layer() const { return layer_; }
  bool empty() const { return segments_.empty(); }
  /// Bounding box of all wall points.
  void bounds(Vec2& lo, Vec2& hi) const;

 private:
  struct Segment {
    Vec2 a, t, n;  // start, unit direction, unit left normal
    double len;
  };
  struct Vertex {
    Vec2 p, t_in, t_out;  // vertex, directions of the segments before and after
  };
  /// The segments and convex vertices of one line, [begin, end) in the
  /// arrays below.
  struct LineRange {
    std::size_t seg_begin, seg_end, vtx_begin, vtx_end;
    bool moving = false;
    Vec2 velocity = Vec2::Zero();
    // The line's bounding box where it stands now (move()): a moving line
    // is tested for every particle, and most of them lie beyond its reach.
    Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
    /// Whether a feature of the line can lie within `reach` of x; false
    /// only where none can (the box grown by a little more than reach, so
    /// that a distance rounded below reach is not skipped).
    bool within(const Vec2& x, double reach) const {
      const double r = 1.01 * reach;
      return x.x() >= lo.x() - r && x.x() <= hi.x() + r && x.y() >= lo.y() - r && x.y() <= hi.y() + r;
    }
  };
  /// Set r.lo, r.hi from its segments' present positions.
  void update_box(LineRange& r);
  void add_moving(const Vec2& x, Contact& c) const;
  /// take(segment, velocity, distance) for each segment whose mirror can
  /// fill the kernel at x, in mirrors()' order, until take returns false.
  template <class Take>
  void mirror_candidates(const Vec2& x, std::size_t cell, Take&& take) const;
  void add_vertex(const Vertex& v, const Vec2& x, Contact& c) const;

  std::vector<Polyline> lines_;
  WallLayer layer_;
  std::vector<Segment> segments_;
  std::vector<Vertex> convex_;      // vertices convex as seen from the water
  std::vector<Segment> segments0_;  // scene positions, for moving lines
  std::vector<Vertex> convex0_;
  std::vector<LineRange> ranges_;
  bool any_moving_ = false;
  /// Per cell (by Morton rank), the features within reach, CSR: the
  /// entries start[r] .. start[r + 1] of list are cell r's segments (their
  /// indices), then its vertices (their indices with kVertex set), each in
  /// stored order. One start array for both kinds: at 4 bytes a cell a
  /// start array weighs a byte a particle in a flume whose grid covers the air.
  struct CellFeatures {
    static constexpr std::uint32_t kVertex = std::uint32_t{1} << 31;
    std::vector<std::uint32_t> start, list;
    bool empty() const { return start.empty(); }
    /// seg(i) for each of cell r's segments, then vtx(i) for each of its vertices.
    template <class Seg, class Vtx>
    void for_each(std::size_t r, Seg&& seg, Vtx&& vtx) const {
      auto i = start[r];
      const auto e = start[r + 1];
      for (; i < e && (list[i] & kVertex) == 0; ++i) seg(list[i]);
      for (; i < e; ++i) vtx(list[i] & ~kVertex);
    }
  };
  CellFeatures reach_;  // within the layer's reach (contact())
  // The same within `near` (bind()), for keep_off() and the mirrors.
  double near_ = 0.0;
  CellFeatures near_features_;
};

/// Even-odd point-in-polygon test (polygon given by its vertices).
bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& x);

}  // namespace reefsph
