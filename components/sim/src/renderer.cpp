#include "evrace/sim/renderer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "evrace/sim/simd.hpp"
#include "render_kernels.hpp"

namespace evrace::sim {

namespace {

// Keeps the part of a convex polygon (camera frame) in front of the near plane.
std::vector<Eigen::Vector3d> clip_near(const std::vector<Eigen::Vector3d>& poly, double near) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    const bool ina = a.z() >= near;
    const bool inb = b.z() >= near;
    if (ina) out.push_back(a);
    if (ina != inb) out.push_back(a + (b - a) * ((near - a.z()) / (b.z() - a.z())));
  }
  return out;
}

// Narrows [xa, xb] to the pixel centres of row py that the convex outline can cover (one pixel of
// slack each side: the hit test decides exactly).
void row_span(const Renderer::QuadForms& f, float py, int& xa, int& xb) {
  if (f.corners < 3) return;
  float lo = std::numeric_limits<float>::max(), hi = -lo;
  for (int k = 0; k < f.corners; ++k) {
    const int j = (k + 1) % f.corners;
    const float ya = f.corner_y[k], yb = f.corner_y[j];
    if ((py < ya && py < yb) || (py > ya && py > yb)) continue;
    float x;
    if (ya == yb) {
      lo = std::min({lo, f.corner_x[k], f.corner_x[j]});
      hi = std::max({hi, f.corner_x[k], f.corner_x[j]});
      continue;
    }
    x = f.corner_x[k] + (f.corner_x[j] - f.corner_x[k]) * (py - ya) / (yb - ya);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (lo > hi) {
    xb = xa - 1;
    return;
  }
  xa = std::max(xa, static_cast<int>(std::floor(lo - 0.5f)) - 1);
  xb = std::min(xb, static_cast<int>(std::floor(hi - 0.5f)) + 2);
}

// The candidate quads of edge pixel (x, y): its own quad first (it wins exact depth ties), then
// the other quads of its 3 x 3 neighbourhood in row-major order, each once. Returns the count.
int gather_candidates(const int16_t* ids, int W, int H, int x, int y, std::array<int, 9>& cand) {
  int ncand = 0;
  const auto add = [&](int q) {
    if (q < 0) return;
    for (int k = 0; k < ncand; ++k) {
      if (cand[static_cast<size_t>(k)] == q) return;
    }
    cand[static_cast<size_t>(ncand++)] = q;
  };
  const int16_t* centre = ids + static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x);
  add(*centre);
  if (x > 0 && y > 0 && x + 1 < W && y + 1 < H) {
    // Interior: the 9 ids without bounds tests; most edge pixels see only 2 quads, so most are
    // the same id as the one just added.
    const int16_t* r = centre - W - 1;
    for (int dy = 0; dy < 3; ++dy, r += W) {
      int last = -2;
      for (int dx = 0; dx < 3; ++dx) {
        if (r[dx] == last) continue;  // a repeat of its left neighbour is already a candidate
        last = r[dx];
        add(last);
      }
    }
    return ncand;
  }
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
      add(ids[static_cast<size_t>(yy) * static_cast<size_t>(W) + static_cast<size_t>(xx)]);
    }
  }
  return ncand;
}

}  // namespace

Renderer::Renderer(const PinholeCamera& camera, const RenderConfig& config)
    : camera_(camera), config_(config) {
  if (config.aa_grid < 1 || config.aa_grid > 8) {
    throw std::invalid_argument(fmt::format("render aa_grid {} is not in 1..8", config.aa_grid));
  }
  lanes_ = resolve_simd_lanes(config.simd_lanes, "render");
  const size_t n = static_cast<size_t>(camera.width) * camera.height;
  edge_.resize(n);
}

void Renderer::setup_quads(const Scene& scene, const CameraPose& cam) {
  forms_.resize(scene.quads.size());
  const double ifx = 1.0 / camera_.fx, ify = 1.0 / camera_.fy;
  // Linear form G . d of the ray d = ((x - cx)/fx, (y - cy)/fy, 1) through pixel position (x, y).
  auto form = [&](const Eigen::Vector3d& g, float& fx_, float& fy_, float& f0) {
    fx_ = static_cast<float>(g.x() * ifx);
    fy_ = static_cast<float>(g.y() * ify);
    f0 = static_cast<float>(g.z() - g.x() * camera_.cx * ifx - g.y() * camera_.cy * ify);
  };
  for (size_t q = 0; q < scene.quads.size(); ++q) {
    const Quad& quad = scene.quads[q];
    QuadForms& f = forms_[q];
    f.x0 = 1;
    f.x1 = 0;
    const Eigen::Vector3d c = cam.to_camera(quad.corner);
    const Eigen::Vector3d u = cam.rotation.transpose() * quad.edge_u;
    const Eigen::Vector3d v = cam.rotation.transpose() * quad.edge_v;
    const Eigen::Vector3d n = u.cross(v);
    const double nc = n.dot(c);
    const double nn = n.squaredNorm();
    if (std::fabs(nc) < 1e-9 * std::sqrt(nn) || nn == 0) continue;  // seen edge-on
    // Surface coordinate s of the ray's hit: ((P - C) x V) . N / |N|^2 with P = d (N.C)/(N.d).
    const Eigen::Vector3d as = v.cross(n);
    const Eigen::Vector3d ar = n.cross(u);
    const double ulen = u.norm(), vlen = v.norm();
    const Eigen::Vector3d su = (nc * as - c.dot(as) * n) * (ulen / nn);
    const Eigen::Vector3d sv = (nc * ar - c.dot(ar) * n) * (vlen / nn);
    const double sign = nc < 0 ? -1.0 : 1.0;  // u = U / W is unchanged by a common sign
    form(sign * n, f.wx, f.wy, f.w0);
    form(sign * su, f.ux, f.uy, f.u0);
    form(sign * sv, f.vx, f.vy, f.v0);
    form(n / nc, f.idx, f.idy, f.id0);
    f.depth_num = static_cast<float>(sign * nc);
    f.u_len = static_cast<float>(ulen);
    f.v_len = static_cast<float>(vlen);
    const auto poly = clip_near({c, c + u, c + u + v, c + v}, camera_.near_m);
    if (poly.size() < 3) continue;
    double minx = std::numeric_limits<double>::max(), maxx = -minx, miny = minx, maxy = -minx;
    f.corners = 0;
    for (const auto& p : poly) {
      const double px = camera_.fx * p.x() / p.z() + camera_.cx;
      const double py = camera_.fy * p.y() / p.z() + camera_.cy;
      if (f.corners < 5) {
        f.corner_x[f.corners] = static_cast<float>(px);
        f.corner_y[f.corners] = static_cast<float>(py);
        ++f.corners;
      }
      minx = std::min(minx, px);
      maxx = std::max(maxx, px);
      miny = std::min(miny, py);
      maxy = std::max(maxy, py);
    }
    const double w = camera_.width, h = camera_.height;
    if (maxx < 0 || maxy < 0 || minx > w || miny > h) continue;
    f.x0 = static_cast<int>(std::max(0.0, std::ceil(minx - 0.5)));
    f.x1 = static_cast<int>(std::min(w - 1, std::floor(maxx - 0.5)));
    f.y0 = static_cast<int>(std::max(0.0, std::ceil(miny - 0.5)));
    f.y1 = static_cast<int>(std::min(h - 1, std::floor(maxy - 0.5)));
  }
}

namespace {

// Box-filtered checker at the pixel position (x, y) of quad form f, in float (the hot loop).
inline float shade_plain(const Renderer::QuadForms& f, float inv_cell, float dark, float bright,
                         float x, float y) {
  using texture_detail::odd_fraction;
  const float inv = 1.0f / (f.wx * x + f.wy * y + f.w0);
  const float u = (f.ux * x + f.uy * y + f.u0) * inv;
  const float v = (f.vx * x + f.vy * y + f.v0) * inv;
  // Extent of the pixel's footprint along u and v: |du/dx| + |du/dy| (derivative of a ratio).
  const float fu = (std::fabs((f.ux - u * f.wx) * inv) + std::fabs((f.uy - u * f.wy) * inv));
  const float fv = (std::fabs((f.vx - v * f.wx) * inv) + std::fabs((f.vy - v * f.wy) * inv));
  const float ou = odd_fraction(u * inv_cell, fu * inv_cell);
  const float ov = odd_fraction(v * inv_cell, fv * inv_cell);
  const float b_share = ou * (1.0f - ov) + ov * (1.0f - ou);
  return dark + (bright - dark) * b_share;
}

// Shades pixels xa..xb of row py, which all see quad f, into out[xa..xb]: shade_plain's arithmetic
// with the row's constant terms hoisted. kernels::shade_run takes all but a tail of the run (GCC 12
// does not vectorise odd_fraction's branches, "control flow in loop"); the scalar loop below is
// what its lanes reproduce bit for bit.
void shade_run(const Renderer::QuadForms& f, float inv_cell, float dark, float bright, float py,
               int xa, int xb, float* out, int lanes) {
  using texture_detail::odd_fraction;
  const float wy = f.wy * py + f.w0, uy = f.uy * py + f.u0, vy = f.vy * py + f.v0;
  int x = kernels::shade_run(lanes, f, inv_cell, dark, bright, wy, uy, vy, xa, xb, out);
  for (; x <= xb; ++x) {
    const float px = static_cast<float>(x) + 0.5f;
    const float inv = 1.0f / (f.wx * px + wy);
    const float u = (f.ux * px + uy) * inv;
    const float v = (f.vx * px + vy) * inv;
    const float fu = (std::fabs((f.ux - u * f.wx) * inv) + std::fabs((f.uy - u * f.wy) * inv));
    const float fv = (std::fabs((f.vx - v * f.wx) * inv) + std::fabs((f.vy - v * f.wy) * inv));
    const float ou = odd_fraction(u * inv_cell, fu * inv_cell);
    const float ov = odd_fraction(v * inv_cell, fv * inv_cell);
    const float b_share = ou * (1.0f - ov) + ov * (1.0f - ou);
    out[x] = dark + (bright - dark) * b_share;
  }
}

}  // namespace

float Renderer::shade_at(const Scene& scene, int q, float x, float y, float scale) const {
  const QuadForms& f = forms_[static_cast<size_t>(q)];
  const QuadShade& s = shades_[static_cast<size_t>(q)];
  if (s.plain && scale == 1.0f) return shade_plain(f, s.inv_cell, s.dark, s.bright, x, y);
  const Quad& quad = scene.quads[static_cast<size_t>(q)];
  const float inv = 1.0f / (f.wx * x + f.wy * y + f.w0);
  const float u = (f.ux * x + f.uy * y + f.u0) * inv;
  const float v = (f.vx * x + f.vy * y + f.v0) * inv;
  const float fu = (std::fabs((f.ux - u * f.wx) * inv) + std::fabs((f.uy - u * f.wy) * inv)) * scale;
  const float fv = (std::fabs((f.vx - v * f.wx) * inv) + std::fabs((f.vy - v * f.wy) * inv)) * scale;
  const float albedo = scene.textures[static_cast<size_t>(quad.texture)].sample(u, v, fu, fv);
  return albedo * quad.shade * light_;
}

void Renderer::render(const Scene& scene, const Pose& pose, double t_s, Frame& out) {
  draw(scene, pose, t_s, out, true);
}

void Renderer::render_visibility(const Scene& scene, const Pose& pose, double t_s, Frame& out) {
  draw(scene, pose, t_s, out, false);
  // The shading pass counts these on the way; here they come from the id buffer alone.
  for (const int16_t q : out.quad) {
    if (q < 0) continue;
    const int gate = scene.quads[static_cast<size_t>(q)].gate;
    if (gate >= 0) ++out.gate_visible[static_cast<size_t>(gate)];
  }
}

void Renderer::draw(const Scene& scene, const Pose& pose, double t_s, Frame& out, bool shaded) {
  if (scene.quads.size() > 32000) {
    throw std::invalid_argument(fmt::format("scene has {} quads (at most 32000)", scene.quads.size()));
  }
  const int W = static_cast<int>(camera_.width), H = static_cast<int>(camera_.height);
  const size_t npix = static_cast<size_t>(W) * static_cast<size_t>(H);
  out.width = camera_.width;
  out.height = camera_.height;
  out.intensity.assign(npix, 0.0f);
  out.quad.assign(npix, -1);
  out.gate_drawn.assign(scene.gates.size(), 0);
  out.gate_visible.assign(scene.gates.size(), 0);
  // The depth buffer is the frame's own (no copy at the end).
  out.inverse_depth.assign(npix, 0.0f);
  light_ = static_cast<float>(scene.white_dn * scene.lights.factor(t_s));
  setup_quads(scene, camera_pose(pose, config_.camera_uptilt_rad));
  shades_.resize(scene.quads.size());
  for (size_t q = 0; q < scene.quads.size(); ++q) {
    const Texture& t = scene.textures[static_cast<size_t>(scene.quads[q].texture)];
    const float k = scene.quads[q].shade * light_;
    shades_[q] = {static_cast<float>(1.0 / t.cell_m), static_cast<float>(t.albedo_a) * k,
                  static_cast<float>(t.albedo_b) * k, t.variation == 0.0};
  }
  const float near = static_cast<float>(camera_.near_m);

  // 1. Visibility at pixel centres (inverse depth buffer: larger is nearer).
  const float max_id = 1.0f / near;
  for (size_t q = 0; q < forms_.size(); ++q) {
    const QuadForms& f = forms_[q];
    const int gate = scene.quads[q].gate;
    int32_t drawn = 0;
    for (int y = f.y0; y <= f.y1 && f.x0 <= f.x1; ++y) {
      const float py = static_cast<float>(y) + 0.5f;
      const size_t row = static_cast<size_t>(y) * static_cast<size_t>(W);
      float* depth = out.inverse_depth.data() + row;
      int16_t* ids = out.quad.data() + row;
      int xa = f.x0, xb = f.x1;
      row_span(f, py, xa, xb);
      int x = kernels::visibility_run(lanes_, f, py, max_id, xa, xb, static_cast<int16_t>(q),
                                      depth, ids, drawn);
      for (; x <= xb; ++x) {
        const float id = f.hit(static_cast<float>(x) + 0.5f, py, max_id);
        drawn += id > 0 ? 1 : 0;
        if (id > depth[x]) {
          depth[x] = id;
          ids[x] = static_cast<int16_t>(q);
        }
      }
    }
    if (gate >= 0) out.gate_drawn[static_cast<size_t>(gate)] += drawn;
  }

  out.max_inverse_depth = kernels::max_value(lanes_, out.inverse_depth.data(), npix);
  if (!shaded) return;

  // 2. Shading once per pixel; gate visibility counts.
  // Runs of pixels that see the same quad are shaded together.
  for (int y = 0; y < H; ++y) {
    const float py = static_cast<float>(y) + 0.5f;
    const size_t row = static_cast<size_t>(y) * static_cast<size_t>(W);
    const int16_t* ids = out.quad.data() + row;
    float* intensity = out.intensity.data() + row;
    for (int x = 0; x < W;) {
      const int q = ids[x];
      int end = kernels::run_end(lanes_, ids, x + 1, W);
      while (end < W && ids[end] == q) ++end;
      if (q >= 0) {
        const QuadShade& sh = shades_[static_cast<size_t>(q)];
        if (sh.plain) {
          shade_run(forms_[static_cast<size_t>(q)], sh.inv_cell, sh.dark, sh.bright, py, x, end - 1,
                    intensity, lanes_);
        } else {
          for (int k = x; k < end; ++k) {
            intensity[k] = shade_at(scene, q, static_cast<float>(k) + 0.5f, py, 1.0f);
          }
        }
        const int gate = scene.quads[static_cast<size_t>(q)].gate;
        if (gate >= 0) out.gate_visible[static_cast<size_t>(gate)] += end - x;
      }
      x = end;
    }
  }

  // 3. Coverage anti-aliasing where the visible quad changes between neighbours.
  const int n = config_.aa_grid;
  if (n <= 1) return;
  // A pixel is an edge when a 4-neighbour sees another quad (the image border does not count).
  const auto edge_at = [&](int x, int y) {
    const size_t i = static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x);
    const int16_t q = out.quad[i];
    return (x > 0 && out.quad[i - 1] != q) || (x + 1 < W && out.quad[i + 1] != q) ||
           (y > 0 && out.quad[i - static_cast<size_t>(W)] != q) ||
           (y + 1 < H && out.quad[i + static_cast<size_t>(W)] != q);
  };
  for (int y = 0; y < H; ++y) {
    uint8_t* e = edge_.data() + static_cast<size_t>(y) * static_cast<size_t>(W);
    int x = 0;
    // Interior rows by the lanes from x = 1 (row ends and the first and last rows take the
    // scalar test, which knows the border).
    if (lanes_ > 1 && y > 0 && y + 1 < H) {
      e[0] = edge_at(0, y);
      x = kernels::edge_row(lanes_, out.quad.data() + static_cast<size_t>(y) * static_cast<size_t>(W),
                            W, e);
    }
    for (; x < W; ++x) e[x] = edge_at(x, y);
  }
  const float step = 1.0f / static_cast<float>(n);
  // Sub-sample offsets in the pixel, sample s = sy * n + sx. "n-rooks": all n * n sub-samples
  // have distinct x and distinct y, so an edge parallel to the pixel grid still passes n * n + 1
  // coverage levels.
  const int samples = n * n;
  std::array<float, 64> off_x{}, off_y{};
  for (int sy = 0; sy < n; ++sy) {
    for (int sx = 0; sx < n; ++sx) {
      const auto s = static_cast<size_t>(sy * n + sx);
      off_x[s] = (static_cast<float>(sx) + (static_cast<float>(sy) + 0.5f) * step) * step;
      off_y[s] = (static_cast<float>(sy) + (static_cast<float>(sx) + 0.5f) * step) * step;
    }
  }
  for (int y = 0; y < H; ++y) {
    const uint8_t* row_edges = edge_.data() + static_cast<size_t>(y) * static_cast<size_t>(W);
    for (int x = 0; x < W; ++x) {
      // The next edge pixel of the row (memchr scans many bytes at a time).
      const void* next = std::memchr(row_edges + x, 1, static_cast<size_t>(W - x));
      if (next == nullptr) break;
      x = static_cast<int>(static_cast<const uint8_t*>(next) - row_edges);
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x);
      std::array<int, 9> cand{};
      std::array<int, 9> cover{};
      const int ncand = gather_candidates(out.quad.data(), W, H, x, y, cand);
      int hits = 0;
      const int k0 = kernels::cover_samples(lanes_, forms_.data(), cand.data(), ncand, x, y,
                                            off_x.data(), off_y.data(), samples, max_id,
                                            cover.data(), hits);
      for (int s = k0; s < samples; ++s) {
        const float px = static_cast<float>(x) + off_x[static_cast<size_t>(s)];
        const float py = static_cast<float>(y) + off_y[static_cast<size_t>(s)];
        int best = -1;
        float best_id = 0;
        for (int k = 0; k < ncand; ++k) {
          const float id =
              forms_[static_cast<size_t>(cand[static_cast<size_t>(k)])].hit(px, py, max_id);
          if (id > best_id) {
            best = k;
            best_id = id;
          }
        }
        if (best >= 0) {
          ++cover[static_cast<size_t>(best)];
          ++hits;
        }
      }
      if (hits == 0) continue;
      // Every sub-sample on the pixel's own quad (the edge passes by, about half the edge
      // pixels): the centre shade of step 2 stands.
      if (out.quad[i] >= 0 && cover[0] == samples) continue;
      const float px = static_cast<float>(x) + 0.5f, py = static_cast<float>(y) + 0.5f;
      // The covering quads' shades at the pixel centre (plain checkers up to 4 at once), then
      // the blend in candidate order.
      std::array<float, 9> shade{};
      std::array<int, 4> lane_k{};
      int lanes = 0;
      // The pixel's own quad (candidate 0) was shaded at this centre in step 2.
      const int own = out.quad[i] >= 0 ? 1 : 0;
      if (own) shade[0] = out.intensity[i];
      for (int k = own; k < ncand; ++k) {
        const auto kk = static_cast<size_t>(k);
        if (cover[kk] == 0) continue;
        if (lanes_ > 1 && lanes < 4 && shades_[static_cast<size_t>(cand[kk])].plain) {
          lane_k[static_cast<size_t>(lanes++)] = k;
        } else {
          shade[kk] = shade_at(scene, cand[kk], px, py, 1.0f);
        }
      }
      if (lanes >= 2) {
        std::array<const QuadForms*, 4> lf{};
        std::array<float, 4> ic{}, dk{}, br{}, res{};
        for (size_t l = 0; l < static_cast<size_t>(lanes); ++l) {
          const auto q = static_cast<size_t>(cand[static_cast<size_t>(lane_k[l])]);
          lf[l] = &forms_[q];
          ic[l] = shades_[q].inv_cell;
          dk[l] = shades_[q].dark;
          br[l] = shades_[q].bright;
        }
        kernels::shade_plain4(lf.data(), ic.data(), dk.data(), br.data(), lanes, px, py, res.data());
        for (size_t l = 0; l < static_cast<size_t>(lanes); ++l) {
          shade[static_cast<size_t>(lane_k[l])] = res[l];
        }
        lanes = 0;
      }
      for (int l = 0; l < lanes; ++l) {
        const auto kk = static_cast<size_t>(lane_k[static_cast<size_t>(l)]);
        shade[kk] = shade_at(scene, cand[kk], px, py, 1.0f);
      }
      float sum = 0;
      for (int k = 0; k < ncand; ++k) {
        const auto kk = static_cast<size_t>(k);
        if (cover[kk] != 0) sum += static_cast<float>(cover[kk]) * shade[kk];
      }
      out.intensity[i] = sum / static_cast<float>(hits);
    }
  }
}

}  // namespace evrace::sim
