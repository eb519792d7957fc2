#include "grft/rft3d/body.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <queue>
#include <unordered_map>
#include <utility>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::rft3d {

namespace {

/// The most triangles a primitive or a refinement may produce.
constexpr double kMaxTriangles = 5e6;
/// A triangle whose area is below this fraction of the squared diagonal of
/// the mesh's bounding box has "zero area".
constexpr double kZeroAreaFraction = 1e-12;
/// An edge up to h (1 + kEdgeSlack) long counts as "not longer than h": the
/// round-off of L / n or of a chord must not split a boundary edge.
constexpr double kEdgeSlack = 1e-9;
/// Largest angle one edge of a circular profile may span (8 around a circle).
constexpr double kMaxArcStep = kPi / 4;

using Vec2 = Eigen::Vector2d;  // (x, z) in a profile

std::string Num(double v) { return FormatNumber(v); }
std::string Mm(double h) { return FormatNumber(h * 1e3) + " mm"; }
std::string Text(const Vec3& v) {
  return "(" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + ")";
}

void RequirePositive(double v, const char* field, const std::string& where,
                     const char* unit = " m") {
  if (!(v > 0) || !std::isfinite(v))
    throw Error(where + ": " + field + " = " + Num(v) + unit + " must be positive and finite");
}

/// Refuses a body of more than kMaxTriangles (before anything is allocated).
void CheckBudget(double triangles, const std::string& where, double h) {
  if (!(triangles <= kMaxTriangles))
    throw Error(where + ": h = " + Num(h) + " m gives about " + Num(std::ceil(triangles)) +
                " triangles, more than the 5e6 allowed (use a larger h)");
}

/// Number of pieces of at most h for a length (at least `at_least`); a double
/// so that an absurd count is caught by CheckBudget before any int cast.
double Pieces(double length, double h, double at_least = 1) {
  return std::max(at_least, std::ceil(length / h));
}

/// (cos, sin) of 2π k / n, exact at the quarter turns (so the vertices of a
/// circle with 4 | n on the axes have coordinates exactly 0 and ±1).
Vec2 CosSinTurn(long k, long n) {
  k %= n;
  if (k < 0) k += n;
  if ((4 * k) % n == 0) {
    switch ((4 * k) / n) {
      case 0:
        return {1, 0};
      case 1:
        return {0, 1};
      case 2:
        return {-1, 0};
      default:
        return {0, -1};
    }
  }
  const double a = 2 * kPi * static_cast<double>(k) / static_cast<double>(n);
  return {std::cos(a), std::sin(a)};
}

double Cross2(const Vec2& a, const Vec2& b, const Vec2& c) {  // (b − a) × (c − a)
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

std::uint64_t EdgeKey(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

// ---- Conforming longest-edge refinement ------------------------------------

/// Repeatedly splits the globally longest edge longer than `h_split` at its
/// midpoint, bisecting every triangle that uses it from the opposite vertex
/// ((p, q, r) with edge p→q becomes (p, m, r) and (m, q, r): orientation
/// kept). As that edge is the longest of every triangle using it, each split
/// is a longest-edge bisection, which keeps the smallest angle at least half
/// the initial smallest angle (Rosenberg & Stenger 1975) and terminates;
/// every triangle on the edge is split with one shared midpoint, so the mesh
/// stays conforming (a closed manifold stays closed, for any number of
/// triangles on an edge). Edges no longer than h_split are never split: an
/// extruded primitive's cap relies on this to keep its boundary (the side
/// walls' vertices). Only the long edges are tracked (edge → triangles), so
/// the memory is that of the coarse part of the mesh.
void RefineLongEdges(Mesh& m, double h_split, const std::string& where, double h) {
  std::unordered_map<std::uint64_t, std::vector<int>> long_edges;
  std::priority_queue<std::pair<double, std::uint64_t>> queue;  // longest first
  auto add = [&](int a, int b, int t) {
    const double len = (m.vertices[a] - m.vertices[b]).norm();
    if (!(len > h_split)) return;
    auto [it, inserted] = long_edges.try_emplace(EdgeKey(a, b));
    it->second.push_back(t);
    if (inserted) queue.emplace(len, it->first);
  };
  for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) add(m.triangles[t][k], m.triangles[t][(k + 1) % 3], t);

  while (!queue.empty()) {
    const std::uint64_t key = queue.top().second;
    queue.pop();
    auto it = long_edges.find(key);
    if (it == long_edges.end()) continue;  // (each edge is queued once; defensive)
    const std::vector<int> tris = std::move(it->second);
    long_edges.erase(it);
    const int a = static_cast<int>(key >> 32);
    const int b = static_cast<int>(key & 0xffffffffu);
    const int mid = static_cast<int>(m.vertices.size());
    m.vertices.push_back(0.5 * (m.vertices[a] + m.vertices[b]));
    for (const int t : tris) {
      const std::array<int, 3> tri = m.triangles[t];
      int k = 0;
      while (k < 3 &&
             !((tri[k] == a && tri[(k + 1) % 3] == b) || (tri[k] == b && tri[(k + 1) % 3] == a)))
        ++k;
      assert(k < 3);
      const int p = tri[k], q = tri[(k + 1) % 3], r = tri[(k + 2) % 3];
      const int t2 = static_cast<int>(m.triangles.size());
      m.triangles[t] = {p, mid, r};
      m.triangles.push_back({mid, q, r});
      if (auto e = long_edges.find(EdgeKey(q, r)); e != long_edges.end())
        std::replace(e->second.begin(), e->second.end(), t, t2);  // (q, r) moved to t2
      add(p, mid, t);
      add(mid, q, t2);
      add(mid, r, t);
      add(mid, r, t2);
    }
    if (static_cast<double>(m.triangles.size()) > kMaxTriangles)
      CheckBudget(static_cast<double>(m.triangles.size()), where, h);
  }
}

// ---- Extruded primitives ---------------------------------------------------

/// A planar triangulation in the x-z plane (v holds (x, z)): the profile is
/// vertices 0 .. n_profile − 1 in order (closed, counter-clockwise in (x, z),
/// i.e. seen from −y), the others are interior; triangles are
/// counter-clockwise in (x, z).
struct Cap {
  std::vector<Vec2> v;
  std::vector<std::array<int, 3>> t;
  int n_profile = 0;

  int Add(const Vec2& p) {
    v.push_back(p);
    return static_cast<int>(v.size()) - 1;
  }
  void Triangle(int a, int b, int c) {
    assert(Cross2(v[a], v[b], v[c]) > 0);
    t.push_back({a, b, c});
  }
  /// A convex quad (corners in cyclic order, either sense) split about its
  /// centre into four triangles: each edge centre–corner is at most the
  /// quad's longest side, so the cell's triangles are no coarser than it.
  void Cell(int a, int b, int c, int d) {
    std::array<int, 4> q{a, b, c, d};
    const double area2 = Cross2(v[a], v[b], v[c]) + Cross2(v[a], v[c], v[d]);
    if (area2 < 0) std::swap(q[1], q[3]);
    const int m = Add(0.25 * (v[a] + v[b] + v[c] + v[d]));
    for (int k = 0; k < 4; ++k) Triangle(m, q[k], q[(k + 1) % 4]);
  }
};

/// The outline of a convex region about the origin, as pieces (arcs of
/// circles centred on the origin, angles from +x toward +z, or straight
/// segments), for the inner rings of DiskRings.
struct Piece {
  bool arc = true;
  double radius = 0, theta0 = 0, theta1 = 0;  // arc
  Vec2 p = Vec2::Zero(), q = Vec2::Zero();    // segment p → q
};

/// The points of the outline scaled by `scale`, each piece cut into pieces
/// of at most s (arcs also of at most kMaxArcStep), counter-clockwise.
std::vector<Vec2> RingPoints(const std::vector<Piece>& outline, double scale, double s) {
  std::vector<Vec2> out;
  for (const Piece& pc : outline) {
    if (pc.arc) {
      const double span = pc.theta1 - pc.theta0;
      const int n =
          static_cast<int>(Pieces(pc.radius * scale * span, s, std::ceil(span / kMaxArcStep)));
      for (int k = 0; k < n; ++k) {
        const double a = pc.theta0 + span * k / n;
        out.push_back(pc.radius * scale * Vec2(std::cos(a), std::sin(a)));
      }
    } else {
      const int n = static_cast<int>(Pieces((pc.q - pc.p).norm() * scale, s));
      for (int k = 0; k < n; ++k)
        out.push_back(scale * (pc.p + (pc.q - pc.p) * (static_cast<double>(k) / n)));
    }
  }
  return out;
}

/// Triangulates the band between two nested rings (closed, counter-clockwise
/// about the origin): a merge of the two rings by polar angle, each step
/// advancing the ring whose next vertex comes first.
void Zip(Cap& cap, const std::vector<int>& in, const std::vector<int>& out) {
  const int ni = static_cast<int>(in.size()), no = static_cast<int>(out.size());
  auto angle = [&](int v) { return std::atan2(cap.v[v].y(), cap.v[v].x()); };
  auto wrap = [](double a) {  // into (−π, π]
    while (a > kPi) a -= 2 * kPi;
    while (a <= -kPi) a += 2 * kPi;
    return a;
  };
  // Unwrapped, increasing angles; the outer ring starts at its vertex nearest
  // in angle to in[0].
  std::vector<double> ai(ni + 1), ao(no + 1);
  ai[0] = angle(in[0]);
  for (int k = 1; k < ni; ++k)
    ai[k] = ai[k - 1] + std::fmod(angle(in[k]) - ai[k - 1] + 4 * kPi, 2 * kPi);
  ai[ni] = ai[0] + 2 * kPi;
  int o0 = 0;
  for (int k = 1; k < no; ++k)
    if (std::fabs(wrap(angle(out[k]) - ai[0])) < std::fabs(wrap(angle(out[o0]) - ai[0]))) o0 = k;
  ao[0] = ai[0] + wrap(angle(out[o0]) - ai[0]);
  for (int k = 1; k < no; ++k) {
    const double a = angle(out[(o0 + k) % no]);
    ao[k] = ao[k - 1] + std::fmod(a - ao[k - 1] + 4 * kPi, 2 * kPi);
  }
  ao[no] = ao[0] + 2 * kPi;
  int i = 0, o = 0;
  while (i < ni || o < no) {
    const bool advance_inner = o == no || (i < ni && ai[i + 1] <= ao[o + 1]);
    const int vi = in[i % ni], vo = out[(o0 + o) % no];
    if (advance_inner) {
      cap.Triangle(vi, vo, in[(i + 1) % ni]);
      ++i;
    } else {
      cap.Triangle(vi, vo, out[(o0 + o + 1) % no]);
      ++o;
    }
  }
}

/// Triangulates a convex region about the origin whose boundary vertices are
/// `boundary` (already in the cap, counter-clockwise) and whose outline is
/// `outline` (extent r_max): a centre vertex, rings that are the outline
/// scaled by j / J (J = ceil(r_max / 0.8 h), vertices about 0.85 h apart),
/// a fan from the centre to the first ring and zips between rings, the last
/// ring being the boundary. The edges of this are about h; the cap is then
/// refined (RefineLongEdges) wherever one is longer.
void DiskRings(Cap& cap, const std::vector<int>& boundary, const std::vector<Piece>& outline,
               double r_max, double h) {
  const int rings = static_cast<int>(Pieces(r_max, 0.8 * h));
  const int centre = cap.Add(Vec2::Zero());
  std::vector<int> prev;
  for (int j = 1; j <= rings; ++j) {
    std::vector<int> ring;
    if (j == rings) {
      ring = boundary;
    } else {
      for (const Vec2& p : RingPoints(outline, static_cast<double>(j) / rings, 0.85 * h))
        ring.push_back(cap.Add(p));
    }
    if (j == 1) {
      for (std::size_t k = 0; k < ring.size(); ++k)
        cap.Triangle(centre, ring[k], ring[(k + 1) % ring.size()]);
    } else {
      Zip(cap, prev, ring);
    }
    prev = std::move(ring);
  }
}

/// The closed surface of the profile extruded from y = −wy/2 to +wy/2:
/// side walls of cells (profile edge × y strip, ceil(wy / h) strips) split
/// about their centres, and the cap (refined so that its edges are <= h; its
/// profile edges, already <= h, stay) at both ends on the side walls' first
/// and last rows of vertices. The cap's counter-clockwise (x, z) triangles
/// have normal −y ((b − a) × (c − a) has y component −(2D cross)): as they
/// are for the cap at −wy/2, reversed for the one at +wy/2. A side cell
/// a0 = (P_k, y_j), b0 = (P_k+1, y_j), a1 = (P_k, y_j+1), b1 = (P_k+1, y_j+1)
/// traversed a0 → a1 → b1 → b0 has normal ∝ (e_z, 0, −e_x) for the profile
/// edge e = P_k+1 − P_k, which for a counter-clockwise profile points out.
Body Extrude(Cap cap, double wy, double h, const std::string& name) {
  const int np = cap.n_profile;
  {
    double area2 = 0;
    for (int k = 0; k < np; ++k) {
      const Vec2 &p = cap.v[k], &q = cap.v[(k + 1) % np];
      area2 += p.x() * q.y() - q.x() * p.y();
    }
    assert(area2 > 0);  // counter-clockwise profile
    (void)area2;
  }
  // Refine the cap's interior where an edge is longer than h.
  Mesh flat;
  for (const Vec2& p : cap.v) flat.vertices.emplace_back(p.x(), 0.0, p.y());
  flat.triangles = cap.t;
  RefineLongEdges(flat, h * (1 + kEdgeSlack), name, h);

  const int ny = static_cast<int>(Pieces(wy, h));
  Mesh mesh;
  auto row_vertex = [np](int j, int k) { return j * np + (k % np); };
  for (int j = 0; j <= ny; ++j) {
    const double y = j == ny ? wy / 2 : -wy / 2 + wy * j / ny;
    for (int k = 0; k < np; ++k) mesh.vertices.emplace_back(cap.v[k].x(), y, cap.v[k].y());
  }
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < np; ++k) {
      const int a0 = row_vertex(j, k), b0 = row_vertex(j, k + 1);
      const int a1 = row_vertex(j + 1, k), b1 = row_vertex(j + 1, k + 1);
      const int c = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(
          0.25 * (mesh.vertices[a0] + mesh.vertices[b0] + mesh.vertices[a1] + mesh.vertices[b1]));
      const std::array<int, 4> cycle{a0, a1, b1, b0};
      for (int q = 0; q < 4; ++q) mesh.triangles.push_back({c, cycle[q], cycle[(q + 1) % 4]});
    }
  for (const bool top : {false, true}) {
    const double y = top ? wy / 2 : -wy / 2;
    std::vector<int> index(flat.vertices.size());
    for (std::size_t v = 0; v < flat.vertices.size(); ++v) {
      if (static_cast<int>(v) < np) {
        index[v] = row_vertex(top ? ny : 0, static_cast<int>(v));
      } else {
        index[v] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.emplace_back(flat.vertices[v].x(), y, flat.vertices[v].z());
      }
    }
    for (const auto& t : flat.triangles) {
      if (top)
        mesh.triangles.push_back({index[t[0]], index[t[2]], index[t[1]]});
      else
        mesh.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
    }
  }
  CheckBudget(static_cast<double>(mesh.triangles.size()), name, h);
  return BodyFromMesh(std::move(mesh), name, name);
}

/// Triangles of an extrusion whose profile has `np` vertices and area `area`
/// (an over-estimate for the caps, for CheckBudget).
double ExtrusionBudget(double np, double area, double wy, double h) {
  return 4 * np * Pieces(wy, h) + 2 * (8 * area / (h * h) + 4 * np);
}

/// Rectangle lx × lz centred on the origin of the (x, z) plane as a cap: an
/// nx × nz grid of cells split about their centres.
Cap RectangleCap(double lx, double lz, int nx, int nz) {
  Cap cap;
  std::vector<std::vector<int>> g(nx + 1, std::vector<int>(nz + 1, -1));
  auto at = [&](int i, int j) {
    return Vec2(i == nx ? lx / 2 : -lx / 2 + lx * i / nx, j == nz ? lz / 2 : -lz / 2 + lz * j / nz);
  };
  // Profile, counter-clockwise: bottom (+x), right (+z), top (−x), left (−z).
  for (int i = 0; i < nx; ++i) g[i][0] = cap.Add(at(i, 0));
  for (int j = 0; j < nz; ++j) g[nx][j] = cap.Add(at(nx, j));
  for (int i = nx; i > 0; --i) g[i][nz] = cap.Add(at(i, nz));
  for (int j = nz; j > 0; --j) g[0][j] = cap.Add(at(0, j));
  cap.n_profile = static_cast<int>(cap.v.size());
  for (int i = 1; i < nx; ++i)
    for (int j = 1; j < nz; ++j) g[i][j] = cap.Add(at(i, j));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nz; ++j) cap.Cell(g[i][j], g[i + 1][j], g[i + 1][j + 1], g[i][j + 1]);
  return cap;
}

std::string BoxName(const char* kind, double lx, double ly, double lz, double h) {
  return std::string(kind) + " " + Num(lx) + " x " + Num(ly) + " x " + Num(lz) + " m, h = " + Mm(h);
}

Body Box(double lx, double ly, double lz, double h, const std::string& name,
         const std::string& where) {
  const double nx = Pieces(lx, h), ny = Pieces(ly, h), nz = Pieces(lz, h);
  CheckBudget(8 * (nx * ny + ny * nz + nx * nz), where, h);
  return Extrude(RectangleCap(lx, lz, static_cast<int>(nx), static_cast<int>(nz)), ly, h, name);
}

Body Cylinder(double r, double ly, double h, const std::string& name, const std::string& where) {
  const double quarter = Pieces(2 * kPi * r, 4 * h, 2);
  CheckBudget(ExtrusionBudget(4 * quarter, kPi * r * r, ly, h), where, h);
  const int n = 4 * static_cast<int>(quarter);
  Cap cap;
  for (int k = 0; k < n; ++k) cap.Add(r * CosSinTurn(k, n));
  cap.n_profile = n;
  std::vector<int> boundary(n);
  for (int k = 0; k < n; ++k) boundary[k] = k;
  Piece circle;
  circle.radius = r;
  circle.theta1 = 2 * kPi;
  DiskRings(cap, boundary, {circle}, r, h);
  return Extrude(std::move(cap), ly, h, name);
}

}  // namespace

// ---- Body ---------------------------------------------------------------

double Body::TotalArea() const {
  double a = 0;
  for (const Element& e : elements) a += e.area_m2;
  return a;
}

Vec3 Body::MinCorner() const {
  if (mesh.vertices.empty()) return Vec3::Zero();
  Vec3 m = mesh.vertices.front();
  for (const Vec3& v : mesh.vertices) m = m.cwiseMin(v);
  return m;
}

Vec3 Body::MaxCorner() const {
  if (mesh.vertices.empty()) return Vec3::Zero();
  Vec3 m = mesh.vertices.front();
  for (const Vec3& v : mesh.vertices) m = m.cwiseMax(v);
  return m;
}

Body BodyFromMesh(Mesh mesh, std::string name, const std::string& source) {
  const int nv = static_cast<int>(mesh.vertices.size());
  if (mesh.triangles.empty()) throw Error(source + ": the mesh has no triangles");
  std::vector<char> used(mesh.vertices.size(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const int i : mesh.triangles[t]) {
      if (i < 0 || i >= nv)
        throw Error(source + ": triangle " + std::to_string(t + 1) + " has vertex index " +
                    std::to_string(i) + " outside [0, " + std::to_string(nv - 1) + "] (" +
                    std::to_string(nv) + " vertices)");
      if (!mesh.vertices[i].allFinite())
        throw Error(source + ": triangle " + std::to_string(t + 1) + " has a non-finite vertex " +
                    Text(mesh.vertices[i]) + " (vertex " + std::to_string(i + 1) + ")");
      used[i] = 1;
    }
  for (int i = 0; i < nv; ++i)
    if (!used[i] && !mesh.vertices[i].allFinite())
      throw Error(source + ": vertex " + std::to_string(i + 1) + " " + Text(mesh.vertices[i]) +
                  " is not finite");
  Vec3 lo = mesh.vertices.front(), hi = lo;
  for (const Vec3& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double diag2 = (hi - lo).squaredNorm();

  Body body;
  body.name = std::move(name);
  body.elements.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
    const Vec3 cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (!(area > 0) || area < kZeroAreaFraction * diag2)
      throw Error(source + ": triangle " + std::to_string(t + 1) + " has zero area (" + Num(area) +
                  " m^2, below 1e-12 times the squared bounding-box diagonal " + Num(diag2) +
                  " m^2): vertices " + Text(a) + ", " + Text(b) + ", " + Text(c));
    Element e;
    e.center = (a + b + c) / 3.0;
    e.normal = cross / cross.norm();
    e.area_m2 = area;
    body.elements.push_back(e);
  }
  body.mesh = std::move(mesh);
  return body;
}

void CheckClosedManifold(const Mesh& mesh, const std::string& source) {
  // Per undirected edge: how often it is traversed low → high and high → low.
  std::unordered_map<std::uint64_t, std::pair<int, int>> uses;
  uses.reserve(mesh.triangles.size() * 2);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      auto& u = uses[EdgeKey(a, b)];
      (a < b ? u.first : u.second) += 1;
    }
  long open = 0, non_manifold = 0, misoriented = 0;
  for (const auto& [key, u] : uses) {
    const int n = u.first + u.second;
    if (n == 1)
      ++open;
    else if (n > 2)
      ++non_manifold;
    else if (u.first != 1)
      ++misoriented;  // two uses in the same direction
  }
  const long bad = open + non_manifold + misoriented;
  if (bad > 0) {
    // The first bad edge in triangle order (deterministic).
    std::string first;
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3 && first.empty(); ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        const auto& u = uses.at(EdgeKey(a, b));
        const int n = u.first + u.second;
        if (n == 2 && u.first == 1) continue;
        first = "the first, from " + Text(mesh.vertices[a]) + " to " + Text(mesh.vertices[b]) +
                ", is " +
                (n == 1  ? std::string("used by 1 triangle only (a hole: open surface)")
                 : n > 2 ? "shared by " + std::to_string(n) + " triangles (non-manifold)"
                         : std::string("traversed in the same direction by both its triangles "
                                       "(inconsistent orientation)"));
      }
      if (!first.empty()) break;
    }
    throw Error(source + ": the surface is not closed, manifold and consistently oriented: " +
                std::to_string(bad) + " bad edge" + (bad == 1 ? "" : "s") + " of " +
                std::to_string(uses.size()) + " (" + std::to_string(open) + " open, " +
                std::to_string(non_manifold) + " non-manifold, " + std::to_string(misoriented) +
                " misoriented); " + first);
  }
  const double volume = EnclosedVolume(mesh);
  if (!(volume > 0))
    throw Error(source + ": the enclosed volume is " + Num(volume) +
                " m^3 <= 0: the triangles' normals point inward (each triangle's vertices must "
                "be counter-clockwise seen from outside the body)");
}

double EnclosedVolume(const Mesh& mesh) {
  if (mesh.vertices.empty()) return 0;
  // Relative to the bounding-box centre (less round-off than the origin for a
  // body far from it; the same value for a closed surface).
  Vec3 lo = mesh.vertices.front(), hi = lo;
  for (const Vec3& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 o = 0.5 * (lo + hi);
  double six_v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o, b = mesh.vertices[t[1]] - o,
               c = mesh.vertices[t[2]] - o;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6;
}

Mesh RefineMesh(const Mesh& mesh, double h) {
  RequirePositive(h, "h", "RefineMesh");
  const int nv = static_cast<int>(mesh.vertices.size());
  double area = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (const int i : tri)
      if (i < 0 || i >= nv)
        throw Error("RefineMesh: triangle " + std::to_string(t + 1) + " has vertex index " +
                    std::to_string(i) + " outside [0, " + std::to_string(nv - 1) + "]");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0])
      throw Error("RefineMesh: triangle " + std::to_string(t + 1) + " repeats a vertex");
    area += 0.5 * (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                      .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]])
                      .norm();
  }
  // A triangle with edges <= h has area <= (√3/4) h²: a lower bound on the
  // count, to refuse an absurd h before working.
  CheckBudget(area / (std::sqrt(3.0) / 4 * h * h), "RefineMesh", h);
  Mesh out = mesh;
  RefineLongEdges(out, h * (1 + kEdgeSlack), "RefineMesh", h);
  return out;
}

// ---- Primitives -----------------------------------------------------------

Body MakePlate(double lx, double wy, double tz, double h) {
  const std::string where = "MakePlate";
  RequirePositive(lx, "lx", where);
  RequirePositive(wy, "wy", where);
  RequirePositive(tz, "tz", where);
  RequirePositive(h, "h", where);
  return Box(lx, wy, tz, h, BoxName("plate", lx, wy, tz, h), where);
}

Body MakeBox(double lx, double ly, double lz, double h) {
  const std::string where = "MakeBox";
  RequirePositive(lx, "lx", where);
  RequirePositive(ly, "ly", where);
  RequirePositive(lz, "lz", where);
  RequirePositive(h, "h", where);
  return Box(lx, ly, lz, h, BoxName("box", lx, ly, lz, h), where);
}

Body MakeCylinder(double r, double ly, double h) {
  const std::string where = "MakeCylinder";
  RequirePositive(r, "r", where);
  RequirePositive(ly, "ly", where);
  RequirePositive(h, "h", where);
  return Cylinder(r, ly, h, "cylinder r = " + Num(r) + " m, length " + Num(ly) + " m, h = " + Mm(h),
                  where);
}

Body MakeSphere(double r, double h) {
  const std::string where = "MakeSphere";
  RequirePositive(r, "r", where);
  RequirePositive(h, "h", where);
  const double n_d = Pieces(kPi * r, 2 * h, 2);
  CheckBudget(4 * (4 * n_d) * (2 * n_d), where, h);
  const int n = static_cast<int>(n_d);
  const int nlat = 2 * n, nlon = 4 * n;
  // Vertex at polar angle θ_j = π j / nlat (from +z), longitude φ_k = 2π k /
  // nlon (from +x toward +y). Exact symmetry: ring nlat − j is ring j
  // mirrored in z, the equator has z = 0 exactly.
  auto point = [&](int j2, int k2) {  // θ = π j2 / (2 nlat), φ = 2π k2 / (2 nlon)
    const bool south_half = j2 > nlat;
    const Vec2 cs_t = CosSinTurn(south_half ? 2 * nlat - j2 : j2, 4 * nlat);  // (cos θ, sin θ)
    const Vec2 cs_p = CosSinTurn(k2, 2 * nlon);                               // (cos φ, sin φ)
    const double z = south_half ? -r * cs_t.x() : r * cs_t.x();
    const double rho = r * cs_t.y();
    return Vec3(rho * cs_p.x(), rho * cs_p.y(), z);
  };
  Mesh mesh;
  const int north = 0;
  mesh.vertices.emplace_back(0, 0, r);
  auto ring = [&](int j, int k) { return 1 + (j - 1) * nlon + ((k % nlon) + nlon) % nlon; };
  for (int j = 1; j < nlat; ++j)
    for (int k = 0; k < nlon; ++k) mesh.vertices.push_back(point(2 * j, 2 * k));
  const int south = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, -r);
  // Seen from outside, φ increases to the right and θ downward, so the
  // outward (counter-clockwise) order of a quad is upper-left (j, k),
  // lower-left (j+1, k), lower-right (j+1, k+1), upper-right (j, k+1).
  for (int k = 0; k < nlon; ++k) mesh.triangles.push_back({north, ring(1, k), ring(1, k + 1)});
  for (int j = 1; j < nlat - 1; ++j)
    for (int k = 0; k < nlon; ++k) {
      const int c = static_cast<int>(mesh.vertices.size());
      const std::array<int, 4> cycle{ring(j, k), ring(j + 1, k), ring(j + 1, k + 1),
                                     ring(j, k + 1)};
      // The cell's centre is the mean of its corners (inside the sphere by
      // O(h²)), not their projection onto the sphere: projected centres
      // make the four triangles next to the equator exactly vertical (the
      // chord and the centre at the same radius for square cells), so a
      // band of facets O(h) wide would look edge-on to vertical motion and
      // the leading surface of a sinking sphere would converge at first
      // order only (tests/rft3d, SphereSinkingConverges...).
      mesh.vertices.push_back(0.25 * (mesh.vertices[cycle[0]] + mesh.vertices[cycle[1]] +
                                      mesh.vertices[cycle[2]] + mesh.vertices[cycle[3]]));
      for (int q = 0; q < 4; ++q) mesh.triangles.push_back({c, cycle[q], cycle[(q + 1) % 4]});
    }
  for (int k = 0; k < nlon; ++k)
    mesh.triangles.push_back({south, ring(nlat - 1, k + 1), ring(nlat - 1, k)});
  const std::string name = "sphere r = " + Num(r) + " m, h = " + Mm(h);
  return BodyFromMesh(std::move(mesh), name, name);
}

Body MakeCLeg(double r, double t, double wy, double arc_deg, double h) {
  const std::string where = "MakeCLeg";
  RequirePositive(r, "r", where);
  RequirePositive(t, "t", where);
  RequirePositive(wy, "wy", where);
  RequirePositive(h, "h", where);
  if (!(t < 2 * r))
    throw Error(where + ": t = " + Num(t) + " m must be less than 2 r = " + Num(2 * r) +
                " m (the inner radius r − t/2 must be positive)");
  if (!(arc_deg > 0 && arc_deg < 360))
    throw Error(where + ": arc_deg = " + Num(arc_deg) + " is outside (0, 360) deg");
  const double arc = arc_deg * kPi / 180;
  const double ro = r + t / 2, ri = r - t / 2;
  const double ns_d = Pieces(ro * arc, h, std::ceil(arc / kMaxArcStep)), nt_d = Pieces(t, h);
  CheckBudget(8 * ns_d * nt_d + 4 * (2 * ns_d + 2 * nt_d) * Pieces(wy, h), where, h);
  const int ns = static_cast<int>(ns_d), nt = static_cast<int>(nt_d);
  // Grid point (i, j): arc angle s_i = arc i / ns, radius ρ_j = ri + t j / nt,
  // at (ρ sin s, −r + ρ cos s). s grows clockwise in (x, z), so the profile
  // runs counter-clockwise: outer arc from s = arc back to 0, the hip's end
  // face outer → inner, inner arc from 0 to arc, the far end face inner → outer.
  Cap cap;
  std::vector<std::vector<int>> g(ns + 1, std::vector<int>(nt + 1, -1));
  auto at = [&](int i, int j) {
    const double s = arc * i / ns, rho = j == nt ? ro : ri + t * j / nt;
    return Vec2(rho * std::sin(s), -r + rho * std::cos(s));
  };
  for (int i = ns; i >= 0; --i) g[i][nt] = cap.Add(at(i, nt));
  for (int j = nt - 1; j >= 0; --j) g[0][j] = cap.Add(at(0, j));
  for (int i = 1; i <= ns; ++i) g[i][0] = cap.Add(at(i, 0));
  for (int j = 1; j < nt; ++j) g[ns][j] = cap.Add(at(ns, j));
  cap.n_profile = static_cast<int>(cap.v.size());
  for (int i = 1; i < ns; ++i)
    for (int j = 1; j < nt; ++j) g[i][j] = cap.Add(at(i, j));
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nt; ++j) cap.Cell(g[i][j], g[i + 1][j], g[i + 1][j + 1], g[i][j + 1]);
  return Extrude(std::move(cap), wy, h,
                 "C-leg r = " + Num(r) + " m, t = " + Num(t) + " m, width " + Num(wy) + " m, arc " +
                     Num(arc_deg) + " deg, h = " + Mm(h));
}

Body MakeWheel(double r, double wy, int grousers, double gh, double gt, double h) {
  const std::string where = "MakeWheel";
  RequirePositive(r, "r", where);
  RequirePositive(wy, "wy", where);
  RequirePositive(h, "h", where);
  if (grousers < 0 || grousers > 1000)
    throw Error(where + ": grousers = " + std::to_string(grousers) + " is outside [0, 1000]");
  const std::string base = "wheel r = " + Num(r) + " m, width " + Num(wy) + " m, ";
  if (grousers == 0) return Cylinder(r, wy, h, base + "no grousers, h = " + Mm(h), where);
  RequirePositive(gh, "gh", where);
  RequirePositive(gt, "gt", where);
  if (!(gt < r))
    throw Error(where + ": gt = " + Num(gt) + " m must be less than r = " + Num(r) + " m");
  const int n_g = grousers;
  const double spacing = 2 * kPi / n_g;
  if (n_g >= 2 && !(gt < 2 * r * std::sin(kPi / n_g)))
    throw Error(where + ": gt = " + Num(gt) + " m must be less than the spacing of the " +
                std::to_string(n_g) + " grousers at the rim, 2 r sin(180 deg / grousers) = " +
                Num(2 * r * std::sin(kPi / n_g)) + " m");
  // Blade root half-angle α (the roots at distance a0 along the ray, ±gt/2
  // across it, lie on the rim), rim gap γ between neighbouring blades.
  const double alpha = std::asin(gt / (2 * r));
  const double a0 = std::sqrt(r * r - gt * gt / 4);
  const double rise = r + gh - a0;  // blade side length, root to top
  const double gap = spacing - 2 * alpha;
  const double nrim_d = Pieces(r * gap, h, std::ceil(gap / kMaxArcStep));
  const double nw_d = Pieces(gt, h), nu_d = Pieces(rise, h);
  const double profile_n = n_g * (nrim_d + 2 * nu_d + nw_d);
  const double area = kPi * r * r + n_g * gt * rise;
  CheckBudget(ExtrusionBudget(profile_n, area, wy, h) + 2 * n_g * 4 * nw_d * nu_d, where, h);
  const int nrim = static_cast<int>(nrim_d), nw = static_cast<int>(nw_d),
            nu = static_cast<int>(nu_d);

  // Blade i: axis u = (cos φ, sin φ), across w = (−sin φ, cos φ); grid point
  // (a, b) = (a0 + rise b / nu) u + (−gt/2 + gt a / nw) w, a = 0..nw across,
  // b = 0..nu outward; row b = 0 is the chord between the roots R− = (0, 0)
  // and R+ = (nw, 0), shared with the disk. Profile, counter-clockwise: R−,
  // up the side a = 0 to the top, across the top, down the side a = nw to
  // R+, then the rim to the next blade's R−.
  Cap cap;
  std::vector<std::vector<std::vector<int>>> blade(
      n_g, std::vector<std::vector<int>>(nw + 1, std::vector<int>(nu + 1, -1)));
  std::vector<std::vector<int>> rim(n_g);
  auto at = [&](int i, int a, int b) {
    const Vec2 u = CosSinTurn(i, n_g), w(-u.y(), u.x());
    const double along = b == 0 ? a0 : b == nu ? r + gh : a0 + rise * b / nu;
    const double across = a == nw ? gt / 2 : -gt / 2 + gt * a / nw;
    return Vec2(along * u + across * w);
  };
  for (int i = 0; i < n_g; ++i) {
    auto& g = blade[i];
    for (int b = 0; b <= nu; ++b) g[0][b] = cap.Add(at(i, 0, b));
    for (int a = 1; a <= nw; ++a) g[a][nu] = cap.Add(at(i, a, nu));
    for (int b = nu - 1; b >= 0; --b) g[nw][b] = cap.Add(at(i, nw, b));
    const double theta0 = spacing * i + alpha;
    for (int k = 1; k < nrim; ++k) {
      const double th = theta0 + gap * k / nrim;
      rim[i].push_back(cap.Add(r * Vec2(std::cos(th), std::sin(th))));
    }
  }
  cap.n_profile = static_cast<int>(cap.v.size());
  std::vector<int> disk_boundary;
  std::vector<Piece> outline;
  for (int i = 0; i < n_g; ++i) {
    auto& g = blade[i];
    for (int a = 1; a < nw; ++a)
      for (int b = 0; b < nu; ++b) g[a][b] = cap.Add(at(i, a, b));
    for (int a = 0; a < nw; ++a)
      for (int b = 0; b < nu; ++b) cap.Cell(g[a][b], g[a + 1][b], g[a + 1][b + 1], g[a][b + 1]);
    for (int a = 0; a <= nw; ++a) disk_boundary.push_back(g[a][0]);
    disk_boundary.insert(disk_boundary.end(), rim[i].begin(), rim[i].end());
    Piece chord;
    chord.arc = false;
    chord.p = at(i, 0, 0);
    chord.q = at(i, nw, 0);
    Piece arc;
    arc.radius = r;
    arc.theta0 = spacing * i + alpha;
    arc.theta1 = spacing * i + alpha + gap;
    outline.push_back(chord);
    outline.push_back(arc);
  }
  DiskRings(cap, disk_boundary, outline, r, h);
  return Extrude(std::move(cap), wy, h,
                 base + std::to_string(n_g) + " grousers " + Num(gh) + " m high, " + Num(gt) +
                     " m thick, h = " + Mm(h));
}

std::string ToStlAscii(const Mesh& mesh, const std::string& solid_name) {
  std::string name = solid_name;
  for (char& c : name)
    if (c == '\n' || c == '\r') c = ' ';
  std::string out = "solid " + name + "\n";
  char buf[32];
  auto num = [&](double v) {
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, res.ptr);
  };
  auto vec = [&](const Vec3& v) {
    num(v.x());
    out += ' ';
    num(v.y());
    out += ' ';
    num(v.z());
    out += '\n';
  };
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    Vec3 n = (b - a).cross(c - a);
    n = n.norm() > 0 ? Vec3(n / n.norm()) : Vec3::Zero();
    out += "  facet normal ";
    vec(n);
    out += "    outer loop\n";
    for (const Vec3* p : {&a, &b, &c}) {
      out += "      vertex ";
      vec(*p);
    }
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid " + name + "\n";
  return out;
}

}  // namespace grft::rft3d
