// Fuzzes the dataset index parsers (dataset.hpp, tum_trajectory.hpp): the
// first byte picks TUM rgb.txt, EuRoC data.csv, a times file, EuRoC
// sensor.yaml, a TUM trajectory or EuRoC ground truth. Results are checked
// against the documented invariants.
#include <didslam/file/dataset.hpp>
#include <didslam/file/tum_trajectory.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

using namespace didslam;
using namespace didslam::file;

namespace {

void checkError(Status s, const std::string& error) {
  if (s != Status::kOk && (error.empty() || error.find('\n') != std::string::npos)) std::abort();
}

void checkFrames(const FrameList& list) {
  if (list.paths.size() != list.times.size() || list.paths.size() != list.times_ns.size()) std::abort();
  for (std::size_t i = 1; i < list.times_ns.size(); ++i)
    if (list.times_ns[i] <= list.times_ns[i - 1]) std::abort();
}

// TUM times increase strictly; EuRoC's are strict in nanoseconds, and two
// nanosecond stamps may round to one double in seconds.
void checkPoses(const std::vector<TimedPose>& poses, bool strict) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!std::isfinite(poses[i].t) || std::abs(poses[i].T_WC.q_WC.norm() - 1.0) > 1e-9) std::abort();
    if (i > 0 && (strict ? !(poses[i].t > poses[i - 1].t) : poses[i].t < poses[i - 1].t)) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string error;
  Status s = Status::kOk;
  switch (data[0] % 6) {
    case 0: {
      FrameList list;
      s = parseTumFrameList(text, "rgb.txt", "base", &list, &error);
      checkFrames(list);
      break;
    }
    case 1: {
      FrameList list;
      s = parseEurocFrameList(text, "data.csv", "base", &list, &error);
      checkFrames(list);
      break;
    }
    case 2: {
      std::vector<double> t;
      std::vector<std::int64_t> ns;
      const std::size_t count = std::size_t(data[0] / 6);  // 0..42 frames
      s = parseTimesFile(text, "times.txt", count, &t, &ns, &error);
      if (s == Status::kOk && (t.empty() || t.size() > count || ns.size() != t.size())) std::abort();
      break;
    }
    case 3: {
      CameraIntrinsics<double> k;
      Pose<double> T_BS;
      bool has_T_BS = false;
      s = parseEurocSensorYaml(text, "sensor.yaml", &k, &T_BS, &has_T_BS, &error);
      if (s == Status::kOk && (k.width < 1 || k.height < 1 || !(k.fx > 0) || !(k.fy > 0) ||
                               std::abs(T_BS.q_WC.norm() - 1.0) > 1e-9))
        std::abort();
      break;
    }
    case 4: {
      std::vector<TimedPose> poses;
      s = parseTumTrajectory(text, "traj.tum", &poses, &error);
      checkPoses(poses, true);
      break;
    }
    default: {
      std::vector<TimedPose> poses;
      s = parseEurocGroundTruth(text, "gt.csv", &poses, &error);
      checkPoses(poses, false);
      break;
    }
  }
  checkError(s, error);
  return 0;
}
