// The CPU rasterizer's per-tile work, written once over 8-lane vectors (GCC vector extensions)
// and compiled once per instruction set by cpu_kernels_<isa>.cc, which define FACIES_ISA (a
// namespace) and FACIES_ISA_NAME. Only IEEE-exact operations (+ - * / sqrt, conversions, integer
// arithmetic; no FMA, no library calls, pow by the same polynomials everywhere), so every build
// of this file computes the same bits.
//
// A tile is drawn in passes over its buffers (depth, triangle and RGBA8 per sample): the opaque
// triangles' visibility (no shading: the triangles are a few pixels each, so shading while
// rasterizing would waste most lanes and shade what is later hidden), then one shading per
// pixel and visible triangle in batches of 8 fragments, then the see-through triangles in
// order, blended, then the wireframe, then the resolve into the image.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#if defined(__SSE4_1__) || defined(__AVX2__)
#include <immintrin.h>
#endif

#include "cpu_raster.h"

namespace facies::internal::cpu {
namespace FACIES_ISA {
namespace {

constexpr int kLanes = 8;
typedef float vf __attribute__((vector_size(32)));
typedef int32_t vi __attribute__((vector_size(32)));

inline vf Splat(float x) { return vf{} + x; }
inline vi SplatI(int32_t x) { return vi{} + x; }
inline vf Load(const float* p) {
  vf v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void Store(float* p, vf v) { std::memcpy(p, &v, sizeof v); }
inline vi LoadI(const uint32_t* p) {
  vi v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void StoreI(uint32_t* p, vi v) { std::memcpy(p, &v, sizeof v); }
inline bool Any(vi mask) {
#if defined(__AVX2__)
  const __m256i m = std::bit_cast<__m256i>(mask);
  return !_mm256_testz_si256(m, m);
#elif defined(__SSE4_1__)
  struct Halves {
    __m128i lo, hi;
  };
  const Halves h = std::bit_cast<Halves>(mask);
  const __m128i m = _mm_or_si128(h.lo, h.hi);
  return !_mm_testz_si128(m, m);
#else
  uint64_t u[4];
  std::memcpy(u, &mask, sizeof u);
  return (u[0] | u[1] | u[2] | u[3]) != 0;
#endif
}
inline vf Max(vf a, vf b) { return a > b ? a : b; }
inline vf Min(vf a, vf b) { return a < b ? a : b; }
inline vf Sqrt(vf x) {
  vf r;
  for (int i = 0; i < kLanes; ++i) r[i] = __builtin_sqrtf(x[i]);
  return r;
}
inline vf ToFloat(vi x) { return __builtin_convertvector(x, vf); }

// rows[i][j] becomes rows[j][i]: the unpack / shuffle / 128-bit permute sequence (one
// instruction each with AVX), element moves only.
inline void Transpose(vf (&r)[kLanes]) {
  vf t[kLanes], u[kLanes];
  for (int i = 0; i < kLanes; i += 2) {
    t[i] = __builtin_shuffle(r[i], r[i + 1], vi{0, 8, 1, 9, 4, 12, 5, 13});
    t[i + 1] = __builtin_shuffle(r[i], r[i + 1], vi{2, 10, 3, 11, 6, 14, 7, 15});
  }
  for (int i = 0; i < kLanes; i += 4) {
    u[i] = __builtin_shuffle(t[i], t[i + 2], vi{0, 1, 8, 9, 4, 5, 12, 13});
    u[i + 1] = __builtin_shuffle(t[i], t[i + 2], vi{2, 3, 10, 11, 6, 7, 14, 15});
    u[i + 2] = __builtin_shuffle(t[i + 1], t[i + 3], vi{0, 1, 8, 9, 4, 5, 12, 13});
    u[i + 3] = __builtin_shuffle(t[i + 1], t[i + 3], vi{2, 3, 10, 11, 6, 7, 14, 15});
  }
  for (int i = 0; i < 4; ++i) {
    r[i] = __builtin_shuffle(u[i], u[i + 4], vi{0, 1, 2, 3, 8, 9, 10, 11});
    r[i + 4] = __builtin_shuffle(u[i], u[i + 4], vi{4, 5, 6, 7, 12, 13, 14, 15});
  }
}

// log2 of x > 0 (0 gives -127): the exponent plus 2/ln2 atanh((m - 1)/(m + 1)) for the mantissa
// m in [1, 2), whose series to s^9 is within 6e-6.
inline vf Log2(vf x) {
  const vi bits = std::bit_cast<vi>(x);
  const vi exponent = ((bits >> 23) & 0xff) - 127;
  const vf m = std::bit_cast<vf>((bits & 0x007fffff) | 0x3f800000);
  const vf s = (m - 1.0f) / (m + 1.0f);
  const vf s2 = s * s;
  const vf series =
      s *
      (2.8853900817779268f +
       s2 * (0.9617966939259756f +
             s2 * (0.5770780163555854f + s2 * (0.41219858311113244f + s2 * 0.3205988979753219f))));
  return ToFloat(exponent) + series;
}

// 2^y for y <= 0 (under -126 gives 2^-126): 2^floor(y) times a degree-7 Taylor polynomial of
// 2^f, f in [0, 1), within 2e-6.
inline vf Exp2(vf y) {
  y = Max(y, Splat(-126.0f));
  vi i = __builtin_convertvector(y, vi);  // toward zero
  i += ToFloat(i) > y;                    // -1 where that rounded up: floor
  const vf f = y - ToFloat(i);
  const vf p =
      1.0f + f * (0.6931471805599453f +
                  f * (0.2402265069591007f +
                       f * (0.05550410866482158f +
                            f * (0.009618129107628477f + f * (0.0013333558146428443f +
                                                              f * (0.00015403530393381608f +
                                                                   f * 1.525273380405984e-05f))))));
  return p * std::bit_cast<vf>((i + 127) << 23);
}

// x^y for x >= 0 and y > 0, as GLSL's pow (0 for x = 0).
inline vf Pow(vf x, vf y) { return x > 0.0f ? Exp2(y * Log2(x)) : Splat(0.0f); }

struct V3 {
  vf x, y, z;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(vf s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline vf Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 Cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 Normalize(V3 a) { return (1.0f / Sqrt(Max(Dot(a, a), Splat(1e-30f)))) * a; }

// The renderer's three-point rig (renderer's kLighting in the GL backend): one lamp's diffuse
// (wrapped) and Blinn-Phong terms.
inline V3 Lamp(V3 n, V3 v, const float (&l)[3], float power, V3 albedo, vf ks, vf shine, vf wrap) {
  const V3 light{Splat(l[0]), Splat(l[1]), Splat(l[2])};
  const vf diffuse = Max((Dot(n, light) + wrap) / (1.0f + wrap), Splat(0.0f));
  const vf spec = Pow(Max(Dot(n, Normalize(light + v)), Splat(0.0f)), shine);
  const vf lit = diffuse >= 1e-6f ? spec : Splat(0.0f);
  const vf s = ks * lit;
  return Splat(power) * V3{diffuse * albedo.x + s, diffuse * albedo.y + s, diffuse * albedo.z + s};
}

constexpr float kKey[3] = {-0.4511f, 0.5514f, 0.7018f};
constexpr float kFill[3] = {0.7814f, 0.1116f, 0.6140f};
constexpr float kRim[3] = {0.0f, 0.5433f, -0.8396f};

inline V3 Light(V3 p, V3 n, V3 albedo, vf ks, vf shine, vf wrap) {
  const V3 v = Normalize(V3{-p.x, -p.y, -p.z});
  const vf facing = Dot(n, v) + 1e-9f;  // light the side the camera sees (GLSL's sign())
  const vf sign = facing > 0.0f ? Splat(1.0f) : facing < 0.0f ? Splat(-1.0f) : Splat(0.0f);
  n = sign * n;
  return Splat(0.20f) * albedo + Lamp(n, v, kKey, 0.85f, albedo, ks, shine, wrap) +
         Lamp(n, v, kFill, 0.30f, albedo, ks, shine, wrap) +
         Lamp(n, v, kRim, 0.40f, albedo, ks, shine, wrap);
}

inline uint32_t Quantize(float c) { return static_cast<uint32_t>(c * 255.0f + 0.5f); }
inline uint32_t Pack(uint32_t r, uint32_t g, uint32_t b) {
  return r | g << 8 | b << 16 | 255u << 24;
}

// Where a tile is and how its sample slots map to pixels: a tile row holds kTileSize * S slots
// (pixel-major), and a vector covers 8 consecutive slots, 8 / S pixels (or half a pixel at
// S = 16, two phases).
struct TileContext {
  int px, py;       // the tile's first pixel
  int w, h;         // its pixels inside the image
  vi ox[2], oy[2];  // per phase: slot offsets from the group's first pixel corner, subpixels
  vf fx[2], fy[2];  // the same in pixels
  vf cx[2];         // the slot's pixel centre, x from the group's first pixel
  int pixel_of_slot[2][kLanes], sample_of_slot[2][kLanes];
};

// At N samples a pixel: the slots of a tile row, and the vector groups' phases.
template <int N>
constexpr int kRowSlots = kTileSize* N;
template <int N>
constexpr int kPhases = N > kLanes ? N / kLanes : 1;

TileContext MakeContext(const FrameData& f, int tile) {
  TileContext c{};
  c.px = (tile % f.tiles_x) * kTileSize;
  c.py = (tile / f.tiles_x) * kTileSize;
  c.w = std::min(kTileSize, f.width - c.px);
  c.h = std::min(kTileSize, f.height - c.py);
  for (int ph = 0; ph < std::max(1, f.samples / kLanes); ++ph) {
    for (int j = 0; j < kLanes; ++j) {
      const int slot = ph * kLanes + j;  // from the group's first pixel's first slot
      const int pixel = slot / f.samples, sample = slot % f.samples;
      c.pixel_of_slot[ph][j] = pixel;
      c.sample_of_slot[ph][j] = sample;
      c.ox[ph][j] = pixel * kSubpixel + f.sample_x[sample];
      c.oy[ph][j] = f.sample_y[sample];
      c.fx[ph][j] = static_cast<float>(c.ox[ph][j]) / kSubpixel;
      c.fy[ph][j] = static_cast<float>(c.oy[ph][j]) / kSubpixel;
      c.cx[ph][j] = static_cast<float>(pixel) + 0.5f;
    }
  }
  return c;
}

// A triangle's edge functions in the tile: E = c + a * qx + b * qy >= 0 inside, q the sample's
// subpixel position from the tile's corner; false when the triangle misses the tile.
struct Edges {
  int32_t a[3], b[3], c[3];
};

bool SetupEdges(const Triangle& t, const TileContext& tc, Edges* e) {
  const int64_t ox = static_cast<int64_t>(tc.px) * kSubpixel,
                oy = static_cast<int64_t>(tc.py) * kSubpixel;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;  // the edge opposite vertex k, i -> j
    const int32_t dx = t.x[j] - t.x[i], dy = t.y[j] - t.y[i];
    e->a[k] = -dy;
    e->b[k] = dx;
    // Top-left rule: samples exactly on an edge belong to the triangle on its top or left.
    const bool top_left = (dy == 0 && dx > 0) || dy < 0;
    int64_t c = static_cast<int64_t>(dy) * t.x[i] - static_cast<int64_t>(dx) * t.y[i] +
                (top_left ? 0 : -1) - static_cast<int64_t>(dy) * ox + static_cast<int64_t>(dx) * oy;
    // |a qx + b qy| < 2^28 inside a tile (guard band): beyond +-2^29 an edge is all in or out.
    constexpr int64_t kLimit = int64_t{1} << 29;
    if (c < -kLimit) return false;
    e->c[k] = static_cast<int32_t>(std::min(c, kLimit));
  }
  return true;
}

// The tile's rows are cleared when a triangle first reaches them: rows no triangle reaches
// (above and below the head) are the background without touching the buffers.
template <int N>
void ClearRows(int y0, int y1, TileScratch* s) {
  for (int y = y0; y <= y1; ++y) {
    if (s->cleared[y]) continue;
    s->cleared[y] = 1;
    float* depth = &s->depth[static_cast<size_t>(y) * kRowSlots<N>];
    uint32_t* id = &s->id[static_cast<size_t>(y) * kRowSlots<N>];
    for (int i = 0; i < kRowSlots<N>; i += kLanes) {
      Store(depth + i, Splat(1.0f));
      StoreI(id + i, SplatI(static_cast<int32_t>(kNoTriangle)));
    }
  }
}

// Calls visit(slot, group x pixel, row, phase, inside mask, depth) for each group of slots of
// the triangle's bounding box in the tile that has a sample inside.
// With `all`, every group of the box is visited, empty or not: for the depth pass a masked
// store costs less than the mispredicted branch that would skip it.
template <int N, bool all = false, typename Visit>
void ForEachGroup(const Triangle& t, const TileContext& tc, TileScratch* s, Visit&& visit) {
  Edges e;
  if (!SetupEdges(t, tc, &e)) return;
  const int x0 = std::max(t.minx - tc.px, 0), x1 = std::min(t.maxx - tc.px, tc.w - 1);
  const int y0 = std::max(t.miny - tc.py, 0), y1 = std::min(t.maxy - tc.py, tc.h - 1);
  if (x0 > x1 || y0 > y1) return;
  ClearRows<N>(y0, y1, s);
  constexpr int n = N;
  vi d[2][3];
  for (int ph = 0; ph < kPhases<N>; ++ph) {
    for (int k = 0; k < 3; ++k) d[ph][k] = e.a[k] * tc.ox[ph] + e.b[k] * tc.oy[ph];
  }
  const int g0 = x0 * n / kLanes, g1 = ((x1 + 1) * n - 1) / kLanes;
  const int log_n = __builtin_ctz(n), phase_mask = kPhases<N> - 1;
  // Up to 8 samples a group, every group has the same offsets: the edge values step by a
  // constant from group to group; at 16 samples the two phases alternate.
  const int32_t step = (n <= kLanes ? kLanes / n : 0) * kSubpixel;
  const vi step0 = SplatI(e.a[0] * step), step1 = SplatI(e.a[1] * step),
           step2 = SplatI(e.a[2] * step);
  for (int y = y0; y <= y1; ++y) {
    const int32_t qy = y * kSubpixel;
    const int32_t qx0 = ((g0 * kLanes) >> log_n) * kSubpixel;
    const int ph0 = g0 & phase_mask;
    vi e0 = (e.c[0] + e.b[0] * qy + e.a[0] * qx0) + d[ph0][0];
    vi e1 = (e.c[1] + e.b[1] * qy + e.a[1] * qx0) + d[ph0][1];
    vi e2 = (e.c[2] + e.b[2] * qy + e.a[2] * qx0) + d[ph0][2];
    const vf zy = t.z[2] * (static_cast<float>(tc.py + y) + tc.fy[0]);
    for (int g = g0; g <= g1; ++g) {
      const int gx = (g * kLanes) >> log_n, ph = g & phase_mask;
      if (n > kLanes && g != g0) {
        const int32_t qx = gx * kSubpixel;
        e0 = (e.c[0] + e.b[0] * qy + e.a[0] * qx) + d[ph][0];
        e1 = (e.c[1] + e.b[1] * qy + e.a[1] * qx) + d[ph][1];
        e2 = (e.c[2] + e.b[2] * qy + e.a[2] * qx) + d[ph][2];
      }
      const vi inside = (e0 | e1 | e2) >= 0;
      e0 += step0;
      e1 += step1;
      e2 += step2;
      if (!all && !Any(inside)) continue;
      const vf z = t.z[0] + t.z[1] * (static_cast<float>(tc.px + gx) + tc.fx[ph]) +
                   (ph == 0 ? zy : t.z[2] * (static_cast<float>(tc.py + y) + tc.fy[ph]));
      visit(y * kRowSlots<N> + g * kLanes, gx, y, ph, inside, z);
    }
  }
}

// Where the interpolated coverage at the slots' pixel centres is at least 0.5 (alpha test).
vi Uncut(const FrameData& f, const Triangle& t, const TileContext& tc, int gx, int y, int ph) {
  const vf x = static_cast<float>(tc.px + gx) + tc.cx[ph];
  const vf yy = Splat(static_cast<float>(tc.py + y) + 0.5f);
  const vf l1 = t.l1[0] + t.l1[1] * x + t.l1[2] * yy;
  const vf l2 = t.l2[0] + t.l2[1] * x + t.l2[2] * yy;
  const vf l0 = 1.0f - l1 - l2;
  const ShadeVertex &a = f.vertices[t.v[0]], &b = f.vertices[t.v[1]], &c = f.vertices[t.v[2]];
  const vf w0 = l0 * a.inv_w, w1 = l1 * b.inv_w, w2 = l2 * c.inv_w;
  const vf coverage = (w0 * a.coverage + w1 * b.coverage + w2 * c.coverage) / (w0 + w1 + w2);
  return coverage >= 0.5f;
}

template <int N>
void RasterOpaque(const FrameData& f, uint32_t index, const TileContext& tc, TileScratch* s) {
  const Triangle& t = f.triangles[index];
  const bool cut = t.flags & kAlphaTest;
  auto visit = [&](int slot, int gx, int y, int ph, vi inside, vf z) {
    const vf depth = Load(&s->depth[slot]);
    vi pass = inside & (z < depth);
    if (cut && Any(pass)) pass &= Uncut(f, t, tc, gx, y, ph);
    Store(&s->depth[slot], pass ? z : depth);
    const vi id = LoadI(&s->id[slot]);
    StoreI(&s->id[slot], pass ? SplatI(static_cast<int32_t>(index)) : id);
  };
  if (cut) {
    ForEachGroup<N>(t, tc, s, visit);
  } else {
    ForEachGroup<N, true>(t, tc, s, visit);
  }
}

// The display curve, the GL shader's gamma pow(c, 1 / 2.2) after its tone curve, as a table
// over sqrt(c), where c^(1 / 2.2) = s^(2 / 2.2) has a bounded slope: within 0.05 of an 8-bit
// level of the exact curve, for one gather a channel instead of a power.
constexpr int kDisplaySteps = 4096;
const float* DisplayTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(kDisplaySteps + kLanes);
    for (int i = 0; i <= kDisplaySteps; i += kLanes) {
      vf s;
      for (int j = 0; j < kLanes; ++j) {
        s[j] = static_cast<float>(std::min(i + j, kDisplaySteps)) / kDisplaySteps;
      }
      Store(&t[i], Pow(s, Splat(2.0f / 2.2f)));
    }
    return t;
  }();
  return table.data();
}

// The table's index for a linear colour: the gentle tone curve (Reinhard, white at 2.5) as the
// GL shader's, clamped.
inline vi DisplayIndex(vf c) {
  c = c * (1.0f + c / 6.25f) / (1.0f + c);
  c = Min(Max(c, Splat(0.0f)), Splat(1.0f));
  return __builtin_convertvector(Sqrt(c) * static_cast<float>(kDisplaySteps) + 0.5f, vi);
}

// Shades up to 8 fragments at their pixel centres: `out` gets 3 display values each. The
// position comes from the pixel and the interpolated depth (the point of the triangle's plane
// under the pixel centre, which is what interpolating the corners' positions gives), so only
// the normals and colours are gathered.
void ShadeBatch(const FrameData& f, const TileContext& tc, const TileScratch::Fragment* fragments,
                int count, float* out) {
  alignas(32) float px[kLanes], py[kLanes], ks[kLanes], shine[kLanes], wrap[kLanes];
  const Triangle* t[kLanes];
  for (int i = 0; i < kLanes; ++i) {
    const TileScratch::Fragment& fr = fragments[std::min(i, count - 1)];
    t[i] = &f.triangles[fr.triangle];
    px[i] = static_cast<float>(tc.px + fr.x) + 0.5f;
    py[i] = static_cast<float>(tc.py + fr.y) + 0.5f;
    const Material& m = f.materials[t[i]->material];
    ks[i] = m.specular;
    shine[i] = m.shininess;
    wrap[i] = m.wrap;
  }
  const bool flat = f.shading == 0, gouraud = f.shading == 1;
  // The corners' attributes, one vector per corner and attribute over the lanes: 8 floats of
  // each lane's record loaded at once and transposed (normal, colour, 1/w; the triangle's
  // barycentric planes).
  vf attr[3][9], inv_w[3], rows[kLanes];
  for (int k = 0; k < 3; ++k) {
    if (flat) {  // the positions too (for the face's normal)
      for (int i = 0; i < kLanes; ++i) rows[i] = Load(f.vertices[t[i]->v[k]].p);
      Transpose(rows);
      for (int a = 0; a < 3; ++a) attr[k][a] = rows[a];
    }
    for (int i = 0; i < kLanes; ++i) rows[i] = Load(f.vertices[t[i]->v[k]].n);
    Transpose(rows);
    for (int a = 0; a < 6; ++a) attr[k][3 + a] = rows[a];
    inv_w[k] = rows[6];
  }
  for (int i = 0; i < kLanes; ++i) rows[i] = Load(t[i]->l1);  // l1, l2, z_slope, material
  Transpose(rows);
  const vf x = Load(px), y = Load(py);
  const vf l1 = rows[0] + rows[1] * x + rows[2] * y;
  const vf l2 = rows[3] + rows[4] * x + rows[5] * y;
  const vf l0 = 1.0f - l1 - l2;
  const vf w0 = l0 * inv_w[0], w1 = l1 * inv_w[1], w2 = l2 * inv_w[2];
  const vf w = 1.0f / (w0 + w1 + w2);  // the clip w at the pixel: -z in view space
  const vf m0 = w0 * w, m1 = w1 * w, m2 = w2 * w;
  auto interpolate = [&](int a) {
    return V3{m0 * attr[0][a] + m1 * attr[1][a] + m2 * attr[2][a],
              m0 * attr[0][a + 1] + m1 * attr[1][a + 1] + m2 * attr[2][a + 1],
              m0 * attr[0][a + 2] + m1 * attr[1][a + 2] + m2 * attr[2][a + 2]};
  };
  const V3 color3 = interpolate(6);
  V3 lit;
  if (gouraud) {  // the colours are the vertices' lit ones
    lit = color3;
  } else {
    const V3 p{w * (f.eye_x[0] + f.eye_x[1] * x + f.eye_x[2] * y),
               w * (f.eye_y[0] + f.eye_y[1] * x + f.eye_y[2] * y), Splat(0.0f) - w};
    V3 n;
    if (flat) {  // the face's normal (GL: the derivatives' cross product)
      auto corner = [&](int k) { return V3{attr[k][0], attr[k][1], attr[k][2]}; };
      n = Normalize(Cross(corner(1) - corner(0), corner(2) - corner(0)));
    } else {
      n = Normalize(interpolate(3));
    }
    lit = Light(p, n, color3, Load(ks), Load(shine), Load(wrap));
  }
  const float* table = DisplayTable();
  const vi r = DisplayIndex(lit.x), g = DisplayIndex(lit.y), b = DisplayIndex(lit.z);
  for (int i = 0; i < count; ++i) {
    out[3 * i] = table[r[i]];
    out[3 * i + 1] = table[g[i]];
    out[3 * i + 2] = table[b[i]];
  }
}

void ShadeFragments(const FrameData& f, const TileContext& tc, TileScratch* s) {
  const int n = static_cast<int>(s->fragments.size());
  s->shaded.resize(3 * static_cast<size_t>(n) + 3 * kLanes);
  for (int i = 0; i < n; i += kLanes) {
    ShadeBatch(f, tc, &s->fragments[i], std::min(kLanes, n - i), &s->shaded[3 * i]);
  }
}

// The background's colour in row y (the GL backend's full-screen gradient).
uint32_t BackgroundOf(const FrameData& f, int y) {
  const float height = 1.0f - (static_cast<float>(y) + 0.5f) / static_cast<float>(f.height);
  uint32_t c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = Quantize(f.background_bottom[k] * (1.0f - height) + f.background_top[k] * height);
  }
  return Pack(c[0], c[1], c[2]);
}

// The opaque visibility shaded: one fragment per pixel and triangle seen in it. With `direct`
// (nothing is drawn over it in this tile) the samples' colours are summed per pixel and the
// tile resolved into the image at once, the same sums as Resolve's.
template <int N>
void ShadeVisible(const FrameData& f, const TileContext& tc, bool direct, TileScratch* s) {
  constexpr int n = N;
  const uint32_t all = (1u << n) - 1u;
  s->fragments.clear();
  if (direct) s->sums.resize(3 * kTileSize * kTileSize);
  auto background_samples = [&](size_t base, int x, int y, uint32_t mask, uint32_t background) {
    if (direct) {
      const uint32_t count = static_cast<uint32_t>(__builtin_popcount(mask));
      uint32_t* sum = &s->sums[3 * (static_cast<size_t>(y) * kTileSize + x)];
      for (int ch = 0; ch < 3; ++ch) sum[ch] += count * (background >> (8 * ch) & 0xffu);
      return;
    }
    for (int j = 0; j < n; ++j) {
      if (mask >> j & 1u) s->color[base + j] = background;
    }
  };
  for (int y = 0; y < tc.h; ++y) {
    const uint32_t background = BackgroundOf(f, tc.py + y);
    if (!s->cleared[y]) {  // no triangle here: the background
      if (direct) {
        uint8_t* out = f.image + 3 * (static_cast<size_t>(tc.py + y) * f.width + tc.px);
        for (int x = 0; x < tc.w; ++x) {
          for (int ch = 0; ch < 3; ++ch)
            out[3 * x + ch] = static_cast<uint8_t>(background >> (8 * ch));
        }
      } else {
        std::fill_n(&s->color[static_cast<size_t>(y) * kRowSlots<N>], kRowSlots<N>, background);
      }
      continue;
    }
    if (direct) std::fill_n(&s->sums[3 * static_cast<size_t>(y) * kTileSize], 3 * kTileSize, 0u);
    for (int x = 0; x < tc.w; ++x) {
      const size_t base = static_cast<size_t>(y) * kRowSlots<N> + static_cast<size_t>(x) * n;
      const uint32_t* ids = &s->id[base];
      bool same;
      if (n == 4) {  // the usual case: two 64-bit compares
        uint64_t a, b;
        std::memcpy(&a, ids, sizeof a);
        std::memcpy(&b, ids + 2, sizeof b);
        same = a == b && static_cast<uint32_t>(a) == static_cast<uint32_t>(a >> 32);
      } else {
        same = true;
        for (int k = 1; k < n; ++k) same &= ids[k] == ids[0];
      }
      if (same) {
        if (ids[0] == kNoTriangle) {
          background_samples(base, x, y, all, background);
        } else {
          s->fragments.push_back({x, y, ids[0], all});
        }
        continue;
      }
      // The pixel's triangles and the samples each covers.
      uint32_t tri[n], masks[n];
      int count = 0;
      uint32_t done = 0;
      for (int k = 0; k < n; ++k) {
        if (done >> k & 1u) continue;
        uint32_t mask = 0;
        for (int j = k; j < n; ++j) mask |= static_cast<uint32_t>(ids[j] == ids[k]) << j;
        done |= mask;
        if (ids[k] == kNoTriangle) {
          background_samples(base, x, y, mask, background);
        } else {
          tri[count] = ids[k];
          masks[count++] = mask;
        }
      }
      // Triangles that meet here on one surface (the same material, the same depth at the
      // pixel's centre within their slopes) are one fragment, shaded once with the one that
      // covers most samples: an edge inside a smooth surface does not need two shadings
      // (the head's triangles are so small that most covered pixels hold such an edge). At an
      // occluding edge (lips over teeth, a lid over the eye) each surface keeps its own.
      const float cx = static_cast<float>(tc.px + x) + 0.5f,
                  cy = static_cast<float>(tc.py + y) + 0.5f;
      for (int i = 0; i < count; ++i) {
        if (masks[i] == 0) continue;
        const Triangle& a = f.triangles[tri[i]];
        const float za = a.z[0] + a.z[1] * cx + a.z[2] * cy;
        for (int j = i + 1; j < count; ++j) {
          if (masks[j] == 0) continue;
          const Triangle& b = f.triangles[tri[j]];
          if (b.material != a.material) continue;
          const float zb = b.z[0] + b.z[1] * cx + b.z[2] * cy;
          if (std::abs(za - zb) > 2.0f * std::max(a.z_slope, b.z_slope) + 1e-7f) continue;
          if (__builtin_popcount(masks[j]) > __builtin_popcount(masks[i])) tri[i] = tri[j];
          masks[i] |= masks[j];
          masks[j] = 0;
        }
        s->fragments.push_back({x, y, tri[i], masks[i]});
      }
    }
  }
  ShadeFragments(f, tc, s);
  for (size_t i = 0; i < s->fragments.size(); ++i) {
    const TileScratch::Fragment& fr = s->fragments[i];
    const float* c = &s->shaded[3 * i];
    const uint32_t q[3] = {Quantize(c[0]), Quantize(c[1]), Quantize(c[2])};
    if (direct) {
      const uint32_t count = fr.mask == all ? static_cast<uint32_t>(n)
                                            : static_cast<uint32_t>(__builtin_popcount(fr.mask));
      uint32_t* sum = &s->sums[3 * (static_cast<size_t>(fr.y) * kTileSize + fr.x)];
      for (int ch = 0; ch < 3; ++ch) sum[ch] += count * q[ch];
      continue;
    }
    const uint32_t rgba = Pack(q[0], q[1], q[2]);
    const size_t base = static_cast<size_t>(fr.y) * kRowSlots<N> + static_cast<size_t>(fr.x) * n;
    for (int k = 0; k < n; ++k) {
      if (fr.mask >> k & 1u) s->color[base + k] = rgba;
    }
  }
  if (!direct) return;
  const uint32_t half = static_cast<uint32_t>(n / 2),
                 shift = static_cast<uint32_t>(__builtin_ctz(n));
  for (int y = 0; y < tc.h; ++y) {
    if (!s->cleared[y]) continue;
    uint8_t* __restrict out = f.image + 3 * (static_cast<size_t>(tc.py + y) * f.width + tc.px);
    const uint32_t* __restrict sum = &s->sums[3 * static_cast<size_t>(y) * kTileSize];
    for (int i = 0; i < 3 * tc.w; ++i) out[i] = static_cast<uint8_t>((sum[i] + half) >> shift);
  }
}

// A see-through triangle: shaded where it is in front, blended over (no depth writes).
template <int N>
void DrawBlended(const FrameData& f, uint32_t index, const TileContext& tc, TileScratch* s) {
  const Triangle& t = f.triangles[index];
  const bool cut = t.flags & kAlphaTest;
  constexpr int n = N;
  s->fragments.clear();
  // The passing samples of each pixel, gathered row by row.
  uint32_t masks[kTileSize];
  int current_row = -1;
  auto flush = [&] {
    if (current_row < 0) return;
    for (int x = 0; x < kTileSize; ++x) {
      if (masks[x] != 0) s->fragments.push_back({x, current_row, index, masks[x]});
    }
  };
  ForEachGroup<N>(t, tc, s, [&](int slot, int gx, int y, int ph, vi inside, vf z) {
    vi pass = inside & (z < Load(&s->depth[slot]));
    if (cut && Any(pass)) pass &= Uncut(f, t, tc, gx, y, ph);
    if (!Any(pass)) return;
    if (y != current_row) {
      flush();
      current_row = y;
      std::fill_n(masks, kTileSize, 0u);
    }
    for (int j = 0; j < kLanes; ++j) {
      const int x = gx + tc.pixel_of_slot[ph][j];
      if (pass[j] != 0 && x < kTileSize) masks[x] |= 1u << tc.sample_of_slot[ph][j];
    }
  });
  flush();
  if (s->fragments.empty()) return;
  ShadeFragments(f, tc, s);
  const float alpha = f.materials[t.material].alpha;
  for (size_t i = 0; i < s->fragments.size(); ++i) {
    const TileScratch::Fragment& fr = s->fragments[i];
    const float* c = &s->shaded[3 * i];
    const size_t base = static_cast<size_t>(fr.y) * kRowSlots<N> + static_cast<size_t>(fr.x) * n;
    for (int k = 0; k < n; ++k) {
      if (!(fr.mask >> k & 1u)) continue;
      uint32_t& dst = s->color[base + k];
      uint32_t out[3];
      for (int ch = 0; ch < 3; ++ch) {
        const float d = static_cast<float>(dst >> (8 * ch) & 0xffu) / 255.0f;
        out[ch] = Quantize(c[ch] * alpha + d * (1.0f - alpha));
      }
      dst = Pack(out[0], out[1], out[2]);
    }
  }
}

// The wireframe: the opaque triangles' edges, one pixel wide, where they are not behind the
// surface (the GL backend's polygon offset: the surface's depth slope plus a little).
template <int N>
void DrawWires(const FrameData& f, const TileContext& tc, TileScratch* s, uint32_t rgba) {
  constexpr int n = N;
  auto plot = [&](int x, int y, float z) {
    x -= tc.px;
    y -= tc.py;
    if (x < 0 || y < 0 || x >= tc.w || y >= tc.h || !s->cleared[y]) return;
    const size_t base = static_cast<size_t>(y) * kRowSlots<N> + static_cast<size_t>(x) * n;
    for (int k = 0; k < n; ++k) {
      const uint32_t id = s->id[base + k];
      const float offset = id == kNoTriangle ? 0.0f : f.triangles[id].z_slope + 1e-6f;
      if (z < s->depth[base + k] + offset) s->color[base + k] = rgba;
    }
  };
  auto line = [&](float xa, float ya, float za, float xb, float yb, float zb) {
    const float dx = xb - xa, dy = yb - ya;
    const bool along_x = std::abs(dx) >= std::abs(dy);
    const float major_a = along_x ? xa : ya, major_b = along_x ? xb : yb;
    const float lo = std::min(major_a, major_b), hi = std::max(major_a, major_b);
    if (hi - lo <= 0.0f) return;
    const int tile_lo = along_x ? tc.px : tc.py, tile_hi = tile_lo + (along_x ? tc.w : tc.h);
    // Pixel centres c + 0.5 in [lo, hi).
    const int first = std::max(static_cast<int>(std::ceil(lo - 0.5f)), tile_lo);
    const int last = std::min(static_cast<int>(std::ceil(hi - 0.5f)) - 1, tile_hi - 1);
    const float step = along_x ? dx : dy;
    for (int c = first; c <= last; ++c) {
      const float u = (static_cast<float>(c) + 0.5f - major_a) / step;
      const float minor = along_x ? ya + u * dy : xa + u * dx;
      const int m = static_cast<int>(std::floor(minor));
      const float z = za + u * (zb - za);
      if (along_x) {
        plot(c, m, z);
      } else {
        plot(m, c, z);
      }
    }
  };
  for (int set = 0; set < f.bin_sets; ++set) {
    const std::vector<uint32_t>& bin = f.bins[static_cast<size_t>(set) * f.tiles_x * f.tiles_y +
                                              tc.py / kTileSize * f.tiles_x + tc.px / kTileSize];
    for (uint32_t index : bin) {  // the opaque triangles
      const Triangle& t = f.triangles[index];
      float x[3], y[3], z[3];
      for (int k = 0; k < 3; ++k) {
        x[k] = static_cast<float>(t.x[k]) / kSubpixel;
        y[k] = static_cast<float>(t.y[k]) / kSubpixel;
        z[k] = t.z[0] + t.z[1] * x[k] + t.z[2] * y[k];
      }
      for (int k = 0; k < 3; ++k) {
        const int j = (k + 1) % 3;
        line(x[k], y[k], z[k], x[j], y[j], z[j]);
      }
    }
  }
}

template <int N>
void Resolve(const FrameData& f, const TileContext& tc, const TileScratch& s) {
  constexpr int n = N;  // a power of two
  const uint32_t shift = static_cast<uint32_t>(__builtin_ctz(n));
  for (int y = 0; y < tc.h; ++y) {
    uint8_t* out = f.image + 3 * (static_cast<size_t>(tc.py + y) * f.width + tc.px);
    const uint32_t* c = &s.color[static_cast<size_t>(y) * kRowSlots<N>];
    for (int x = 0; x < tc.w; ++x, c += n) {
      uint32_t r = 0, g = 0, b = 0;
      for (int k = 0; k < n; ++k) {
        r += c[k] & 0xffu;
        g += c[k] >> 8 & 0xffu;
        b += c[k] >> 16 & 0xffu;
      }
      out[3 * x] = static_cast<uint8_t>((r + n / 2) >> shift);
      out[3 * x + 1] = static_cast<uint8_t>((g + n / 2) >> shift);
      out[3 * x + 2] = static_cast<uint8_t>((b + n / 2) >> shift);
    }
  }
}

template <int N>
void DrawTile(const FrameData& f, int tile, TileScratch* s) {
  const TileContext tc = MakeContext(f, tile);
  const size_t tiles = static_cast<size_t>(f.tiles_x) * f.tiles_y;
  auto opaque = [&](int set) -> const std::vector<uint32_t>& { return f.bins[set * tiles + tile]; };
  auto blended = [&](int set) -> const std::vector<uint32_t>& {
    return f.bins[(f.bin_sets + set) * tiles + tile];
  };
  size_t opaques = 0, blends = 0;
  for (int set = 0; set < f.bin_sets; ++set) {
    opaques += opaque(set).size();
    blends += blended(set).size();
  }
  if (opaques + blends == 0) {  // the background alone
    for (int y = 0; y < tc.h; ++y) {
      const uint32_t c = BackgroundOf(f, tc.py + y);
      uint8_t* out = f.image + 3 * (static_cast<size_t>(tc.py + y) * f.width + tc.px);
      for (int x = 0; x < tc.w; ++x) {
        out[3 * x] = static_cast<uint8_t>(c);
        out[3 * x + 1] = static_cast<uint8_t>(c >> 8);
        out[3 * x + 2] = static_cast<uint8_t>(c >> 16);
      }
    }
    return;
  }
  const size_t slots = static_cast<size_t>(kTileSize) * kRowSlots<N>;
  s->depth.resize(slots);
  s->id.resize(slots);
  std::fill_n(s->cleared, kTileSize, uint8_t{0});
  for (int set = 0; set < f.bin_sets; ++set) {
    for (uint32_t index : opaque(set)) RasterOpaque<N>(f, index, tc, s);
  }
  const bool direct = blends == 0 && !f.wireframe;
  if (!direct) s->color.resize(slots);
  ShadeVisible<N>(f, tc, direct, s);
  if (direct) return;
  for (int set = 0; set < f.bin_sets; ++set) {
    for (uint32_t index : blended(set)) DrawBlended<N>(f, index, tc, s);
  }
  if (f.wireframe) {
    const vi wire = DisplayIndex(vf{0.05f, 0.05f, 0.08f});
    const float* table = DisplayTable();
    DrawWires<N>(
        f, tc, s,
        Pack(Quantize(table[wire[0]]), Quantize(table[wire[1]]), Quantize(table[wire[2]])));
  }
  Resolve<N>(f, tc, *s);
}

void RenderTile(const FrameData& f, int tile, TileScratch* s) {
  switch (f.samples) {  // one build per sample count: its loops unrolled and folded
    case 1:
      return DrawTile<1>(f, tile, s);
    case 2:
      return DrawTile<2>(f, tile, s);
    case 4:
      return DrawTile<4>(f, tile, s);
    case 8:
      return DrawTile<8>(f, tile, s);
    default:
      return DrawTile<16>(f, tile, s);
  }
}

// Per-vertex lighting (Gouraud) in batches of 8 vertices: c becomes the lit colour.
void LightVertices(ShadeVertex* vertices, const uint16_t* materials_of, const Material* materials,
                   int count) {
  for (int i = 0; i < count; i += kLanes) {
    alignas(32) float a[9][kLanes], ks[kLanes], shine[kLanes], wrap[kLanes];
    for (int j = 0; j < kLanes; ++j) {
      const int v = std::min(i + j, count - 1);
      for (int k = 0; k < 3; ++k) {
        a[k][j] = vertices[v].p[k];
        a[3 + k][j] = vertices[v].n[k];
        a[6 + k][j] = vertices[v].c[k];
      }
      const Material& m = materials[materials_of[v]];
      ks[j] = m.specular;
      shine[j] = m.shininess;
      wrap[j] = m.wrap;
    }
    const V3 p{Load(a[0]), Load(a[1]), Load(a[2])};
    const V3 n = Normalize(V3{Load(a[3]), Load(a[4]), Load(a[5])});
    const V3 albedo{Load(a[6]), Load(a[7]), Load(a[8])};
    const V3 lit = Light(p, n, albedo, Load(ks), Load(shine), Load(wrap));
    for (int j = 0; j < kLanes && i + j < count; ++j) {
      vertices[i + j].c[0] = lit.x[j];
      vertices[i + j].c[1] = lit.y[j];
      vertices[i + j].c[2] = lit.z[j];
    }
  }
}

// sRGB palette values to linear light, as the GL vertex shader's pow(c, 2.2).
void ToLinear(float* values, int count) {
  for (int i = 0; i < count; i += kLanes) {
    alignas(32) float v[kLanes];
    for (int j = 0; j < kLanes; ++j) v[j] = values[std::min(i + j, count - 1)];
    const vf linear = Pow(Max(Load(v), Splat(0.0f)), Splat(2.2f));
    for (int j = 0; j < kLanes && i + j < count; ++j) values[i + j] = linear[j];
  }
}

}  // namespace
}  // namespace FACIES_ISA

const Kernels& FACIES_ISA_KERNELS() {
  static const Kernels kernels{FACIES_ISA_NAME, &FACIES_ISA::RenderTile, &FACIES_ISA::LightVertices,
                               &FACIES_ISA::ToLinear};
  return kernels;
}

}  // namespace facies::internal::cpu
