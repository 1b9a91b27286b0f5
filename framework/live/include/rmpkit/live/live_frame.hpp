// What the live loop hands to a viewer after every tick (the page of `rmpkit live --serve`), and what the page's
// operator input hands to input/browser: fixed-size samples through sequence locks (rmpkit/live/handover.hpp), so
// that the control thread neither blocks nor allocates.
//
//   rmpkit::live::SeqLock<rmpkit::live::LiveFrame> frames;
//   options.frames = &frames;                                 // the live loop stores one per tick
//   rmpkit::live::LiveFrame f; if (frames.load(f)) draw(f);   // the viewer's thread, at the display's rate
#pragma once

#include <atomic>
#include <cstdint>

#include "rmpkit/live/handover.hpp"

namespace rmpkit::live {

/// One tick of a live session as a viewer draws it.
struct LiveFrame {
  static constexpr int kMaxQ = 64;         ///< configuration coordinates kept (a larger robot is cut)
  static constexpr int kMaxMissions = 64;  ///< mission policies kept
  static constexpr int kMaxInput = 16;     ///< coordinates of u_H kept
  long long tick = -1;                     ///< -1: no tick yet
  double t = 0.0;                          ///< s, session time
  int nq = 0, missions = 0, nu = 0;        ///< how many entries of q, w and P, u are set
  double q[kMaxQ] = {};                    ///< configuration (rad, m; floating joints x y z qw qx qy qz)
  double w[kMaxMissions] = {};             ///< weight α of each mission policy (configuration order)
  double P[kMaxMissions] = {};             ///< likelihood P of each (NaN without an adapter reporting it)
  double u[kMaxInput] = {};                ///< the operator's input u_H used this tick
  double clearance = 0.0;                  ///< m, the smallest collision distance (NaN: none)
  double witness[6] = {};                  ///< the closest pair's points (world, m), if has_witness
  bool has_witness = false;
  bool safe = false;                       ///< the next tick runs in the safe state
  bool waiting_for_arm = false;            ///< the safe state waits for the operator to re-arm
  int cause = 0;                           ///< SafetyCause as a number (rmpkit/live/safety.hpp)
};

/// The operator's input from the live page, as input/browser reads it.
struct BrowserInputSample {
  static constexpr int kMaxDim = LiveFrame::kMaxInput;
  double direction[kMaxDim] = {};  ///< per coordinate of H, in [-1, 1] (keys held, or a gamepad's stick)
  int dim = 0;                     ///< entries set
  std::uint64_t arm_presses = 0;   ///< presses of the arm key (Enter) or button since the page connected
  bool hold = false;               ///< the page asks the robot to hold
  bool connected = false;          ///< a page is connected and sends input
  std::int64_t stamp_ns = 0;       ///< CLOCK_MONOTONIC time of the page's latest accepted message
};

/// The one channel between the live page's server (the writer) and input/browser (the reader), process-wide.
SeqLock<BrowserInputSample>& browserInputChannel();
/// Set while a server serves the live page (input/browser refuses to start without one).
std::atomic<bool>& browserPageServed();

}  // namespace rmpkit::live
