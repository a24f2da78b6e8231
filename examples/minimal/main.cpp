// didslam as an application embeds it: the engine owned statically, grey frames from
// the application's own source (it renders a textured wall), poses read back.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <didslam/engine.hpp>

using namespace didslam;
using S = Config::Scalar;
constexpr int kW = 320, kH = 240;
constexpr double kF = 300, kCx = 159.5, kCy = 119.5, kWallZ = 2.0;  // metres
static Engine<Config> engine;        // ~0.4 MB: static, never on the stack
static std::uint8_t pixels[kW * kH];  // the application's frame buffer
// Value noise on the wall Z = kWallZ, 4 cm cells.
static double wall(double X, double Y) {
  auto cell = [](long i, long j) {  // a grey level from a hash of the cell
    std::uint32_t h = std::uint32_t(i * 73856093L ^ j * 19349663L) * 0x5bd1e995u;
    return double((h ^ (h >> 15)) >> 24); };
  const double x = X / 0.04, y = Y / 0.04, fx = x - std::floor(x), fy = y - std::floor(y);
  const long i = long(std::floor(x)), j = long(std::floor(y));
  return (cell(i, j) * (1 - fx) + cell(i + 1, j) * fx) * (1 - fy) +
         (cell(i, j + 1) * (1 - fx) + cell(i + 1, j + 1) * fx) * fy;
}

// The camera looks along +Z (world = camera axes) from (tx, 0, 0).
static Frame render(double tx, std::int64_t t_ns, std::uint32_t seq) {
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u)
      pixels[v * kW + u] = std::uint8_t(wall(tx + kWallZ * (u - kCx) / kF,  // ray meets wall
                                             kWallZ * (v - kCy) / kF));
  return Frame{GreyImageView{pixels, kW, kH, kW}, t_ns, seq};
}

int main() {
  CameraIntrinsics<S> calib;
  calib.width = kW; calib.height = kH;  // pinhole, no distortion
  calib.fx = calib.fy = S(kF); calib.cx = S(kCx); calib.cy = S(kCy);
  ReferencePoint<S> refs[4];  // four wall points and their pixels in frame 0
  const double corners[4][2] = {{-0.4, -0.3}, {0.4, -0.3}, {0.4, 0.3}, {-0.4, 0.3}};
  for (int k = 0; k < 4; ++k) {
    const double X = corners[k][0], Y = corners[k][1];
    refs[k].X_W = Vec3<S>(S(X), S(Y), S(kWallZ));
    refs[k].uv = Vec2<S>(S(kCx + kF * X / kWallZ), S(kCy + kF * Y / kWallZ));  // pinhole
  }
  if (engine.init(calib, EngineParams<S>{}, render(0, 0, 0), refs, 4) != Status::kOk) return 1;
  const double speed = 0.2, fps = 30;  // m/s along x
  double err = 0;                      // metres, of the last frame
  for (std::uint32_t i = 1; i <= 90; ++i) {
    const double tx = speed * i / fps;
    const FrameResult<S> r = engine.processFrame(render(tx, std::int64_t(i * 1e9 / fps), i));
    if (r.status != Status::kOk) return 1;
    const Vec3<S>& r_WC = r.pose.r_WC;  // camera centre in W, metres
    err = std::hypot(double(r_WC.x()) - tx, double(r_WC.y()), double(r_WC.z()));
    if (i % 30 == 0)
      std::printf("frame %2u %-8s x %.3f m (true %.3f)  matched %d rejected %d  error %.1f mm\n", i,
                  toString(r.state), double(r_WC.x()), tx, r.matched, r.rejected, 1e3 * err);
  }
  std::printf("didslam minimal: %s\n", err < 0.03 ? "OK" : "FAIL");
  return err < 0.03 ? 0 : 1;
}
