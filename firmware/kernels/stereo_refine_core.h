// The loops of the PS refinement (stereo_refine.h) with no C++ library: the same source is the
// host kernel (counting the Cortex-A9 instructions of each statement into Counts) and the
// Cortex-A9 program of firmware/arm (NoCounts: every count compiles away). The tables and
// buffers come from the caller; the input checks (dimensions, dmax, disparities <= dmax) are
// the caller's too.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "firmware/kernels/kernel_counts.h"

namespace zvp {
namespace refine_core {

constexpr uint8_t kInvalid = 255;  // a discarded disparity (kStereoInvalid of the stereo IP)

// Per-row table of the uniqueness check, indexed by kOff + c - d: candidate columns -255..-1
// (outside the image, never discarded) land below kOff, so no pixel needs a range test. A
// table holds kOff + width entries.
constexpr unsigned kOff = 256;

using kernel_counts::Counts;
using kernel_counts::NoCounts;

template <typename T>
inline void fill(T* first, T* last, T v) {
  for (; first != last; ++first) *first = v;
}

// Loop control of a pass over one row, unrolled by 4: per group of 4 pixels add (table
// pointer), cmp, bne; the width % 4 tail pixels one at a time (add, cmp, bne each).
template <class N>
inline void count_row_loop(unsigned width, N& n) {
  const unsigned groups = width / 4, tail = width % 4;
  n.alu += 2ull * (groups + tail), n.branch += groups + tail;
}

// Clearing `bytes` bytes of a table with strd of two zero (or all-ones) registers, unrolled by
// 4: strd per 8 bytes, subs + bne per 32 bytes.
template <class N>
inline void count_clear(uint64_t bytes, N& n) {
  const uint64_t strd = (bytes + 7) / 8;
  n.store += strd, n.alu += (strd + 3) / 4, n.branch += (strd + 3) / 4;
}

// discard_all in place; `hits`: kOff + width bytes.
template <class N>
void uniqueness_check(uint8_t* disp, unsigned width, unsigned height, unsigned dmax,
                      uint8_t* hits, N& n) {
  for (unsigned r = 0; r < height; ++r) {
    uint8_t* row = disp + static_cast<size_t>(r) * width;
    uint8_t* base = hits + kOff;  // base[c - d]
    // Row pointers (mla, add), loop r (add, cmp, blt); clear the counters the row can reach,
    // columns -dmax..width-1.
    fill(base - dmax, base + width, uint8_t{0});
    n.alu += 4, n.branch += 1;
    count_clear(uint64_t{dmax} + width, n);
    // Pass 1, per pixel: ldrb d,[row,#i]; sub t,p,d; ldrb h,[t,#i]; add h,#1; strb h,[t,#i]
    // (at most dr <= 255 pixels share a candidate: a byte counter does not overflow).
    for (unsigned c = 0; c < width; ++c) ++base[static_cast<int>(c) - row[c]];
    n.load += 2ull * width, n.alu += 2ull * width, n.store += width;
    count_row_loop(width, n);
    // Candidates left of the image are never discarded: zero their counters again.
    fill(base - dmax, base, uint8_t{0});
    count_clear(dmax, n);
    // Pass 2, per pixel: ldrb d,[row,#i]; sub t,p,d; ldrb h,[t,#i]; cmp h,#1;
    // strbhi inv,[row,#i]
    for (unsigned c = 0; c < width; ++c)
      if (base[static_cast<int>(c) - row[c]] > 1) row[c] = kInvalid;
    n.load += 2ull * width, n.alu += 2ull * width, n.store += width;
    count_row_loop(width, n);
  }
}

// keep_best: `words` the PL's scored map, `disp` the checked 8-bit map; `table`: kOff + width
// words.
template <class N>
void uniqueness_keep_best(const uint32_t* words, uint8_t* disp, unsigned width, unsigned height,
                          unsigned dmax, uint32_t* table, N& n) {
  // best[c - d]: the smallest word (score << 8 | d) of the pixels matching candidate c - d. For
  // one candidate a smaller d is an earlier column, so the smallest word is the lowest score and,
  // among equal scores, the first pixel of the row: the survivor of the sequential rule of [78].
  for (unsigned r = 0; r < height; ++r) {
    const uint32_t* src = words + static_cast<size_t>(r) * width;
    uint8_t* row = disp + static_cast<size_t>(r) * width;
    uint32_t* best = table + kOff;
    fill(best - dmax, best + width, ~uint32_t{0});
    n.alu += 5, n.branch += 1;  // three row pointers, loop r
    count_clear(4ull * (dmax + width), n);
    // Pass 1, per pixel: ldr x,[src,#4i]; and d,x,#255; sub t,p,d,lsl #2; ldr b,[t,#4i];
    // cmp x,b; strlo x,[t,#4i]
    for (unsigned c = 0; c < width; ++c) {
      uint32_t& b = best[static_cast<int>(c) - static_cast<int>(src[c] & 255u)];
      if (src[c] < b) b = src[c];
    }
    n.load += 2ull * width, n.alu += 3ull * width, n.store += width;
    count_row_loop(width, n);
    // Candidates left of the image keep every claimant: all-ones never compares below a word.
    fill(best - dmax, best, ~uint32_t{0});
    count_clear(4ull * dmax, n);
    // Pass 2, per pixel: ldr x,[src,#4i]; and d,x,#255; sub t,p,d,lsl #2; ldr b,[t,#4i];
    // cmp x,b; movhi d,#255; strb d,[row,#i]
    for (unsigned c = 0; c < width; ++c) {
      const uint32_t x = src[c];
      const uint8_t d = static_cast<uint8_t>(x & 255u);
      row[c] = x > best[static_cast<int>(c) - d] ? kInvalid : d;
    }
    n.load += 2ull * width, n.alu += 4ull * width, n.store += width;
    count_row_loop(width, n);
  }
}

template <class N>
void fill_holes(uint8_t* disp, unsigned width, unsigned height, uint8_t invalid, N& n) {
  for (unsigned r = 0; r < height; ++r) {
    uint8_t* row = disp + static_cast<size_t>(r) * width;
    // row pointer: mla; prev = -1: mvn; c = 0: mov; loop r: add, cmp, blt
    n.alu += 5, n.branch += 1;
    int prev = -1;
    unsigned c = 0;
    while (c < width) {
      // ldrb d,[row,c]; cmp d,#255; beq hole
      const uint8_t d = row[c];
      n.load += 1, n.alu += 1, n.branch += 1;
      if (d != invalid) {
        // mov prev,d; add c; cmp c,w; blt
        prev = d;
        ++c;
        n.alu += 3, n.branch += 1;
        continue;
      }
      // A run of holes: find its end e (first valid column or width). e = c + 1: add
      unsigned e = c + 1;
      n.alu += 1;
      int after = -1;
      while (true) {
        // cmp e,w; bhs done
        n.alu += 1, n.branch += 1;
        if (e >= width) break;
        // ldrb t,[row,e]; cmp t,#255; bne found
        const uint8_t t = row[e];
        n.load += 1, n.alu += 1, n.branch += 1;
        if (t != invalid) {
          // mov after,t
          after = t;
          n.alu += 1;
          break;
        }
        // add e; b loop
        ++e;
        n.alu += 1, n.branch += 1;
      }
      // v = max(prev, after): cmp, movlt; v < 0 -> 0: cmp, movlt
      int v = prev > after ? prev : after;
      if (v < 0) v = 0;
      n.alu += 4;
      for (; c < e; ++c) {
        // strb v,[row,c]; add c; cmp c,e; blo
        row[c] = static_cast<uint8_t>(v);
        n.store += 1, n.alu += 2, n.branch += 1;
      }
      // loop head re-tests c < w: cmp, bhs
      n.alu += 1, n.branch += 1;
    }
  }
}

// Huang's running histogram of one 5x5 window: the median (13th smallest of 25) is kept as the
// bin m with `lt` elements below it.
struct MedianHistogram {
  uint16_t h[256];
  unsigned m = 0, lt = 0;

  // ldrb v,[rowk,col]; add a,hist,v,lsl #1; ldrh x,[a]; add/sub x; strh x,[a]; cmp v,m;
  // addlo/sublo lt
  template <class N>
  void insert(uint8_t v, N& n) {
    ++h[v];
    if (v < m) ++lt;
    n.load += 2, n.alu += 4, n.store += 1;
  }
  template <class N>
  void remove(uint8_t v, N& n) {
    --h[v];
    if (v < m) --lt;
    n.load += 2, n.alu += 4, n.store += 1;
  }
  template <class N>
  unsigned median(N& n) {
    // Move down while more than 12 elements lie below m: cmp lt,#12; bls up
    while (true) {
      n.alu += 1, n.branch += 1;
      if (lt <= 12) break;
      // sub m,#1; add a,hist,m,lsl #1; ldrh x,[a]; sub lt,x; b
      --m;
      lt -= h[m];
      n.alu += 3, n.load += 1, n.branch += 1;
    }
    // Move up while m and the bins below hold 13 elements or fewer:
    // add a,hist,m,lsl #1; ldrh x,[a]; add s,lt,x; cmp s,#12; bhi done
    while (true) {
      n.alu += 3, n.load += 1, n.branch += 1;
      if (lt + h[m] > 12) break;
      // mov lt,s; add m,#1; b
      lt += h[m];
      ++m;
      n.alu += 2, n.branch += 1;
    }
    return m;
  }
};

template <class N>
void median5x5(const uint8_t* in, uint8_t* out, unsigned width, unsigned height, N& n) {
  MedianHistogram hist;
  const int w = static_cast<int>(width), hgt = static_cast<int>(height);
  for (int r = 0; r < hgt; ++r) {
    // Five window rows, replicated at the borders: per row add, cmp, movlt, cmp, movge, mla.
    const uint8_t* rows[5];
    for (int k = 0; k < 5; ++k) {
      int rr = r + k - 2;
      rr = rr < 0 ? 0 : (rr >= hgt ? hgt - 1 : rr);
      rows[k] = in + static_cast<size_t>(rr) * width;
    }
    n.alu += 6 * 5;
    // Clear the 512-byte histogram: 32 x (stm hist!,{4 regs}; subs; bne), m = lt = 0: 2 mov.
    for (int b = 0; b < 256; ++b) hist.h[b] = 0;
    hist.m = hist.lt = 0;
    n.store += 32, n.alu += 32 + 2, n.branch += 32;
    // Window of column 0: columns -2..2 replicated (0, 0, 0, 1, 2).
    for (int dx = -2; dx <= 2; ++dx) {
      // column: cmp, movlt, cmp, movge
      const int col = dx < 0 ? 0 : (dx >= w ? w - 1 : dx);
      n.alu += 4;
      for (int k = 0; k < 5; ++k) hist.insert(rows[k][col], n);
    }
    uint8_t* orow = out + static_cast<size_t>(r) * width;
    for (int c = 0; c < w; ++c) {
      // strb m,[orow,c]
      orow[c] = static_cast<uint8_t>(hist.median(n));
      n.store += 1;
      if (c + 1 < w) {
        // Slide: the column leaving (c - 2, clamped) and the one entering (c + 3, clamped):
        // sub, cmp, movlt; add, cmp, movge
        const int cl = c - 2 < 0 ? 0 : c - 2;
        const int cr = c + 3 >= w ? w - 1 : c + 3;
        n.alu += 6;
        for (int k = 0; k < 5; ++k) hist.remove(rows[k][cl], n);
        for (int k = 0; k < 5; ++k) hist.insert(rows[k][cr], n);
      }
      // add c; cmp c,w; blt (the c + 1 < w test shares the compare: one more bge)
      n.alu += 2, n.branch += 2;
    }
    // loop r: add, cmp, blt
    n.alu += 2, n.branch += 1;
  }
}

}  // namespace refine_core
}  // namespace zvp
