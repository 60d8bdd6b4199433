#include "apps/render/cpu_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "projection/core/error.h"

namespace dome::render {

std::vector<Eigen::Vector2d> oriented_rect(const Eigen::Vector2d& centre, const Eigen::Vector2d& along,
                                           double length_m, double width_m) {
  const Eigen::Vector2d a = along.normalized() * (length_m / 2);
  const Eigen::Vector2d n = Eigen::Vector2d(-along.y(), along.x()).normalized() * (width_m / 2);
  return {centre - a - n, centre + a - n, centre + a + n, centre - a + n};
}

namespace {

// Face axes of SPEC §7 as plain arrays (the inner loops read these).
struct FaceAxes {
  double f[3], r[3], u[3];
};
FaceAxes axes_of(Face face) {
  const dome::FaceAxes& a = dome::face_axes(face);
  return {{a.forward.x(), a.forward.y(), a.forward.z()},
          {a.right.x(), a.right.y(), a.right.z()},
          {a.up.x(), a.up.y(), a.up.z()}};
}

constexpr double kNear = 1e-3;  // hits closer than this are ignored (m)
constexpr int kMaxHits = 48;

inline double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

inline Bgr scale(Bgr c, double k) {
  auto s = [k](std::uint8_t v) { return static_cast<std::uint8_t>(std::min(255.0, v * k + 0.5)); };
  return {s(c.b), s(c.g), s(c.r)};
}

// A deterministic hash of two integers (tile shading): no RNG state.
inline std::uint32_t hash2(int x, int y) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^ static_cast<std::uint32_t>(y) * 0xd8163841u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return h;
}

cv::Scalar scalar(Bgr c) { return cv::Scalar(c.b, c.g, c.r); }

// Polygon in world coordinates -> raster coordinates with 8 fractional bits
// (raster pixel centres sit at integer coordinates for cv::fillPoly).
std::vector<cv::Point> raster_polygon(const std::vector<Eigen::Vector2d>& poly, const Scene& s) {
  std::vector<cv::Point> out;
  out.reserve(poly.size());
  for (const auto& p : poly) {
    const double u = (p.x() - s.min.x()) / s.texel_m - 0.5;
    const double v = (p.y() - s.min.y()) / s.texel_m - 0.5;
    out.emplace_back(static_cast<int>(std::lround(u * 256)), static_cast<int>(std::lround(v * 256)));
  }
  return out;
}

void fill(cv::Mat* raster, const std::vector<Eigen::Vector2d>& poly, Bgr c, const Scene& s) {
  if (poly.size() < 3) return;
  const std::vector<std::vector<cv::Point>> polys{raster_polygon(poly, s)};
  cv::fillPoly(*raster, polys, scalar(c), cv::LINE_8, 8);
}

void polyline(cv::Mat* raster, const std::vector<Eigen::Vector2d>& pts, double width_m, Bgr c, bool closed,
              const Scene& s) {
  for (size_t i = 0; i + 1 < pts.size() + (closed ? 1 : 0); ++i) {
    const Eigen::Vector2d& a = pts[i];
    const Eigen::Vector2d& b = pts[(i + 1) % pts.size()];
    if ((b - a).norm() < 1e-9) continue;
    fill(raster, oriented_rect((a + b) / 2, b - a, (b - a).norm() + width_m, width_m), c, s);
  }
}

cv::Mat build_floor(const Scene& s) {
  const int w = static_cast<int>(std::ceil((s.max.x() - s.min.x()) / s.texel_m));
  const int h = static_cast<int>(std::ceil((s.max.y() - s.min.y()) / s.texel_m));
  cv::Mat raster(h, w, CV_8UC3);
  for (int iy = 0; iy < h; ++iy) {
    auto* row = raster.ptr<Bgr>(iy);
    const double y = s.min.y() + (iy + 0.5) * s.texel_m;
    for (int ix = 0; ix < w; ++ix) {
      const double x = s.min.x() + (ix + 0.5) * s.texel_m;
      if (!s.floor_tiles) {
        row[ix] = s.floor_colour;
        continue;
      }
      // 0.5 m tiles, each a slightly different shade, with 1 cm grout: the
      // texture that lets the subject see the chair move.
      constexpr double kTile = 0.5;
      const double fx = x / kTile - std::floor(x / kTile), fy = y / kTile - std::floor(y / kTile);
      const int tx = static_cast<int>(std::floor(x / kTile)), ty = static_cast<int>(std::floor(y / kTile));
      double k = 0.82 + 0.18 * (hash2(tx, ty) & 0xff) / 255.0;
      if (fx < 0.02 || fy < 0.02) k = 0.6;
      row[ix] = scale(s.floor_colour, k);
    }
  }
  for (const Zone& z : s.zones) {
    if (z.kind == ZoneKind::kKerb) {
      fill(&raster, z.polygon, rgb(175, 175, 170), s);
      polyline(&raster, z.polygon, 0.06, rgb(235, 200, 30), true, s);
    } else {
      fill(&raster, z.polygon, rgb(120, 135, 160), s);
      polyline(&raster, z.polygon, 0.04, rgb(245, 245, 245), true, s);
    }
  }
  if (s.centre_line.size() >= 2)
    polyline(&raster, s.centre_line, s.centre_line_width_m, s.centre_line_colour, false, s);
  for (const FlatShape& m : s.floor_marks) fill(&raster, m.polygon, m.colour, s);
  return raster;
}

cv::Mat build_ceiling(const Scene& s) {
  if (s.ceiling_m <= 0) return {};
  const int w = static_cast<int>(std::ceil((s.max.x() - s.min.x()) / s.texel_m));
  const int h = static_cast<int>(std::ceil((s.max.y() - s.min.y()) / s.texel_m));
  cv::Mat raster(h, w, CV_8UC3, scalar(s.ceiling_colour));
  if (s.ceiling_panels) {
    for (int iy = 0; iy < h; ++iy) {
      auto* row = raster.ptr<Bgr>(iy);
      const double y = s.min.y() + (iy + 0.5) * s.texel_m;
      for (int ix = 0; ix < w; ++ix) {
        const double x = s.min.x() + (ix + 0.5) * s.texel_m;
        constexpr double kPanel = 0.6;  // suspended-ceiling panels
        const double fx = x / kPanel - std::floor(x / kPanel), fy = y / kPanel - std::floor(y / kPanel);
        if (fx < 0.03 || fy < 0.03) row[ix] = scale(s.ceiling_colour, 0.7);
      }
    }
  }
  for (const FlatShape& m : s.ceiling_marks) fill(&raster, m.polygon, m.colour, s);
  return raster;
}

// Walls in flat arrays (the inner loops read only these).
struct WallData {
  double ax, ay, bx, by, dx, dy, len, top;
  double light;  // Lambert-like factor from the wall's orientation
};

struct Hit {
  double t;    // horizontal distance (m), or fraction tau of the ray on top/bottom faces
  double top;  // height of the span's top at this column (m)
  int index;   // wall index, or -(cone index + 1)
  double u;    // along the wall (m) or lateral offset / radius for a cone
};

// A raster stored in 8 x 8 blocks: a face row may cross the world in any
// direction, and blocks keep its lookups in few cache lines.
class TiledRaster {
 public:
  void assign(const cv::Mat& m) {
    cols_ = m.cols;
    rows_ = m.rows;
    bw_ = (cols_ + 7) / 8;
    const int bh = (rows_ + 7) / 8;
    data_.assign(static_cast<size_t>(bw_) * bh * 64, Bgr{});
    for (int v = 0; v < rows_; ++v) {
      const Bgr* row = m.ptr<Bgr>(v);
      for (int u = 0; u < cols_; ++u) data_[index(u, v)] = row[u];
    }
  }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  Bgr at(int u, int v) const { return data_[index(u, v)]; }

 private:
  size_t index(int u, int v) const {
    return (static_cast<size_t>(v >> 3) * bw_ + (u >> 3)) * 64 + ((v & 7) << 3) + (u & 7);
  }
  int cols_ = 0, rows_ = 0, bw_ = 0;
  std::vector<Bgr> data_;
};

struct MaskTexel {
  std::uint32_t index;
  Bgr colour;
};
struct ArrowTexel {
  std::uint32_t index;
  float right_m, forward_m;  // chair-frame point on the arrow's plane, relative to the arrow centre
};

}  // namespace

struct CpuRenderer::Impl {
  const Scene* scene = nullptr;
  const RenderOptions* opt = nullptr;
  const cv::Mat* floor = nullptr;
  const cv::Mat* ceiling = nullptr;
  std::vector<WallData> walls;
  double max_wall_m = 0.0;
  std::vector<double> b;  // b_j = 1 - 2 (j + 0.5) / n, also a_i for columns
  // Chair parts and cue arrow texels, per face, for `cached_eye_m`.
  double cached_eye_m = -1.0;
  std::array<std::vector<MaskTexel>, kFaceCount> chair;
  std::array<std::vector<ArrowTexel>, kFaceCount> arrow;

  // Per frame.
  EyePose pose;
  double fx = 1, fy = 0, rx = 0, ry = -1;  // world forward and right
  double plane_m = 0;                      // ceiling or virtual top plane
  bool has_ceiling = false;

  double inv_texel = 1.0;
  std::vector<double> k_floor, k_ceiling;  // per row of the side faces: -e / b_j and (H - e) / b_j

  TiledRaster floor_tiles, ceiling_tiles;
  TexelSpans spans;          // face_px 0: draw everything
  std::vector<int> face_of;  // per frame: the faces drawn

  // The span of line `line` of face f to draw (the whole line without spans).
  TexelSpan span_of(int f, int line, int n) const {
    const auto& lines = spans.lines[f];
    return lines.empty() ? TexelSpan{0, n - 1} : lines[line];
  }
  std::vector<double> decal_reach;  // per wall: largest half-width of its decals

  Bgr floor_at(double x, double y) const {
    const double u = (x - scene->min.x()) * inv_texel;
    const double v = (y - scene->min.y()) * inv_texel;
    if (!(u >= 0 && v >= 0 && u < floor_tiles.cols() && v < floor_tiles.rows())) return scene->floor_outside;
    return floor_tiles.at(static_cast<int>(u), static_cast<int>(v));
  }
  Bgr ceiling_at(double x, double y) const {
    const double u = (x - scene->min.x()) * inv_texel;
    const double v = (y - scene->min.y()) * inv_texel;
    if (!(u >= 0 && v >= 0 && u < ceiling_tiles.cols() && v < ceiling_tiles.rows()))
      return scene->ceiling_colour;
    return ceiling_tiles.at(static_cast<int>(u), static_cast<int>(v));
  }

  // Decals of wall k that cover position `along` (decals sorted by along_m).
  template <typename F>
  void for_decals(int k, double along, F&& f) const {
    const auto& d = scene->walls[k].decals;
    if (d.empty()) return;
    const double lo = along - decal_reach[k];
    auto it =
        std::lower_bound(d.begin(), d.end(), lo, [](const WallDecal& w, double x) { return w.along_m < x; });
    for (; it != d.end() && it->along_m <= along + decal_reach[k]; ++it)
      if (std::abs(along - it->along_m) <= it->width_m / 2) f(*it);
  }

  // One texel of a hit (top and bottom faces): the same colours as
  // paint_for, without building the bands.
  Bgr texel_colour(const Hit& h, double z) const {
    if (h.index < 0) {
      const Cone& c = scene->cones[-h.index - 1];
      const double k = 1.0 - 0.35 * std::abs(h.u);
      const bool band = z >= 0.45 * c.height_m && z <= 0.65 * c.height_m;
      return scale(band ? rgb(245, 245, 245) : rgb(250, 110, 10), k);
    }
    const Wall& w = scene->walls[h.index];
    const double along = h.u;
    bool found = false;
    Bgr decal;
    for_decals(h.index, along, [&](const WallDecal& d) {
      if (!found && std::abs(z - d.z_m) <= d.height_m / 2) {
        found = true;
        decal = d.colour;
      }
    });
    if (found) return decal;
    const double light = walls[h.index].light;
    switch (w.pattern) {
      case WallPattern::kPlain:
        return w.colour;
      case WallPattern::kPanels: {
        if (z <= 0.10) return scale(w.colour, 0.45 * light);
        const double f = along / 0.5 - std::floor(along / 0.5);
        return scale(w.colour, (f < 0.04 ? 0.7 : 1.0) * light);
      }
      case WallPattern::kHazard: {
        const long band = static_cast<long>(std::floor(along / 0.25)) +
                          static_cast<long>(std::floor((z + along - std::floor(along / 0.25) * 0.25) / 0.25));
        return scale(band % 2 == 0 ? rgb(215, 35, 30) : rgb(240, 240, 240), light);
      }
      case WallPattern::kDoor: {
        const double len = walls[h.index].len;
        const Bgr frame = scale(rgb(90, 60, 35), light);
        if (along < 0.06 || along > len - 0.06 || z >= w.height_m - 0.06) return frame;
        if (std::abs(along - (len - 0.15)) < 0.04 && z >= 0.98 && z <= 1.02) return rgb(220, 220, 200);
        return scale(w.colour, light);
      }
    }
    return w.colour;
  }

  // What a vertical line of a wall or cone looks like: height bands over a
  // default colour. Along a face column (or any one texel's hit) the
  // position along the wall is fixed, so the pattern reduces to this.
  struct Band {
    double z0, z1;
    Bgr colour;
  };
  struct Paint {
    Bgr fill;
    int count = 0;
    Band bands[24];
    void add(double z0, double z1, Bgr c) {
      if (count < 24) bands[count++] = {z0, z1, c};
    }
    Bgr at(double z) const {
      for (int i = 0; i < count; ++i)
        if (z >= bands[i].z0 && z <= bands[i].z1) return bands[i].colour;
      return fill;
    }
  };

  void paint_for(const Hit& h, Paint* p) const {
    p->count = 0;
    if (h.index < 0) {
      const Cone& c = scene->cones[-h.index - 1];
      const double k = 1.0 - 0.35 * std::abs(h.u);
      p->fill = scale(rgb(250, 110, 10), k);
      p->add(0.45 * c.height_m, 0.65 * c.height_m, scale(rgb(245, 245, 245), k));
      return;
    }
    const Wall& w = scene->walls[h.index];
    const double along = h.u;
    for_decals(h.index, along,
               [&](const WallDecal& d) { p->add(d.z_m - d.height_m / 2, d.z_m + d.height_m / 2, d.colour); });
    const double light = walls[h.index].light;
    switch (w.pattern) {
      case WallPattern::kPlain:
        p->fill = w.colour;
        break;
      case WallPattern::kPanels: {
        p->add(-1.0, 0.10, scale(w.colour, 0.45 * light));  // skirting board
        const double f = along / 0.5 - std::floor(along / 0.5);
        p->fill = scale(w.colour, (f < 0.04 ? 0.7 : 1.0) * light);
        break;
      }
      case WallPattern::kHazard: {
        // Diagonal red and white bands 0.25 m wide: band index floor((along + z) / 0.25).
        const Bgr red = scale(rgb(215, 35, 30), light), white = scale(rgb(240, 240, 240), light);
        const double first = std::floor(along / 0.25);
        for (int i = 0; i < 23; ++i) {
          const double z0 = (first + i) * 0.25 - along;
          if (z0 > w.height_m) break;
          p->add(std::max(-1.0, z0), z0 + 0.25, static_cast<long>(first + i) % 2 == 0 ? red : white);
        }
        p->fill = red;
        break;
      }
      case WallPattern::kDoor: {
        const double len = walls[h.index].len;
        const Bgr frame = scale(rgb(90, 60, 35), light);
        if (along < 0.06 || along > len - 0.06) {
          p->fill = frame;
          break;
        }
        p->add(w.height_m - 0.06, w.height_m + 1.0, frame);
        if (std::abs(along - (len - 0.15)) < 0.04) p->add(0.98, 1.02, rgb(220, 220, 200));
        p->fill = scale(w.colour, light);
        break;
      }
    }
  }

  // World horizontal direction of camera vector (x, z).
  void world_dir(double cx, double cz, double* wx, double* wy) const {
    *wx = fx * (-cz) + rx * cx;
    *wy = fy * (-cz) + ry * cx;
  }

  // Hits of the horizontal ray from the eye along unit (wx, wy), sorted.
  int column_hits(double wx, double wy, Hit* hits) const {
    int n = 0;
    const double ex = pose.x_m, ey = pose.y_m;
    for (size_t k = 0; k < walls.size(); ++k) {
      const WallData& w = walls[k];
      const double denom = cross(wx, wy, w.dx, w.dy);
      if (std::abs(denom) < 1e-12) continue;
      const double aex = w.ax - ex, aey = w.ay - ey;
      const double t = cross(aex, aey, w.dx, w.dy) / denom;
      if (t <= kNear) continue;
      const double sigma = cross(aex, aey, wx, wy) / denom;
      if (sigma < 0 || sigma > 1) continue;
      if (n < kMaxHits) hits[n++] = {t, w.top, static_cast<int>(k), sigma * w.len};
    }
    for (size_t k = 0; k < scene->cones.size(); ++k) {
      const Cone& c = scene->cones[k];
      const double rx_ = c.centre.x() - ex, ry_ = c.centre.y() - ey;
      const double along = rx_ * wx + ry_ * wy;
      const double lat = cross(wx, wy, rx_, ry_);
      if (along <= kNear || std::abs(lat) >= c.radius_m) continue;
      const double top =
          std::min(c.height_m * (1.0 - std::abs(lat) / c.radius_m), has_ceiling ? plane_m : 1e9);
      if (n < kMaxHits) hits[n++] = {along, top, -static_cast<int>(k) - 1, lat / c.radius_m};
    }
    // Insertion sort: few hits, and ties broken by index for determinism.
    for (int i = 1; i < n; ++i) {
      const Hit h = hits[i];
      int j = i - 1;
      while (j >= 0 && (hits[j].t > h.t || (hits[j].t == h.t && hits[j].index > h.index))) {
        hits[j + 1] = hits[j];
        --j;
      }
      hits[j + 1] = h;
    }
    return n;
  }

  void render_side_columns(Face face, int c0, int c1, cv::Mat* img) const {
    const int n = img->rows;
    const FaceAxes ax = axes_of(face);
    const double e = pose.eye_height_m;
    const size_t step = img->step1() / 3;  // in Bgr
    Bgr* base = img->ptr<Bgr>(0);
    Hit hits[kMaxHits];
    Paint paint;
    for (int c = c0; c < c1; ++c) {
      const TexelSpan sp = span_of(static_cast<int>(face), c, n);
      if (sp.empty()) continue;
      const int lo = sp.first, hi = sp.last;  // only rows lo..hi are drawn
      const double a = -b[c];                 // a_i = 2 (i + 0.5) / n - 1
      const double cx = ax.f[0] + a * ax.r[0], cz = ax.f[2] + a * ax.r[2];
      double wx, wy;
      world_dir(cx, cz, &wx, &wy);
      const double len = std::sqrt(wx * wx + wy * wy);
      const int nh = column_hits(wx / len, wy / len, hits);
      Bgr* col = base + c;
      auto put = [&](int j, Bgr v) { col[static_cast<size_t>(j) * step] = v; };
      auto floor_rows = [&](int j0, int j1) {  // rows j0..j1 inclusive, all below the horizon
        for (int j = std::max(j0, lo); j <= std::min(j1, hi); ++j)
          put(j, floor_at(pose.x_m + k_floor[j] * wx, pose.y_m + k_floor[j] * wy));
      };
      // Rows j >= cur are painted. Continuous row of slope s: (1 - s len) n/2 - 0.5.
      int cur = n;
      for (int h = 0; h < nh && cur > lo; ++h) {
        const Hit& hit = hits[h];
        const double s_top = (hit.top - e) / hit.t, s_bot = -e / hit.t;
        const int jt = std::max(0, static_cast<int>(std::ceil((1 - s_top * len) * n / 2 - 0.5)));
        const int jb = std::min(n - 1, static_cast<int>(std::floor((1 - s_bot * len) * n / 2 - 0.5)));
        if (jt > jb || jt >= cur) continue;
        if (jb + 1 <= cur - 1) floor_rows(jb + 1, cur - 1);  // floor seen before (or over) the earlier spans
        const int last = std::min(jb, cur - 1);
        paint_for(hit, &paint);
        const double dz = hit.t / len;
        for (int j = std::max(jt, lo); j <= std::min(last, hi); ++j) put(j, paint.at(e + b[j] * dz));
        cur = jt;
      }
      for (int j = std::min(cur - 1, hi); j >= lo; --j) {
        if (b[j] < 0) {
          put(j, floor_at(pose.x_m + k_floor[j] * wx, pose.y_m + k_floor[j] * wy));
        } else if (has_ceiling) {
          put(j, ceiling_at(pose.x_m + k_ceiling[j] * wx, pose.y_m + k_ceiling[j] * wy));
        } else {
          put(j, scene->sky_colour);
        }
      }
    }
  }

  // Per frame, for one of the top/bottom faces: the walls and cones that can
  // cut a ray from the eye to the plane, relative to the eye.
  struct NearWall {
    int index;
    double dx, dy;    // wall direction b - a
    double aex, aey;  // a - eye
    double tau_num;   // cross(a - eye, b - a): tau = tau_num / cross(D, b - a)
    double top;
  };
  struct NearCone {
    int index;
    double ox, oy, radius, height;
  };
  std::vector<NearWall> near_walls[2];
  std::vector<NearCone> near_cones[2];

  // Top (up = true) or bottom face rows j0..j1-1.
  void render_cap_rows(bool up, int j0, int j1, cv::Mat* img) const {
    const int n = img->rows;
    const FaceAxes ax = axes_of(up ? Face::kTop : Face::kBottom);
    const double e = pose.eye_height_m;
    const double reach = up ? plane_m - e : e;  // vertical distance to the plane
    const std::vector<NearWall>& nw = near_walls[up ? 1 : 0];
    const std::vector<NearCone>& nc = near_cones[up ? 1 : 0];
    const bool sky = up && !has_ceiling;
    const int f = static_cast<int>(up ? Face::kTop : Face::kBottom);
    for (int j = j0; j < j1; ++j) {
      const TexelSpan sp = span_of(f, j, n);
      if (sp.empty()) continue;
      Bgr* row = img->ptr<Bgr>(j);
      if (reach <= 0) {
        for (int i = sp.first; i <= sp.last; ++i) row[i] = scene->sky_colour;
        continue;
      }
      const double bj = b[j];
      // Eye -> plane point D(a) = D0 + a Da along the row (affine in a).
      double d0x, d0y, dax, day;
      world_dir(ax.f[0] + bj * ax.u[0], ax.f[2] + bj * ax.u[2], &d0x, &d0y);
      world_dir(ax.r[0], ax.r[2], &dax, &day);
      d0x *= reach, d0y *= reach, dax *= reach, day *= reach;
      for (int i = sp.first; i <= sp.last; ++i) {
        const double a = -b[i];
        const double dx = d0x + a * dax, dy = d0y + a * day;
        double best = 2.0;
        int best_k = 0;
        double best_u = 0;
        for (const NearWall& w : nw) {
          const double denom = cross(dx, dy, w.dx, w.dy);
          if (std::abs(denom) < 1e-15) continue;
          const double tau = w.tau_num / denom;
          if (tau <= 0 || tau >= best) continue;
          const double sigma = cross(w.aex, w.aey, dx, dy) / denom;
          if (sigma < 0 || sigma > 1) continue;
          const double z = up ? e + tau * reach : e * (1 - tau);
          if (z > w.top) continue;
          best = tau;
          best_k = w.index;
          best_u = sigma * walls[w.index].len;
        }
        if (!nc.empty()) {
          const double dist = std::sqrt(dx * dx + dy * dy);
          for (const NearCone& c : nc) {
            const double along = (c.ox * dx + c.oy * dy) / dist;
            const double lat = cross(dx, dy, c.ox, c.oy) / dist;
            if (along <= kNear || std::abs(lat) >= c.radius) continue;
            const double tau = along / dist;
            if (tau >= best) continue;
            const double z = up ? e + tau * reach : e * (1 - tau);
            if (z > c.height * (1 - std::abs(lat) / c.radius)) continue;
            best = tau;
            best_k = -c.index - 1;
            best_u = lat / c.radius;
          }
        }
        if (best < 2.0) {
          row[i] = texel_colour({best, 0, best_k, best_u}, up ? e + best * reach : e * (1 - best));
        } else if (sky) {
          row[i] = scene->sky_colour;
        } else {
          const double px = pose.x_m + dx, py = pose.y_m + dy;
          row[i] = up ? ceiling_at(px, py) : floor_at(px, py);
        }
      }
    }
  }

  void build_body_cache(int n) {
    const double e = pose.eye_height_m;
    cached_eye_m = e;
    const ChairBody& cb = opt->chair;
    struct Box {
      double lo[3], hi[3];
      Bgr colour;
    };
    std::vector<Box> boxes;
    for (const BodyBox& b : cb.visible ? cb.boxes : std::vector<BodyBox>{}) {
      // Camera frame: x right, y up from the eye, z back.
      boxes.push_back({{b.lateral0_m, b.up0_m - e, -b.ahead1_m},
                       {b.lateral1_m, b.up1_m - e, -b.ahead0_m},
                       rgb(102, 102, 102)});
    }
    if (cb.visible && cb.boxes.empty()) {
      const double ay1 = cb.armrest_height_m - e, ay0 = ay1 - 0.05;
      const double x0 = cb.armrest_inner_m, x1 = x0 + cb.armrest_width_m;
      boxes.push_back({{x0, ay0, -cb.armrest_front_m}, {x1, ay1, cb.armrest_back_m}, rgb(55, 55, 60)});
      boxes.push_back({{-x1, ay0, -cb.armrest_front_m}, {-x0, ay1, cb.armrest_back_m}, rgb(55, 55, 60)});
      const double fy1 = cb.footrest_height_m - e, fy0 = fy1 - 0.03;
      boxes.push_back({{-cb.footrest_half_width_m, fy0, -(cb.footrest_forward_m + cb.footrest_length_m)},
                       {cb.footrest_half_width_m, fy1, -cb.footrest_forward_m},
                       rgb(70, 70, 78)});
    }
    const CueArrow& ca = opt->cue_arrow;
    for (int f = 0; f < kFaceCount; ++f) {
      chair[f].clear();
      arrow[f].clear();
      if (!opt->faces[f]) continue;
      const FaceAxes ax = axes_of(static_cast<Face>(f));
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const double a = -b[i], bb = b[j];
          double d[3];
          for (int k = 0; k < 3; ++k) d[k] = ax.f[k] + a * ax.r[k] + bb * ax.u[k];
          const auto index = static_cast<std::uint32_t>(j * n + i);
          double best = 1e9;
          Bgr colour{};
          for (const Box& box : boxes) {
            double t0 = 0, t1 = 1e9;
            int entered = -1;
            bool miss = false;
            for (int k = 0; k < 3 && !miss; ++k) {
              if (std::abs(d[k]) < 1e-12) {
                miss = box.lo[k] > 0 || box.hi[k] < 0;
                continue;
              }
              double ta = box.lo[k] / d[k], tb = box.hi[k] / d[k];
              if (ta > tb) std::swap(ta, tb);
              if (ta > t0) {
                t0 = ta;
                entered = k;
              }
              t1 = std::min(t1, tb);
              miss = t0 > t1;
            }
            if (miss || entered < 0 || t0 >= best) continue;
            best = t0;
            // Upper surfaces lit, sides darker: the parts read as solid.
            colour = scale(box.colour, entered == 1 ? 1.5 : (entered == 0 ? 1.0 : 0.8));
          }
          if (best < 1e9) chair[f].push_back({index, colour});
          if (ca.visible && best >= 1e9 && d[1] < 0) {
            const double t = (ca.height_m - e) / d[1];
            if (t > 0) {
              const double right = t * d[0], fwd = -t * d[2] - ca.forward_m;
              if (right * right + fwd * fwd <= ca.length_m * ca.length_m / 4)
                arrow[f].push_back({index, static_cast<float>(right), static_cast<float>(fwd)});
            }
          }
        }
      }
    }
  }

  void overlay_body(int f, cv::Mat* img) const {
    Bgr* px = img->ptr<Bgr>(0);
    const int n = img->cols;
    const size_t step = img->step1() / 3;
    auto at = [&](std::uint32_t index) -> Bgr& { return px[(index / n) * step + index % n]; };
    for (const MaskTexel& m : chair[f]) at(m.index) = m.colour;
    const CueArrow& ca = opt->cue_arrow;
    if (!ca.visible || arrow[f].empty()) return;
    // The arrow's direction in the chair frame: world heading relative to the chair's.
    const double rel = ca.world_heading_rad - pose.heading_rad;
    const double pf = std::cos(rel), pr = -std::sin(rel);
    const double half = ca.length_m / 2;
    for (const ArrowTexel& t : arrow[f]) {
      const double along = t.forward_m * pf + t.right_m * pr;
      const double across = std::abs(-t.forward_m * pr + t.right_m * pf);
      const bool shaft = along >= -half && along <= half / 3 && across <= 0.025;
      const bool head = along > half / 3 && along <= half && across <= (half - along) * 0.9;
      if (shaft || head) at(t.index) = rgb(40, 220, 60);
    }
  }
};

void RenderOptions::validate() const {
  if (face_px < 8 || face_px > 8192) throw InputError("", 0, "face_px", "must be between 8 and 8192");
  if (threads < 0) throw InputError("", 0, "threads", "must be >= 0 (0: every core)");
}

CpuRenderer::CpuRenderer(Scene scene, RenderOptions options)
    : scene_(std::move(scene)), options_(options), impl_(std::make_unique<Impl>()) {
  options_.validate();
  if (!(scene_.texel_m > 0) || !(scene_.max.x() > scene_.min.x()) || !(scene_.max.y() > scene_.min.y()))
    throw InputError("", 0, "scene", "the scene's bounds and texel size must be positive");
  const double texels = (scene_.max.x() - scene_.min.x()) * (scene_.max.y() - scene_.min.y()) /
                        (scene_.texel_m * scene_.texel_m);
  if (!(texels <= 64e6))
    throw InputError("", 0, "scene", "the floor raster would have over 64 Mtexels: raise texel_m");
  floor_ = build_floor(scene_);
  ceiling_ = build_ceiling(scene_);
  Impl& m = *impl_;
  m.scene = &scene_;
  m.opt = &options_;
  m.floor = &floor_;
  m.ceiling = &ceiling_;
  m.has_ceiling = scene_.ceiling_m > 0;
  m.inv_texel = 1.0 / scene_.texel_m;
  for (const Wall& w : scene_.walls) {
    const double dx = w.b.x() - w.a.x(), dy = w.b.y() - w.a.y();
    const double len = std::sqrt(dx * dx + dy * dy);
    if (len < 1e-9) continue;
    const double top = m.has_ceiling ? std::min(w.height_m, scene_.ceiling_m) : w.height_m;
    // Light from a fixed horizontal direction: walls of different
    // orientation differ in brightness, which makes corners visible.
    const double nx = -dy / len, ny = dx / len;
    const double light = 0.75 + 0.25 * std::abs(nx * 0.8 + ny * 0.6);
    m.walls.push_back({w.a.x(), w.a.y(), w.b.x(), w.b.y(), dx, dy, len, top, light});
    m.max_wall_m = std::max(m.max_wall_m, top);
  }
  // Decals refer to scene walls by index: keep indices aligned (degenerate
  // walls are dropped from the scene itself).
  std::vector<Wall> kept;
  for (const Wall& w : scene_.walls)
    if ((w.b - w.a).norm() >= 1e-9) kept.push_back(w);
  scene_.walls = std::move(kept);
  for (Wall& w : scene_.walls) {
    std::stable_sort(w.decals.begin(), w.decals.end(),
                     [](const WallDecal& a, const WallDecal& b) { return a.along_m < b.along_m; });
    double reach = 0;
    for (const WallDecal& d : w.decals) reach = std::max(reach, d.width_m / 2);
    m.decal_reach.push_back(reach);
  }
  m.floor_tiles.assign(floor_);
  if (!ceiling_.empty()) m.ceiling_tiles.assign(ceiling_);
  for (const Cone& c : scene_.cones) m.max_wall_m = std::max(m.max_wall_m, c.height_m);
  const int n = options_.face_px;
  m.b.resize(n);
  for (int j = 0; j < n; ++j) m.b[j] = 1.0 - 2.0 * (j + 0.5) / n;
}

CpuRenderer::~CpuRenderer() = default;

void CpuRenderer::set_texel_spans(TexelSpans spans) {
  if (spans.face_px != 0 && spans.face_px != options_.face_px)
    throw std::invalid_argument("CpuRenderer::set_texel_spans: spans are for another face size");
  for (int f = 0; f < kFaceCount; ++f)
    if (!spans.lines[f].empty() && static_cast<int>(spans.lines[f].size()) != options_.face_px)
      throw std::invalid_argument("CpuRenderer::set_texel_spans: a face needs one span per line");
  impl_->spans = std::move(spans);
}

void CpuRenderer::render(const EyePose& pose, dome::CubeFaces* faces) {
  Impl& m = *impl_;
  const int n = options_.face_px;
  if (faces->face_px() != n || faces->type() != CV_8UC3)
    throw std::invalid_argument("CpuRenderer::render: faces must be CV_8UC3 of face_px texels");
  m.pose = pose;
  m.fx = std::cos(pose.heading_rad);
  m.fy = std::sin(pose.heading_rad);
  m.rx = m.fy;
  m.ry = -m.fx;
  m.plane_m = m.has_ceiling ? scene_.ceiling_m : m.max_wall_m;
  if (pose.eye_height_m != m.cached_eye_m) m.build_body_cache(n);
  // Walls and cones within reach of the top and bottom faces' footprints
  // (a square of half-side = vertical distance to the plane, so a radius of
  // that times sqrt 2) that rise high enough to be seen there.
  const double e = pose.eye_height_m;
  for (int up = 0; up < 2; ++up) {
    const double reach = up ? m.plane_m - e : e;
    const double r = std::max(0.0, reach) * std::sqrt(2.0) * (1 + 1e-9) + 1e-9;
    m.near_walls[up].clear();
    m.near_cones[up].clear();
    for (size_t k = 0; k < m.walls.size(); ++k) {
      const WallData& w = m.walls[k];
      if (up && w.top <= e) continue;  // below the eye: never in the top face
      const double px = pose.x_m - w.ax, py = pose.y_m - w.ay;
      const double s = std::clamp((px * w.dx + py * w.dy) / (w.len * w.len), 0.0, 1.0);
      const double qx = px - s * w.dx, qy = py - s * w.dy;
      if (qx * qx + qy * qy > r * r) continue;
      const double aex = w.ax - pose.x_m, aey = w.ay - pose.y_m;
      m.near_walls[up].push_back(
          {static_cast<int>(k), w.dx, w.dy, aex, aey, cross(aex, aey, w.dx, w.dy), w.top});
    }
    for (size_t k = 0; k < scene_.cones.size(); ++k) {
      const Cone& c = scene_.cones[k];
      if (up && c.height_m <= e) continue;
      const double ox = c.centre.x() - pose.x_m, oy = c.centre.y() - pose.y_m;
      if (std::sqrt(ox * ox + oy * oy) > r + c.radius_m) continue;
      m.near_cones[up].push_back({static_cast<int>(k), ox, oy, c.radius_m, c.height_m});
    }
  }
  if (m.k_floor.size() != static_cast<size_t>(n) || pose.eye_height_m != m.cached_eye_m) {
    m.k_floor.resize(n);
    m.k_ceiling.resize(n);
  }
  for (int j = 0; j < n; ++j) {
    m.k_floor[j] = -e / m.b[j];
    m.k_ceiling[j] = (m.plane_m - e) / m.b[j];
  }

  std::array<cv::Mat, kFaceCount> images;  // views into the atlas
  for (int f = 0; f < kFaceCount; ++f) {
    if (options_.faces[f]) {
      images[f] = faces->draw(static_cast<Face>(f));
    } else {
      faces->remove(static_cast<Face>(f));
    }
  }
  // Tasks: strips of 32 columns (side faces) or rows (top, bottom).
  constexpr int kStrip = 32;
  const int strips = (n + kStrip - 1) / kStrip;
  std::vector<int>& face_of = m.face_of;  // reused: no allocation per frame
  face_of.clear();
  for (int f = 0; f < kFaceCount; ++f)
    if (options_.faces[f]) face_of.push_back(f);
  const int tasks = static_cast<int>(face_of.size()) * strips;
  auto body = [&](const cv::Range& range) {
    for (int t = range.start; t < range.end; ++t) {
      const int f = face_of[t / strips];
      const int s0 = (t % strips) * kStrip, s1 = std::min(n, s0 + kStrip);
      cv::Mat* img = &images[f];
      const Face face = static_cast<Face>(f);
      if (face == Face::kTop || face == Face::kBottom) {
        m.render_cap_rows(face == Face::kTop, s0, s1, img);
      } else {
        m.render_side_columns(face, s0, s1, img);
      }
    }
  };
  if (options_.threads == 1) {
    body(cv::Range(0, tasks));
  } else {
    cv::parallel_for_(cv::Range(0, tasks), body, tasks);
  }
  for (int f = 0; f < kFaceCount; ++f)
    if (options_.faces[f]) m.overlay_body(f, &images[f]);
}

}  // namespace dome::render
