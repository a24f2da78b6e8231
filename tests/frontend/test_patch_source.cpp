// PatchSource and imageRoll (patch_source.hpp): the unrotated template is the
// patch itself, a rotated template matches the texture rendered rotated (and
// not the one rotated the other way), bad input is refused, and the image
// turn of a rolled camera is its roll wherever the feature is.
#include <didslam/patch_source.hpp>
#include <didslam/rotation.hpp>
#include <didslam/zncc.hpp>
#include <doctest/doctest.h>

#include <cmath>

#include "frontend_images.hpp"

using namespace didslam;
using didslam::test::TestImage;

namespace {

constexpr std::uint32_t kSeed = 41;
constexpr double kPi = 3.14159265358979323846;

// The texture turned by angle about (cx, cy): image(p) = texture(c + Rot(-angle)(p - c)),
// so what lay at offset d from c now lies at Rot(angle) d.
void renderRotated(TestImage& img, double cx, double cy, double angle) {
  img.resize(120, 100);
  const double c = std::cos(angle), s = std::sin(angle);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double dx = x - cx, dy = y - cy;
      img.at(x, y) = test::toGrey(test::texture(cx + c * dx + s * dy, cy - s * dx + c * dy, kSeed));
    }
}

CameraModel<double> camera() {
  CameraIntrinsics<double> k;
  k.width = 752;
  k.height = 480;
  k.fx = 458.7;
  k.fy = 457.3;
  k.cx = 367.2;
  k.cy = 248.4;
  k.k1 = -0.2834;
  k.k2 = 0.0740;
  CameraModel<double> cam;
  REQUIRE(cam.init(k) == Status::kOk);
  return cam;
}

}  // namespace

TEST_CASE("unrotated, the source at a whole pixel gives the patch itself") {
  static TestImage img;
  test::renderTexture(img, 120, 100, kSeed);
  PatchSource source;
  REQUIRE(source.sample(img.view(), 60.0f, 50.0f) == Status::kOk);
  Patch from_source, direct;
  REQUIRE(source.rotated(0.0f, from_source) == Status::kOk);
  REQUIRE(direct.extract(img.view(), 60, 50) == Status::kOk);
  for (int i = 0; i < Patch::kPixels; ++i) CHECK(from_source.pixels()[i] == direct.pixels()[i]);
}

TEST_CASE("a rotated template matches the rotated view, the wrong turn does not") {
  static TestImage before, after;
  test::renderTexture(before, 120, 100, kSeed);
  PatchSource source;
  REQUIRE(source.sample(before.view(), 60.0f, 50.0f) == Status::kOk);
  for (double deg : {20.0, 45.0, -60.0, 90.0, 170.0}) {
    CAPTURE(deg);
    const double a = deg * kPi / 180.0;
    renderRotated(after, 60.0, 50.0, a);
    // The view turned by a: a template offset d was at Rot(-a) d in the source.
    Patch right, wrong, plain;
    REQUIRE(source.rotated(float(-a), right) == Status::kOk);
    REQUIRE(source.rotated(float(a), wrong) == Status::kOk);
    REQUIRE(source.rotated(0.0f, plain) == Status::kOk);
    float s_right = 0, s_wrong = 0, s_plain = 0;
    REQUIRE(zncc(right, after.view(), 60, 50, s_right) == Status::kOk);
    REQUIRE(zncc(wrong, after.view(), 60, 50, s_wrong) == Status::kOk);
    REQUIRE(zncc(plain, after.view(), 60, 50, s_plain) == Status::kOk);
    CHECK(s_right > 0.95f);
    CHECK(s_right > s_wrong + 0.1f);
    CHECK(s_right > s_plain + 0.1f);
  }
}

TEST_CASE("a sub-pixel source keeps its offset: the template sits on the feature") {
  static TestImage shifted;
  // The texture moved by (0.4, -0.3): the feature at (60, 50) is now at (60.4, 49.7).
  test::renderTexture(shifted, 120, 100, kSeed, 0.4, -0.3);
  static TestImage plain;
  test::renderTexture(plain, 120, 100, kSeed);
  PatchSource source;
  REQUIRE(source.sample(shifted.view(), 60.4f, 49.7f) == Status::kOk);
  Patch t;
  REQUIRE(source.rotated(0.0f, t) == Status::kOk);
  float s = 0;
  REQUIRE(zncc(t, plain.view(), 60, 50, s) == Status::kOk);
  CHECK(s > 0.99f);
}

TEST_CASE("bad input: invalid view, NaN, too near the border, unsampled source") {
  static TestImage img;
  test::renderTexture(img, 120, 100, kSeed);
  PatchSource source;
  Patch out;
  CHECK(source.rotated(0.0f, out) == Status::kInvalidArgument);
  CHECK(source.sample(GreyImageView{}, 60.0f, 50.0f) == Status::kInvalidArgument);
  CHECK(source.sample(img.view(), NAN, 50.0f) == Status::kNonFinite);
  CHECK(source.sample(img.view(), float(PatchSource::kReach) - 1.0f, 50.0f) == Status::kOutsideImage);
  CHECK(source.sample(img.view(), 60.0f, 100.0f - float(PatchSource::kReach)) == Status::kOutsideImage);
  CHECK_FALSE(source.valid());
  REQUIRE(source.sample(img.view(), float(PatchSource::kReach), float(PatchSource::kReach)) == Status::kOk);
  CHECK(source.rotated(NAN, out) == Status::kNonFinite);
}

TEST_CASE("imageRoll: a camera rolled about its axis turns the image by the roll everywhere") {
  const CameraModel<double> cam = camera();
  const Quat<double> q_source = quatFromRotationVector<double>(Vec3<double>(0.3, -0.2, 0.1), nullptr);
  const Mat3<double> R_source = rotationMatrix(q_source);
  for (double roll_deg : {-70.0, -10.0, 25.0, 120.0}) {
    const double roll = roll_deg * kPi / 180.0;
    const Quat<double> q_now =
        quatMultiply(q_source, quatFromRotationVector<double>(Vec3<double>(0, 0, roll), nullptr));
    for (const Vec2<double>& xn : {Vec2<double>(0, 0), Vec2<double>(0.5, -0.3), Vec2<double>(-0.6, 0.4)}) {
      CAPTURE(roll_deg);
      // The feature's direction from the camera, fixed in the world: seen at
      // xn from the source camera.
      const Vec3<double> d_W = R_source * Vec3<double>(xn(0), xn(1), 1.0) * 2.5;
      double angle = 0;
      REQUIRE(imageRoll(cam, q_source, q_now, d_W, angle) == Status::kOk);
      // Radial distortion is symmetric about the principal point, so a roll
      // turns every neighbourhood by the roll.
      CHECK(angle == doctest::Approx(roll).epsilon(1e-3));
    }
  }
  // No rotation, no turn; behind the camera, a status.
  double angle = 1;
  REQUIRE(imageRoll(cam, q_source, q_source, Vec3<double>(R_source.col(2)), angle) == Status::kOk);
  CHECK(std::fabs(angle) < 1e-12);
  CHECK(imageRoll(cam, q_source, q_source, Vec3<double>(-R_source.col(2)), angle) == Status::kBehindCamera);
}
