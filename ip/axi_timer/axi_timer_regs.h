// AXI Timer v2.0 register map (PG079): two 32-bit timers, timer 1 at +0x10.
#pragma once
#include <cstdint>

namespace zvp {
namespace axi_timer {

constexpr uint32_t kTcsr0 = 0x00;  // control/status timer 0
constexpr uint32_t kTlr0 = 0x04;   // load register timer 0
constexpr uint32_t kTcr0 = 0x08;   // counter register timer 0 (read only)
constexpr uint32_t kTcsr1 = 0x10;
constexpr uint32_t kTlr1 = 0x14;
constexpr uint32_t kTcr1 = 0x18;
constexpr uint32_t kTimer1Offset = 0x10;

// TCSRx bits
constexpr uint32_t kMdt = 1u << 0;    // 0 generate, 1 capture
constexpr uint32_t kUdt = 1u << 1;    // 0 count up, 1 count down
constexpr uint32_t kGent = 1u << 2;   // external generate signal enable
constexpr uint32_t kCapt = 1u << 3;   // external capture trigger enable
constexpr uint32_t kArht = 1u << 4;   // 1 auto reload, 0 hold at terminal count
constexpr uint32_t kLoad = 1u << 5;   // 1 loads TLR into TCR (held while set)
constexpr uint32_t kEnit = 1u << 6;   // interrupt enable
constexpr uint32_t kEnt = 1u << 7;    // timer enable
constexpr uint32_t kTint = 1u << 8;   // interrupt status, write 1 to clear
constexpr uint32_t kPwma = 1u << 9;   // PWM mode
constexpr uint32_t kEnall = 1u << 10; // enable all timers (mirrored in both TCSRs)
constexpr uint32_t kCasc = 1u << 11;  // TCSR0 only: 64-bit cascade of timer 1 : timer 0
constexpr uint32_t kTcsr0Writable = 0x0EFFu;
constexpr uint32_t kTcsr1Writable = 0x06FFu;

}  // namespace axi_timer
}  // namespace zvp
