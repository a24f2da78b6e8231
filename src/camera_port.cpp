// CameraPort's call order (camera_port.hpp): the one state machine every
// port shares. The checks come in a fixed order — lost, then state, then
// arguments, then end of stream — so that every port answers a given wrong
// call with the same status.
#include <didslam/camera_port.hpp>

#include <cmath>

namespace didslam {

Status CameraPort::refuse(const char* why) {
  refusal_ = why;
  return Status::kBadState;
}

// The state after a hook: kDeviceLost is sticky whatever the call, so it is
// handled here once instead of in each port.
Status CameraPort::track(Status s, State on_ok, State on_failure) {
  if (s == Status::kOk)
    state_ = on_ok;
  else if (s == Status::kDeviceLost)
    state_ = State::kLost;
  else
    state_ = on_failure;
  return s;
}

Status CameraPort::open() {
  if (state_ == State::kLost) return Status::kDeviceLost;
  if (state_ != State::kClosed) return refuse("open: already open (close first)");
  const Status s = doOpen();
  // A failed open leaves the port closed, kDeviceLost included: the hook
  // closed what it opened, so open may simply be tried again.
  if (s != Status::kOk) return s;
  ended_ = false;
  state_ = State::kOpen;
  return s;
}

Status CameraPort::configure(const CameraRequest& request, CameraFormat* granted) {
  if (state_ == State::kLost) return Status::kDeviceLost;
  if (state_ != State::kOpen && state_ != State::kConfigured)
    return refuse(state_ == State::kClosed ? "configure: not open" : "configure: streaming (stop first)");
  if (granted == nullptr || request.width < 0 || request.height < 0 || !std::isfinite(request.fps) ||
      request.fps < 0.0)
    return Status::kInvalidArgument;
  const Status s = doConfigure(request, granted);
  // The port's own kInvalidArgument is found before it touches anything;
  // any other failure may have left a device half set up, so the port is no
  // longer configured.
  if (s == Status::kInvalidArgument) return s;
  return track(s, State::kConfigured, State::kOpen);
}

Status CameraPort::start() {
  if (state_ == State::kLost) return Status::kDeviceLost;
  if (state_ != State::kConfigured)
    return refuse(state_ == State::kStarted || state_ == State::kHolding ? "start: already started"
                                                                                      : "start: not configured");
  return track(doStart(), State::kStarted, State::kConfigured);
}

Status CameraPort::acquire(int timeout_ms, Frame* frame) {
  if (state_ == State::kLost) return Status::kDeviceLost;
  if (state_ == State::kHolding) return refuse("acquire: a frame is held (release it first)");
  if (state_ != State::kStarted) return refuse("acquire: not started");
  if (frame == nullptr || timeout_ms < 0) return Status::kInvalidArgument;
  if (ended_) return Status::kEndOfStream;
  const Status s = doAcquire(timeout_ms, frame);
  if (s == Status::kEndOfStream) ended_ = true;
  return track(s, State::kHolding, State::kStarted);
}

Status CameraPort::release() {
  if (state_ == State::kLost) return Status::kDeviceLost;
  if (state_ != State::kHolding) return refuse("release: no frame is held");
  return track(doRelease(), State::kStarted, State::kHolding);
}

Status CameraPort::stop() {
  if (state_ == State::kLost) return Status::kDeviceLost;
  if (state_ != State::kStarted && state_ != State::kHolding) return refuse("stop: not started");
  if (state_ == State::kHolding) {
    const Status s = track(doRelease(), State::kStarted, State::kHolding);
    if (s != Status::kOk) return s;
  }
  return track(doStop(), State::kConfigured, State::kStarted);
}

void CameraPort::close() {
  if (state_ == State::kClosed) return;
  // Unwind in order while the source answers; once it is lost, doClose
  // alone frees what is left (its calls would fail anyway).
  if (state_ == State::kHolding && doRelease() == Status::kOk) state_ = State::kStarted;
  if (state_ == State::kStarted) (void)doStop();
  doClose();
  state_ = State::kClosed;
  ended_ = false;
}

}  // namespace didslam
