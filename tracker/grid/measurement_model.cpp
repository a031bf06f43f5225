#include "tracker/grid/measurement_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif
#include <type_traits>

namespace pgt::grid {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Each padded cell holds the nearest obstacle found so far, packed as row | col << 16 (two int16,
// so that SSE2's madd gives dr^2 + dc^2 of four cells at once), and its squared distance. "None"
// is a far-away sentinel site, farther than any real obstacle, so that relaxing needs no test for
// it. A pass relaxes each row from its neighbour row first (independent across the row: vector
// code), then sweeps along the row. In a sweep a site travels unchanged for as long as it is
// strictly nearer than the cell's own, so only where that starts (flagged by vector code before
// the sweep) is there sequential work: the result is the one of the plain 8SSEDT, cell by cell.
constexpr std::int32_t pack_site(int row, int col) {
  return static_cast<std::int32_t>((static_cast<std::uint32_t>(col) << 16) | (static_cast<std::uint32_t>(row) & 0xffffu));
}
inline int site_row(std::int32_t site) { return static_cast<std::int16_t>(site & 0xffff); }
inline int site_col(std::int32_t site) { return site >> 16; }
inline std::int32_t site_dist2(std::int32_t site, int r, int c) {
  const int dr = r - site_row(site), dc = c - site_col(site);
  return dr * dr + dc * dc;
}

// One row of a pass before its sweeps. Forward: the cell's own obstacle (or none), then the
// upper-left, upper and upper-right neighbours; backward: the cell's site from the forward pass,
// then the lower-right, lower and lower-left ones. The first found wins ties.
// (From column c_begin on: the AVX2 version below does the first ones where the CPU has it.)
template <bool kForward>
void relax_from_row(std::int32_t* site, std::int32_t* d2, const std::int32_t* next_to, const std::uint8_t* occupied,
                    int r, int cols, std::int32_t none, int c_begin) {
  constexpr int kFirst = kForward ? -1 : 1;
  int c = c_begin;
#if defined(__SSE2__)
  const __m128i vnone = _mm_set1_epi32(none), zero = _mm_setzero_si128();
  const __m128i step = _mm_set1_epi32(4 << 16);
  __m128i pos = _mm_add_epi32(_mm_set1_epi32(pack_site(r, c)), _mm_set_epi32(3 << 16, 2 << 16, 1 << 16, 0));
  for (; c + 4 <= cols; c += 4) {
    __m128i best, best_d;
    if (kForward) {
      std::int32_t occ4;
      std::memcpy(&occ4, occupied + c, 4);
      const __m128i o = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(occ4), zero), zero);
      const __m128i free = _mm_cmpeq_epi32(o, zero);
      const __m128i diff = _mm_sub_epi16(pos, vnone);
      best = _mm_or_si128(_mm_and_si128(free, vnone), _mm_andnot_si128(free, pos));
      best_d = _mm_and_si128(free, _mm_madd_epi16(diff, diff));
    } else {
      best = _mm_loadu_si128(reinterpret_cast<const __m128i*>(site + c));
      best_d = _mm_loadu_si128(reinterpret_cast<const __m128i*>(d2 + c));
    }
    for (int k = 0; k < 3; ++k) {
      const __m128i cand = _mm_loadu_si128(reinterpret_cast<const __m128i*>(next_to + c + kFirst * (1 - k)));
      const __m128i diff = _mm_sub_epi16(pos, cand);
      const __m128i d = _mm_madd_epi16(diff, diff);
      const __m128i take = _mm_cmplt_epi32(d, best_d);
      best = _mm_or_si128(_mm_and_si128(take, cand), _mm_andnot_si128(take, best));
      best_d = _mm_or_si128(_mm_and_si128(take, d), _mm_andnot_si128(take, best_d));
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(site + c), best);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(d2 + c), best_d);
    pos = _mm_add_epi32(pos, step);
  }
#endif
  for (; c < cols; ++c) {
    std::int32_t best = site[c], best_d = d2[c];
    if (kForward) {
      best = occupied[c] ? pack_site(r, c) : none;
      best_d = site_dist2(best, r, c);
    }
    for (int k = 0; k < 3; ++k) {
      const std::int32_t cand = next_to[c + kFirst * (1 - k)];
      const std::int32_t d = site_dist2(cand, r, c);
      const bool take = d < best_d;
      best = take ? cand : best;
      best_d = take ? d : best_d;
    }
    site[c] = best;
    d2[c] = best_d;
  }
}

// Bit c: the neighbour on side kFrom (-1 left, +1 right) is strictly nearer than cell c's site.
template <int kFrom>
void flag_sweep_starts(const std::int32_t* site, const std::int32_t* d2, int r, int cols, std::uint64_t* flags) {
#if defined(__SSE2__)
  const __m128i step = _mm_set1_epi32(4 << 16);
  __m128i pos = _mm_add_epi32(_mm_set1_epi32(pack_site(r, 0)), _mm_set_epi32(3 << 16, 2 << 16, 1 << 16, 0));
#endif
  for (int word = 0; word * 64 < cols; ++word) {
    const int end = std::min(cols, word * 64 + 64);
    std::uint64_t bits = 0;
    int c = word * 64;
#if defined(__SSE2__)
    for (; c + 4 <= end; c += 4) {
      const __m128i cand = _mm_loadu_si128(reinterpret_cast<const __m128i*>(site + c + kFrom));
      const __m128i diff = _mm_sub_epi16(pos, cand);
      const __m128i take = _mm_cmplt_epi32(_mm_madd_epi16(diff, diff), _mm_loadu_si128(reinterpret_cast<const __m128i*>(d2 + c)));
      bits |= static_cast<std::uint64_t>(_mm_movemask_ps(_mm_castsi128_ps(take))) << (c & 63);
      pos = _mm_add_epi32(pos, step);
    }
#endif
    for (; c < end; ++c)
      if (site_dist2(site[c + kFrom], r, c) < d2[c]) bits |= std::uint64_t{1} << (c & 63);
    flags[word] = bits;
  }
}


#if defined(__x86_64__) || defined(__i386__)
#define PGT_HAVE_AVX2_KERNELS 1
// The same with eight cells per instruction (integer only: the same results as the SSE2 or scalar
// code). Returns the first column not done.
template <bool kForward>
__attribute__((target("avx2"))) int relax_from_row_avx2(std::int32_t* site, std::int32_t* d2, const std::int32_t* next_to,
                                                      const std::uint8_t* occupied, int r, int cols, std::int32_t none) {
  constexpr int kFirst = kForward ? -1 : 1;
  const __m256i vnone = _mm256_set1_epi32(none), zero = _mm256_setzero_si256();
  const __m256i step = _mm256_set1_epi32(8 << 16);
  __m256i pos = _mm256_add_epi32(_mm256_set1_epi32(pack_site(r, 0)), _mm256_set_epi32(7 << 16, 6 << 16, 5 << 16, 4 << 16, 3 << 16, 2 << 16, 1 << 16, 0));
  int c = 0;
  for (; c + 8 <= cols; c += 8) {
    __m256i best, best_d;
    if (kForward) {
      std::int64_t occ8;
      std::memcpy(&occ8, occupied + c, 8);
      const __m256i o = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(occ8));
      const __m256i free = _mm256_cmpeq_epi32(o, zero);
      const __m256i diff = _mm256_sub_epi16(pos, vnone);
      best = _mm256_blendv_epi8(pos, vnone, free);
      best_d = _mm256_and_si256(free, _mm256_madd_epi16(diff, diff));
    } else {
      best = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(site + c));
      best_d = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(d2 + c));
    }
    for (int k = 0; k < 3; ++k) {
      const __m256i cand = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(next_to + c + kFirst * (1 - k)));
      const __m256i diff = _mm256_sub_epi16(pos, cand);
      const __m256i d = _mm256_madd_epi16(diff, diff);
      const __m256i take = _mm256_cmpgt_epi32(best_d, d);
      best = _mm256_blendv_epi8(best, cand, take);
      best_d = _mm256_min_epi32(best_d, d);
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(site + c), best);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(d2 + c), best_d);
    pos = _mm256_add_epi32(pos, step);
  }
  return c;
}

template <int kFrom>
__attribute__((target("avx2"))) void flag_sweep_starts_avx2(const std::int32_t* site, const std::int32_t* d2, int r, int cols,
                                                          std::uint64_t* flags) {
  const __m256i step = _mm256_set1_epi32(8 << 16);
  __m256i pos = _mm256_add_epi32(_mm256_set1_epi32(pack_site(r, 0)), _mm256_set_epi32(7 << 16, 6 << 16, 5 << 16, 4 << 16, 3 << 16, 2 << 16, 1 << 16, 0));
  for (int word = 0; word * 64 < cols; ++word) {
    const int end = std::min(cols, word * 64 + 64);
    std::uint64_t bits = 0;
    int c = word * 64;
    for (; c + 8 <= end; c += 8) {
      const __m256i cand = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(site + c + kFrom));
      const __m256i diff = _mm256_sub_epi16(pos, cand);
      const __m256i take = _mm256_cmpgt_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(d2 + c)), _mm256_madd_epi16(diff, diff));
      bits |= static_cast<std::uint64_t>(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(take)))) << (c & 63);
      pos = _mm256_add_epi32(pos, step);
    }
    for (; c < end; ++c)
      if (site_dist2(site[c + kFrom], r, c) < d2[c]) bits |= std::uint64_t{1} << (c & 63);
    flags[word] = bits;
  }
}

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

// First flagged column at or after from, or cols.
int next_flag(const std::uint64_t* flags, int from, int cols) {
  if (from >= cols) return cols;
  const int words = (cols + 63) / 64;
  int w = from >> 6;
  std::uint64_t bits = flags[w] & (~std::uint64_t{0} << (from & 63));
  while (bits == 0) {
    if (++w >= words) return cols;
    bits = flags[w];
  }
  return w * 64 + __builtin_ctzll(bits);
}
// Last flagged column at or before from, or -1.
int previous_flag(const std::uint64_t* flags, int from) {
  if (from < 0) return -1;
  int w = from >> 6;
  std::uint64_t bits = flags[w] & (~std::uint64_t{0} >> (63 - (from & 63)));
  while (bits == 0) {
    if (--w < 0) return -1;
    bits = flags[w];
  }
  return w * 64 + 63 - __builtin_clzll(bits);
}

// The sequential sweep from the left (kFrom = -1) or the right neighbour, in the plain order.
// Outside a run of taken sites a cell's neighbour is unchanged, so the flags say where runs start.
template <int kFrom>
void sweep(std::int32_t* site, std::int32_t* d2, int r, int cols, const std::uint64_t* flags) {
  if (kFrom < 0) {
    for (int c = next_flag(flags, 0, cols); c < cols;) {
      const std::int32_t s = site[c - 1];
      int k = c;
      for (; k < cols; ++k) {
        const std::int32_t d = site_dist2(s, r, k);
        if (d >= d2[k]) break;
        site[k] = s;
        d2[k] = d;
      }
      c = next_flag(flags, k + 1, cols);
    }
  } else {
    for (int c = previous_flag(flags, cols - 1); c >= 0;) {
      const std::int32_t s = site[c + 1];
      int k = c;
      for (; k >= 0; --k) {
        const std::int32_t d = site_dist2(s, r, k);
        if (d >= d2[k]) break;
        site[k] = s;
        d2[k] = d;
      }
      c = previous_flag(flags, k - 1);
    }
  }
}

// The two raster passes; row_done(r, sites) is called with each row's final sites, from the
// last row to the first.
template <class RowDone>
void nearest_obstacle_passes(const MeasurementGrid& m, NearestObstacleScratch& scratch, RowDone&& row_done) {
#if defined(PGT_HAVE_AVX2_KERNELS)
  const bool avx2 = cpu_has_avx2();
#else
  const bool avx2 = false;
#endif
  auto relax = [&](auto forward, std::int32_t* site, std::int32_t* d2, const std::int32_t* next_to,
                   const std::uint8_t* occupied, int r, int cols, std::int32_t none) {
    constexpr bool kForward = decltype(forward)::value;
    int done = 0;
#if defined(PGT_HAVE_AVX2_KERNELS)
    if (avx2) done = relax_from_row_avx2<kForward>(site, d2, next_to, occupied, r, cols, none);
#endif
    if (done < cols) relax_from_row<kForward>(site, d2, next_to, occupied, r, cols, none, done);
  };
  auto flag = [&](auto from, const std::int32_t* site, const std::int32_t* d2, int r, int cols, std::uint64_t* flags) {
    constexpr int kFrom = decltype(from)::value;
#if defined(PGT_HAVE_AVX2_KERNELS)
    if (avx2) return flag_sweep_starts_avx2<kFrom>(site, d2, r, cols, flags);
#endif
    flag_sweep_starts<kFrom>(site, d2, r, cols, flags);
  };
  using Forward = std::true_type;
  using Backward = std::false_type;
  using Left = std::integral_constant<int, -1>;
  using Right = std::integral_constant<int, 1>;
  const int rows = m.geometry.rows, cols = m.geometry.cols;
  // (Packed 16-bit coordinates: differences to the sentinel stay below 2^15 for rows + cols
  // below 16000.)
  if (rows + cols >= 16000) throw std::invalid_argument("nearest_obstacle_transform: grid too large");
  const int none_coordinate = -(rows + cols + 1);
  const std::int32_t none = pack_site(none_coordinate, none_coordinate);
  const int stride = cols + 2;
  const auto padded = static_cast<std::size_t>((rows + 2) * stride);
  scratch.site.resize(padded);
  scratch.dist2.resize(padded);
  scratch.flags.resize(static_cast<std::size_t>((cols + 63) / 64));
  std::int32_t* const site = scratch.site.data();
  std::int32_t* const d2 = scratch.dist2.data();
  std::uint64_t* const flags = scratch.flags.data();
  // The padding is never written by the passes.
  std::fill(site, site + stride, none);
  std::fill(site + static_cast<std::size_t>((rows + 1) * stride), site + padded, none);
  for (int r = 0; r < rows; ++r) {
    site[static_cast<std::size_t>((r + 1) * stride)] = none;
    site[static_cast<std::size_t>((r + 1) * stride + cols + 1)] = none;
  }
  for (int r = 0; r < rows; ++r) {
    const auto row = static_cast<std::size_t>((r + 1) * stride + 1);
    relax(Forward{}, site + row, d2 + row, site + row - static_cast<std::size_t>(stride),
          m.occupied.data() + static_cast<std::size_t>(r * cols), r, cols, none);
    flag(Left{}, site + row, d2 + row, r, cols, flags);
    sweep<-1>(site + row, d2 + row, r, cols, flags);
    flag(Right{}, site + row, d2 + row, r, cols, flags);
    sweep<1>(site + row, d2 + row, r, cols, flags);
  }
  for (int r = rows - 1; r >= 0; --r) {
    const auto row = static_cast<std::size_t>((r + 1) * stride + 1);
    relax(Backward{}, site + row, d2 + row, site + row + static_cast<std::size_t>(stride), nullptr, r, cols, none);
    flag(Right{}, site + row, d2 + row, r, cols, flags);
    sweep<1>(site + row, d2 + row, r, cols, flags);
    flag(Left{}, site + row, d2 + row, r, cols, flags);
    sweep<-1>(site + row, d2 + row, r, cols, flags);
    row_done(r, static_cast<const std::int32_t*>(site + row), none);
  }
}

inline std::uint32_t float_bits(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}
inline float float_of_bits(std::uint32_t bits) {
  float x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// One row of compute(), the cells of the row at consecutive addresses.
struct WeighRow {
  int r, cols;
  const std::uint8_t* occupied;
  const std::uint8_t* needed;
  // Eq. 18: cumulative column counts before rows r0 and r1 + 1 of the row's window, its height.
  const std::int32_t *top, *bottom;
  int window_rows;
  const std::int16_t* half_cols;
  // Distance cue (site null: off): nearest obstacle sites, the spreads.
  const std::int32_t* site;
  std::int32_t none;
  float sigma_row;
  const float* sigma_col;
  // Visibility (first_hit null: off).
  const std::uint8_t* in_view;
  const float* range;
  const std::int32_t* bin;
  const float* first_hit;
  float margin;
  float floor;
  // Scratch, cols each.
  std::int32_t *count, *column_sum;
  float *hit, *free_factor;
  const float* ones;
  float *p_occupied, *p_distance, *w_occupied, *w_free;
  std::uint8_t* observable;
};

// (An AVX2 clone of this loop bought nothing: scripts/ab_tracker.sh, B/A 0.99-1.00 without it.)
bool needed_cells(const std::uint8_t* occupied, const std::uint32_t* start, int cols, std::uint8_t* needed) {
  std::uint8_t any = 0;
  for (int c = 0; c < cols; ++c) {
    needed[c] = static_cast<std::uint8_t>((occupied[c] != 0) | (start[c + 1] != start[c]));  // starts never decrease
    any |= needed[c];
  }
  return any != 0;
}

// count / area of each cell's window, clipped at the grid border and divided by the cells it
// really covers (restrict arguments, inlined into the clones: vectorised with gathers).
__attribute__((always_inline)) inline void window_density(int c_begin, int n, int cols,
                                                          const std::int32_t* __restrict column_sum,
                                                          const std::int16_t* __restrict half_cols, int window_rows,
                                                          float* __restrict p_occupied) {
  for (int k = 0; k < n; ++k) {
    const int c = c_begin + k;
    const int lo = std::max(0, c - half_cols[k]), hi = std::min(cols, c + half_cols[k] + 1);
    p_occupied[k] = static_cast<float>(column_sum[hi] - column_sum[lo]) / static_cast<float>(window_rows * (hi - lo));  // eq. 18
  }
}
__attribute__((always_inline)) inline void gather(int cols, const float* __restrict from,
                                                  const std::int32_t* __restrict index, float* __restrict to) {
  for (int c = 0; c < cols; ++c) to[c] = from[index[c]];
}

// Journal distance cue: a Gaussian of the per-axis distances to the nearest obstacle cell, in
// units of the cell's spreads; zero below 2e-9, beyond 6.3 sigma (q >= 40: q >= 0 orders like its
// bits, and exp's argument is clamped to [-20, 0] there). std::exp, glibc's expf: a copy of it
// that vectorised the loop (bit for bit the same values on [-20, 0]) bought 1-3 % of the cycle
// (scripts/ab_tracker.sh), under the 5 % a special path must earn, and was removed.
__attribute__((always_inline)) inline void distance_cue(int c_begin, int n, int r, const std::int32_t* __restrict site,
                                                        const float* __restrict sigma_col, std::int32_t none,
                                                        float sigma_row, float* __restrict p_distance,
                                                        float* __restrict free_factor) {
  constexpr std::uint32_t kForty = 0x42200000u;  // bits of 40.0f
  for (int k = 0; k < n; ++k) {
    const std::int32_t s = site[k];
    const float dr = static_cast<float>(r - site_row(s)) / sigma_row;
    const float dc = static_cast<float>(c_begin + k - site_col(s)) / sigma_col[k];
    const float q = dr * dr + dc * dc;
    const std::uint32_t q_bits = float_bits(q);
    const float p = std::exp(-0.5f * float_of_bits(std::min(q_bits, kForty)));
    const bool keep = (s != none) & (q_bits < kForty);
    p_distance[k] = float_of_bits(float_bits(p) & (0u - static_cast<std::uint32_t>(keep)));
    free_factor[k] = 1.0f - p_distance[k];
  }
}

// The weights (eq. 18 and 19 times the cue factors), clamped, the visibility, and the defaults
// outside the needed cells. Without the distance cue the factors are one (exact); without the
// visibility model hit is infinite. (Value selects and flat arguments: the loop vectorises.) The
// AVX2 clone (no FMA: the same floats as the SSE2 one) buys 5 % of the whole cycle:
// scripts/ab_tracker.sh without it, B/A 1.054 and 1.056 (means; medians of the per-frame ratios
// 1.053, 1.050) over 2000 cycles, 1.04-1.065 in shorter runs (AMD EPYC with AVX-512).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void finish_row(int cols, const std::uint8_t* __restrict needed, const std::uint8_t* __restrict occupied,
                const std::uint8_t* __restrict in_view, const float* __restrict range, const float* __restrict hit,
                float margin, const float* __restrict occupied_factor, const float* __restrict free_factor,
                float floor, float ceiling, float* __restrict p_occupied, float* __restrict p_distance,
                float* __restrict w_occupied, float* __restrict w_free, std::uint8_t* __restrict observable) {
  for (int c = 0; c < cols; ++c) {
    const bool is_needed = needed[c] != 0;
    const float p_occ = p_occupied[c];
    float w_occ = p_occ * occupied_factor[c];
    float w_fr = (1.0f - p_occ) * free_factor[c];
    w_occ = w_occ < floor ? floor : w_occ;
    w_occ = ceiling < w_occ ? ceiling : w_occ;
    w_fr = w_fr < floor ? floor : w_fr;
    w_fr = ceiling < w_fr ? ceiling : w_fr;
    const bool obstructed = range[c] > hit[c] + margin;
    const bool seen = (in_view[c] != 0) & ((occupied[c] != 0) | !obstructed);
    p_occupied[c] = is_needed ? p_occ : 0.0f;
    p_distance[c] = is_needed ? p_distance[c] : 0.0f;
    w_occupied[c] = is_needed & seen ? w_occ : 0.5f;
    w_free[c] = is_needed & seen ? w_fr : 0.5f;
    observable[c] = static_cast<std::uint8_t>(!is_needed | seen);
  }
}

// (An AVX2 clone bought nothing measurable: scripts/ab_tracker.sh, B/A 1.00-1.04 without it.)
void weigh_row(const WeighRow& w) {
  const int cols = w.cols;
  // Eq. 18: the window's column counts (from the column-wise cumulative counts), their running
  // sum along the row.
  {
    std::int32_t* __restrict count = w.count;
    const std::int32_t* __restrict top = w.top;
    const std::int32_t* __restrict bottom = w.bottom;
    std::int32_t* __restrict column_sum = w.column_sum;
    for (int c = 0; c < cols; ++c) count[c] = bottom[c] - top[c];
    std::int32_t running = 0;
    column_sum[0] = 0;
    for (int c = 0; c < cols; ++c) column_sum[c + 1] = running += count[c];
  }
  const bool distance = w.site != nullptr, visibility = w.first_hit != nullptr;
  // The cues by blocks of eight cells, skipping those without a needed cell (about half).
  auto cues = [&](int c, int n) {
    window_density(c, n, cols, w.column_sum, w.half_cols + c, w.window_rows, w.p_occupied + c);
    if (distance)
      distance_cue(c, n, w.r, w.site + c, w.sigma_col + c, w.none, w.sigma_row, w.p_distance + c, w.free_factor + c);
    if (visibility) gather(n, w.first_hit, w.bin + c, w.hit + c);
  };
  int c = 0;
  for (; c + 8 <= cols; c += 8) {
    std::uint64_t any;
    std::memcpy(&any, w.needed + c, sizeof any);
    if (any != 0) cues(c, 8);
  }
  if (c < cols) cues(c, cols - c);
  if (!visibility) std::fill(w.hit, w.hit + cols, std::numeric_limits<float>::infinity());
  finish_row(cols, w.needed, w.occupied, w.in_view, w.range, w.hit, w.margin, distance ? w.p_distance : w.ones,
             distance ? w.free_factor : w.ones, w.floor, 1.0f - w.floor, w.p_occupied, w.p_distance, w.w_occupied,
             w.w_free, w.observable);
}

}  // namespace

void nearest_obstacle_transform(const MeasurementGrid& m, std::vector<std::int16_t>& nr,
                                std::vector<std::int16_t>& nc) {
  NearestObstacleScratch scratch;
  nearest_obstacle_transform(m, nr, nc, scratch);
}

void nearest_obstacle_transform(const MeasurementGrid& m, std::vector<std::int16_t>& nr,
                                std::vector<std::int16_t>& nc, NearestObstacleScratch& scratch) {
  const int cols = m.geometry.cols;
  const auto n = static_cast<std::size_t>(m.geometry.cell_count());
  nr.resize(n);
  nc.resize(n);
  nearest_obstacle_passes(m, scratch, [&](int r, const std::int32_t* site, std::int32_t none) {
    std::int16_t* row_out = nr.data() + static_cast<std::size_t>(r * cols);
    std::int16_t* col_out = nc.data() + static_cast<std::size_t>(r * cols);
    for (int c = 0; c < cols; ++c) {
      const bool is_none = site[c] == none;
      row_out[c] = static_cast<std::int16_t>(is_none ? -1 : site_row(site[c]));
      col_out[c] = static_cast<std::int16_t>(is_none ? -1 : site_col(site[c]));
    }
  });
}

MeasurementModel::MeasurementModel(const TrackerConfig& config) : config_(config) {
  if (auto error = validate(config)) throw std::invalid_argument(error->text());
  const GridGeometry& g = config.grid;
  const auto n = static_cast<std::size_t>(g.cell_count());
  sigma_row_.resize(n);
  sigma_col_.resize(n);
  half_rows_.resize(n);
  half_cols_.resize(n);
  range_m_.resize(n);
  distance_sigma_col_.resize(n);
  distance_sigma_row_.resize(static_cast<std::size_t>(g.rows));
  occlusion_margin_m_.resize(static_cast<std::size_t>(g.rows));
  bin_.resize(n);
  bin_lo_.resize(n);
  bin_hi_.resize(n);
  const double bin_rad = config.occlusion_bin_deg * kPi / 180.0;
  bin_count_ = static_cast<int>(std::ceil(2.0 * kPi / bin_rad));
  auto bin_of = [&](double angle) {
    return std::clamp(static_cast<int>((angle + kPi) / bin_rad), 0, bin_count_ - 1);
  };
  for (int row = 0; row < g.rows; ++row) {
    const double z = g.row_centre_z(row);
    const double sigma_z = stereo_sigma_z(std::max(z, 0.0), config.baseline_m, config.focal_px,
                                          config.disparity_sigma_px);  // eq. 15
    for (int col = 0; col < g.cols; ++col) {
      const auto i = static_cast<std::size_t>(row * g.cols + col);
      const double x = g.col_centre_x(col) - config.camera_x_m;
      const double sigma_x = stereo_sigma_x(x, z, sigma_z);  // eq. 16
      sigma_row_[i] = static_cast<float>(sigma_z / g.cell_size_m);  // eq. 17
      sigma_col_[i] = static_cast<float>(sigma_x / g.cell_size_m);
      half_rows_[i] = static_cast<std::int16_t>(
          std::min<long>(g.rows, std::max<long>(config.min_window_half_rows, std::lround(sigma_row_[i]))));
      half_cols_[i] = static_cast<std::int16_t>(
          std::min<long>(g.cols, std::max<long>(config.min_window_half_cols, std::lround(sigma_col_[i]))));
      range_m_[i] = static_cast<float>(std::hypot(x, z));
      // Half a cell is the smallest spread a cell-quantised measurement can have.
      const float scale = static_cast<float>(config.distance_cue_sigma_scale);
      distance_sigma_row_[static_cast<std::size_t>(row)] = std::max(0.5f, scale * sigma_row_[i]);  // the same on the row
      distance_sigma_col_[i] = std::max(0.5f, scale * sigma_col_[i]);
      occlusion_margin_m_[static_cast<std::size_t>(row)] =
          static_cast<float>(config.occlusion_margin_m + config.occlusion_margin_sigmas * sigma_z);
      // Angular bin of the centre, and the bins the cell covers (from its corners).
      bin_[i] = bin_of(std::atan2(x, z));
      double lo = kPi, hi = -kPi;
      for (int corner = 0; corner < 4; ++corner) {
        const double cx = x + ((corner & 1) ? 0.5 : -0.5) * g.cell_size_m;
        const double cz = z + ((corner & 2) ? 0.5 : -0.5) * g.cell_size_m;
        const double a = std::atan2(cx, cz);
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
      const bool straddles_camera = std::abs(x) < 0.5 * g.cell_size_m && std::abs(z) < 0.5 * g.cell_size_m;
      if (hi - lo > kPi || straddles_camera) {  // behind the camera across the branch cut, or at it
        lo = -kPi;
        hi = kPi;
      }
      bin_lo_[i] = bin_of(lo);
      bin_hi_[i] = bin_of(hi);
    }
  }
}

void MeasurementModel::compute(const MeasurementGrid& m, MeasurementWeights& out, const std::uint32_t* cell_start) {
  const GridGeometry& g = config_.grid;
  if (m.geometry.rows != g.rows || m.geometry.cols != g.cols)
    throw std::invalid_argument("measurement grid is " + std::to_string(m.geometry.rows) + "x" +
                                std::to_string(m.geometry.cols) + ", tracker grid is " +
                                std::to_string(g.rows) + "x" + std::to_string(g.cols));
  const auto n = static_cast<std::size_t>(g.cell_count());
  if (m.occupied.size() != n) throw std::invalid_argument("measurement grid: occupied has the wrong size");
  if (!m.in_view.empty() && m.in_view.size() != n)
    throw std::invalid_argument("measurement grid: in_view has the wrong size");
  const int rows = g.rows, cols = g.cols;
  // Back to the defaults everywhere for a new output; else each row is rewritten where this call
  // or the last one weighted a cell of it.
  const bool same_output = &out == last_out_ && out.p_occupied.size() == n && out.p_occupied.data() == last_data_;
  if (!same_output) {
    out.p_occupied.assign(n, 0.0f);
    out.p_distance.assign(n, 0.0f);
    out.w_occupied.assign(n, 0.5f);
    out.w_free.assign(n, 0.5f);
    out.observable.assign(n, 1);
    row_written_.assign(static_cast<std::size_t>(rows), 0);
  }
  last_out_ = &out;
  last_data_ = out.p_occupied.data();

  // Eq. 18 in constant time per cell: cumulative counts down each column (a zero first row),
  // summed along the row for each row's window.
  cumulative_.resize(static_cast<std::size_t>((rows + 1) * cols));
  std::fill_n(cumulative_.begin(), cols, 0);
  for (int r = 0; r < rows; ++r) {
    const std::uint8_t* __restrict occupied = m.occupied.data() + r * cols;
    std::int32_t* __restrict line = cumulative_.data() + (r + 1) * cols;
    const std::int32_t* __restrict previous = line - cols;
    for (int c = 0; c < cols; ++c) line[c] = previous[c] + (occupied[c] != 0);
  }

  // Occlusion: in polar order from the camera, cells farther than the first raw obstacle of
  // their bearing (plus a stereo-sized margin) are obstructed. Measured cells were seen.
  if (config_.use_visibility) {
    first_hit_m_.assign(static_cast<std::size_t>(bin_count_), std::numeric_limits<float>::infinity());
    // A few percent of the cells are occupied: skip the empty words.
    const std::uint8_t* occupied = m.occupied.data();
    for (std::size_t word = 0; word < n; word += 8) {
      const std::size_t end = std::min(n, word + 8);
      if (end - word == 8) {
        std::uint64_t bits;
        std::memcpy(&bits, occupied + word, sizeof bits);
        if (bits == 0) continue;
      }
      for (std::size_t i = word; i < end; ++i) {
        if (!occupied[i]) continue;
        for (int b = bin_lo_[i]; b <= bin_hi_[i]; ++b)
          first_hit_m_[static_cast<std::size_t>(b)] = std::min(first_hit_m_[static_cast<std::size_t>(b)], range_m_[i]);
      }
    }
  }

  row_needed_.resize(static_cast<std::size_t>(cols));
  row_scratch_.resize(static_cast<std::size_t>(2 * cols + 1));
  row_hit_m_.resize(static_cast<std::size_t>(3 * cols));
  all_in_view_.assign(static_cast<std::size_t>(cols), 1);
  WeighRow w{};
  w.cols = cols;
  w.window_rows = 0;
  w.sigma_row = 0.0f;
  w.first_hit = config_.use_visibility ? first_hit_m_.data() : nullptr;
  w.floor = static_cast<float>(config_.likelihood_floor);
  w.count = row_scratch_.data();
  w.column_sum = row_scratch_.data() + cols;
  w.hit = row_hit_m_.data();
  w.free_factor = row_hit_m_.data() + cols;
  w.ones = row_hit_m_.data() + 2 * cols;
  std::fill_n(row_hit_m_.data() + 2 * cols, cols, 1.0f);
  w.needed = row_needed_.data();
  if (!cell_start) std::fill(row_needed_.begin(), row_needed_.end(), std::uint8_t{1});
  // One row of weights; site: the row's nearest obstacle sites (distance cue only).
  auto weigh = [&](int r, const std::int32_t* site, std::int32_t none) {
    const auto base = static_cast<std::size_t>(r * cols);
    const bool any = !cell_start || needed_cells(m.occupied.data() + base, cell_start + base, cols, row_needed_.data());
    std::uint8_t& written = row_written_[static_cast<std::size_t>(r)];
    if (!any) {
      if (written) {
        std::fill_n(out.p_occupied.data() + base, cols, 0.0f);
        std::fill_n(out.p_distance.data() + base, cols, 0.0f);
        std::fill_n(out.w_occupied.data() + base, cols, 0.5f);
        std::fill_n(out.w_free.data() + base, cols, 0.5f);
        std::fill_n(out.observable.data() + base, cols, std::uint8_t{1});
        written = 0;
      }
      return;
    }
    written = 1;
    const int half_rows = half_rows_[base];  // depends on the row only
    const int r0 = std::max(0, r - half_rows), r1 = std::min(rows - 1, r + half_rows);
    w.r = r;
    w.occupied = m.occupied.data() + base;
    w.top = cumulative_.data() + r0 * cols;
    w.bottom = cumulative_.data() + (r1 + 1) * cols;
    w.window_rows = r1 - r0 + 1;
    w.half_cols = half_cols_.data() + base;
    w.site = site;
    w.none = none;
    w.sigma_row = distance_sigma_row_[static_cast<std::size_t>(r)];
    w.sigma_col = distance_sigma_col_.data() + base;
    w.in_view = m.in_view.empty() ? all_in_view_.data() : m.in_view.data() + base;
    w.range = range_m_.data() + base;
    w.bin = bin_.data() + base;
    w.margin = occlusion_margin_m_[static_cast<std::size_t>(r)];
    w.p_occupied = out.p_occupied.data() + base;
    w.p_distance = out.p_distance.data() + base;
    w.w_occupied = out.w_occupied.data() + base;
    w.w_free = out.w_free.data() + base;
    w.observable = out.observable.data() + base;
    weigh_row(w);
  };
  if (config_.use_distance_cue) {
    nearest_obstacle_passes(m, nearest_scratch_, weigh);
  } else {
    for (int r = 0; r < rows; ++r) weigh(r, nullptr, 0);
  }
}

}  // namespace pgt::grid
