// Register map of the AXI IIC bus interface v2.0 (PG090) as used to configure the camera,
// and the VGA 640x480 timing used by the video output. Offsets relative to C_BASEADDR.
#pragma once
#include <cstdint>

namespace zvp {
namespace axi_iic {

constexpr uint32_t kGie = 0x01C;
constexpr uint32_t kIsr = 0x020;
constexpr uint32_t kIer = 0x028;
constexpr uint32_t kSoftr = 0x040;  // write 0xA resets the core
constexpr uint32_t kCr = 0x100;
constexpr uint32_t kSr = 0x104;
constexpr uint32_t kTxFifo = 0x108;
constexpr uint32_t kRxFifo = 0x10C;
constexpr uint32_t kAdr = 0x110;
constexpr uint32_t kTxFifoOcy = 0x114;
constexpr uint32_t kRxFifoOcy = 0x118;
constexpr uint32_t kTenAdr = 0x11C;
constexpr uint32_t kRxFifoPirq = 0x120;
constexpr uint32_t kGpo = 0x124;
constexpr uint32_t kTsusta = 0x128;
constexpr uint32_t kTsusto = 0x12C;
constexpr uint32_t kThdsta = 0x130;
constexpr uint32_t kTsudat = 0x134;
constexpr uint32_t kTbuf = 0x138;
constexpr uint32_t kThigh = 0x13C;
constexpr uint32_t kTlow = 0x140;
constexpr uint32_t kThddat = 0x144;

constexpr uint32_t kSoftrKey = 0xA;
constexpr uint32_t kSrTxFifoEmpty = 1u << 7;
constexpr uint32_t kSrRxFifoEmpty = 1u << 6;
constexpr uint32_t kSrResetValue = kSrTxFifoEmpty | kSrRxFifoEmpty;
// ISR after reset: TX FIFO empty, TX FIFO half empty, bus not busy.
constexpr uint32_t kIsrResetValue = 0xD0;

}  // namespace axi_iic

namespace vga {
// 640x480 at 60 Hz (25 MHz pixel clock): active, front porch, sync, back porch.
constexpr unsigned kHActive = 640, kHFp = 16, kHSync = 96, kHBp = 48;
constexpr unsigned kVActive = 480, kVFp = 10, kVSync = 2, kVBp = 33;
}  // namespace vga

}  // namespace zvp
