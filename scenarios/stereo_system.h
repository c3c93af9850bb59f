// The elaboration steps both frame sources of the stereo system share (scenarios/stereo.cpp,
// scenarios/stereo_camera.cpp): the arguments the pipeline's blocks take from the system
// (frame size, scores, the rectification tables), and what the report and the firmware read
// back from the built design (clk_op, the timer's clock, the DMAs' ports).
#pragma once
#include <set>
#include <string>

#include "firmware/apps/stereo/stereo_app.h"
#include "ip/axi_timer/axi_timer.h"
#include "ip/stereo/stereo.h"
#include "platform/design/builder.h"
#include "scenarios/stereo_report.h"

namespace zvp {

// `score_out`: the Disparity computation block sends disparity | score words.
inline bd::SystemArgs stereo_pipeline_args(const fw::StereoAppParams& p, const std::string& design, unsigned fifo,
                                           bool score_out) {
  bd::SystemArgs args;
  args.default_design = bd::designs_dir() + "/" + design;
  args.default_stream_depth = fifo;
  args.args[p.inst.accel] = {{"width", p.w}, {"height", p.h}, {"score_out", score_out}};
  if (p.hw) {
    args.args[p.inst.refine] = {{"width", p.w}, {"height", p.h}, {"uniqueness", p.gopt.uniqueness}};
    InstrMix unused;
    RectifyOptions o;
    o.skip_zz_divide = p.ropt.skip_zz_divide;  // the datapath evaluates the full model
    try {
      args.args[p.inst.rect_left]["lut"] = build_rectify_lut(p.cal, StereoSide::kLeft, o, unused);
      args.args[p.inst.rect_right]["lut"] = build_rectify_lut(p.cal, StereoSide::kRight, o, unused);
    } catch (const std::invalid_argument& ex) {
      throw ConfigError(std::string("config error: [rect_hw]: ") + ex.what());
    }
  }
  return args;
}

// Checks the accelerator against the frame size and takes its algorithm into the firmware's
// parameters; clk_op, the timer's clock, the ports of the three DMAs (left, right, output)
// and the bandwidth they provision into the report's input.
inline void stereo_read_design(Config& c, bd::System& sys, fw::StereoAppParams& p, const std::string (&dmas)[3],
                               StereoReportInput& rep) {
  const StereoCoreConfig& ac = sys.ip<Stereo>(p.inst.accel).core.config();
  if (ac.width != p.w || ac.height != p.h)
    c.fail("accel.width", "must equal the frame size " + std::to_string(p.w) + "x" + std::to_string(p.h));
  p.algo = ac.algo(), p.dmin = ac.dmin, p.dmax = ac.dmax;
  rep.clk_mhz = sys.clock_mhz(sys.clock_of(p.inst.accel));
  p.timer_hz = sys.clock_mhz(sys.clock_of(p.inst.timer)) * 1e6;
  const AxiTimerConfig& tc = sys.ip<AxiTimer>(p.inst.timer).core.config();
  p.timer_has_timer1 = tc.enable_timer1;
  sys.declare_interval(p.inst.timer, stereo_disparity_span_s(p.w, p.h, rep.clk_mhz),
                       "a frame's disparity phase (its map at 8 bytes a cycle)");
  std::set<std::string> ports;
  for (unsigned i = 0; i < 3; ++i) {
    const std::string port = sys.port_of(dmas[i]);
    rep.dma_port[i] = ZynqPs::port_title(port).substr(6);
    if (ports.insert(port).second) {
      const SlavePortParams& sp = sys.ps().port_params(port);
      rep.provisioned += sp.data_bits * sp.clock_mhz * 1e6;
    }
  }
  rep.ddr_peak = sys.zynq().ddr.peak_bytes_per_s();
}

}  // namespace zvp
