#include "ip/iim/iim_sw.h"

#include "ip/iim/iim_sw_core.h"

namespace zvp {

SwIimCounts software_integral_image(const uint8_t* src, size_t src_stride, uint32_t* dst,
                                    size_t dst_stride, uint32_t m, uint32_t n) {
  SwIimCounts c;
  iim_sw_core::integral_image(src, src_stride, dst, dst_stride, m, n, c);
  return c;
}

namespace {
enum Reg { kIdx, kSrc, kAbove, kDst, kRs, kPix, kUp, kVal, kFlags };
}

const LoopBody& iim_sw_first_row_body() {
  static const LoopBody b = [] {
    LoopBody l;
    l.name = "iim_sw_row0";
    l.add(A9Op::kLoad, kPix, {kSrc, kIdx})    // ldrb pix,[src,idx]
        .add(A9Op::kAlu, kRs, {kRs, kPix})    // add rs,rs,pix
        .add(A9Op::kStore, -1, {kRs, kDst, kIdx})  // str rs,[dst,idx,lsl #2]
        .add(A9Op::kAlu, kIdx, {kIdx})        // add idx,idx,#1
        .add(A9Op::kAlu, kFlags, {kIdx})      // cmp idx,m
        .add(A9Op::kBranch, -1, {kFlags});    // bne
    return l;
  }();
  return b;
}

const LoopBody& iim_sw_row_body() {
  static const LoopBody b = [] {
    LoopBody l;
    l.name = "iim_sw_row";
    l.add(A9Op::kLoad, kPix, {kSrc, kIdx})     // ldrb pix,[src,idx]
        .add(A9Op::kLoad, kUp, {kAbove, kIdx})  // ldr up,[above,idx,lsl #2]
        .add(A9Op::kAlu, kRs, {kRs, kPix})     // add rs,rs,pix
        .add(A9Op::kAlu, kVal, {kUp, kRs})     // add val,up,rs
        .add(A9Op::kStore, -1, {kVal, kDst, kIdx})  // str val,[dst,idx,lsl #2]
        .add(A9Op::kAlu, kIdx, {kIdx})         // add idx,idx,#1
        .add(A9Op::kAlu, kFlags, {kIdx})       // cmp idx,m
        .add(A9Op::kBranch, -1, {kFlags});     // bne
    return l;
  }();
  return b;
}

InstrMix software_integral_image_mix(uint32_t m, uint32_t n) {
  InstrMix mix;
  mix.alu = 4 + 4ull * n;  // call, and per row: mov rs,#0, two pointer adds, add/cmp row
  mix.branch = 1 + uint64_t(n);
  if (n > 0) mix.run(iim_sw_first_row_body(), m);
  if (n > 1) mix.run(iim_sw_row_body(), uint64_t(m) * (n - 1));
  return mix;
}

}  // namespace zvp
