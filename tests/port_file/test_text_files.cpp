// The port's text formats: calibration, reference points, TUM trajectories,
// the index files of the dataset layouts and EuRoC's sensor.yaml — values
// read back, and each bad input an error naming the file and line.
#include <doctest/doctest.h>

#include <didslam/file/calibration_file.hpp>
#include <didslam/file/dataset.hpp>
#include <didslam/file/reference_points_file.hpp>
#include <didslam/file/tum_trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fixtures.hpp"

using namespace didslam;
using namespace didslam::file;
using didslam::test::TempDir;

TEST_CASE("calibration: the vamr format reads back; bad files name path:line") {
  TempDir dir;
  REQUIRE(dir.ok());
  REQUIRE(test::writeText(dir / "calib.txt",
                          "# width height fx fy cx cy k1 k2 p1 p2 k3\n"
                          "752 480 420.506712 420.610940 355.208298 250.336787 -0.296609 0.080818 0 0 0  # the camera\n"
                          "\n"));
  CameraIntrinsics<double> k;
  std::string error;
  REQUIRE(readCalibrationFile(dir / "calib.txt", &k, &error) == Status::kOk);
  CHECK(k.width == 752);
  CHECK(k.height == 480);
  CHECK(k.fx == 420.506712);
  CHECK(k.fy == 420.610940);
  CHECK(k.cx == 355.208298);
  CHECK(k.cy == 250.336787);
  CHECK(k.k1 == -0.296609);
  CHECK(k.k2 == 0.080818);
  CHECK(k.k3 == 0.0);
  CHECK(k.readout_s == 0.0);  // eleven fields: a global shutter

  // A twelfth field is the rolling shutter's readout time.
  REQUIRE(parseCalibration("640 480 517.3 516.5 318.6 255.3 0.26 -0.95 -0.005 0.003 1.16 0.03\n", "rs",
                           &k, &error) == Status::kOk);
  CHECK(k.k3 == 1.16);
  CHECK(k.readout_s == 0.03);

  CameraIntrinsics<double> keep;
  keep.fx = 7;
  struct Bad {
    const char* text;
    const char* expect;
  };
  const Bad bad[] = {
      {"# only a comment\n", "calib: no calibration line"},
      {"752 480 420 420 355 250 0 0 0 0\n", "calib:1: 10 fields, expected 11 or 12"},
      {"\n752 480 420 420 355 250 0 0 0 0 0 0 9\n", "calib:2: 13 fields"},
      {"752 480 420 420 355 250 0 0 0 0 0 -0.01\n", "calib:1: readout_s '-0.01' is not a time from 0 to 1 s"},
      {"752 480 420 420 355 250 0 0 0 0 0 1.5\n", "calib:1: readout_s '1.5' is not a time"},
      {"752 480 420 420 355 250 0 0 0 0 0 inf\n", "calib:1: readout_s 'inf' is not a finite number"},
      {"752 480 420 abc 355 250 0 0 0 0 0\n", "calib:1: fy 'abc' is not a finite number"},
      {"752 480 420 420 355 nan 0 0 0 0 0\n", "calib:1: cy 'nan' is not a finite number"},
      {"752.5 480 420 420 355 250 0 0 0 0 0\n", "calib:1: width '752.5' is not an integer"},
      {"752 480 -420 420 355 250 0 0 0 0 0\n", "calib:1: fx '-420' must be > 0"},
      {"752 480 420 420 355 250 0 0 0 0 0\n#\n752 480 420 420 355 250 0 0 0 0 0\n", "calib:3: a second calibration line"},
  };
  for (const Bad& b : bad) {
    CAPTURE(b.text);
    CHECK(parseCalibration(b.text, "calib", &keep, &error) == Status::kBadData);
    CHECK(error.find(b.expect) == 0);
    CHECK(keep.fx == 7);
  }
  CHECK(readCalibrationFile(dir / "missing.txt", &keep, &error) == Status::kNotFound);
  CHECK(error.find(dir / "missing.txt") == 0);
  CHECK(parseCalibration("", "calib", nullptr, &error) == Status::kInvalidArgument);
}

TEST_CASE("reference points: SPEC §9 format; wrong counts and non-numbers name path:line") {
  TempDir dir;
  REQUIRE(dir.ok());
  const std::string good =
      "# X Y Z u v\n"
      "0 0 0 248.848 104.163\n"
      "0.32 0 0 562.635 124.030   # corner 2\n"
      "0.32 0.2 0 592.849 318.547\n"
      "\t0 0.2 0 205.675 298.232\r\n";
  REQUIRE(test::writeText(dir / "refs.txt", good));
  std::vector<ReferencePoint<double>> refs;
  std::string error;
  REQUIRE(readReferencePoints(dir / "refs.txt", &refs, &error) == Status::kOk);
  REQUIRE(refs.size() == 4);
  CHECK(refs[1].X_W.x() == 0.32);
  CHECK(refs[3].X_W.y() == 0.2);
  CHECK(refs[2].uv.x() == 592.849);
  CHECK(refs[3].uv.y() == 298.232);

  std::vector<ReferencePoint<double>> keep(2);
  CHECK(parseReferencePoints("0 0 0 1 2\n0 0 1 1 2\n0 1 0 1 2\n", "r", &keep, &error) == Status::kBadData);
  CHECK(error.find("r: 3 reference points, at least 4") == 0);
  CHECK(parseReferencePoints("0 0 0 1 2\n0 0 1 1\n", "r", &keep, &error) == Status::kBadData);
  CHECK(error.find("r:2: 4 fields, expected 5") == 0);
  CHECK(parseReferencePoints("0 0 0 1 2 3\n", "r", &keep, &error) == Status::kBadData);
  CHECK(error.find("r:1: 6 fields") == 0);
  CHECK(parseReferencePoints("0 0 0 1 2\n\n0 x 0 1 2\n", "r", &keep, &error) == Status::kBadData);
  CHECK(error.find("r:3: Y 'x' is not a finite number") == 0);
  CHECK(parseReferencePoints("0 0 0 1 inf\n", "r", &keep, &error) == Status::kBadData);
  CHECK(error.find("r:1: v 'inf'") == 0);
  CHECK(parseReferencePoints("0 0 0 1 2,5\n", "r", &keep, &error) == Status::kBadData);
  CHECK(keep.size() == 2);
  CHECK(readReferencePoints(dir / "none.txt", &keep, &error) == Status::kNotFound);
}

TEST_CASE("TUM trajectory: values, normalisation, order and bad lines") {
  std::vector<TimedPose> poses;
  std::string error;
  REQUIRE(parseTumTrajectory("# t tx ty tz qx qy qz qw\n"
                             "1305031102.175304 1 2 3 0 0 0 1\n"
                             "1305031102.211214 1.5 2 3 0 0 0.6 0.8\n"
                             "1305031102.5 1 2 3 0 0 0 2\n",
                             "gt", &poses, &error) == Status::kOk);
  REQUIRE(poses.size() == 3);
  CHECK(poses[0].t == 1305031102.175304);
  CHECK(poses[1].T_WC.r_WC.x() == 1.5);
  CHECK(poses[1].T_WC.q_WC(0) == doctest::Approx(0.8));  // w first inside didslam
  CHECK(poses[1].T_WC.q_WC(3) == doctest::Approx(0.6));
  CHECK(poses[2].T_WC.q_WC(0) == doctest::Approx(1.0));  // normalised

  std::vector<TimedPose> keep(1);
  CHECK(parseTumTrajectory("1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n", "gt", &keep, &error) == Status::kBadData);
  CHECK(error.find("gt:2: time '0.5' is not after the previous pose's") == 0);
  CHECK(parseTumTrajectory("1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "gt", &keep, &error) == Status::kBadData);
  CHECK(error.find("gt:2:") == 0);
  CHECK(parseTumTrajectory("1 0 0 0 0 0 1\n", "gt", &keep, &error) == Status::kBadData);
  CHECK(error.find("gt:1: 7 fields, expected 8") == 0);
  CHECK(parseTumTrajectory("1 0 0 zero 0 0 0 1\n", "gt", &keep, &error) == Status::kBadData);
  CHECK(error.find("gt:1: field 4 'zero' is not a number") == 0);
  CHECK(parseTumTrajectory("1 0 0 0 0 0 0 0\n", "gt", &keep, &error) == Status::kBadData);
  CHECK(error.find("gt:1: quaternion norm") == 0);
  CHECK(parseTumTrajectory("1 0 nan 0 0 0 0 1\n", "gt", &keep, &error) == Status::kBadData);
  CHECK(keep.size() == 1);
  std::vector<TimedPose> empty(3);
  CHECK(parseTumTrajectory("# nothing\n", "gt", &empty, &error) == Status::kOk);
  CHECK(empty.empty());
}

TEST_CASE("frame lists: TUM rgb.txt, EuRoC data.csv, times.txt; out-of-order frames dropped and counted") {
  FrameList list;
  std::string error;
  REQUIRE(parseTumFrameList("# timestamp filename\n"
                            "1305031102.175304 rgb/1305031102.175304.png\n"
                            "1305031102.211214 rgb/b.png\n"
                            "1305031102.100000 rgb/late.png\n"
                            "1305031102.243211 /abs/c.png\n",
                            "rgb.txt", "/d", &list, &error) == Status::kOk);
  REQUIRE(list.paths.size() == 3);
  CHECK(list.paths[0] == "/d/rgb/1305031102.175304.png");
  CHECK(list.paths[2] == "/abs/c.png");
  // Exact nanoseconds from the decimal text, beyond double's resolution.
  CHECK(list.times_ns[0] == 1305031102175304000LL);
  CHECK(list.times_ns[1] == 1305031102211214000LL);
  CHECK(list.dropped_out_of_order == 1);
  CHECK(list.first_dropped.find("rgb.txt:4: time '1305031102.100000' is not after") == 0);

  FrameList keep;
  keep.paths = {"x"};
  CHECK(parseTumFrameList("1.0\n", "rgb.txt", "", &keep, &error) == Status::kBadData);
  CHECK(error.find("rgb.txt:1: 1 fields, expected 2") == 0);
  CHECK(parseTumFrameList("one a.png\n", "rgb.txt", "", &keep, &error) == Status::kBadData);
  CHECK(error.find("rgb.txt:1: timestamp 'one'") == 0);
  CHECK(keep.paths.size() == 1);

  REQUIRE(parseEurocFrameList("#timestamp [ns],filename\r\n"
                              "1403636579763555584,1403636579763555584.png\r\n"
                              "1403636579813555456, 1403636579813555456.png\r\n"
                              "1403636579813555456,dup.png\r\n",
                              "data.csv", "cam0/data", &list, &error) == Status::kOk);
  REQUIRE(list.paths.size() == 2);
  CHECK(list.paths[1] == "cam0/data/1403636579813555456.png");
  CHECK(list.times_ns[0] == 1403636579763555584LL);
  CHECK(list.dropped_out_of_order == 1);
  CHECK(parseEurocFrameList("1403636579763555584;a.png\n", "data.csv", "", &keep, &error) == Status::kBadData);
  CHECK(error.find("data.csv:1: 1 fields, expected 2") == 0);
  CHECK(parseEurocFrameList("1.5e9,a.png\n", "data.csv", "", &keep, &error) == Status::kBadData);
  CHECK(error.find("data.csv:1: timestamp '1.5e9' is not a count of nanoseconds") == 0);
  CHECK(parseEurocFrameList("12,\n", "data.csv", "", &keep, &error) == Status::kBadData);
  CHECK(error.find("data.csv:1: empty file name") == 0);

  std::vector<double> t;
  std::vector<std::int64_t> ns;
  REQUIRE(parseTimesFile("# seconds\n0\n0.05\n0.1\n", "times.txt", 3, &t, &ns, &error) == Status::kOk);
  CHECK(ns == std::vector<std::int64_t>{0, 50000000, 100000000});
  REQUIRE(parseTimesFile("0\n0.05\n", "times.txt", 3, &t, &ns, &error) == Status::kOk);
  CHECK(ns == std::vector<std::int64_t>{0, 50000000});  // fewer: openDataset leaves the rest out
  CHECK(parseTimesFile("# none\n", "times.txt", 3, &t, &ns, &error) == Status::kBadData);
  CHECK(error.find("times.txt: no times for the 3 frames") == 0);
  CHECK(parseTimesFile("0\n1\n2\n3\n", "times.txt", 3, &t, &ns, &error) == Status::kBadData);
  CHECK(error.find("times.txt:4: more times than the 3 frames") == 0);
  CHECK(parseTimesFile("0\n1 2\n3\n", "times.txt", 3, &t, &ns, &error) == Status::kBadData);
  CHECK(error.find("times.txt:2:") == 0);
  CHECK(t.size() == 2);
}

TEST_CASE("EuRoC sensor.yaml and ground truth") {
  const std::string yaml =
      "# General sensor definitions.\n"
      "sensor_type: camera\n"
      "comment: VI-Sensor cam0 (MT9M034)\n"
      "\n"
      "# Sensor extrinsics wrt. the body-frame.\n"
      "T_BS:\n"
      "  cols: 4\n"
      "  rows: 4\n"
      "  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,\n"
      "         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n"
      "        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n"
      "         0.0, 0.0, 0.0, 1.0]\n"
      "\n"
      "rate_hz: 20\n"
      "resolution: [752, 480]\n"
      "camera_model: pinhole\n"
      "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
      "distortion_model: radial-tangential\n"
      "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n";
  CameraIntrinsics<double> k;
  Pose<double> T_BS;
  bool has_T_BS = false;
  std::string error;
  REQUIRE(parseEurocSensorYaml(yaml, "sensor.yaml", &k, &T_BS, &has_T_BS, &error) == Status::kOk);
  CHECK(k.width == 752);
  CHECK(k.height == 480);
  CHECK(k.fx == 458.654);
  CHECK(k.cy == 248.375);
  CHECK(k.k1 == -0.28340811);
  CHECK(k.p2 == 1.76187114e-05);
  CHECK(has_T_BS);
  CHECK(T_BS.r_WC.x() == -0.0216401454975);
  CHECK(T_BS.r_WC.z() == 0.00981073058949);
  // R(0,1) = -0.99988: a rotation of about +90 degrees about z.
  CHECK(T_BS.q_WC.norm() == doctest::Approx(1.0));
  CHECK(std::abs(T_BS.q_WC(3)) == doctest::Approx(std::sqrt(0.5)).epsilon(0.02));

  CameraIntrinsics<double> keep;
  keep.fx = 3;
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = yaml;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  CHECK(parseEurocSensorYaml(replaced("radial-tangential", "equidistant"), "y", &keep, &T_BS, &has_T_BS, &error) ==
        Status::kBadData);
  CHECK(error.find("y:18: distortion_model 'equidistant' is not supported") == 0);
  CHECK(parseEurocSensorYaml(replaced("[752, 480]", "[752]"), "y", &keep, &T_BS, &has_T_BS, &error) ==
        Status::kBadData);
  CHECK(error.find("y:15: resolution") == 0);
  CHECK(parseEurocSensorYaml(replaced("458.654", "fu"), "y", &keep, &T_BS, &has_T_BS, &error) == Status::kBadData);
  CHECK(error.find("y:17: intrinsics: list value 'fu'") == 0);
  CHECK(parseEurocSensorYaml(replaced("0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 0.0, 1.0"), "y", &keep, &T_BS, &has_T_BS,
                             &error) == Status::kBadData);
  CHECK(error.find("y:9: data: list without its closing ']'") == 0);
  CHECK(parseEurocSensorYaml(replaced("0.999557249008", "0.5"), "y", &keep, &T_BS, &has_T_BS, &error) ==
        Status::kBadData);
  CHECK(error.find("y:9: T_BS is not a rigid transform") == 0);
  CHECK(parseEurocSensorYaml("sensor_type: imu\n", "y", &keep, &T_BS, &has_T_BS, &error) == Status::kBadData);
  CHECK(keep.fx == 3);

  std::vector<TimedPose> gt;
  REQUIRE(parseEurocGroundTruth("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
                                "q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1]\n"
                                "1403636580838555648,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-"
                                "0.082152,-0.027876\n"
                                "1403636580843555328,4.688177,-1.786770,0.787695,0.534640,-0.152990,-0.826976,-"
                                "0.082863,-0.029272\n",
                                "gt.csv", &gt, &error) == Status::kOk);
  REQUIRE(gt.size() == 2);
  CHECK(gt[0].t == doctest::Approx(1403636580.838555648));
  CHECK(gt[1].T_WC.r_WC.z() == 0.787695);
  CHECK(gt[0].T_WC.q_WC(0) == doctest::Approx(0.534108).epsilon(1e-5));
  std::vector<TimedPose> keep_gt;
  CHECK(parseEurocGroundTruth("2,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n", "gt.csv", &keep_gt, &error) == Status::kBadData);
  CHECK(error.find("gt.csv:2: timestamp '1' is not after the previous one") == 0);
  CHECK(parseEurocGroundTruth("2,0,0,0,1,0,0\n", "gt.csv", &keep_gt, &error) == Status::kBadData);
  CHECK(error.find("gt.csv:1: 7 fields") == 0);
  CHECK(keep_gt.empty());
}

TEST_CASE("natural order of frame names") {
  CHECK(naturalLess("frame2.png", "frame10.png"));
  CHECK(!naturalLess("frame10.png", "frame2.png"));
  CHECK(naturalLess("img_0009.jpg", "img_0010.jpg"));
  CHECK(naturalLess("a1b2", "a1b10"));
  CHECK(naturalLess("1.png", "01.png"));  // equal values: fewer leading zeros first
  CHECK(!naturalLess("x.png", "x.png"));
  CHECK(naturalLess("99999999999999999999998", "99999999999999999999999"));
  CHECK(naturalLess("abc", "abd"));
  CHECK(naturalLess("ab", "abc"));
}
