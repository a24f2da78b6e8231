// CameraPort: the one contract every frame source implements — the live
// V4L2 camera, recorded datasets, the synthetic camera (SPEC §12, STYLE 2).
//
// A port is called once per frame, so a virtual interface is fine here (per
// pixel and per feature code never is). The core never calls a port: the
// application acquires a frame and pushes it into the engine (STYLE 1).
#pragma once

#include <didslam/image.hpp>
#include <didslam/status.hpp>

namespace didslam {

/// What the application asks for; 0 means "the port's default".
struct CameraRequest {
  int width = 0;     ///< pixels
  int height = 0;    ///< pixels
  double fps = 0.0;  ///< frames per second
};

/// What the port delivers after configure().
struct CameraFormat {
  int width = 0;
  int height = 0;
  double fps = 0.0;
};

/// Life cycle: open -> configure -> start -> (acquire -> release)* -> stop
/// -> close; start may follow stop again. A call out of that order returns
/// kBadState and changes nothing. Statuses every call may return besides
/// those listed: kDeviceLost (the source vanished; close, then open again
/// when it is back).
class CameraPort {
 public:
  /// kNotFound (no such device or dataset), kUnsupportedFormat, kBadData.
  virtual Status open() = 0;
  /// Negotiates size and rate; *granted receives what the port will deliver.
  /// kUnsupportedFormat when nothing close to the request is possible.
  virtual Status configure(const CameraRequest& request, CameraFormat* granted) = 0;
  virtual Status start() = 0;
  /// Waits at most timeout_ms for the next frame. kOk: *frame is valid until
  /// release(); kTimeout: nothing arrived, try again; kEndOfStream: a finite
  /// source is done; kBadData: this frame was corrupt and is skipped (the
  /// next acquire continues). Only one frame is held at a time.
  virtual Status acquire(int timeout_ms, Frame* frame) = 0;
  /// Gives the frame's buffer back. kBadState if no frame is held.
  virtual Status release() = 0;
  virtual Status stop() = 0;
  virtual void close() = 0;

 protected:
  // Not deletable through the interface: no deleting destructor is emitted,
  // so the core's objects never reference operator delete.
  ~CameraPort() = default;
};

}  // namespace didslam
