// The frame index files of the dataset layouts (dataset.hpp): TUM rgb.txt,
// EuRoC cam0/data.csv, and a plain folder's times.txt.
#include <didslam/file/dataset.hpp>

#include "text_fields.hpp"

namespace didslam::file {
namespace {

std::string joined(const std::string& base, std::string_view file) {
  if (base.empty() || (!file.empty() && file[0] == '/')) return std::string(file);
  return base + "/" + std::string(file);
}

// Appends a frame, or drops it when its time is not after the last kept
// frame's (dataset.hpp: dropped and counted, not an error).
void appendFrame(FrameList* list, const std::string& name, int line, std::string_view time_text, double t,
                 std::int64_t t_ns, std::string path) {
  if (!list->times_ns.empty() && t_ns <= list->times_ns.back()) {
    if (list->dropped_out_of_order == 0)
      list->first_dropped = detail::lineError(name, line, "time " + detail::quoted(time_text) +
                                                              " is not after the previous frame's: frame dropped");
    ++list->dropped_out_of_order;
    return;
  }
  list->paths.push_back(std::move(path));
  list->times.push_back(t);
  list->times_ns.push_back(t_ns);
}

// Both list formats: `time<sep>file` a line. `ns_integers`: the time is an
// integer count of nanoseconds (EuRoC), else seconds (TUM).
Status parseFrameList(std::string_view text, const std::string& name, const std::string& base, bool commas,
                      bool ns_integers, FrameList* out, std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr) {
    *err = detail::fileError(name, "no output given");
    return Status::kInvalidArgument;
  }
  const char* const kFormat = commas ? "timestamp_ns,filename" : "timestamp filename";
  FrameList list;
  detail::LineReader lines(text);
  std::string_view line;
  int number = 0;
  while (lines.next(&line, &number)) {
    if (line.empty()) continue;
    std::string_view f[2];
    const int n = detail::splitFields(line, commas, f, 2);
    if (n != 2) {
      *err = detail::lineError(name, number, std::to_string(n) + " fields, expected 2: " + kFormat);
      return Status::kBadData;
    }
    if (f[1].empty()) {
      *err = detail::lineError(name, number, "empty file name");
      return Status::kBadData;
    }
    double t = 0.0;
    std::int64_t t_ns = 0;
    if (ns_integers) {
      if (!detail::parseInt64(f[0], &t_ns) || t_ns < 0) {
        *err = detail::lineError(name, number, "timestamp " + detail::quoted(f[0]) +
                                                   " is not a count of nanoseconds");
        return Status::kBadData;
      }
      t = double(t_ns) * 1e-9;
    } else if (!detail::parseSeconds(f[0], &t, &t_ns)) {
      *err = detail::lineError(name, number, "timestamp " + detail::quoted(f[0]) + " is not a time in seconds");
      return Status::kBadData;
    }
    appendFrame(&list, name, number, f[0], t, t_ns, joined(base, f[1]));
  }
  *out = std::move(list);
  return Status::kOk;
}

}  // namespace

Status parseTumFrameList(std::string_view text, const std::string& name, const std::string& base, FrameList* out,
                         std::string* error) {
  return parseFrameList(text, name, base, false, false, out, error);
}

Status parseEurocFrameList(std::string_view text, const std::string& name, const std::string& base, FrameList* out,
                           std::string* error) {
  return parseFrameList(text, name, base, true, true, out, error);
}

Status parseTimesFile(std::string_view text, const std::string& name, std::size_t frame_count,
                      std::vector<double>* times, std::vector<std::int64_t>* times_ns, std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (times == nullptr || times_ns == nullptr) {
    *err = detail::fileError(name, "no output given");
    return Status::kInvalidArgument;
  }
  std::vector<double> t_s;
  std::vector<std::int64_t> t_ns;
  detail::LineReader lines(text);
  std::string_view line;
  int number = 0;
  while (lines.next(&line, &number)) {
    if (line.empty()) continue;
    std::string_view f[1];
    const int n = detail::splitFields(line, false, f, 1);
    if (n != 1) {
      *err = detail::lineError(name, number, std::to_string(n) + " fields, expected one time in seconds");
      return Status::kBadData;
    }
    double t = 0.0;
    std::int64_t ns = 0;
    if (!detail::parseSeconds(f[0], &t, &ns)) {
      *err = detail::lineError(name, number, "time " + detail::quoted(f[0]) + " is not a time in seconds");
      return Status::kBadData;
    }
    if (t_s.size() >= frame_count) {
      *err = detail::lineError(name, number, "more times than the " + std::to_string(frame_count) + " frames");
      return Status::kBadData;
    }
    t_s.push_back(t);
    t_ns.push_back(ns);
  }
  if (t_s.empty()) {
    *err = detail::fileError(name, "no times for the " + std::to_string(frame_count) +
                                       " frames: one time in seconds a line is needed");
    return Status::kBadData;
  }
  *times = std::move(t_s);
  *times_ns = std::move(t_ns);
  return Status::kOk;
}

}  // namespace didslam::file
