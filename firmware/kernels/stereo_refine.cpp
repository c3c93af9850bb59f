// PS refinement of thesis section 3.2.3 with instruction counting (see stereo_refine.h).
// Each count names the Cortex-A9 instructions of the statement next to it; loop-invariant
// values (row pointers, width, the constant 255) are in registers.
#include "firmware/kernels/stereo_refine.h"

#include <stdexcept>
#include <string>

namespace zvp {

namespace {

void check_dims(const char* fn, unsigned width, unsigned height) {
  if (width == 0 || height == 0)
    throw std::invalid_argument(std::string(fn) + ": width x height = " + std::to_string(width) +
                                "x" + std::to_string(height) + ": both must be > 0");
}

// Local counters: kept in registers in the hot loops, added to the mix once.
struct Counts {
  uint64_t alu = 0, load = 0, store = 0, branch = 0;
  void add_to(InstrMix& m) const {
    m.alu += alu, m.load += load, m.store += store, m.branch += branch;
  }
};

}  // namespace

void refine_uniqueness_check(uint8_t* disp, unsigned width, unsigned height, uint8_t invalid,
                             InstrMix& mix) {
  check_dims("refine_uniqueness_check", width, height);
  Counts n;
  const unsigned words = (width + 3) / 4;
  std::vector<uint8_t> hits(words * 4);
  for (unsigned r = 0; r < height; ++r) {
    uint8_t* row = disp + static_cast<size_t>(r) * width;
    // row pointer: mla; loop r: add, cmp, blt
    n.alu += 3, n.branch += 1;
    for (unsigned k = 0; k < words; ++k) {
      // str #0,[hits],#4; subs; bne
      hits[4 * k] = hits[4 * k + 1] = hits[4 * k + 2] = hits[4 * k + 3] = 0;
      n.store += 1, n.alu += 1, n.branch += 1;
    }
    // First pass: flag every candidate column hit once (1) or more (2).
    for (unsigned c = 0; c < width; ++c) {
      // ldrb d,[row,c]; cmp d,#255; beq next
      const uint8_t d = row[c];
      n.load += 1, n.alu += 1, n.branch += 1;
      if (d != invalid) {
        // cmp d,c; bhi next
        n.alu += 1, n.branch += 1;
        if (d <= c) {
          // sub t,c,d; ldrb h,[hits,t]; cmp h,#0; moveq h,#1; movne h,#2; strb h,[hits,t]
          uint8_t& h = hits[c - d];
          h = h ? 2 : 1;
          n.alu += 4, n.load += 1, n.store += 1;
        }
      }
      // add c; cmp c,w; blt
      n.alu += 2, n.branch += 1;
    }
    // Second pass: discard the pixels whose candidate was hit more than once.
    for (unsigned c = 0; c < width; ++c) {
      // ldrb d; cmp d,#255; beq next
      const uint8_t d = row[c];
      n.load += 1, n.alu += 1, n.branch += 1;
      if (d != invalid) {
        // cmp d,c; bhi next
        n.alu += 1, n.branch += 1;
        if (d <= c) {
          // sub t,c,d; ldrb h,[hits,t]; cmp h,#1; bls next
          n.alu += 2, n.load += 1, n.branch += 1;
          if (hits[c - d] > 1) {
            // strb inv,[row,c]
            row[c] = invalid;
            n.store += 1;
          }
        }
      }
      // add c; cmp c,w; blt
      n.alu += 2, n.branch += 1;
    }
  }
  n.add_to(mix);
}

void refine_fill_holes(uint8_t* disp, unsigned width, unsigned height, uint8_t invalid,
                       InstrMix& mix) {
  check_dims("refine_fill_holes", width, height);
  Counts n;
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
  n.add_to(mix);
}

namespace {

// Huang's running histogram of one 5x5 window: the median (13th smallest of 25) is kept as the
// bin m with `lt` elements below it.
struct MedianHistogram {
  uint16_t h[256];
  unsigned m = 0, lt = 0;

  // ldrb v,[rowk,col]; add a,hist,v,lsl #1; ldrh x,[a]; add/sub x; strh x,[a]; cmp v,m;
  // addlo/sublo lt
  void insert(uint8_t v, Counts& n) {
    ++h[v];
    if (v < m) ++lt;
    n.load += 2, n.alu += 4, n.store += 1;
  }
  void remove(uint8_t v, Counts& n) {
    --h[v];
    if (v < m) --lt;
    n.load += 2, n.alu += 4, n.store += 1;
  }
  unsigned median(Counts& n) {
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

}  // namespace

void refine_median5x5(const uint8_t* in, uint8_t* out, unsigned width, unsigned height,
                      InstrMix& mix) {
  check_dims("refine_median5x5", width, height);
  Counts n;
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
  n.add_to(mix);
}

std::vector<uint8_t> refine_disparity(const std::vector<uint8_t>& disp, unsigned width,
                                      unsigned height, InstrMix& mix) {
  check_dims("refine_disparity", width, height);
  const size_t px = static_cast<size_t>(width) * height;
  if (disp.size() != px)
    throw std::invalid_argument("refine_disparity: map size " + std::to_string(disp.size()) +
                                " != width*height = " + std::to_string(px));
  std::vector<uint8_t> d = disp, out(px);
  refine_uniqueness_check(d.data(), width, height, kRefineInvalid, mix);
  refine_fill_holes(d.data(), width, height, kRefineInvalid, mix);
  refine_median5x5(d.data(), out.data(), width, height, mix);
  // The map comes from DDR (written by the PL), the refined map goes back to DDR; the two
  // in-place passes work on cached rows.
  mix.dram_read_bytes += px;
  mix.dram_write_bytes += px;
  return out;
}

}  // namespace zvp
