// CameraPort: the one contract every frame source implements — the live
// V4L2 camera, recorded datasets, the synthetic camera, a microcontroller's
// frame buffer (SPEC §12, STYLE 2).
//
// A port is called once per frame, so a virtual interface is fine here (per
// pixel and per feature code never is). The core never calls a port: the
// application acquires a frame and pushes it into the engine (STYLE 1).
//
// The call order is enforced here, once: the public calls are not virtual;
// they check the state, keep it, and call a port's hooks (doOpen, …) only
// when the call is valid. A port implements the hooks — its mechanism — and
// never sees a call out of order.
#pragma once

#include <cstdint>

#include <didslam/image.hpp>
#include <didslam/status.hpp>

namespace didslam {

/// What the application asks for; 0 means "the port's default".
struct CameraRequest {
  int width = 0;     ///< pixels, >= 0
  int height = 0;    ///< pixels, >= 0
  double fps = 0.0;  ///< frames per second, finite and >= 0
};

/// What the port delivers after configure().
struct CameraFormat {
  int width = 0;
  int height = 0;
  double fps = 0.0;
};

/// Life cycle: open -> configure -> start -> (acquire -> release)* -> stop
/// -> close. configure may be repeated before start and after stop; start
/// may follow stop again; open may follow close again.
///
/// State x call -> status (before the port's own statuses, listed per call):
///
///   state        open   configure  start  acquire   release  stop   close
///   kClosed      port   BadState   BadSt  BadState  BadState BadSt  no-op
///   kOpen        BadSt  port       BadSt  BadState  BadState BadSt  closes
///   kConfigured  BadSt  port       port   BadState  BadState BadSt  closes
///   kStarted     BadSt  BadState   BadSt  port      BadState port   stops, closes
///   kHolding     BadSt  BadState   BadSt  BadState  port     port*  releases, stops, closes
///   kLost        Lost   Lost       Lost   Lost      Lost     Lost   closes
///
/// (* stop() while a frame is held releases it first.) A kBadState call
/// changes nothing (the port's own lastError() included) and the port stays
/// usable; lastRefusal() says why it was refused.
///
/// kDeviceLost, from any call but open(), means the source vanished
/// (unplugged, EIO, held by another program): it is sticky — every call but
/// close() returns it until close(); after close(), open() may succeed again
/// once the source is back. A failed open() leaves the port closed, whatever
/// its status (kDeviceLost included), so open() may simply be retried.
///
/// kEndOfStream (a finite source is done) is sticky too: acquire() returns
/// it, without asking the port, until close(); stop(), start() and close()
/// work as usual. close() then open() rewinds the ports that can.
///
/// No heap, no exceptions, no RTTI. The destructor is protected and not
/// virtual: a port is never deleted through this interface, so no deleting
/// destructor is emitted and the core never references operator delete. The
/// destructor does not close (a base cannot call the hooks of a derived
/// object being destroyed): a port that holds resources calls close() in
/// its own destructor.
class CameraPort {
 public:
  /// Where a port is in its life cycle.
  enum class State : std::uint8_t {
    kClosed,      ///< constructed, or after close() (or a failed open())
    kOpen,        ///< opened, not (or no longer) configured
    kConfigured,  ///< a format is granted; also after stop()
    kStarted,     ///< streaming, no frame held
    kHolding,     ///< streaming, one frame held until release()
    kLost,        ///< a call returned kDeviceLost; only close() does anything
  };

  /// kOk -> kOpen. The port's: kNotFound (no such device or dataset),
  /// kInvalidArgument (its construction parameters are unusable),
  /// kUnsupportedFormat, kBadData, kDeviceLost (busy). kBadState unless closed.
  Status open();
  /// Negotiates size and rate; *granted receives what the port will deliver.
  /// kOk -> kConfigured. kInvalidArgument (granted null, a negative size, a
  /// negative or non-finite fps; the port may refuse more, e.g. one of width
  /// and height): nothing changes. kUnsupportedFormat when nothing close to
  /// the request is possible, or another failure of the port: the port is
  /// left open but unconfigured (kOpen) — configure again before start.
  /// kBadState unless open or configured.
  Status configure(const CameraRequest& request, CameraFormat* granted);
  /// kOk -> kStarted. The port's failures (kUnsupportedFormat, …) leave it
  /// configured. kBadState unless configured.
  Status start();
  /// Waits at most timeout_ms for the next frame. kOk -> kHolding: *frame is
  /// valid until release() (or stop(), close()). kTimeout: nothing arrived,
  /// try again; kEndOfStream: a finite source is done (sticky, see above);
  /// kBadData: this frame was corrupt and is skipped, the next acquire
  /// continues; kInvalidArgument: frame null or timeout_ms < 0. All but kOk
  /// leave the port started with no frame held. kBadState unless started
  /// with no frame held (one frame is held at a time: release it first).
  Status acquire(int timeout_ms, Frame* frame);
  /// Gives the frame's buffer back: kOk -> kStarted. kBadState if no frame
  /// is held.
  Status release();
  /// Stops streaming (releasing a held frame first): kOk -> kConfigured.
  /// kBadState unless started.
  Status stop();
  /// Releases, stops and closes as far as needed; always succeeds, from any
  /// state (a no-op when closed). -> kClosed.
  void close();

  State state() const { return state_; }
  /// Why the last call was refused with kBadState (a static string); empty
  /// when none was.
  const char* lastRefusal() const { return refusal_; }

 protected:
  CameraPort() = default;
  CameraPort(const CameraPort&) = default;
  CameraPort& operator=(const CameraPort&) = default;
  // Not deletable through the interface: no deleting destructor is emitted,
  // so the core's objects never reference operator delete.
  ~CameraPort() = default;

  // The hooks: each is called only in the state its public call requires,
  // with arguments the base has checked (granted and frame not null, request
  // and timeout_ms not negative, fps finite). A hook reports its port's own
  // statuses; the base moves the state from them as documented above.
  /// From kClosed. On failure it must leave nothing open.
  virtual Status doOpen() = 0;
  /// From kOpen or kConfigured.
  virtual Status doConfigure(const CameraRequest& request, CameraFormat* granted) = 0;
  /// From kConfigured. On a failure other than kDeviceLost it undoes what it did.
  virtual Status doStart() = 0;
  /// From kStarted, never after kEndOfStream.
  virtual Status doAcquire(int timeout_ms, Frame* frame) = 0;
  /// From kHolding; kOk or kDeviceLost.
  virtual Status doRelease() = 0;
  /// From kStarted (a held frame was released first); kOk or kDeviceLost.
  virtual Status doStop() = 0;
  /// From any state but kClosed, after the base released and stopped where
  /// it could; after kDeviceLost it is called straight from the state the
  /// port was lost in, so it frees whatever the port still holds. Cannot fail.
  virtual void doClose() = 0;

 private:
  Status refuse(const char* why);
  Status track(Status s, State on_ok, State on_failure);

  State state_ = State::kClosed;
  bool ended_ = false;  ///< kEndOfStream was returned since open()
  const char* refusal_ = "";
};

}  // namespace didslam
