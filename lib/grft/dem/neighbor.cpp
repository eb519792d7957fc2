#include "grft/dem/neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "grft/core/error.hpp"

namespace grft::dem {

namespace {
struct Grid {
  Vec3 lo;
  double cell = 1.0;
  long nx = 1, ny = 1, nz = 1;
  long Index(long ix, long iy, long iz) const { return (iz * ny + iy) * nx + ix; }
  void Coords(Vec3 p, long* ix, long* iy, long* iz) const {
    *ix = std::clamp(static_cast<long>((p.x - lo.x) / cell), 0L, nx - 1);
    *iy = std::clamp(static_cast<long>((p.y - lo.y) / cell), 0L, ny - 1);
    *iz = std::clamp(static_cast<long>((p.z - lo.z) / cell), 0L, nz - 1);
  }
};

Grid MakeGrid(const std::vector<Vec3>& x, double cell) {
  Grid g;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  for (const Vec3& p : x) {
    if (!IsFinite(p)) throw Error("neighbor search: a particle position is not finite");
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  if (x.empty()) lo = hi = Vec3{};
  g.lo = lo;
  // Keep the number of cells at most ~2N + 64 (a few particles flying far
  // away must not blow up the grid): enlarge the cell if needed.
  const double max_cells = 2.0 * static_cast<double>(x.size()) + 64.0;
  // The counts are computed in double and converted only once they are
  // small: a particle 1e17 m away would otherwise overflow the conversion
  // to long (undefined behaviour) and the cell product.
  for (;;) {
    const double fx = std::floor((hi.x - lo.x) / cell) + 1, fy = std::floor((hi.y - lo.y) / cell) + 1,
                 fz = std::floor((hi.z - lo.z) / cell) + 1;
    const double cells = fx * fy * fz;
    if (cells <= max_cells) {
      g.nx = static_cast<long>(fx);
      g.ny = static_cast<long>(fy);
      g.nz = static_cast<long>(fz);
      break;
    }
    cell *= 1.25;  // as before: the same cells as ever for every sane state
  }
  g.cell = cell;
  return g;
}
}  // namespace

void NeighborList::Build(const std::vector<Vec3>& x, const std::vector<std::uint8_t>& species,
                         const std::vector<double>& radius_of, double skin_m, int threads,
                         bool full) {
  (void)threads;  // used by the OpenMP pragmas only
  const std::size_t n = x.size();
  skin_ = skin_m;
  full_ = full;
  x_build_ = x;
  const double r_max = *std::max_element(radius_of.begin(), radius_of.end());
  const Grid g = MakeGrid(x, 2.0 * r_max + skin_m);
  const std::size_t ncell = static_cast<std::size_t>(g.nx * g.ny * g.nz);
  cell_of_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    long ix, iy, iz;
    g.Coords(x[i], &ix, &iy, &iz);
    cell_of_[i] = static_cast<std::uint32_t>(g.Index(ix, iy, iz));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  offsets_.assign(n + 1, 0);
  // Two passes (count, then fill) over the same deterministic traversal.
  for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 xi = x[i];
      const double ri = radius_of[species[i]];
      long ix, iy, iz;
      g.Coords(xi, &ix, &iy, &iz);
      std::uint32_t count = 0;
      std::uint32_t* out = pass == 1 ? indices_.data() + offsets_[i] : nullptr;
      for (long dz = -1; dz <= 1; ++dz) {
        const long cz = iz + dz;
        if (cz < 0 || cz >= g.nz) continue;
        for (long dy = -1; dy <= 1; ++dy) {
          const long cy = iy + dy;
          if (cy < 0 || cy >= g.ny) continue;
          for (long dx = -1; dx <= 1; ++dx) {
            const long cx = ix + dx;
            if (cx < 0 || cx >= g.nx) continue;
            const std::size_t c = static_cast<std::size_t>(g.Index(cx, cy, cz));
            for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
              const std::uint32_t j = cell_items_[k];
              if (full ? j == i : j <= i) continue;
              const Vec3 d = xi - x[j];
              const double cut = ri + radius_of[species[j]] + skin_m;
              if (Dot(d, d) < cut * cut) {
                if (out) out[count] = j;
                ++count;
              }
            }
          }
        }
      }
      if (pass == 0) offsets_[i + 1] = count;
    }
    if (pass == 0) {
      for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
      ResizeExact(indices_, offsets_[n]);
    }
  }
  // The binning arrays are only needed during the build.
  std::vector<std::uint32_t>().swap(cell_of_);
  std::vector<std::uint32_t>().swap(cell_start_);
  std::vector<std::uint32_t>().swap(cell_items_);
  if (full) {
    rev_offsets_.clear();
    rev_pairs_.clear();
    return;
  }
  // Reverse index, filled in increasing i (hence k) for each j.
  rev_offsets_.assign(n + 1, 0);
  for (std::uint32_t j : indices_) ++rev_offsets_[j + 1];
  for (std::size_t i = 0; i < n; ++i) rev_offsets_[i + 1] += rev_offsets_[i];
  ResizeExact(rev_pairs_, indices_.size());
  std::vector<std::uint32_t> fill(rev_offsets_.begin(), rev_offsets_.end() - 1);
  for (std::uint32_t k = 0; k < indices_.size(); ++k) rev_pairs_[fill[indices_[k]]++] = k;
}

bool NeighborList::NeedsRebuild(const std::vector<Vec3>& x, int threads) const {
  (void)threads;  // used by the OpenMP pragma only
  if (x.size() != x_build_.size()) return true;
  const double lim2 = 0.25 * skin_ * skin_;
  const std::size_t n = x.size();
  int need = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : need)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = x[i] - x_build_[i];
    // A NaN compares false; the engine's guard reports it separately.
    if (Dot(d, d) > lim2) need = 1;
  }
  return need != 0;
}

std::vector<std::uint32_t> NeighborList::SpatialOrder(const std::vector<Vec3>& x,
                                                      double cell_m) const {
  const Grid g = MakeGrid(x, cell_m);
  std::vector<std::uint32_t> key(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    long ix, iy, iz;
    g.Coords(x[i], &ix, &iy, &iz);
    key[i] = static_cast<std::uint32_t>(g.Index(ix, iy, iz));
  }
  std::vector<std::uint32_t> order(x.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

std::size_t NeighborList::MemoryBytes() const {
  return offsets_.capacity() * 4 + indices_.capacity() * 4 + rev_offsets_.capacity() * 4 +
         rev_pairs_.capacity() * 4 + x_build_.capacity() * sizeof(Vec3) +
         cell_of_.capacity() * 4 + cell_start_.capacity() * 4 + cell_items_.capacity() * 4;
}

double NeighborList::MeanNeighbors() const {
  return offsets_.size() > 1 ? static_cast<double>(indices_.size()) /
                                   static_cast<double>(offsets_.size() - 1)
                             : 0.0;
}

}  // namespace grft::dem
